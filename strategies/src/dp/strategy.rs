//! The `dp` strategy: solves the whole trip on the first `plan()` call (from the
//! oracle scenario) and answers every call with a closed-loop policy lookup at the
//! actual ego state, rolled out over the plan horizon.

use super::{DpSettings, DpSolution};
use crate::error::Error;
use crate::settings::Resolved;
use ecoshift_models::strategy::{Plan, PlanInput, SolveStats, SolveStatus, Strategy};
use std::time::Instant;

pub struct Dp {
    settings: Resolved<DpSettings>,
    solution: Option<DpSolution>,
    /// Why the solve could not be done (bad scenario), reported in every plan.
    error: Option<Error>,
    solve_time_s: f64,
    /// The (scenario id, vehicle name, start time) the solution is for: a reused
    /// `Dp` re-solves when any of them changes.
    solved_for: Option<(String, String, f64)>,
}

impl Dp {
    /// The solve itself happens on the first `plan()` call.
    pub fn new(settings: Resolved<DpSettings>) -> Dp {
        Dp {
            settings,
            solution: None,
            error: None,
            solve_time_s: 0.0,
            solved_for: None,
        }
    }

    pub fn settings(&self) -> &Resolved<DpSettings> {
        &self.settings
    }
    /// The solved trip (after the first `plan()` call).
    pub fn solution(&self) -> Option<&DpSolution> {
        self.solution.as_ref()
    }
    /// Why the trip could not be solved, if it could not.
    pub fn error(&self) -> Option<&Error> {
        self.error.as_ref()
    }

    fn fallback_plan(&self, input: &PlanInput<'_>, status: SolveStatus) -> Plan {
        let lim = &input.vehicle.config.limits;
        let v = input.ego.speed_m_s;
        let accel = if v > 0.0 { lim.accel_min_m_s2 } else { 0.0 };
        Plan {
            dt_s: self.settings.stage_s,
            accel_m_s2: vec![accel],
            gear: vec![input.ego.gear],
            friction_brake_n: vec![0.0],
            status,
            stats: SolveStats::default(),
        }
    }
}

impl Strategy for Dp {
    fn needs_oracle(&self) -> bool {
        true
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let Some(scenario) = input.oracle else {
            return self.fallback_plan(input, SolveStatus::Fallback);
        };
        let key = (
            scenario.id.clone(),
            input.vehicle.name().to_owned(),
            scenario.ego_start.time_s,
        );
        if self.solved_for.as_ref() != Some(&key) {
            self.solution = None;
            self.error = None;
            self.solved_for = Some(key);
        }
        if self.solution.is_none() && self.error.is_none() {
            let t = Instant::now();
            match DpSolution::solve(
                &self.settings,
                input.vehicle,
                &scenario.lead,
                scenario.end_time_s,
                input.ego,
            ) {
                Ok(s) => self.solution = Some(s),
                Err(e) => self.error = Some(e),
            }
            self.solve_time_s = t.elapsed().as_secs_f64();
        }
        let Some(sol) = self.solution.as_mut() else {
            return self.fallback_plan(input, SolveStatus::Fallback);
        };
        let plan = self.settings.grid().plan;
        let stages = (plan.horizon_s / plan.dt_s).ceil() as usize;
        let steps = sol.rollout(input.vehicle, input.ego, stages.max(1));
        if steps.is_empty() {
            // Past the end of the trip: hold the speed.
            return Plan {
                dt_s: self.settings.stage_s,
                accel_m_s2: vec![0.0],
                gear: vec![input.ego.gear],
                friction_brake_n: vec![0.0],
                status: SolveStatus::Fallback,
                stats: SolveStats::default(),
            };
        }
        let first = steps[0];
        let mut stats = SolveStats {
            objective: Some(sol.predicted_energy_j),
            ..Default::default()
        };
        let x = &mut stats.extra;
        x.insert("dp_predicted_trip_energy_j".into(), sol.predicted_energy_j);
        if first.1 {
            x.insert("dp_value_to_go_j".into(), first.0.value_j);
        }
        x.insert("dp_solve_time_s".into(), self.solve_time_s);
        x.insert("dp_stages".into(), sol.stats.stages as f64);
        x.insert(
            "dp_states_per_stage".into(),
            (sol.stats.speed_nodes * sol.stats.position_nodes * sol.stats.state_gears) as f64,
        );
        x.insert("dp_value_bytes".into(), sol.stats.value_bytes as f64);
        x.insert(
            "dp_jerk_relaxed".into(),
            f64::from(u8::from(first.0.jerk_relaxed)),
        );
        Plan {
            dt_s: self.settings.stage_s,
            accel_m_s2: steps.iter().map(|s| s.0.accel_m_s2).collect(),
            gear: steps.iter().map(|s| s.0.gear).collect(),
            friction_brake_n: vec![0.0; steps.len()],
            status: if first.1 {
                SolveStatus::Optimal
            } else {
                SolveStatus::Infeasible
            },
            stats,
        }
    }
}
