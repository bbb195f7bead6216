//! `export`: the exact MIQP instance the `miqp` solver saw at one control cycle of
//! a closed-loop run, in free MPS (with SOS and QUADOBJ), CPLEX LP and our JSON
//! (which carries our solver's result for cross-checks such as `.ci/scip_check.py`).

use crate::registry::PredictorKind;
use crate::sim::{run_closed_loop, LoopSettings};
use anyhow::{bail, Result};
use ecoshift_models::scenario::Scenario;
use ecoshift_models::Vehicle;
use ecoshift_strategies::export::{our_result, Instance, FORMAT_VERSION};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_strategies::settings::Resolved;
use std::collections::BTreeMap;

/// Runs `miqp` in closed loop up to `cycle` (0-based) and returns that cycle's instance.
///
/// The loop stops after `cycle`, so the problem and outcome `miqp` keeps of its
/// latest `plan` call are that cycle's: nothing calls the strategy after it
/// (`miqp` has no `finish`). No wrapper around the strategy is needed.
pub fn capture_instance(
    sc: &Scenario,
    vehicle: &Vehicle,
    settings: Resolved<MpcSettings>,
    predictor: PredictorKind,
    cycle: usize,
) -> Result<Instance> {
    let formulation = settings.formulation.label();
    let mut miqp = Miqp::new(settings);
    let mut pred = predictor.build(sc);
    let ls = LoopSettings {
        max_cycles: Some(cycle + 1),
        ..LoopSettings::default()
    };
    let trace = run_closed_loop(sc, vehicle, &mut miqp, pred.as_mut(), &ls);
    // Fewer cycles: the scenario ended first, and `miqp`'s latest problem is an
    // earlier cycle's.
    let got = (trace.cycles.len() > cycle)
        .then(|| miqp.last_problem().zip(miqp.last_outcome()))
        .flatten()
        // The branch-and-bound's own outcome: its status, and the bound beside
        // the gap it certifies.
        .map(|(mp, outcome)| (mp.problem.clone(), our_result(outcome)));
    let Some((problem, ours)) = got else {
        bail!(
            "{}: the run has only {} control cycles (asked for cycle {cycle})",
            sc.id,
            trace.cycles.len()
        );
    };
    let t = trace
        .cycles
        .get(cycle)
        .map(|c| c.time_s)
        .unwrap_or(f64::NAN);
    let meta = BTreeMap::from([
        ("scenario".to_owned(), sc.id.clone().into()),
        ("cycle".to_owned(), cycle.into()),
        ("time_s".to_owned(), t.into()),
        ("vehicle".to_owned(), vehicle.name().into()),
        ("predictor".to_owned(), predictor.name().into()),
        ("formulation".to_owned(), formulation.into()),
    ]);
    Ok(Instance {
        format_version: FORMAT_VERSION,
        meta,
        ours: Some(ours),
        problem,
    })
}
