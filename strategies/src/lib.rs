//! ecoshift strategies: eco-driving controllers behind the
//! [`ecoshift_models::strategy::Strategy`] trait, and the optimization machinery
//! they share.
//!
//! * [`milp`]: the sparse mixed-integer problem representation (bounds,
//!   integrality, linear rows, convex quadratic objective, SOS1/SOS2 sets).
//! * [`qp`]: convex QP backends (Clarabel, OSQP, `pdas`) behind one trait, safe
//!   dual bounds.
//! * [`bnb`]: branch-and-bound over QP relaxations (Clarabel directly by default,
//!   or any [`qp`] backend).
//! * [`mpc`]: the paper's MPC problem builder and its settings and formulations.
//! * [`miqp`]: the `miqp` strategy (the paper's MIQP solved exactly).
//! * [`follower`]: the non-eco reference (IDM + conventional shift schedule).
//! * [`dp`]: the offline dynamic-programming optimum (an oracle).
//! * [`dp_mpc`]: `dp-mpc`, receding-horizon DP on the predicted lead (dp's grid,
//!   stage costs and policy).
//! * [`nmpc`]: `nmpc` (fixed-ratio NLP by SQP over warm-started active-set QPs) and `relaxed-nmpc`.
//! * [`enumerate`]: `enum`, gear-schedule enumeration with exact fixed-gear subproblems.
//! * [`emergency`]: any strategy allowed to brake beyond its service limit when
//!   that limit can no longer keep d_min behind the predicted lead.
//! * [`external`]: `external`, any program as a controller over the JSON-lines
//!   protocol of `docs/protocol.md`.
//! * [`error`]: the crate's one error type (bad input only; outcomes are statuses).
//! * [`settings`]: the one path from a strategy's settings to what it plans
//!   on (optional overrides of the loop's grid, resolved and checked once).
//! * [`export`]: instance export (free MPS with SOS/QUADOBJ, CPLEX LP, JSON).
//! * `highs_oa` (feature `highs`): HiGHS as an independent MILP comparator
//!   (outer-approximated objective, SOS sets with binaries; `milp::outer`).

pub mod bnb;
pub mod dp;
pub mod dp_mpc;
pub mod emergency;
pub mod enumerate;
pub mod error;
pub mod export;
pub mod external;
pub mod follower;
#[cfg(feature = "highs")]
pub mod highs_oa;
pub mod milp;
pub mod miqp;
pub mod mpc;
pub mod nmpc;
pub mod qp;
pub mod settings;
pub use error::{Error, Result};
