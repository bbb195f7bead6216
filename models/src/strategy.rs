//! The strategy interface: given the ego state and the predicted lead, return a plan.
//!
//! The closed loop ([`crate::closed_loop`], not the strategy) owns the clock: it
//! calls [`Strategy::prepare`] (timed as *build*) and then [`Strategy::plan`]
//! (timed as *solve*) once per control cycle and applies the first control period
//! of the plan on the plant; its observer (the harness's run) records the
//! outcome. A solve that fails is a status inside the plan, never a panic or an
//! `Err`.

use crate::plant::EgoState;
use crate::prediction::{LeadPrediction, SignalObs};
use crate::scenario::Scenario;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub struct PlanInput<'a> {
    pub ego: EgoState,
    pub lead: &'a LeadPrediction,
    pub vehicle: &'a Vehicle,
    pub signals: &'a [SignalObs],
    /// Wall-clock budget for this solve [s]; a solver stops and reports
    /// `TimeLimit` when it runs out.
    pub time_limit_s: f64,
    /// The whole true scenario: given only to strategies whose
    /// [`Strategy::needs_oracle`] is true, and labelled so in results.
    pub oracle: Option<&'a Scenario>,
}

/// How far past the loop's budget a cycle (problem building + solve) may end
/// and still count as within it [s]: 20 ms, whatever the budget.
///
/// A strategy with a time limit (`miqp`, `enum`, the NLP solvers) reads the clock
/// between branch-and-bound nodes or iterations, so a cycle stopped correctly at
/// the limit ends one node or iteration plus the return of its plan after it. That
/// slack is the length of one node, not a share of the budget, so the tolerance
/// is absolute. Measured on the 2-core benchmark machine, 1 s budget
/// (`results/paper`, `results/miqp-seeds`): `miqp` overshoots by ~10 ms at p50
/// and by more than 20 ms on 2.4 % of its 1 590 cycles, `enum` by at most 15.6 ms.
/// A cycle beyond this tolerance did overrun: a node that could not be
/// interrupted (`miqp` with the piecewise McCormick formulation, whose nodes are
/// longer, on 197 of its 269 cycles), or a plan that came too late to be used. The
/// report's solve-time table states it (`over_budget_rule` in the harness). A
/// controller outside the process (`external`) whose reply comes later than the
/// budget plus this tolerance is not used: the same rule.
pub const OVER_BUDGET_TOLERANCE_S: f64 = 0.020;

/// A cycle that took `elapsed_s` (build + solve) is over a budget of `budget_s`
/// when it ran past the budget by more than [`OVER_BUDGET_TOLERANCE_S`].
pub fn over_budget(elapsed_s: f64, budget_s: f64) -> bool {
    elapsed_s > budget_s + OVER_BUDGET_TOLERANCE_S
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolveStatus {
    /// Proven optimal (to the solver's tolerances).
    Optimal,
    /// Stopped at the requested relative gap.
    GapReached,
    /// Time limit hit; the plan is the best incumbent.
    TimeLimit,
    /// No feasible plan exists (the plan is a fallback).
    Infeasible,
    /// The solver failed numerically (the plan is a fallback).
    NumericalFailure,
    /// An iterative method did not meet its convergence test.
    NotConverged,
    /// The strategy could not plan and returned its safe fallback.
    Fallback,
    /// A rule-based controller: nothing was optimized.
    Rule,
}

impl SolveStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStatus::Optimal => "optimal",
            SolveStatus::GapReached => "gap-reached",
            SolveStatus::TimeLimit => "time-limit",
            SolveStatus::Infeasible => "infeasible",
            SolveStatus::NumericalFailure => "numerical-failure",
            SolveStatus::NotConverged => "not-converged",
            SolveStatus::Fallback => "fallback",
            SolveStatus::Rule => "rule",
        }
    }
    /// Whether the plan came from a successful solve (or a rule).
    pub fn is_success(self) -> bool {
        matches!(
            self,
            SolveStatus::Optimal
                | SolveStatus::GapReached
                | SolveStatus::TimeLimit
                | SolveStatus::Rule
        )
    }
}

/// The solver's own counters, for tables and deterministic work gates.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SolveStats {
    pub objective: Option<f64>,
    pub nodes: u64,
    pub relaxations: u64,
    pub iterations: u64,
    pub mip_gap: Option<f64>,
    /// max over the horizon of |w_m T_m - P_m| at the solution [W] (McCormick gap).
    pub mccormick_gap_max_w: Option<f64>,
    pub mccormick_gap_median_w: Option<f64>,
    /// Steps of the horizon with an active spacing slack.
    pub slack_active_steps: Option<u32>,
    /// Anything else a strategy wants recorded (name -> value).
    pub extra: BTreeMap<String, f64>,
}

/// A plan over the horizon on a uniform grid of `dt_s`; the harness applies step k
/// during [t0 + k dt, t0 + (k+1) dt).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub dt_s: f64,
    pub accel_m_s2: Vec<f64>,
    /// 0-based gear per step.
    pub gear: Vec<usize>,
    /// Commanded friction brake force per step [N] (the plant blends regen first).
    pub friction_brake_n: Vec<f64>,
    pub status: SolveStatus,
    pub stats: SolveStats,
}

impl Plan {
    /// The command for time offset `t` [s] from the plan's start (the last step is held).
    pub fn command_at(&self, t: f64) -> (f64, usize, f64) {
        let n = self.accel_m_s2.len();
        if n == 0 {
            return (0.0, 0, 0.0);
        }
        let k = ((t / self.dt_s + 1e-9).floor().max(0.0) as usize).min(n - 1);
        (self.accel_m_s2[k], self.gear[k], self.friction_brake_n[k])
    }
}

/// An eco-driving controller. One required method.
pub trait Strategy: Send {
    fn plan(&mut self, input: &PlanInput<'_>) -> Plan;

    /// Build or update problem data before `plan` (timed separately as build time).
    fn prepare(&mut self, _input: &PlanInput<'_>) {}

    /// Whether this strategy reads the true future (an oracle; labelled in results).
    fn needs_oracle(&self) -> bool {
        false
    }

    /// Called once before the first cycle, untimed, with the vehicle and the
    /// loop's per-cycle budget [s]: what a built-in strategy does in its
    /// constructor but needs these for (an external controller starts its
    /// process and shakes hands here).
    fn begin(&mut self, _vehicle: &Vehicle, _time_limit_s: f64) {}

    /// A fault that ends the run (an external controller that crashed, hung or
    /// broke the protocol): the loop stops at once and the harness records the
    /// run as failed with this reason. Built-in strategies never fault: a solve
    /// that fails is a status inside the plan.
    fn fault(&self) -> Option<String> {
        None
    }

    /// The run is over: release what the strategy holds and hand over files to
    /// keep in the run's folder (an external controller's stderr).
    fn finish(&mut self) -> Vec<Artifact> {
        Vec::new()
    }
}

/// A file a strategy asks the harness to keep in the run's folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Artifact {
    /// A plain file name (no directory part), e.g. `controller.stderr`.
    pub name: String,
    pub bytes: Vec<u8>,
}
