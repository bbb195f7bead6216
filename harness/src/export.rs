//! `export`: the exact MIQP instance the `miqp` solver saw at one control cycle of
//! a closed-loop run, in free MPS (with SOS and QUADOBJ), CPLEX LP and our JSON
//! (which carries our solver's result for cross-checks such as `.ci/scip_check.py`).

use crate::registry::PredictorKind;
use crate::sim::{run_closed_loop, LoopSettings};
use anyhow::{bail, Result};
use ecoshift_models::scenario::Scenario;
use ecoshift_models::strategy::{Plan, PlanInput, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::export::{our_result, Instance, OurResult, FORMAT_VERSION};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::MpcSettings;
use std::collections::BTreeMap;

/// Wraps `miqp` and keeps the problem and result of one cycle.
struct Capture {
    inner: Miqp,
    cycle: usize,
    at: usize,
    got: Option<(ecoshift_strategies::milp::Problem, OurResult)>,
}

impl Strategy for Capture {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        self.inner.prepare(input);
    }
    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let plan = self.inner.plan(input);
        if self.cycle == self.at {
            if let (Some(mp), Some(outcome)) =
                (self.inner.last_problem(), self.inner.last_outcome())
            {
                // The branch-and-bound's own outcome: its status, and the bound
                // beside the gap it certifies.
                self.got = Some((mp.problem.clone(), our_result(outcome)));
            }
        }
        self.cycle += 1;
        plan
    }
}

/// Runs `miqp` in closed loop up to `cycle` (0-based) and returns that cycle's instance.
pub fn capture_instance(
    sc: &Scenario,
    vehicle: &Vehicle,
    settings: MpcSettings,
    predictor: PredictorKind,
    cycle: usize,
) -> Result<Instance> {
    let formulation = settings.formulation.label();
    let mut cap = Capture {
        inner: Miqp::new(settings),
        cycle: 0,
        at: cycle,
        got: None,
    };
    let mut pred = predictor.build(sc);
    let ls = LoopSettings {
        max_cycles: Some(cycle + 1),
        ..LoopSettings::default()
    };
    let trace = run_closed_loop(sc, vehicle, &mut cap, pred.as_mut(), &ls);
    let Some((problem, ours)) = cap.got else {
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
