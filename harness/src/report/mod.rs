//! Reports: `reports/<experiment>/report.md` with PNG + SVG figures, built only from
//! `results/<experiment>/`: the run summaries and tables, `experiment.toml`,
//! `provenance.json` and `figure_inputs.json` (what the figures draw besides runs:
//! motor maps, signal plans, gear counts). Nothing under `vehicles/`, `scenarios/`
//! or `data/` is read, so a results folder copied elsewhere reports the same.

mod breakeven;
mod compare;
#[cfg(test)]
mod consistency;
mod decomposition;
mod dp_gap;
mod figures;
mod paper_causes;
mod paper_table;
mod prediction_fig;
mod prediction_value;

pub use prediction_fig::prediction_figure;
mod plot;
mod safety;
mod sensitivity;
mod sensitivity_hist;
mod solve_time;
mod sweep_table;
mod tables;
#[cfg(test)]
mod test_rows;
mod unavoidable;
mod violations;
mod work;

use crate::results::{file, Paths, ResultsDir, RunRow};
use crate::resume::read_summaries;
use crate::table::read_parquet;
use anyhow::Result;
use polars::prelude::DataFrame;
use std::fmt::Write;

/// The paper's two vehicles, as the committed vehicle files name them: the
/// paper-comparison rows, the "vs 1-speed" columns and the sweep baselines are
/// defined against these two names, here only.
pub const SINGLE_SPEED: &str = "single-speed";
pub const THREE_SPEED: &str = "three-speed";

/// What the report is built from.
pub struct ReportData {
    pub experiment: String,
    pub rows: Vec<RunRow>,
    pub cycles: Option<DataFrame>,
    pub provenance: Option<crate::provenance::Provenance>,
    /// Absent in results benched before the report recorded them.
    pub figure_inputs: Option<crate::figure_inputs::FigureInputs>,
    /// The loop the runs ran (budget, spacing limits), from the recorded `experiment.toml`.
    pub loop_settings: Option<crate::sim::LoopSettings>,
    /// The experiment's sweeps as recorded (empty when not recorded): the order
    /// its sweep variants were listed in.
    pub sweeps: Vec<crate::sweep::Sweep>,
}

impl ReportData {
    pub fn load(paths: &Paths, exp: &str) -> Result<Self> {
        let rows = read_summaries(paths, exp)?;
        let dir = paths.results(exp);
        let cycles = dir.join(file::CYCLES_PARQUET);
        let cycles = if cycles.is_file() {
            crate::resume::check_gathered(&dir, file::CYCLES_PARQUET)?;
            Some(read_parquet(&cycles)?)
        } else {
            None
        };
        // Optional, but a damaged one is an error, not a report without provenance
        // (or with an edited one: its digest is in tables.json).
        let prov = dir.join(file::PROVENANCE);
        if prov.is_file() {
            crate::resume::check_gathered(&dir, file::PROVENANCE)?;
        }
        let provenance = match std::fs::read(&prov) {
            Err(_) => None,
            Ok(bytes) => Some(serde_json::from_slice(&bytes).map_err(|e| {
                anyhow::anyhow!("{}: not a provenance record: {e}", prov.display())
            })?),
        };
        let figure_inputs = crate::figure_inputs::load(&dir)?;
        let recorded = std::fs::read_to_string(dir.join(file::EXPERIMENT))
            .ok()
            .and_then(|t| toml::from_str::<crate::experiment::Experiment>(&t).ok());
        let sweeps = recorded
            .as_ref()
            .map(|e| e.sweeps.clone())
            .unwrap_or_default();
        let loop_settings = recorded.map(|e| e.loop_settings);
        Ok(ReportData {
            experiment: exp.to_owned(),
            rows,
            cycles,
            provenance,
            figure_inputs,
            loop_settings,
            sweeps,
        })
    }

    /// The spacing limits the runs were measured against (the paper's for
    /// results recorded before the loop owned them).
    pub fn spacing(&self) -> crate::metrics::SpacingLimits {
        self.loop_settings
            .as_ref()
            .map_or(crate::metrics::SpacingLimits::PAPER, |l| l.spacing())
    }

    /// The plant steps of one run (None if the run has no steps file).
    pub fn steps(&self, paths: &Paths, key: &str) -> Option<DataFrame> {
        read_parquet(&ResultsDir::new(paths, &self.experiment).run(key).steps()).ok()
    }
}

/// How many of an experiment's runs a report covers.
#[derive(Debug, Clone)]
pub struct Coverage {
    /// The experiment's runs (its expanded run keys).
    pub expected: usize,
    /// Those without a completed `runs/<key>/summary.json`, sorted.
    pub missing: Vec<String>,
}

/// How many missing runs a message or report names one by one.
const MISSING_LISTED: usize = 20;

/// `  key` lines for up to [`MISSING_LISTED`] keys, then `  ... and N more`.
fn list_keys(keys: &[String], indent: &str) -> String {
    let mut s = String::new();
    for k in keys.iter().take(MISSING_LISTED) {
        let _ = writeln!(s, "{indent}{k}");
    }
    if keys.len() > MISSING_LISTED {
        let _ = writeln!(s, "{indent}... and {} more", keys.len() - MISSING_LISTED);
    }
    s
}

/// The run keys a report of `exp` must cover, or an error when there is no such
/// experiment or no results folder for it. Nothing is written.
///
/// The keys are those the last bench recorded ([`crate::results::file::EXPECTED_RUNS`]:
/// `runner::expand` + `RunSpec::key` of the experiment it ran); results benched
/// before that record expand the `experiment.toml` recorded beside them, else
/// `experiments/<exp>.toml`.
pub fn expected_runs(paths: &Paths, exp: &str) -> Result<Vec<String>> {
    let experiment_file = paths.experiment(exp);
    let dir = paths.results(exp);
    let recorded = dir.join(file::EXPERIMENT);
    if !experiment_file.is_file() && !recorded.is_file() {
        let experiments = paths.root.join("experiments");
        let known = crate::experiment::available(&experiments);
        let benched: Vec<String> = std::fs::read_dir(paths.results_root())
            .into_iter()
            .flatten()
            .flatten()
            .filter(|e| e.path().join(file::EXPERIMENT).is_file())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !known.contains(n))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        let mut msg = format!(
            "no experiment `{exp}`: {} does not exist (nor results benched from it, {})",
            experiment_file.display(),
            recorded.display()
        );
        if known.is_empty() {
            let _ = write!(msg, "; {} holds no experiments", experiments.display());
        } else {
            let _ = write!(msg, "; experiments: {}", known.join(", "));
        }
        if !benched.is_empty() {
            let _ = write!(
                msg,
                "; results of other experiments in {}: {}",
                paths.results_root().display(),
                benched.join(", ")
            );
        }
        anyhow::bail!("{msg}");
    }
    if !dir.is_dir() {
        // A broken experiment file (a name that is not its file's) says so first.
        if experiment_file.is_file() {
            crate::experiment::Experiment::load(&experiment_file)?;
        }
        anyhow::bail!(
            "{}: no results for experiment `{exp}` (the folder does not exist); `ecoshift bench {exp}` runs it",
            dir.display()
        );
    }
    if let Some(keys) =
        crate::results::read_expected_runs(&crate::results::ResultsDir::new(paths, exp), exp)?
    {
        return Ok(keys);
    }
    let e = if recorded.is_file() {
        let text = std::fs::read_to_string(&recorded)
            .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", recorded.display()))?;
        toml::from_str::<crate::experiment::Experiment>(&text)
            .map_err(|e| anyhow::anyhow!("{}: {}", recorded.display(), e.message()))?
    } else {
        crate::experiment::Experiment::load(&experiment_file)?
    };
    let specs = crate::runner::expand(&e, paths).map_err(|err| {
        anyhow::anyhow!(
            "{err:#}: {} has no {} (benched before it was recorded) and the experiment's runs cannot be listed here; `ecoshift bench {exp} --gather` in the repository records them",
            dir.display(),
            crate::results::file::EXPECTED_RUNS
        )
    })?;
    let mut keys: Vec<String> = specs.iter().map(|s| s.key(paths)).collect();
    keys.sort();
    keys.dedup();
    Ok(keys)
}

/// Writes `reports/<exp>/report.md` and its figures from `results/<exp>/`.
///
/// Fails, writing nothing, when the experiment does not exist, has no results
/// folder or no completed run, or (unless `allow_partial`) when any of its runs
/// lacks results (a run whose `summary.json` is gone is missing too); the error
/// names the missing runs. With `allow_partial` the report says at its top which
/// runs it lacks. Runs under `runs/` that are not runs of the experiment (left by
/// older settings) are left out. Figures in `figures/` that this report does not
/// show (left by an earlier report, or half drawn) are removed.
pub fn write_report(paths: &Paths, exp: &str, allow_partial: bool) -> Result<Coverage> {
    let expected = expected_runs(paths, exp)?;
    let mut data = ReportData::load(paths, exp)?;
    let want: std::collections::BTreeSet<&str> = expected.iter().map(String::as_str).collect();
    data.rows.retain(|r| want.contains(r.key.as_str()));
    let done: std::collections::BTreeSet<&str> = data.rows.iter().map(|r| r.key.as_str()).collect();
    let coverage = Coverage {
        expected: expected.len(),
        missing: expected
            .iter()
            .filter(|k| !done.contains(k.as_str()))
            .cloned()
            .collect(),
    };
    let results = paths.results(exp);
    if data.rows.is_empty() {
        anyhow::bail!(
            "{}: no completed runs of experiment `{exp}` (0 of {} have runs/<key>/summary.json); nothing to report; `ecoshift bench {exp}` runs them",
            results.display(),
            coverage.expected
        );
    }
    if !coverage.missing.is_empty() && !allow_partial {
        anyhow::bail!(
            "{}: {} of {} runs of experiment `{exp}` have no results (no runs/<key>/summary.json):\n{}`ecoshift bench {exp}` runs them (resuming the rest), or report what there is with --allow-partial",
            results.display(),
            coverage.missing.len(),
            coverage.expected,
            list_keys(&coverage.missing, "  ")
        );
    }
    let out = paths.reports(exp);
    let fig_dir = out.join("figures");
    std::fs::create_dir_all(&fig_dir)?;
    let mut md = String::new();
    writeln!(md, "# ecoshift report: `{exp}`\n")?;
    if !coverage.missing.is_empty() {
        writeln!(
            md,
            "> **Partial results** (`--allow-partial`): {} of the experiment's {} runs have no results in `results/{exp}/` and are missing from every table and figure below; `ecoshift bench {exp}` runs them. Missing runs:\n>",
            coverage.missing.len(),
            coverage.expected
        )?;
        for line in list_keys(&coverage.missing, "").lines() {
            writeln!(md, "> - `{line}`")?;
        }
        md.push('\n');
    }
    if let Some(p) = &data.provenance {
        writeln!(
            md,
            "Generated from commit `{}`{} on {} ({} cores). {} runs, {} failed. Built only from `results/{exp}/` by `ecoshift report {exp}`.\n",
            p.commit,
            if p.dirty { " (with uncommitted changes)" } else { "" },
            p.machine,
            p.cpus,
            data.rows.len(),
            data.rows.iter().filter(|r| !r.ok).count()
        )?;
    }
    writeln!(md, "{}\n", compare::SIGN_CONVENTION)?;
    // Sweep studies lead with their own section; the generic tables follow.
    if let Some(s) = sensitivity::section(&data, &fig_dir)? {
        md.push_str(&s);
        if let Some(h) = sensitivity_hist::section(paths, &data, &fig_dir)? {
            md.push_str(&h);
        }
    }
    if let Some(t) = sweep_table::section(&data) {
        md.push_str(&t);
    }
    if let Some(s) = safety::section(&data) {
        md.push_str(&s);
    }
    if let Some(u) = unavoidable::section(paths, &data)? {
        md.push_str(&u);
    }
    md.push_str(&tables::energy(&data));
    if let Some(t) = paper_table::paper_vs_ecoshift(&data) {
        md.push_str(&t);
    }
    if let Some(d) = decomposition::section(&data, &fig_dir)? {
        md.push_str(&d);
    }
    if let Some(p) = prediction_value::section(&data, &fig_dir)? {
        md.push_str(&p);
    }
    md.push_str(&solve_time::solve_time(&data));
    md.push_str(&work::solver_work(&data));
    md.push_str(&tables::safety_comfort(&data));
    if let Some(v) = violations::section(paths, &data, &["dp", "miqp", "nmpc", "dp-mpc"])? {
        md.push_str(&v);
    }
    md.push_str(&tables::failures(&data));
    md.push_str(&figures::write_all(paths, &data, &fig_dir)?);
    remove_unlinked_figures(&fig_dir, &md)?;
    crate::table::write_atomic(&out.join("report.md"), md.as_bytes())?;
    Ok(coverage)
}

/// Removes the files in `dir` that `md` does not link as `(figures/<file>)`: every
/// figure drawn for this report is linked, so what is left is stale (a figure an
/// earlier report drew and this one did not) or half drawn (a PNG whose SVG failed).
fn remove_unlinked_figures(dir: &std::path::Path, md: &str) -> Result<()> {
    for e in std::fs::read_dir(dir)?.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if e.path().is_file() && !md.contains(&format!("(figures/{name})")) {
            std::fs::remove_file(e.path())
                .map_err(|err| anyhow::anyhow!("removing stale {}: {err}", e.path().display()))?;
        }
    }
    Ok(())
}
