//! Runs an experiment's matrix: resumable by run key, parallel over runs, and
//! failures recorded as rows rather than crashes. Where each file goes is
//! [`crate::results`]; each run is single-threaded inside, so solve times stay
//! comparable; runs are spread over a rayon pool (`--jobs`).

use crate::experiment::Experiment;
use crate::metrics::{compute, RunMetrics};
use crate::registry::PredictorKind;
use crate::results::{file, write_expected_runs, ResultsDir, RunDir};
use crate::results::{overrides_json, Paths, RunRow, RunSpec};
use crate::sim::{run_closed_loop, CycleRecord, LoopSettings};
use crate::sweep::{check_as_file, select, variants};
use crate::table::{rows_to_df, write_csv, write_json};
use anyhow::{bail, Context, Result};
use ecoshift_models::scenario::{manifest, Scenario};
use ecoshift_models::strategy::Artifact;
use ecoshift_models::vehicle_override::{load_with_overrides, FieldOverride};
use ecoshift_models::Vehicle;
use ecoshift_prediction::eval::with_cv_share;
use ecoshift_prediction::{GuardConfig, Guarded};
use ecoshift_strategies::emergency::EmergencyBraking;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub fn expand(exp: &Experiment, paths: &Paths) -> Result<Vec<RunSpec>> {
    let mut scen = Vec::new();
    for s in &exp.suites {
        scen.extend(manifest::resolve(&paths.scenarios(), s)?);
    }
    scen.sort();
    scen.dedup();
    let mut vehicles = Vec::new();
    for base in &exp.vehicles {
        check_as_file(base, &paths.vehicle(base), &exp.sweeps)
            .with_context(|| format!("experiment `{}`", exp.name))?;
        for v in variants(base, &exp.sweeps)? {
            if !v.overrides.is_empty() {
                // Fail before any run, naming the variant and the field.
                load_with_overrides(&paths.vehicle(base), &v.overrides).with_context(|| {
                    format!("experiment `{}`: sweep variant `{}`", exp.name, v.name)
                })?;
            }
            vehicles.push(v);
        }
    }
    // A selection that selects nothing is a typo, not a smaller experiment.
    for (i, strat) in exp.strategies.iter().enumerate() {
        for p in strat.vehicles.iter().flatten() {
            if select(&vehicles, p).next().is_none() {
                bail!(
                    "experiment `{}`: strategies[{i}] (`{}` `{}`): field `vehicles`: `{p}` selects none of the experiment's vehicles ({})",
                    exp.name,
                    strat.kind.name(),
                    strat.preset,
                    vehicles.iter().map(|v| v.name.as_str()).collect::<Vec<_>>().join(", ")
                );
            }
        }
    }
    let mut out = Vec::new();
    for (id, path) in &scen {
        for strat in &exp.strategies {
            for var in &vehicles {
                let veh = &var.name;
                if strat.vehicles.as_ref().is_some_and(|v| {
                    !v.iter()
                        .any(|p| select(&vehicles, p).any(|s| s.name == var.name))
                }) {
                    continue;
                }
                let suite = id.split('/').next().unwrap_or("");
                if strat
                    .suites
                    .as_ref()
                    .is_some_and(|s| !s.iter().any(|x| x == id || x == suite))
                {
                    continue;
                }
                for &seed in &exp.seeds {
                    out.push(RunSpec {
                        scenario: id.clone(),
                        scenario_path: path.clone(),
                        vehicle: veh.clone(),
                        strategy: strat.clone(),
                        predictor: strat.predictor.unwrap_or(exp.predictor),
                        seed,
                        loop_settings: strat.loop_settings(&exp.loop_settings),
                        variant: (!var.overrides.is_empty()).then(|| var.clone()),
                    });
                }
            }
        }
    }
    Ok(out)
}

/// Caches loaded scenarios and vehicles across runs.
#[derive(Default)]
pub struct Cache {
    scenarios: std::sync::Mutex<BTreeMap<PathBuf, Arc<Scenario>>>,
    vehicles: std::sync::Mutex<BTreeMap<(PathBuf, String), Arc<Vehicle>>>,
}

impl Cache {
    pub fn scenario(&self, p: &Path) -> Result<Arc<Scenario>> {
        if let Some(s) = self.scenarios.lock().expect("cache").get(p) {
            return Ok(s.clone());
        }
        let s = Arc::new(manifest::load_scenario(p)?);
        self.scenarios
            .lock()
            .expect("cache")
            .insert(p.to_owned(), s.clone());
        Ok(s)
    }
    pub fn vehicle(&self, p: &Path, overrides: &[FieldOverride]) -> Result<Arc<Vehicle>> {
        let key = (p.to_owned(), serde_json::to_string(overrides)?);
        if let Some(v) = self.vehicles.lock().expect("cache").get(&key) {
            return Ok(v.clone());
        }
        let v = Arc::new(load_with_overrides(p, overrides)?);
        self.vehicles.lock().expect("cache").insert(key, v.clone());
        Ok(v)
    }
}

/// Outputs of one completed run, ready to write.
pub struct RunOutput {
    pub row: RunRow,
    pub steps: Vec<crate::sim::StepRow>,
    pub cycles: Vec<CycleRecord>,
    /// The strategy's files for the run folder (an external controller's stderr).
    pub artifacts: Vec<Artifact>,
}

/// The scenario as this run's entry connects it: its own connected vehicles, or
/// the entry's `cv_share` of them drawn by the run's seed.
pub(crate) fn connected_as_specified(sc: Arc<Scenario>, spec: &RunSpec) -> Arc<Scenario> {
    match spec.strategy.cv_share {
        Some(share) => Arc::new(with_cv_share(&sc, share, spec.seed)),
        None => sc,
    }
}

pub fn execute(spec: &RunSpec, exp_name: &str, paths: &Paths, cache: &Cache) -> RunOutput {
    let t0 = std::time::Instant::now();
    let key = spec.key(paths);
    let mut row = RunRow {
        experiment: exp_name.to_owned(),
        key: key.clone(),
        scenario: spec.scenario.clone(),
        suite: spec.scenario.split('/').next().unwrap_or("").to_owned(),
        strategy: spec.strategy.kind.name().to_owned(),
        preset: spec.strategy.preset.clone(),
        vehicle: spec.vehicle.clone(),
        vehicle_base: spec.vehicle_file().to_owned(),
        overrides: overrides_json(spec.overrides()),
        predictor: spec.predictor.name().to_owned(),
        oracle: spec.predictor == PredictorKind::Oracle,
        seed: spec.seed,
        settings_hash: spec.settings_hash(paths),
        ok: false,
        error: String::new(),
        wall_s: 0.0,
        safety_filter: spec.loop_settings.safety_filter,
        metrics: RunMetrics::default(),
    };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| -> Result<_> {
        let sc = connected_as_specified(cache.scenario(&spec.scenario_path)?, spec);
        let veh = cache.vehicle(&paths.vehicle(spec.vehicle_file()), spec.overrides())?;
        let mut strategy = spec
            .strategy
            .kind
            .build(&spec.strategy.settings, &spec.loop_settings.grid())
            .map_err(anyhow::Error::msg)?;
        if spec.strategy.emergency_braking {
            let d_min = spec.loop_settings.spacing().d_min_m;
            strategy = Box::new(EmergencyBraking::new(strategy, d_min));
        }
        let mut predictor = spec
            .predictor
            .build_with(&sc, spec.strategy.prediction_error, spec.seed)
            .map_err(anyhow::Error::msg)?;
        if spec.strategy.guard {
            predictor = Box::new(Guarded::new(predictor, GuardConfig::default()));
        }
        let oracle = strategy.needs_oracle() || predictor.is_oracle();
        let trace = run_closed_loop(
            &sc,
            &veh,
            strategy.as_mut(),
            predictor.as_mut(),
            &spec.loop_settings,
        );
        let m = compute(
            &trace,
            spec.loop_settings.spacing(),
            spec.loop_settings.budget_s,
            spec.loop_settings.plant_dt_s,
        );
        Ok((trace, m, oracle))
    }));
    row.wall_s = t0.elapsed().as_secs_f64();
    match result {
        Ok(Ok((mut trace, _, _))) if trace.fault.is_some() => {
            let mut out = failed(
                row,
                trace.fault.take().unwrap_or_default(),
                &spec.loop_settings,
            );
            out.artifacts = trace.artifacts;
            out
        }
        Ok(Ok((trace, m, oracle))) => {
            row.ok = true;
            row.oracle = oracle;
            row.metrics = m;
            RunOutput {
                row,
                steps: trace.steps,
                cycles: trace.cycles,
                artifacts: trace.artifacts,
            }
        }
        Ok(Err(e)) => failed(row, format!("{e:#}"), &spec.loop_settings),
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failed(row, format!("panic: {msg}"), &spec.loop_settings)
        }
    }
}

/// A failed run is a row charged the time limit, never dropped.
fn failed(mut row: RunRow, error: String, ls: &LoopSettings) -> RunOutput {
    row.ok = false;
    row.error = error;
    let ms = ls.budget_s * 1e3;
    row.metrics = RunMetrics {
        solve_mean_ms: ms,
        solve_p50_ms: ms,
        solve_p95_ms: ms,
        solve_p99_ms: ms,
        solve_max_ms: ms,
        wh_per_km: f64::NAN,
        energy_wh: f64::NAN,
        ..RunMetrics::default()
    };
    RunOutput {
        row,
        steps: vec![],
        cycles: vec![],
        artifacts: vec![],
    }
}

/// Writes a run's tables, then its `summary.json` naming their SHA-256
/// ([`crate::resume`]). A rerun first removes the old summary, so a kill while the
/// new tables are written leaves the run incomplete, never half old, half new.
pub fn write_run(dir: &Path, out: &RunOutput) -> Result<()> {
    let run = RunDir::at(dir);
    for f in [run.summary(), run.steps(), run.cycles()] {
        match std::fs::remove_file(&f) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).with_context(|| format!("removing {}", f.display())),
        }
    }
    let mut files = crate::resume::FileDigests::new();
    if !out.steps.is_empty() {
        let rows: Vec<_> = out
            .steps
            .iter()
            .map(|s| StepOut {
                key: &out.row.key,
                step: s,
            })
            .collect();
        let steps = run.steps();
        let bytes = crate::table::encode_parquet(&steps, &mut rows_to_df(&rows)?)?;
        crate::table::write_atomic(&steps, &bytes)?;
        files.insert(file::STEPS_PARQUET.into(), crate::resume::digest(&bytes));
        let rows: Vec<_> = out
            .cycles
            .iter()
            .map(|c| CycleOut {
                key: &out.row.key,
                cycle: c,
            })
            .collect();
        let cycles = run.cycles();
        let bytes = crate::table::encode_parquet(&cycles, &mut rows_to_df(&rows)?)?;
        crate::table::write_atomic(&cycles, &bytes)?;
        files.insert(file::CYCLES_PARQUET.into(), crate::resume::digest(&bytes));
    }
    for a in &out.artifacts {
        // Plain names only: a strategy never writes outside its run's folder.
        if a.name.is_empty() || a.name.contains(['/', '\\']) || a.name.starts_with('.') {
            bail!(
                "run {}: artifact name `{}` is not a plain file name",
                out.row.key,
                a.name
            );
        }
        crate::table::write_atomic(&run.file(&a.name), &a.bytes)?;
        files.insert(a.name.clone(), crate::resume::digest(&a.bytes));
    }
    write_json(
        &run.summary(),
        &SummaryFile {
            row: &out.row,
            files,
            row_sha256: crate::resume::row_digest(&out.row)?,
        },
    )
}

/// `summary.json`: the run's row plus the digests of its tables and of itself.
#[derive(Serialize)]
struct SummaryFile<'a> {
    #[serde(flatten)]
    row: &'a RunRow,
    files: crate::resume::FileDigests,
    row_sha256: String,
}

#[derive(Serialize)]
struct StepOut<'a> {
    key: &'a str,
    #[serde(flatten)]
    step: &'a crate::sim::StepRow,
}

#[derive(Serialize)]
struct CycleOut<'a> {
    key: &'a str,
    #[serde(flatten)]
    cycle: &'a CycleRecord,
}

/// Gathers per-run files into the experiment-level tables.
pub fn gather(paths: &Paths, exp: &str, keys: &[String]) -> Result<()> {
    // Only runs that pass the resume check: a damaged run is never gathered.
    let (mut rows, _) = crate::resume::completed_runs(paths, exp, keys);
    rows.sort_by(|a, b| a.key.cmp(&b.key));
    let dir = ResultsDir::new(paths, exp);
    let mut digests = crate::resume::FileDigests::new();
    let mut df = rows_to_df(&rows)?;
    let runs = dir.file(file::RUNS_PARQUET);
    let bytes = crate::table::encode_parquet(&runs, &mut df)?;
    crate::table::write_atomic(&runs, &bytes)?;
    digests.insert(file::RUNS_PARQUET.into(), crate::resume::digest(&bytes));
    write_csv(&dir.file(file::RUNS_CSV), &mut df)?;
    let mut cycles: Option<polars::prelude::DataFrame> = None;
    for r in &rows {
        let f = dir.run(&r.key).cycles();
        if f.is_file() {
            let df = crate::table::read_parquet(&f)?;
            cycles = Some(match cycles {
                None => df,
                Some(mut acc) => {
                    let df = crate::table::align_to(&mut acc, df)?;
                    acc.vstack_mut(&df)?;
                    acc
                }
            });
        }
    }
    if let Some(mut c) = cycles {
        let gathered = dir.file(file::CYCLES_PARQUET);
        let bytes = crate::table::encode_parquet(&gathered, &mut c)?;
        crate::table::write_atomic(&gathered, &bytes)?;
        digests.insert(file::CYCLES_PARQUET.into(), crate::resume::digest(&bytes));
        write_csv(&dir.file(file::CYCLES_CSV), &mut c)?;
    }
    // The report reads these too: vouch for the ones present now.
    for f in [file::PROVENANCE, file::FIGURE_INPUTS] {
        if let Ok(bytes) = std::fs::read(dir.file(f)) {
            digests.insert(f.into(), crate::resume::digest(&bytes));
        }
    }
    // Read by the report to detect a damaged gathered table (crate::resume).
    write_json(&dir.file(file::TABLES), &digests)
}

pub struct BenchOptions {
    pub rerun: bool,
    pub jobs: usize,
    pub progress: bool,
    /// Run only this shard's runs and do not gather (see [`crate::shard`]).
    pub shard: Option<crate::shard::Shard>,
}

pub struct BenchSummary {
    pub total: usize,
    pub skipped: usize,
    pub ran: usize,
    pub failed: usize,
    pub wall_s: f64,
}

pub fn run_experiment(
    exp: &Experiment,
    paths: &Paths,
    opts: &BenchOptions,
) -> Result<BenchSummary> {
    let t0 = std::time::Instant::now();
    let mut specs = expand(exp, paths)?;
    let mut keys: Vec<String> = specs.iter().map(|s| s.key(paths)).collect();
    let dir = ResultsDir::new(paths, &exp.name);
    std::fs::create_dir_all(dir.path())?;
    crate::table::write_atomic(
        &dir.file(file::EXPERIMENT),
        toml::to_string_pretty(exp)?.as_bytes(),
    )?;
    // Every shard's keys, not only this shard's: what a complete report covers.
    write_expected_runs(&dir, &exp.name, &keys)?;
    let provenance = crate::provenance::Provenance::collect(paths);
    if let Some(shard) = opts.shard {
        let mine = crate::shard::shard_of_specs(&specs, &keys, shard.count);
        let (s, k): (Vec<_>, Vec<_>) = specs
            .into_iter()
            .zip(keys)
            .zip(mine)
            .filter(|(_, m)| *m == shard.index)
            .map(|(sk, _)| sk)
            .unzip();
        specs = s;
        keys = k;
        crate::shard::write_shard_record(&dir, shard, &keys, &provenance, None)?;
    } else {
        write_json(&dir.file(file::PROVENANCE), &provenance)?;
    }
    let redo: std::collections::HashSet<String> = if opts.rerun {
        keys.iter().cloned().collect()
    } else {
        crate::resume::completed_runs(paths, &exp.name, &keys)
            .1
            .into_iter()
            .collect()
    };
    let todo: Vec<&RunSpec> = specs
        .iter()
        .zip(&keys)
        .filter(|(_, k)| redo.contains(*k))
        .map(|(s, _)| s)
        .collect();
    let skipped = specs.len() - todo.len();
    let bar = if opts.progress {
        indicatif::ProgressBar::new(todo.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} runs, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let failures = std::sync::atomic::AtomicUsize::new(0);
    let cache = Cache::default();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()?;
    // Results are written by one plain thread, not by the rayon workers: polars runs
    // its writers on its own rayon pool, and a worker waiting for that pool would
    // start another run meanwhile, holding back the finished run's files.
    let (tx, rx) = std::sync::mpsc::channel::<RunOutput>();
    let write_errors: Vec<anyhow::Error> = std::thread::scope(|scope| {
        let writer = scope.spawn(|| {
            let mut errors = Vec::new();
            for out in rx {
                if let Err(e) = write_run(dir.run(&out.row.key).path(), &out) {
                    errors.push(e);
                }
                bar.inc(1);
            }
            errors
        });
        pool.install(|| {
            todo.par_iter()
                // One task per run: long runs at the tail must not serialize behind each other.
                .with_max_len(1)
                .for_each_with(tx, |tx, spec| {
                    let out = execute(spec, &exp.name, paths, &cache);
                    if !out.row.ok {
                        let n = failures.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                        bar.set_message(format!("{n} failed"));
                        tracing::warn!(run = %out.row.key, error = %out.row.error, "run failed");
                    }
                    // The writer only stops when every sender is gone, so this cannot fail.
                    let _ = tx.send(out);
                })
        });
        writer
            .join()
            .unwrap_or_else(|_| vec![anyhow::anyhow!("the results writer panicked")])
    });
    bar.finish();
    if let Some(e) = write_errors.into_iter().next() {
        return Err(e);
    }
    let summary = BenchSummary {
        total: specs.len(),
        skipped,
        ran: todo.len(),
        failed: failures.into_inner(),
        wall_s: t0.elapsed().as_secs_f64(),
    };
    match opts.shard {
        // A shard never writes the gathered tables: other shards may still be running.
        Some(shard) => {
            let done = crate::shard::ShardDone {
                ran: summary.ran,
                resumed: summary.skipped,
                failed: summary.failed,
                wall_s: summary.wall_s,
            };
            crate::shard::write_shard_record(&dir, shard, &keys, &provenance, Some(done))?
        }
        None => {
            crate::figure_inputs::record(paths, &exp.name, &specs)?;
            gather(paths, &exp.name, &keys)?
        }
    }
    Ok(summary)
}

/// Which of an experiment's runs have no trustworthy `summary.json` yet.
pub fn missing_runs(exp: &Experiment, paths: &Paths) -> Result<(Vec<String>, Vec<String>)> {
    let specs = expand(exp, paths)?;
    let keys: Vec<String> = specs.iter().map(|s| s.key(paths)).collect();
    let (_, missing) = crate::resume::completed_runs(paths, &exp.name, &keys);
    Ok((keys, missing))
}

#[derive(Debug)]
pub struct GatherSummary {
    pub total: usize,
    pub missing: Vec<String>,
}

/// Gathers the runs that exist into `runs.*` / `cycles.*` (and `provenance.json`).
/// With runs missing it fails, naming them (and their shards, where shard records
/// exist), unless `allow_partial`.
pub fn gather_experiment(
    exp: &Experiment,
    paths: &Paths,
    allow_partial: bool,
) -> Result<GatherSummary> {
    let (keys, missing) = missing_runs(exp, paths)?;
    if !missing.is_empty() {
        let mut msg = format!(
            "{}: {} of {} runs have no results (no runs/<key>/summary.json):",
            exp.name,
            missing.len(),
            keys.len()
        );
        let records = crate::shard::read_shard_records(&ResultsDir::new(paths, &exp.name));
        for k in &missing {
            let owners: Vec<String> = records
                .iter()
                .filter(|r| r.keys.contains(k))
                .map(|r| {
                    let state = if r.finished {
                        "finished"
                    } else {
                        "did not finish"
                    };
                    let job = if r.slurm_job.is_empty() {
                        String::new()
                    } else {
                        format!(", job {}", r.slurm_job)
                    };
                    format!("shard {} ({state} on {}{job})", r.shard, r.host)
                })
                .collect();
            msg.push_str(&format!("\n  {k}"));
            if !owners.is_empty() {
                msg.push_str(&format!("  [{}]", owners.join("; ")));
            }
        }
        if !allow_partial {
            anyhow::bail!(
                "{msg}\nrerun the missing shards (resume by key), or gather with --allow-partial"
            );
        }
        eprintln!("warning: {msg}\ngathering the rest (--allow-partial)");
    }
    let dir = ResultsDir::new(paths, &exp.name);
    std::fs::create_dir_all(dir.path())?;
    write_expected_runs(&dir, &exp.name, &keys)?;
    write_json(
        &dir.file(file::PROVENANCE),
        &crate::provenance::Provenance::collect(paths),
    )?;
    crate::figure_inputs::record(paths, &exp.name, &expand(exp, paths)?)?;
    gather(paths, &exp.name, &keys)?;
    Ok(GatherSummary {
        total: keys.len(),
        missing,
    })
}
