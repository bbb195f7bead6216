//! The paper's MPC problem, shared by every optimization strategy.
//!
//! * [`settings`]: weights, limits and named formulation options, validated.
//! * [`reach`]: reachable speeds and the jerk link (source of every big-M).
//! * [`braking`]: optional spacing rows that hold against the lead's braking from
//!   its sensed state, whatever the prediction.
//! * [`builder`]: plan input → sparse MIQP ([`crate::milp::Problem`]).
//! * [`layout`]: where each quantity lives; gear-schedule restrictions.
//! * [`solve`]: one cycle's solve by branch-and-bound, with warm starts.
//! * [`seeds`]: incumbent seeds (the `dp-mpc` paper-fit and `relaxed-nmpc` gear
//!   schedules, gear polishing).
//! * [`solution`]: plan extraction, McCormick gap, slack statistics, fallback.
//! * [`shifting`]: shift penalty and minimum dwell (rows added to a built problem),
//!   with [`shift_memory`] (the gear commanded and the last change, across cycles).
//! * [`testbed`]: a small synthetic closed loop for tests and benchmarks.

pub mod braking;
pub mod builder;
pub mod layout;
pub mod reach;
pub mod seeds;
pub mod settings;
pub mod shift_memory;
pub mod shifting;
pub mod solution;
pub mod solve;
pub mod testbed;

pub use builder::{build, MpcProblem};
pub use layout::{CycleData, Layout};
pub use settings::{
    BigMRule, BrakeSafeStop, CutoffForm, EtaPlacement, Formulation, GearForm, McCormickForm, MpcOn,
    MpcSettings,
};
pub use shifting::{ShiftContext, ShiftMemory, ShiftSettings};
pub use solve::{solve_cycle, CycleSolution};
