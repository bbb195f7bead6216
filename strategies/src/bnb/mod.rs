//! Branch-and-bound for convex MIQPs with SOS1/SOS2 sets over QP relaxations.
//!
//! * [`relax`]: the relaxation backend trait and the Clarabel backend (built once,
//!   bounds updated per node).
//! * [`relax_qp`]: the same over any [`crate::qp`] backend (OSQP, `pdas`), with
//!   safe dual bounds.
//! * [`branch`]: which set or variable to branch on, and how to split it.
//! * [`tree`]: the search (depth-first until the first incumbent, then best
//!   bound), diving heuristics for incumbents, pruning, gap and time limits.

pub mod branch;
pub mod relax;
pub mod relax_qp;
pub mod tree;

pub use relax::{ClarabelBackend, ClarabelOptions, RelaxResult, RelaxStatus, RelaxationBackend};
pub use relax_qp::QpRelaxation;
pub use tree::{solve, solve_with, Polisher};

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NodeSelection {
    /// Depth-first until an incumbent exists, then best bound (the default).
    DepthThenBest,
    /// Best bound throughout.
    BestBound,
    /// Depth-first throughout.
    DepthFirst,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BnbSettings {
    /// Stop when (incumbent − bound) / max(|incumbent|, 1) <= rel_gap.
    pub rel_gap: f64,
    /// A gap at or below this counts as proven optimal (status Optimal).
    pub optimal_gap: f64,
    /// Integrality tolerance for integer variables.
    pub int_tol: f64,
    /// A set member counts as nonzero above this value.
    pub sos_tol: f64,
    /// A relaxation solution is accepted as an incumbent when its largest row or
    /// bound violation is at most this (absolute).
    pub feas_tol: f64,
    pub max_nodes: u64,
    /// Wall-clock limit [s] (checked between relaxations and passed to Clarabel).
    pub time_limit_s: f64,
    pub node_selection: NodeSelection,
    /// Rounds of the diving heuristic (fix sets to the local segment, resolve).
    pub dive_rounds: u32,
    /// Run a dive from the root relaxation.
    pub root_dive: bool,
}

impl Default for BnbSettings {
    fn default() -> Self {
        BnbSettings {
            rel_gap: 1e-4,
            optimal_gap: 1e-6,
            // 1e-6, not 1e-5: with 1e-5 an incumbent could sit off-integral enough
            // to lie 4.6e-6 relative below HiGHS's valid lower bound (issue 13).
            // Must stay above the relaxation backend's widening of fixed bounds
            // (ClarabelOptions::fix_widen, retry_widen), or members fixed to zero
            // would count as nonzero.
            int_tol: 1e-6,
            sos_tol: 1e-6,
            feas_tol: 1e-5,
            max_nodes: 20_000,
            time_limit_s: f64::INFINITY,
            node_selection: NodeSelection::DepthThenBest,
            // 3, not 1: with the (v, F_r) McCormick the relaxation's optimal face
            // is degenerate in λ, so one rounding leaves some SOS2 sets spread;
            // on 22 recorded single-speed cycles (1 s) proven optimal 9 -> 14,
            // p50 960 -> 159 ms. A dive stops as soon as it is integral.
            dive_rounds: 3,
            root_dive: true,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BnbStatus {
    Optimal,
    GapReached,
    TimeLimit,
    NodeLimit,
    Infeasible,
    NumericalFailure,
}

impl From<BnbStatus> for ecoshift_models::strategy::SolveStatus {
    /// A node limit is a budget like the time limit: the plan is the incumbent.
    fn from(b: BnbStatus) -> Self {
        use ecoshift_models::strategy::SolveStatus as S;
        match b {
            BnbStatus::Optimal => S::Optimal,
            BnbStatus::GapReached => S::GapReached,
            BnbStatus::TimeLimit | BnbStatus::NodeLimit => S::TimeLimit,
            BnbStatus::Infeasible => S::Infeasible,
            BnbStatus::NumericalFailure => S::NumericalFailure,
        }
    }
}

/// A set of bound overrides `(variable, lb, ub)` applied on top of the problem's
/// bounds, e.g. a gear schedule to start a dive from.
pub type Restriction = Vec<(usize, f64, f64)>;

#[derive(Debug, Clone)]
pub struct BnbOutcome {
    pub status: BnbStatus,
    /// Best integer-feasible solution found.
    pub x: Option<Vec<f64>>,
    pub objective: Option<f64>,
    /// Proven lower bound on the optimum.
    pub bound: f64,
    /// (objective − bound) / max(|objective|, 1), if there is an incumbent.
    pub gap: Option<f64>,
    pub nodes: u64,
    pub relaxations: u64,
    pub iterations: u64,
    /// Relaxations the backend failed on (their subtrees keep the parent bound).
    pub failed_relaxations: u64,
    /// Which source produced the final incumbent: "start-k", "polish",
    /// "root-dive", "tree".
    pub incumbent_source: Option<String>,
}
