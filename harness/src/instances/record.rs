//! `instances record`: run the closed loop on a few scenarios, label every control
//! cycle by situation, and keep a deterministic selection that covers each
//! situation and each scenario.
//!
//! The loop is `nmpc` on the `single-speed` vehicle with the `ukf-pw` predictor
//! (the paper's baseline, ~40 ms per cycle, never over budget), so the captured
//! states are eco-driving states rather than a rule-based follower's. Cycles are
//! replayed later with any strategy and vehicle; what was captured is only what
//! the controller knew (`RecordedCycle`).

use super::classify::{classify, SITUATIONS};
use crate::registry::{PredictorKind, StrategyKind};
use crate::results::Paths;
use crate::sim::{run_closed_loop_observed, LoopSettings};
use anyhow::{anyhow, bail, Result};
use ecoshift_models::closed_loop::{LoopObserver, PlanTiming};
use ecoshift_models::recorded::{self, RecordedCycle};
use ecoshift_models::scenario::manifest;
use ecoshift_models::strategy::{Plan, PlanInput};
use ecoshift_models::Vehicle;
use rayon::prelude::*;
use std::path::Path;

/// The default sources: several paper-sumo runs, one th55-like run, both cycles.
pub const DEFAULT_SCENARIOS: [&str; 6] = [
    "paper-sumo/run-01",
    "paper-sumo/run-04",
    "paper-sumo/run-07",
    "th55-like/run-01",
    "cycles/udds",
    "cycles/hwfet",
];
const STRATEGY: StrategyKind = StrategyKind::Nmpc;
const VEHICLE: &str = "single-speed";
const PREDICTOR: PredictorKind = PredictorKind::UkfPw;

/// Watches the loop and keeps every input its strategy was given, labelled.
struct Tap {
    scenario: String,
    seen: Vec<RecordedCycle>,
}

impl LoopObserver for Tap {
    fn on_plan(&mut self, cycle: usize, input: &PlanInput<'_>, _: &mut Plan, _: PlanTiming) {
        let situation = classify(&input.ego, input.lead, input.signals);
        let with = format!("{} {VEHICLE} {}", STRATEGY.name(), PREDICTOR.name());
        let rec = RecordedCycle::capture(input, &self.scenario, cycle, situation, &with);
        self.seen.push(rec);
    }
}

/// Every control cycle of the closed loop on `scenario`, labelled.
fn capture(paths: &Paths, scenario: &str, vehicle: &Vehicle) -> Result<Vec<RecordedCycle>> {
    let found = manifest::resolve(&paths.scenarios(), scenario)?;
    let [(id, path)] = found.as_slice() else {
        bail!(
            "`{scenario}` names {} scenarios; give one `suite/run`",
            found.len()
        );
    };
    let sc = manifest::load_scenario(path)?;
    let loop_settings = LoopSettings::default();
    let mut strategy = STRATEGY
        .build(&toml::Table::new(), &loop_settings.grid())
        .map_err(|e| anyhow!(e))?;
    let mut tap = Tap {
        scenario: id.clone(),
        seen: vec![],
    };
    let mut pred = PREDICTOR.build(&sc);
    run_closed_loop_observed(
        &sc,
        vehicle,
        strategy.as_mut(),
        pred.as_mut(),
        &loop_settings,
        &mut [&mut tap],
    );
    Ok(tap.seen)
}

/// `count` cycles: an equal share per situation, spread over the scenarios that
/// have it (round robin) and evenly over each scenario's cycles. Deterministic.
pub fn select(runs: &[Vec<RecordedCycle>], count: usize) -> Vec<RecordedCycle> {
    let mut out = vec![];
    let n_sit = SITUATIONS.len();
    for (si, sit) in SITUATIONS.iter().enumerate() {
        let quota = count / n_sit + usize::from(si < count % n_sit);
        let groups: Vec<Vec<&RecordedCycle>> = runs
            .iter()
            .map(|r| r.iter().filter(|c| c.situation == *sit).collect::<Vec<_>>())
            .filter(|g| !g.is_empty())
            .collect();
        // Hand out the quota one per group in turn, skipping exhausted groups.
        let mut take = vec![0usize; groups.len()];
        let mut left = quota;
        while left > 0 && take.iter().zip(&groups).any(|(t, g)| *t < g.len()) {
            for (t, g) in take.iter_mut().zip(&groups) {
                if left > 0 && *t < g.len() {
                    *t += 1;
                    left -= 1;
                }
            }
        }
        for (k, g) in take.iter().zip(&groups) {
            for j in 0..*k {
                let idx = ((j as f64 + 0.5) * g.len() as f64 / *k as f64) as usize;
                out.push(g[idx.min(g.len() - 1)].clone());
            }
        }
    }
    out.sort_by(|a, b| a.id.cmp(&b.id));
    out
}

pub struct RecordOptions<'a> {
    pub out: &'a Path,
    pub count: usize,
    pub scenarios: Vec<String>,
    pub force: bool,
}

pub fn record(paths: &Paths, o: &RecordOptions<'_>) -> Result<Vec<RecordedCycle>> {
    let existing: Vec<_> = match std::fs::read_dir(o.out) {
        Ok(rd) => rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect(),
        Err(_) => vec![],
    };
    if !existing.is_empty() && !o.force {
        bail!(
            "{} already holds {} recorded instances; the committed set changes only on purpose: pass --force to replace it (and update the gate baselines)",
            o.out.display(),
            existing.len()
        );
    }
    let vehicle = Vehicle::load(&paths.vehicle(VEHICLE))?;
    let runs: Vec<Vec<RecordedCycle>> = o
        .scenarios
        .par_iter()
        .map(|s| capture(paths, s, &vehicle))
        .collect::<Result<_>>()?;
    let picked = select(&runs, o.count);
    std::fs::create_dir_all(o.out)?;
    for p in existing {
        std::fs::remove_file(&p)?;
    }
    for rec in &picked {
        recorded::write(&o.out.join(format!("{}.json", rec.id)), rec)?;
    }
    Ok(picked)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ecoshift_models::plant::EgoState;
    use ecoshift_models::prediction::LeadPrediction;
    use ecoshift_models::recorded::FORMAT_VERSION;

    fn rec(scenario: &str, cycle: usize, situation: &str) -> RecordedCycle {
        RecordedCycle {
            format_version: FORMAT_VERSION,
            id: format!("{scenario}-c{cycle:04}"),
            scenario: scenario.into(),
            cycle,
            situation: situation.into(),
            captured_with: "t".into(),
            ego: EgoState {
                time_s: cycle as f64,
                pos_m: 0.0,
                speed_m_s: 1.0,
                accel_m_s2: 0.0,
                soc: 0.8,
                gear: 0,
            },
            lead: LeadPrediction::held(0.0, 0.2, 2, 10.0, 0.0, "t"),
            signals: vec![],
            time_limit_s: 1.0,
        }
    }

    #[test]
    fn selection_covers_situations_and_scenarios_deterministically() {
        // Scenario a: 20 cruise cycles and 2 stops; scenario b: 10 cruise cycles.
        let a: Vec<_> = (0..22)
            .map(|i| rec("a", i, if i < 2 { "stop" } else { "cruise" }))
            .collect();
        let b: Vec<_> = (0..10).map(|i| rec("b", i, "cruise")).collect();
        let runs = vec![a, b];
        let picked = select(&runs, 12);
        assert_eq!(picked, select(&runs, 12));
        let n = |s: &str| picked.iter().filter(|r| r.situation == s).count();
        // Quota 2 per situation; only stop and cruise exist here.
        assert_eq!((n("stop"), n("cruise")), (2, 2));
        // The cruise picks come one from each scenario.
        assert!(picked.iter().any(|r| r.scenario == "b"));
        let mut ids: Vec<_> = picked.iter().map(|r| r.id.clone()).collect();
        ids.dedup();
        assert_eq!(ids.len(), picked.len());
    }
}
