//! The prediction error each strategy entry ran behind, for the value-of-prediction
//! curve (issue 25 item 2; `report::prediction_value`): its lead predictor's RMSE
//! at 10 s on the entry's own scenarios, recorded by the bench in
//! `figure_inputs.json`, so the report draws energy against it from the results
//! folder alone.
//!
//! Measured open loop, by `ecoshift_prediction::eval`'s protocol (a reference ego
//! 1.5 s behind the true lead, a prediction every control period, on the
//! scenarios as loaded, i.e. with the connected vehicles the runs see), by the
//! very predictor the runs build ([`PredictorKind::build_with`]: same seed, same
//! scenario, so a degraded oracle's noise is the runs' noise). The closed loop
//! records no predictions, and its ego differs from the reference, so for the
//! observation-driven predictors (`ukf-pw`, `cf-rollout`) this is their error on
//! the reference ego, not on each run's own; for the oracle and its degradations,
//! which read the truth by time alone, it is the same.
//!
//! Recorded only for experiments with a `prediction_error` entry: other
//! experiments' `figure_inputs.json` stay as they were.

use crate::registry::PredictorKind;
use crate::results::RunSpec;
use ecoshift_models::scenario::{manifest, Scenario};
use ecoshift_prediction::eval::{rmse_at, EvalSettings, HorizonRmse};
use ecoshift_prediction::PredictionError;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

/// The horizon the curve's x axis is taken at [s].
pub const HORIZON_S: f64 = 10.0;

/// One strategy entry's prediction error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PredictionPoint {
    /// The entry: its strategy kind's name and preset (the runs' columns).
    pub strategy: String,
    pub preset: String,
    pub predictor: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<PredictionError>,
    /// The seeds pooled (each a run's seed, so a noise draw of its own).
    pub seeds: Vec<u64>,
    pub scenarios: usize,
    pub horizon_s: f64,
    /// Predictions scored.
    pub n: usize,
    pub rmse_pos_m: f64,
    pub rmse_speed_m_s: f64,
}

impl PredictionPoint {
    /// `oracle`, `oracle + noise 1 m/s`, `ukf-pw`.
    pub fn label(&self) -> String {
        match &self.error {
            None => self.predictor.clone(),
            Some(e) => format!("{} + {}", self.predictor, e.label()),
        }
    }
}

/// The eval protocol on the runs' loop: its prediction grid, period and spacing.
fn settings(s: &RunSpec) -> EvalSettings {
    let l = &s.loop_settings;
    EvalSettings {
        horizon_s: l.horizon_s,
        dt_s: l.prediction_dt_s,
        horizons_s: vec![],
        beta: 1.0,
        cycle_s: l.control_period_s,
        headway_s: l.h_min_s,
        standstill_m: l.d_min_m,
    }
}

/// The points of an experiment's entries; empty when none degrades the oracle.
/// Never fails: an entry whose scenarios or predictor do not load gets no point
/// (its runs fail as rows and say why).
pub fn collect(specs: &[RunSpec]) -> Vec<PredictionPoint> {
    if specs.iter().all(|s| s.strategy.prediction_error.is_none()) {
        return vec![];
    }
    // (kind, preset) -> the runs' predictor, error, scenarios, seeds, loop.
    type Entry<'a> = (
        PredictorKind,
        Option<PredictionError>,
        BTreeSet<&'a PathBuf>,
        BTreeSet<u64>,
        &'a RunSpec,
    );
    let mut entries: BTreeMap<(String, String), Entry> = BTreeMap::new();
    for s in specs {
        let k = (s.strategy.kind.name().to_owned(), s.strategy.preset.clone());
        let e = entries.entry(k).or_insert_with(|| {
            (
                s.predictor,
                s.strategy.prediction_error,
                BTreeSet::new(),
                BTreeSet::new(),
                s,
            )
        });
        e.2.insert(&s.scenario_path);
        e.3.insert(s.seed);
    }
    let mut scenarios: BTreeMap<&PathBuf, Option<Scenario>> = BTreeMap::new();
    // The same predictor on the same scenarios is scored once.
    let mut scored: BTreeMap<String, Option<HorizonRmse>> = BTreeMap::new();
    let mut out = Vec::new();
    for ((strategy, preset), (kind, error, paths, seeds, spec)) in &entries {
        // The full-trip dp reads the true lead itself: the predictor is not its input.
        let oracle_strategy = spec
            .strategy
            .kind
            .build(&spec.strategy.settings, &spec.loop_settings.grid())
            .is_ok_and(|s| s.needs_oracle());
        if oracle_strategy {
            continue;
        }
        for p in paths {
            scenarios
                .entry(p)
                .or_insert_with(|| manifest::load_scenario(p).ok());
        }
        let set = settings(spec);
        let id = serde_json::json!([kind, error, paths, seeds, set]).to_string();
        let r = scored.entry(id).or_insert_with(|| {
            let scs: Option<Vec<&Scenario>> = paths.iter().map(|p| scenarios[p].as_ref()).collect();
            let scs = scs?;
            let mut pooled: Option<(usize, f64, f64)> = Some((0, 0.0, 0.0));
            for &seed in seeds {
                let make = |sc: &Scenario| {
                    kind.build_with(sc, *error, seed)
                        .unwrap_or_else(|_| kind.build(sc))
                };
                if kind.build_with(scs[0], *error, seed).is_err() {
                    pooled = None;
                    break;
                }
                let h = rmse_at(&scs, &make, HORIZON_S.min(set.horizon_s), &set);
                if let Some(a) = pooled.as_mut() {
                    a.0 += h.n;
                    a.1 += h.rmse_pos_m.powi(2) * h.n as f64;
                    a.2 += h.rmse_speed_m_s.powi(2) * h.n as f64;
                }
            }
            let (n, se_p, se_v) = pooled?;
            let d = n.max(1) as f64;
            Some(HorizonRmse {
                horizon_s: HORIZON_S.min(set.horizon_s),
                n,
                rmse_pos_m: (se_p / d).sqrt(),
                rmse_speed_m_s: (se_v / d).sqrt(),
            })
        });
        let Some(r) = r else { continue };
        out.push(PredictionPoint {
            strategy: strategy.clone(),
            preset: preset.clone(),
            predictor: kind.name().to_owned(),
            error: *error,
            seeds: seeds.iter().copied().collect(),
            scenarios: paths.len(),
            horizon_s: r.horizon_s,
            n: r.n,
            rmse_pos_m: (r.rmse_pos_m * 1e3).round() / 1e3,
            rmse_speed_m_s: (r.rmse_speed_m_s * 1e3).round() / 1e3,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::Experiment;
    use crate::results::Paths;
    use crate::runner::expand;

    fn repo() -> Paths {
        Paths::new(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
    }

    fn experiment() -> Experiment {
        Experiment::load(&repo().experiment("prediction-value")).unwrap()
    }

    #[test]
    fn the_experiment_loads_and_keys_each_level_and_seed() {
        let (paths, exp) = (repo(), experiment());
        let specs = expand(&exp, &paths).unwrap();
        let keys: BTreeSet<String> = specs.iter().map(|s| s.key(&paths)).collect();
        assert_eq!(keys.len(), specs.len(), "two runs share a key");
        let noisy = specs
            .iter()
            .find(|s| s.strategy.prediction_error.is_some())
            .unwrap()
            .clone();
        // Same entry name, another level or seed: another run (resume must not mix them).
        let mut other = noisy.clone();
        other.strategy.prediction_error.as_mut().unwrap().level += 0.5;
        assert_ne!(noisy.key(&paths), other.key(&paths));
        let mut reseeded = noisy.clone();
        reseeded.seed += 1;
        assert_ne!(noisy.key(&paths), reseeded.key(&paths));
        // An entry without an error keeps the key it had before the field existed.
        let plain = specs
            .iter()
            .find(|s| s.strategy.prediction_error.is_none())
            .unwrap();
        assert_eq!(
            plain.settings_hash(&paths),
            plain.hash_before_optional_fields(&paths)
        );
    }

    #[test]
    fn bad_prediction_errors_fail_at_load_naming_the_entry_and_field() {
        let text = std::fs::read_to_string(repo().experiment("prediction-value")).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("prediction-value.toml");
        for (from, to, needle) in [
            ("level = 8.0", "level = -8.0", "prediction_error.level"),
            ("level = 8.0", "level = 8.0, extra = 1", "unknown field"),
            (
                "preset = \"noise-0.5\"\npredictor = \"oracle\"",
                "preset = \"noise-0.5\"\npredictor = \"ukf-pw\"",
                "degrades the `oracle` only",
            ),
        ] {
            assert!(text.contains(from), "{from}");
            std::fs::write(&f, text.replacen(from, to, 1)).unwrap();
            let e = format!("{:#}", Experiment::load(&f).unwrap_err());
            assert!(
                e.contains(needle) && e.contains("prediction-value.toml"),
                "{e}"
            );
        }
    }

    #[test]
    fn the_recorded_rmse_is_zero_for_the_oracle_and_grows_with_the_noise() {
        let (paths, mut exp) = (repo(), experiment());
        exp.suites = vec!["paper-sumo/run-01".into()];
        exp.vehicles = vec!["single-speed".into()];
        exp.strategies.retain(|s| {
            s.kind.name() == "dp"
                || (s.kind.name() == "dp-mpc"
                    && (s.preset == "oracle" || s.preset.starts_with("noise")))
        });
        let pts = collect(&expand(&exp, &paths).unwrap());
        assert!(
            pts.iter().all(|p| p.strategy == "dp-mpc"),
            "dp reads the truth: no point"
        );
        let r: Vec<f64> = pts
            .iter()
            .map(|p| {
                (
                    (p.error.map_or(0.0, |e| e.level) * 10.0) as u64,
                    p.rmse_pos_m,
                )
            })
            .collect::<BTreeMap<_, _>>()
            .into_values()
            .collect();
        assert_eq!(r.len(), 6);
        assert_eq!(r[0], 0.0);
        assert!(r.windows(2).all(|w| w[1] > w[0]), "{r:?}");
        assert!(pts.iter().all(|p| p.n > 50 && p.seeds == [0]));
        // The same again: recorded from the seed alone.
        assert_eq!(pts, collect(&expand(&exp, &paths).unwrap()));
    }
}
