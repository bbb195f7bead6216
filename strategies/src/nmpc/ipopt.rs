//! IPOPT as the second NLP solver of `nmpc` (the paper's solver), over the same
//! [`Nlp`] trait as our SQP. Compiled only with the cargo feature `ipopt`, which
//! links Debian's `coinor-libipopt-dev` (3.11) dynamically through [`super::ffi`];
//! the settings and result types exist without it, so settings files parse the
//! same either way and choosing IPOPT in a default build is a validation error
//! ([`super::NmpcSettings::validate`]).
//!
//! What IPOPT is given: exact first and second derivatives — the Hessian of the
//! Lagrangian σ·Q + Σᵢ λᵢ∇²cᵢ(x) with Q from [`Nlp::objective`] and the
//! constraint part from [`Nlp::hessian`] (IPOPT's L = σf + λᵀc, so its λ are
//! passed as they are; the SQP's QP multipliers have the opposite sign). Sparsity
//! is fixed up front from [`Nlp::jacobian_structure`] / [`Nlp::hessian_structure`].
//!
//! Iterate-dependent choices ([`Nlp::update`], the NMPC's regeneration-cutoff
//! set) cannot follow IPOPT's iterates: the bounds are handed over once. `update`
//! is called exactly once, at the start point (projected on the bounds), and the
//! NLP is then fixed. This is SQP with `cutoff_freeze_iter = 0`; the SQP-vs-IPOPT
//! comparison uses that setting for both so they solve the same NLP.
//!
//! Option preset ([`IpoptSettings`], each mapped 1:1 onto an IPOPT option):
//! `tol` 1e-8, `constr_viol_tol` 1e-6 (the SQP's `feas_tol`), `max_iter` 200,
//! `mu_strategy` "adaptive" (IPOPT's default is "monotone"; adaptive needed fewer
//! iterations on the recorded MPC instances), `print_level` 0, linear solver
//! MUMPS (the only one Debian's build has), `hessian_approximation` "exact",
//! primal start only (IPOPT's `warm_start_init_point` is off: the interior point
//! method pushes the start `bound_push` into the interior anyway).
//! Time limit: `max_cpu_time` = the cycle's limit, which IPOPT 3.11 measures as
//! process CPU time (all threads), so the intermediate callback also stops the
//! solve on wall time (status `TimeLimit` either way).
//!
//! MUMPS as built by Debian is not thread-safe, so solves are serialized by a
//! process-wide mutex: parallel closed-loop runs queue on IPOPT.

use super::sqp::Nlp;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IpoptSettings {
    /// IPOPT `tol`: the scaled NLP error (KKT) at which it stops.
    pub tol: f64,
    /// IPOPT `constr_viol_tol`: absolute constraint violation at termination.
    pub constr_viol_tol: f64,
    /// IPOPT `acceptable_tol` (IPOPT's default 1e-6).
    pub acceptable_tol: f64,
    pub max_iter: i32,
    /// "adaptive" or "monotone".
    pub mu_strategy: String,
    /// IPOPT `print_level` (0 = silent, 5 = IPOPT's default log).
    pub print_level: i32,
    /// A non-converged final iterate is still used as the plan when its summed row
    /// violation is at most this (as `SqpSettings::accept_viol`).
    pub accept_viol: f64,
}

impl Default for IpoptSettings {
    fn default() -> Self {
        IpoptSettings {
            tol: 1e-8,
            constr_viol_tol: 1e-6,
            acceptable_tol: 1e-6,
            max_iter: 200,
            mu_strategy: "adaptive".into(),
            print_level: 0,
            accept_viol: 1e-3,
        }
    }
}

impl IpoptSettings {
    pub fn validate(&self) -> Result<(), crate::error::Error> {
        use crate::error::Error;
        use crate::settings::positive;
        positive("tol", self.tol)?;
        positive("constr_viol_tol", self.constr_viol_tol)?;
        positive("acceptable_tol", self.acceptable_tol)?;
        positive("accept_viol", self.accept_viol)?;
        if self.max_iter < 1 {
            return Err(Error::setting(
                "max_iter",
                format!("expected at least 1, found {}", self.max_iter),
            ));
        }
        if !matches!(self.mu_strategy.as_str(), "adaptive" | "monotone") {
            return Err(Error::setting(
                "mu_strategy",
                format!(
                    "expected \"adaptive\" or \"monotone\", found \"{}\"",
                    self.mu_strategy
                ),
            ));
        }
        if !(0..=12).contains(&self.print_level) {
            return Err(Error::setting(
                "print_level",
                format!("expected 0..=12, found {}", self.print_level),
            ));
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IpoptStatus {
    /// `Solve_Succeeded`.
    Converged,
    /// `Solved_To_Acceptable_Level` (IPOPT's looser `acceptable_*` test).
    Acceptable,
    MaxIter,
    /// `max_cpu_time` or our wall-clock check in the intermediate callback.
    TimeLimit,
    /// `Infeasible_Problem_Detected` (locally infeasible) or restoration failure.
    Infeasible,
    /// `Invalid_Number_Detected`, or a non-finite value at the returned point.
    NaN,
    /// Any other outcome (step computation error, a callback failed or panicked, …).
    Failed,
    /// Built without the `ipopt` feature.
    Unavailable,
}

impl From<IpoptStatus> for ecoshift_models::strategy::SolveStatus {
    /// IPOPT's "acceptable" level is looser than its convergence test, so it
    /// counts as not converged; without the feature the strategy falls back.
    fn from(s: IpoptStatus) -> Self {
        use ecoshift_models::strategy::SolveStatus as S;
        match s {
            IpoptStatus::Converged => S::Optimal,
            IpoptStatus::Acceptable | IpoptStatus::MaxIter => S::NotConverged,
            IpoptStatus::TimeLimit => S::TimeLimit,
            IpoptStatus::Infeasible => S::Infeasible,
            IpoptStatus::NaN | IpoptStatus::Failed => S::NumericalFailure,
            IpoptStatus::Unavailable => S::Fallback,
        }
    }
}

#[derive(Debug, Clone)]
pub struct IpoptResult {
    pub status: IpoptStatus,
    /// IPOPT's `ApplicationReturnStatus` (None if IPOPT was not called).
    pub return_code: Option<i32>,
    pub x: Vec<f64>,
    pub objective: f64,
    /// Summed row violation at `x` (as the SQP's).
    pub violation: f64,
    /// Constraint multipliers in IPOPT's sign convention (L = f + λᵀc).
    pub multipliers: Vec<f64>,
    pub iterations: u64,
    /// What went wrong in a callback, if anything.
    pub callback_error: Option<String>,
}

impl IpoptResult {
    pub(crate) fn not_run(status: IpoptStatus, x0: &[f64], why: &str) -> Self {
        IpoptResult {
            status,
            return_code: None,
            x: x0.to_vec(),
            objective: f64::NAN,
            violation: f64::NAN,
            multipliers: vec![],
            iterations: 0,
            callback_error: Some(why.into()),
        }
    }
    /// The plan-worthy point: `x` if converged, or if its violation is acceptable.
    pub fn usable(&self, s: &IpoptSettings) -> Option<(Vec<f64>, f64)> {
        let ok = match self.status {
            IpoptStatus::Converged => true,
            IpoptStatus::NaN | IpoptStatus::Unavailable => false,
            _ => self.violation <= s.accept_viol && self.objective.is_finite(),
        };
        (ok && self.x.iter().all(|v| v.is_finite())).then(|| (self.x.clone(), self.objective))
    }
}

/// Whether this build can run IPOPT.
pub const AVAILABLE: bool = cfg!(feature = "ipopt");

/// Solve from `x0` (projected onto the variable bounds; `update` is called once
/// there). `time_limit_s` is both `max_cpu_time` and the wall-clock stop.
#[cfg(feature = "ipopt")]
pub fn solve<N: Nlp>(nlp: &mut N, x0: &[f64], s: &IpoptSettings, time_limit_s: f64) -> IpoptResult {
    super::ipopt_run::solve(nlp, x0, s, time_limit_s)
}

/// Without the `ipopt` feature: status `Unavailable`, never a panic.
#[cfg(not(feature = "ipopt"))]
pub fn solve<N: Nlp>(
    _nlp: &mut N,
    x0: &[f64],
    _s: &IpoptSettings,
    _time_limit_s: f64,
) -> IpoptResult {
    IpoptResult::not_run(
        IpoptStatus::Unavailable,
        x0,
        "built without the `ipopt` feature",
    )
}
