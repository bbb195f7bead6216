//! Convex QP backends behind one trait: Clarabel, OSQP and [`pdas`]. The SQP's
//! step QPs always go through it (default `pdas`); branch-and-bound relaxations
//! go through it only with `relaxation_backend = "osqp"` / `"pdas"`
//! (`crate::bnb::QpRelaxation`), by default Clarabel directly
//! (`crate::bnb::ClarabelBackend`).
//!
//!   minimize ½ xᵀPx + qᵀx   s.t.  l ≤ Ax ≤ u
//!
//! (OSQP's form: a row with `l == u` is an equality, an infinite side is absent;
//! variable bounds are rows of A.) A backend is set up once for a sparsity
//! pattern; bounds and the linear cost can then be updated in place and the next
//! solve warm-started (OSQP: from the previous primal-dual pair, or one given with
//! [`QpBackend::warm_start`]; Clarabel, an interior-point method, has no warm
//! start and ignores it — its symbolic factorization is reused instead).
//!
//! Multipliers follow OSQP's convention: `y_i > 0` when the upper side of row i is
//! active, `< 0` for the lower side, so that `Px + q + Aᵀy = 0` at a solution.
//!
//! One [`TolerancePreset`] maps onto each backend's own settings (`pdas` takes
//! the Clarabel column):
//!
//! | preset    | Clarabel `tol_gap_abs/rel`, `tol_feas` | OSQP `eps_abs`, `eps_rel` (+ polish) |
//! |-----------|----------------------------------------|---------------------------------------|
//! | `low`     | 1e-6                                   | 1e-4                                  |
//! | `default` | 1e-8                                   | 1e-6                                  |
//! | `high`    | 1e-10                                  | 1e-8                                  |
//!
//! OSQP, a first-order method, needs ~100× looser tolerances than an
//! interior-point method for comparable effort; `polish` (an active-set refinement)
//! recovers high accuracy when it succeeds. [`bound`] turns any approximate
//! primal-dual pair into a *valid* lower bound, which branch-and-bound needs.

pub mod bound;
mod clarabel;
pub(crate) mod csc;
mod osqp;
mod osqp_shim;
pub mod pdas;

pub use self::clarabel::ClarabelQp;
pub use self::osqp::OsqpQp;
pub use self::pdas::PdasQp;

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// A convex QP in OSQP form. Triplets are `(row, col, value)`; `p` holds the
/// upper triangle (i ≤ j) with full values (½xᵀPx convention); duplicates add up.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct QpData {
    pub n: usize,
    pub p: Vec<(usize, usize, f64)>,
    pub q: Vec<f64>,
    pub a: Vec<(usize, usize, f64)>,
    pub l: Vec<f64>,
    pub u: Vec<f64>,
}

impl QpData {
    pub fn m(&self) -> usize {
        self.l.len()
    }
    /// Shape and value checks: the only `Err` a backend returns.
    pub fn validate(&self) -> Result<(), Error> {
        let m = self.m();
        if self.q.len() != self.n || self.u.len() != m {
            return Err(Error::solver(
                "qp",
                format!(
                    "q has {} entries for {} variables, l {} and u {} rows",
                    self.q.len(),
                    self.n,
                    m,
                    self.u.len()
                ),
            ));
        }
        if let Some(&(i, j, _)) = self
            .p
            .iter()
            .find(|&&(i, j, v)| i > j || j >= self.n || !v.is_finite())
        {
            return Err(Error::solver(
                "qp",
                format!("P entry ({i},{j}) is not finite upper-triangular in range"),
            ));
        }
        if let Some(&(i, j, _)) = self
            .a
            .iter()
            .find(|&&(i, j, v)| i >= m || j >= self.n || !v.is_finite())
        {
            return Err(Error::solver(
                "qp",
                format!("A entry ({i},{j}) is out of range or not finite"),
            ));
        }
        check_row_bounds("qp", m, &self.l, &self.u)?;
        if self.q.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver("qp", "q has a non-finite entry"));
        }
        Ok(())
    }
    /// ½xᵀPx + qᵀx.
    pub fn objective(&self, x: &[f64]) -> f64 {
        let lin: f64 = self.q.iter().zip(x).map(|(a, b)| a * b).sum();
        lin + crate::milp::quad_form(&self.p, x)
    }
}

/// `m` row bounds with l ≤ u, l ≠ +∞, u ≠ −∞ (the messages name `who`).
pub(crate) fn check_row_bounds(
    who: &'static str,
    m: usize,
    l: &[f64],
    u: &[f64],
) -> Result<(), Error> {
    if l.len() != m || u.len() != m {
        return Err(Error::solver(
            who,
            format!("{} / {} bounds for {m} rows", l.len(), u.len()),
        ));
    }
    if let Some(i) =
        (0..m).find(|&i| !(l[i] <= u[i]) || l[i] == f64::INFINITY || u[i] == f64::NEG_INFINITY)
    {
        return Err(Error::solver(
            who,
            format!("row {i} has bounds [{}, {}]", l[i], u[i]),
        ));
    }
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QpStatus {
    Solved,
    /// The backend stopped at its reduced accuracy (Clarabel `AlmostSolved`,
    /// OSQP `SolvedInaccurate`); the point is usable, its bound is not tight.
    Inaccurate,
    Infeasible,
    MaxIter,
    TimeLimit,
    /// Numerical failure, unboundedness, NaN, or a panic caught inside the backend.
    Failed,
}

#[derive(Debug, Clone)]
pub struct QpSolution {
    pub status: QpStatus,
    /// Primal point (empty unless Solved, Inaccurate, MaxIter or TimeLimit).
    pub x: Vec<f64>,
    /// Row multipliers in OSQP's sign convention (see the module doc).
    pub y: Vec<f64>,
    /// ½xᵀPx + qᵀx at `x`.
    pub objective: f64,
    pub iterations: u32,
    /// Primal infeasibility certificate (OSQP), when `status == Infeasible`.
    pub certificate: Option<Vec<f64>>,
    /// The backend's own status word.
    pub detail: String,
    /// The `pdas` backend handed this QP to Clarabel (see [`pdas`]).
    pub fell_back: bool,
}

impl QpSolution {
    pub fn failed(detail: impl Into<String>) -> Self {
        QpSolution {
            status: QpStatus::Failed,
            x: vec![],
            y: vec![],
            objective: f64::NAN,
            iterations: 0,
            certificate: None,
            detail: detail.into(),
            fell_back: false,
        }
    }
    pub fn has_point(&self) -> bool {
        !self.x.is_empty()
    }
}

/// A QP solver set up for one sparsity pattern.
pub trait QpBackend: Send {
    /// Replace the row bounds (same length; which rows are equalities may change
    /// only for backends that say so — Clarabel fixes that at setup).
    fn update_bounds(&mut self, l: &[f64], u: &[f64]) -> Result<(), Error>;
    fn update_q(&mut self, q: &[f64]) -> Result<(), Error>;
    /// Replace the values of P and A (same conventions as [`QpData`]) when every
    /// entry lies in the pattern set up; `Err` otherwise, or when the backend
    /// cannot update matrices in place (then set a new one up).
    fn update_matrices(
        &mut self,
        _p: &[(usize, usize, f64)],
        _a: &[(usize, usize, f64)],
    ) -> Result<(), Error> {
        Err(Error::solver(self.name(), "no in-place matrix update"))
    }
    /// Primal and dual start for the next solve (ignored by interior-point backends).
    fn warm_start(&mut self, x: &[f64], y: &[f64]);
    fn solve(&mut self, time_limit_s: f64) -> QpSolution;
    fn name(&self) -> &'static str;
}

/// Tolerance level, mapped onto each backend's settings (table in the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TolerancePreset {
    Low,
    #[default]
    Default,
    High,
}

impl TolerancePreset {
    pub fn clarabel_tol(self) -> f64 {
        match self {
            TolerancePreset::Low => 1e-6,
            TolerancePreset::Default => 1e-8,
            TolerancePreset::High => 1e-10,
        }
    }
    pub fn osqp_eps(self) -> f64 {
        match self {
            TolerancePreset::Low => 1e-4,
            TolerancePreset::Default => 1e-6,
            TolerancePreset::High => 1e-8,
        }
    }
}

/// Which QP backend; selectable per run from settings (`qp_backend = "osqp"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QpBackendKind {
    #[default]
    Clarabel,
    Osqp,
    /// Primal-dual active set on a fixed LDLᵀ pattern, warm-started, with
    /// Clarabel behind it ([`pdas`]).
    Pdas,
}

/// Backend options beyond the tolerance preset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct QpOptions {
    pub preset: TolerancePreset,
    /// Iteration cap (Clarabel: interior-point iterations; OSQP: ADMM iterations).
    pub max_iter_clarabel: u32,
    pub max_iter_osqp: u32,
    /// OSQP's solution polishing (an active-set refinement of the ADMM point).
    pub osqp_polish: bool,
    /// `pdas`: working-set corrections before the QP goes to Clarabel.
    pub pdas_max_iter: u32,
}

impl Default for QpOptions {
    fn default() -> Self {
        QpOptions {
            preset: TolerancePreset::Default,
            max_iter_clarabel: 100,
            max_iter_osqp: 20_000,
            osqp_polish: true,
            pdas_max_iter: 8,
        }
    }
}

impl QpBackendKind {
    pub fn name(self) -> &'static str {
        match self {
            QpBackendKind::Clarabel => "clarabel",
            QpBackendKind::Osqp => "osqp",
            QpBackendKind::Pdas => "pdas",
        }
    }
    /// Set up a backend for `data` (`Err` only for malformed data).
    pub fn setup(self, data: &QpData, opts: &QpOptions) -> Result<Box<dyn QpBackend>, Error> {
        data.validate()?;
        Ok(match self {
            QpBackendKind::Clarabel => Box::new(ClarabelQp::new(data, opts)?),
            QpBackendKind::Osqp => Box::new(OsqpQp::new(data, opts)?),
            QpBackendKind::Pdas => Box::new(PdasQp::new(data, opts)?),
        })
    }
}
