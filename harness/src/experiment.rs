//! Experiments as data: `experiments/<name>.toml` lists suites (or scenario ids),
//! vehicles, strategies with settings presets, the predictor and seeds.
//!
//! ```toml
//! name = "quick"
//! suites = ["cycles/udds"]             # suite names or suite/run ids
//! vehicles = ["single-speed", "three-speed"]
//! predictor = "constant-speed"
//! seeds = [0]
//! [loop]                               # optional, LoopSettings
//! budget_s = 1.0
//! [[strategies]]
//! kind = "follower"
//! preset = "default"                   # a name for these settings
//! vehicles = ["three-speed"]           # optional restriction
//! settings = { time_headway_s = 1.5 }  # the strategy's own settings table
//! # predictor = "oracle"               # optional: this entry's predictor
//! # safety_filter = false              # optional: overrides [loop] safety_filter
//! # prediction_error = { kind = "noise", level = 2.0 }  # optional, with predictor = "oracle"
//! [[sweeps]]                           # optional: vehicle variants, see `sweep`
//! name = "eta"
//! field = "transmission.efficiency"
//! values = [0.83, 0.93]
//! ```

use crate::registry::{PredictorKind, StrategyKind};
use crate::sim::LoopSettings;
use crate::sweep::Sweep;
use anyhow::{bail, Context, Result};
use ecoshift_prediction::PredictionError;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub suites: Vec<String>,
    pub vehicles: Vec<String>,
    pub predictor: PredictorKind,
    #[serde(default = "default_seeds")]
    pub seeds: Vec<u64>,
    #[serde(default, rename = "loop")]
    pub loop_settings: LoopSettings,
    pub strategies: Vec<StrategySpec>,
    /// Vehicle parameter sweeps (see [`crate::sweep`]): each point a vehicle variant.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<Sweep>,
}

fn default_seeds() -> Vec<u64> {
    vec![0]
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategySpec {
    pub kind: StrategyKind,
    #[serde(default = "default_preset")]
    pub preset: String,
    #[serde(default)]
    pub vehicles: Option<Vec<String>>,
    /// Optional restriction to these suites or scenario ids (e.g. a slow strategy
    /// on a subset); default: all of the experiment's suites.
    #[serde(default)]
    pub suites: Option<Vec<String>>,
    /// Overrides the experiment's predictor for this strategy.
    #[serde(default)]
    pub predictor: Option<PredictorKind>,
    /// Overrides `[loop] safety_filter` for this strategy (e.g. the stress suite
    /// runs each strategy with the filter and again without it, as a preset of
    /// its own, so the safety table shows both).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety_filter: Option<bool>,
    /// The oracle degraded by a controlled error for this entry
    /// (`{ kind = "noise" | "delay" | "bias", level = ... }`,
    /// [`ecoshift_prediction::degraded`]); needs `predictor = "oracle"`. Runs
    /// hash it into their key; absent, keys are as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prediction_error: Option<PredictionError>,
    /// The share of the scenario's vehicles (other than the lead, which the ego
    /// always senses) that broadcast to the ego for this entry, 0..=1: round(share
    /// N) of them, drawn by the run's seed (`ecoshift_prediction::eval::with_cv_share`,
    /// the rule `prediction eval` uses). Absent: the scenario's own connected
    /// vehicles, and keys are as before; set, runs hash it into their key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cv_share: Option<f64>,
    /// Lays the guard over this entry's predictor: a lead at rest stays at rest
    /// until it is seen moving, and accelerates no faster than it has been seen
    /// to ([`ecoshift_prediction::guarded`]). Off by default; set, runs hash it
    /// into their key.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub guard: bool,
    /// Lets this entry's strategy brake beyond its service limit, down to the
    /// friction brakes, on a cycle where the service limit could not keep d_min
    /// behind the lead it predicts ([`ecoshift_strategies::emergency`]). Off by
    /// default; set, runs hash it into their key.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub emergency_braking: bool,
    #[serde(default)]
    pub settings: toml::Table,
}

impl StrategySpec {
    /// An entry that restricts nothing and changes nothing but `settings`.
    pub fn new(kind: StrategyKind, preset: &str, settings: toml::Table) -> Self {
        StrategySpec {
            kind,
            preset: preset.into(),
            vehicles: None,
            suites: None,
            predictor: None,
            safety_filter: None,
            prediction_error: None,
            cv_share: None,
            guard: false,
            emergency_braking: false,
            settings,
        }
    }
}

impl StrategySpec {
    /// The loop this entry runs in: the experiment's, with the entry's overrides.
    pub fn loop_settings(&self, experiment_loop: &LoopSettings) -> LoopSettings {
        LoopSettings {
            safety_filter: self.safety_filter.unwrap_or(experiment_loop.safety_filter),
            ..experiment_loop.clone()
        }
    }
}

fn default_preset() -> String {
    "default".into()
}

impl Experiment {
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        let exp: Experiment = toml::from_str(&text).map_err(|e| {
            let line = ecoshift_models::error::toml_error_line(&text, &e).unwrap_or(0);
            anyhow::anyhow!("{}:{line}: {}", path.display(), e.message())
        })?;
        // An experiment is its file: `bench`, `report` and `slurm` find it by the
        // file's name and write results/<name>/ by the `name` inside, so the two
        // must agree (a copy saved as mine.toml would otherwise run as its original).
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if exp.name != stem {
            bail!(
                "{}: field `name`: `{}` differs from the file name `{stem}`; an experiment is named by its file (experiments/<name>.toml): set `name = \"{stem}\"`, or save the file as {}.toml",
                path.display(),
                exp.name,
                exp.name
            );
        }
        if exp.strategies.is_empty() {
            bail!(
                "{}: field `strategies`: expected at least one strategy",
                path.display()
            );
        }
        if exp.vehicles.is_empty() {
            bail!(
                "{}: field `vehicles`: expected at least one vehicle",
                path.display()
            );
        }
        for (i, s) in exp.sweeps.iter().enumerate() {
            s.check(i)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        }
        check_loop(&exp.loop_settings, path)?;
        check_distinct_presets(&exp, path)?;
        check_prediction_errors(&exp, path)?;
        check_cv_shares(&exp, path)?;
        for s in &exp.strategies {
            s.kind
                .build(&s.settings, &exp.loop_settings.grid())
                .map_err(|e| {
                    anyhow::anyhow!(
                        "{}: strategy `{}` preset `{}`: {e}",
                        path.display(),
                        s.kind.name(),
                        s.preset
                    )
                })?;
        }
        Ok(exp)
    }
}

/// `[loop]` within bounds: TOML accepts `inf`, `nan` and 0, which the closed loop
/// would take silently (an endless or empty run; found by the fuzz).
fn check_loop(l: &crate::sim::LoopSettings, path: &Path) -> Result<()> {
    for (field, v, hi) in [
        ("control_period_s", l.control_period_s, 60.0),
        ("plant_dt_s", l.plant_dt_s, 1.0),
        ("horizon_s", l.horizon_s, 600.0),
        ("prediction_dt_s", l.prediction_dt_s, 10.0),
        ("budget_s", l.budget_s, 3600.0),
    ] {
        if !(v > 0.0 && v <= hi) {
            bail!(
                "{}: field `loop.{field}`: expected a number in (0, {hi}], found {v}",
                path.display()
            );
        }
    }
    for (field, v) in [("d_min_m", l.d_min_m), ("h_min_s", l.h_min_s)] {
        if !(v.is_finite() && v >= 0.0) {
            bail!(
                "{}: field `loop.{field}`: expected a finite number >= 0, found {v}",
                path.display()
            );
        }
    }
    if l.plant_dt_s > l.control_period_s || l.prediction_dt_s > l.horizon_s {
        bail!(
            "{}: field `loop`: expected plant_dt_s <= control_period_s and prediction_dt_s <= horizon_s",
            path.display()
        );
    }
    Ok(())
}

/// Results are tabulated by strategy and preset, so two entries of one kind and
/// preset must run the same thing (they may select different vehicles or
/// suites, as `paper.toml` does); an entry that changes its settings, predictor,
/// `prediction_error` or `safety_filter` needs a preset name of its own, else its
/// rows would be pooled with the other's under one label. Predictor and filter
/// are compared as they run (an entry naming the experiment's own is the same).
fn check_distinct_presets(exp: &Experiment, path: &Path) -> Result<()> {
    let strategies = &exp.strategies;
    let runs_as = |s: &StrategySpec| {
        (
            s.predictor.unwrap_or(exp.predictor),
            s.loop_settings(&exp.loop_settings).safety_filter,
        )
    };
    for (i, s) in strategies.iter().enumerate() {
        let same_label = strategies[..i]
            .iter()
            .position(|o| o.kind == s.kind && o.preset == s.preset);
        if let Some(j) = same_label {
            let o = &strategies[j];
            if o.settings != s.settings
                || runs_as(o) != runs_as(s)
                || o.prediction_error != s.prediction_error
                || o.cv_share != s.cv_share
                || o.guard != s.guard
                || o.emergency_braking != s.emergency_braking
            {
                bail!(
                    "{}: strategies[{i}]: `{}` preset `{}` is already strategies[{j}] with other settings, predictor, prediction_error, cv_share, guard, emergency_braking or safety_filter; give this entry its own `preset` name",
                    path.display(),
                    s.kind.name(),
                    s.preset
                );
            }
        }
    }
    Ok(())
}

/// Each `cv_share` once, at load: a share, 0 to 1.
fn check_cv_shares(exp: &Experiment, path: &Path) -> Result<()> {
    for (i, s) in exp.strategies.iter().enumerate() {
        if let Some(c) = s.cv_share.filter(|c| !(0.0..=1.0).contains(c)) {
            bail!(
                "{}: strategies[{i}] (`{}` preset `{}`): field `cv_share`: expected a share from 0 to 1 (of the scenario's vehicles other than the lead), found {c}",
                path.display(),
                s.kind.name(),
                s.preset
            );
        }
    }
    Ok(())
}

/// Each `prediction_error` once, at load: a level in range, on the oracle.
fn check_prediction_errors(exp: &Experiment, path: &Path) -> Result<()> {
    for (i, s) in exp.strategies.iter().enumerate() {
        let Some(e) = s.prediction_error else {
            continue;
        };
        let predictor = s.predictor.unwrap_or(exp.predictor);
        let why = if predictor != PredictorKind::Oracle {
            Some(format!(
                "field `prediction_error`: degrades the `oracle` only, and this entry's predictor is `{}` (set `predictor = \"oracle\"`)",
                predictor.name()
            ))
        } else {
            e.validate().err().map(|e| e.to_string())
        };
        if let Some(why) = why {
            bail!(
                "{}: strategies[{i}] (`{}` preset `{}`): {why}",
                path.display(),
                s.kind.name(),
                s.preset
            );
        }
    }
    Ok(())
}

/// The experiments in `dir` (normally `experiments/`): the stems of its `*.toml`
/// files, sorted; empty when the folder does not exist.
pub fn available(dir: &Path) -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| p.file_stem().and_then(|s| s.to_str()).map(str::to_owned))
        .collect();
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_that_differs_from_the_file_is_an_error_naming_both() {
        let dir = tempfile::tempdir().unwrap();
        let quick =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../experiments/quick.toml");
        let text = std::fs::read_to_string(&quick).unwrap();
        assert!(text.contains("name = \"quick\""));
        let mine = dir.path().join("mine.toml");
        std::fs::write(&mine, &text).unwrap();
        let e = format!("{:#}", Experiment::load(&mine).unwrap_err());
        for needle in [
            mine.display().to_string(),
            "`quick`".into(),
            "`mine`".into(),
        ] {
            assert!(e.contains(&needle), "{needle} not in: {e}");
        }
        // Renamed inside too, it is an experiment of its own.
        std::fs::write(&mine, text.replace("name = \"quick\"", "name = \"mine\"")).unwrap();
        assert_eq!(Experiment::load(&mine).unwrap().name, "mine");
        assert_eq!(available(dir.path()), ["mine"]);
    }

    #[test]
    fn an_entry_overrides_the_loop_filter_and_needs_its_own_preset() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("e.toml");
        let entry = |preset: &str| {
            format!("[[strategies]]\nkind = \"follower\"\npreset = \"{preset}\"\nsafety_filter = false\n")
        };
        let head = "name = \"e\"\nsuites = [\"stress\"]\nvehicles = [\"single-speed\"]\npredictor = \"ukf-pw\"\n[loop]\nsafety_filter = true\n[[strategies]]\nkind = \"follower\"\n";
        std::fs::write(&p, format!("{head}{}", entry("default"))).unwrap();
        let e = format!("{:#}", Experiment::load(&p).unwrap_err());
        assert!(
            e.contains("strategies[1]")
                && e.contains("preset `default` is already strategies[0] with other"),
            "{e}"
        );
        std::fs::write(&p, format!("{head}{}", entry("unfiltered"))).unwrap();
        let exp = Experiment::load(&p).unwrap();
        let filters: Vec<bool> = exp
            .strategies
            .iter()
            .map(|s| s.loop_settings(&exp.loop_settings).safety_filter)
            .collect();
        assert_eq!(filters, [true, false]);
    }

    #[test]
    fn the_stress_experiment_runs_every_strategy_with_and_without_the_filter() {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let paths = crate::results::Paths::new(root.clone());
        let exp = Experiment::load(&paths.experiment("stress")).unwrap();
        let runs = crate::runner::expand(&exp, &paths).unwrap();
        let mut by_kind: std::collections::BTreeMap<&str, (usize, usize)> = Default::default();
        for r in &runs {
            let c = by_kind.entry(r.strategy.kind.name()).or_default();
            if r.loop_settings.safety_filter {
                c.0 += 1;
            } else {
                c.1 += 1;
                assert_eq!(r.strategy.preset, "unfiltered");
            }
        }
        assert!(by_kind.len() >= 7, "{by_kind:?}");
        assert!(
            by_kind.values().all(|(on, off)| on == off && *on > 0),
            "{by_kind:?}"
        );
        let keys: std::collections::BTreeSet<String> = runs.iter().map(|r| r.key(&paths)).collect();
        assert_eq!(keys.len(), runs.len(), "every run its own key");
    }
}
