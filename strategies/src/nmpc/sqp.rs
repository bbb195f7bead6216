//! A sequential quadratic programming (SQP) method for smooth NLPs with a convex
//! quadratic objective and nonlinear constraints, each QP solved by a [`crate::qp`]
//! backend (`pdas` by default, Clarabel or OSQP).
//!
//!   minimize ½ xᵀQx + cᵀx + c0   s.t.  lo ≤ c(x) ≤ hi,  lb ≤ x ≤ ub.
//!
//! Per iteration: linearize c at x, solve the QP in the step p with the Hessian
//! H = Q + conv(−Σ yᵢ∇²cᵢ) + δI, where y are the previous QP's multipliers (at
//! the first iteration: those given to [`solve_from`], else 0) and conv(·) is
//! the nearest PSD matrix per block ([`super::psd`]). Then a backtracking line
//! search on the ℓ1 merit φ(x) = f(x) + ρ·viol(x), ρ ≥ 1.1‖y‖∞ (never decreased).
//! The step QPs of one solve share a sparsity pattern, so a backend that takes
//! new values in place (`pdas`) is set up once per solve, or once per run when
//! the caller keeps it across cycles ([`solve_reusing`]).
//!
//! Convergence tests (stated), at iterate x with QP step p and multipliers y;
//! either ends the solve:
//! * objective: |f(x + p) − f(x)| + Σᵢ |yᵢ|·violᵢ(x) ≤ `obj_tol`·max(1, |f(x)|)
//!   with viol(x) ≤ `accept_viol` — what is left of the objective, to first
//!   order, is below the tolerance the solver is judged by;
//! * step: viol(x) ≤ `feas_tol` and either ‖p‖∞ ≤ `step_tol`·(1 + ‖x‖∞) or the
//!   stationarity residual ‖∇f(x) − J(x)ᵀy − ν‖∞ = ‖Hp‖∞ ≤ `kkt_tol` (the QP's
//!   own stationarity makes those equal; ν are the bound multipliers).
//!
//! A cap of `max_iter` QPs ends with `MaxIter` and the best feasible iterate seen.

use crate::qp::{QpBackend, QpBackendKind, QpData, QpOptions, QpStatus};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use super::psd::convexify;

/// A smooth NLP for [`solve`]. Triplets are `(row, col, value)`.
pub trait Nlp {
    fn n(&self) -> usize;
    fn m(&self) -> usize;
    /// Variable bounds (lb == ub fixes a variable).
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Constraint bounds lo ≤ c(x) ≤ hi (may depend on [`Nlp::update`]).
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Objective: upper-triangular Q triplets with the ½ convention, c, c0.
    fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64);
    /// c(x) into `c` (length m) and its Jacobian triplets into `jac`.
    fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>);
    /// Σᵢ yᵢ∇²cᵢ(x) as upper-triangular triplets (i ≤ j, full values).
    fn hessian(&self, x: &[f64], y: &[f64], h: &mut Vec<(usize, usize, f64)>);
    /// Called before each iteration's linearization: iterate-dependent choices
    /// (e.g. which steps lie below the regeneration cutoff). Must settle after a
    /// few iterations so the merit function stays fixed.
    fn update(&mut self, _x: &[f64], _iter: usize) {}
    /// Every (row, col) at which [`Nlp::eval`] may report a Jacobian entry, for
    /// solvers that fix the sparsity up front (IPOPT). Default: the entries `eval`
    /// reports at `x` — override when `eval` skips zeros that can become nonzero.
    fn jacobian_structure(&self, x: &[f64]) -> Vec<(usize, usize)> {
        let mut c = vec![0.0; self.m()];
        let mut jac = vec![];
        self.eval(x, &mut c, &mut jac);
        jac.into_iter().map(|(i, j, _)| (i, j)).collect()
    }
    /// Every (i, j) at which [`Nlp::hessian`] may report an entry. Default: the
    /// entries at `x` with all multipliers 1.
    fn hessian_structure(&self, x: &[f64]) -> Vec<(usize, usize)> {
        let mut h = vec![];
        self.hessian(x, &vec![1.0; self.m()], &mut h);
        h.into_iter().map(|(i, j, _)| (i, j)).collect()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SqpSettings {
    pub max_iter: usize,
    /// Converged when the remaining objective change is at most this relative
    /// to max(1, |f|): |f(x + p) − f(x)| + Σ |y_i| viol_i(x), with the summed
    /// violation at most `accept_viol`. The IPOPT gate compares objectives at
    /// 1e-4 relative; this default keeps two orders of magnitude inside it.
    /// 0 disables the test (then only the step / stationarity test stops).
    pub obj_tol: f64,
    pub step_tol: f64,
    pub kkt_tol: f64,
    pub feas_tol: f64,
    /// δ of the Hessian regularization δI (also makes Clarabel's QP strictly convex).
    pub regularization: f64,
    /// Armijo constant of the line search.
    pub armijo: f64,
    /// Smallest step length tried before the line search gives up.
    pub min_alpha: f64,
    /// The QP backend of the step subproblems: `pdas` (default: warm-started
    /// active set, set up once per solve, Clarabel when it does not settle),
    /// `clarabel` or `osqp`.
    pub qp_backend: QpBackendKind,
    /// Its tolerance preset and iteration caps. `pdas` and OSQP are
    /// warm-started from the previous step's multipliers.
    pub qp: QpOptions,
    /// An iterate counts as feasible for the returned plan when its summed row
    /// violation (scaled rows: kW, kN, m) is at most this.
    pub accept_viol: f64,
    /// Print one line per iteration to stderr (diagnostics only).
    pub trace: bool,
    /// In a crawl (the previous step length at most 1/8, the iterate within
    /// `accept_viol`), when the merit rejects a full step, try its
    /// second-order correction (one more step QP with the constraint values
    /// at the trial point) before backtracking.
    pub second_order_correction: bool,
}

impl SqpSettings {
    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), crate::error::Error> {
        use crate::error::Error;
        if self.max_iter == 0 {
            return Err(Error::setting("max_iter", "expected at least 1"));
        }
        for (field, v, lo_open) in [
            ("obj_tol", self.obj_tol, false),
            ("step_tol", self.step_tol, false),
            ("kkt_tol", self.kkt_tol, false),
            ("feas_tol", self.feas_tol, false),
            ("regularization", self.regularization, false),
            ("armijo", self.armijo, true),
            ("min_alpha", self.min_alpha, true),
            ("accept_viol", self.accept_viol, false),
        ] {
            let ok = v.is_finite() && if lo_open { v > 0.0 } else { v >= 0.0 };
            if !ok {
                let want = if lo_open { "> 0" } else { ">= 0" };
                return Err(Error::setting(
                    field,
                    format!("expected a finite number {want}, found {v}"),
                ));
            }
        }
        if self.armijo >= 1.0 || self.min_alpha > 1.0 {
            return Err(Error::setting(
                "armijo",
                format!(
                    "expected armijo < 1 and min_alpha <= 1, found armijo = {} and min_alpha = {}",
                    self.armijo, self.min_alpha
                ),
            ));
        }
        Ok(())
    }
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings {
            max_iter: 40,
            obj_tol: 1e-6,
            step_tol: 1e-6,
            kkt_tol: 1e-5,
            feas_tol: 1e-6,
            regularization: 1e-6,
            armijo: 1e-4,
            min_alpha: 1e-3,
            qp_backend: QpBackendKind::Pdas,
            qp: QpOptions::default(),
            trace: false,
            accept_viol: 1e-3,
            second_order_correction: true,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SqpStatus {
    Converged,
    MaxIter,
    /// The line search found no acceptable step (a stall).
    LineSearchFailed,
    /// A QP subproblem was infeasible (the linearization is inconsistent).
    QpInfeasible,
    /// Clarabel failed numerically, or the NLP returned non-finite values.
    QpFailed,
}

impl From<SqpStatus> for ecoshift_models::strategy::SolveStatus {
    /// A stall counts as not converged, like the iteration limit: the plan is
    /// the best feasible iterate, if any.
    fn from(s: SqpStatus) -> Self {
        use ecoshift_models::strategy::SolveStatus as S;
        match s {
            SqpStatus::Converged => S::Optimal,
            SqpStatus::MaxIter | SqpStatus::LineSearchFailed => S::NotConverged,
            SqpStatus::QpInfeasible => S::Infeasible,
            SqpStatus::QpFailed => S::NumericalFailure,
        }
    }
}

#[derive(Debug, Clone)]
pub struct SqpResult {
    pub status: SqpStatus,
    /// The last iterate.
    pub x: Vec<f64>,
    pub objective: f64,
    pub violation: f64,
    /// Lowest-objective iterate with violation ≤ `accept_viol`, and its objective.
    pub best_feasible: Option<(Vec<f64>, f64)>,
    pub iterations: u64,
    pub qp_iterations: u64,
    /// Step QPs the `pdas` backend handed to Clarabel.
    pub qp_fallbacks: u64,
    pub step_norm: f64,
    pub kkt_residual: f64,
    pub multipliers: Vec<f64>,
}

pub(crate) fn quad_obj(q: &[(usize, usize, f64)], c: &[f64], c0: f64, x: &[f64]) -> f64 {
    let lin: f64 = c.iter().zip(x).map(|(a, b)| a * b).sum();
    c0 + lin + crate::milp::quad_form(q, x)
}

pub(crate) fn grad_obj(q: &[(usize, usize, f64)], c: &[f64], x: &[f64]) -> Vec<f64> {
    let mut g = c.to_vec();
    for &(i, j, v) in q {
        if i == j {
            g[i] += v * x[i];
        } else {
            g[i] += v * x[j];
            g[j] += v * x[i];
        }
    }
    g
}

pub(crate) fn violation(c: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    c.iter()
        .zip(lo.iter().zip(hi))
        .map(|(&c, (&l, &h))| (l - c).max(c - h).max(0.0))
        .sum()
}

/// Solve from `x0` (projected onto the variable bounds first), multipliers 0.
pub fn solve<N: Nlp>(nlp: &mut N, x0: &[f64], s: &SqpSettings) -> SqpResult {
    solve_from(nlp, x0, None, s)
}

/// A step at most this long counts as a crawl (see `second_order_correction`).
const CRAWL_ALPHA: f64 = 0.125;

/// Solve from the primal `x0` and, when given (length m), the constraint
/// multipliers `y0` of a neighbouring solve: the first Hessian then carries the
/// constraint curvature instead of the objective's alone, which on a warm start
/// keeps the first step from running to the far side of the linearization.
pub fn solve_from<N: Nlp>(
    nlp: &mut N,
    x0: &[f64],
    y0: Option<&[f64]>,
    s: &SqpSettings,
) -> SqpResult {
    solve_reusing(nlp, x0, y0, s, &mut None)
}

/// [`solve_from`] with the step-QP backend kept by the caller: a receding
/// horizon solves an NLP of the same structure every cycle, so a backend that
/// takes new values in place (`pdas`) keeps its ordering and symbolic
/// factorization from one cycle to the next. A backend whose pattern does not
/// fit is replaced.
pub fn solve_reusing<N: Nlp>(
    nlp: &mut N,
    x0: &[f64],
    y0: Option<&[f64]>,
    s: &SqpSettings,
    backend: &mut Option<Box<dyn QpBackend>>,
) -> SqpResult {
    let (n, m) = (nlp.n(), nlp.m());
    let (lb, ub) = nlp.var_bounds();
    let fixed: Vec<bool> = (0..n).map(|j| lb[j] == ub[j]).collect();
    let mut x: Vec<f64> = (0..n).map(|j| x0[j].max(lb[j]).min(ub[j])).collect();
    let y0 = y0.filter(|y0| y0.len() == m && y0.iter().all(|v| v.is_finite()));
    let mut y = y0.map_or_else(|| vec![0.0; m], <[f64]>::to_vec);
    let mut rho = 1.0f64;
    // The first QP's dual start, in the QP's sign convention (bound rows 0:
    // an active-set backend reads their activity off the point).
    // Without y0 the first QP starts cold, on a kept backend too.
    let mut warm_y: Option<Vec<f64>> = Some(match y0 {
        Some(y0) => y0
            .iter()
            .map(|v| -v)
            .chain(std::iter::repeat_n(0.0, n))
            .collect(),
        None => vec![0.0; m + n],
    });
    let (mut c, mut jac, mut hess) = (vec![0.0; m], vec![], vec![]);
    let mut best: Option<(Vec<f64>, f64)> = None;
    // Every structural entry goes into each step QP (explicit zeros included),
    // so the QP's pattern is the same at every iteration and a backend that
    // can update values in place keeps its factorization's symbolic part.
    let jac_pattern = nlp.jacobian_structure(&x);
    let hess_pattern: Vec<(usize, usize)> = nlp
        .hessian_structure(&x)
        .into_iter()
        .filter(|&(i, j)| !(fixed[i] || fixed[j]))
        .map(|(i, j)| (i.min(j), i.max(j)))
        .collect();
    let mut res = SqpResult {
        status: SqpStatus::MaxIter,
        x: x.clone(),
        objective: f64::NAN,
        violation: f64::NAN,
        best_feasible: None,
        iterations: 0,
        qp_iterations: 0,
        qp_fallbacks: 0,
        step_norm: f64::NAN,
        kkt_residual: f64::NAN,
        multipliers: vec![],
    };
    let mut last_alpha = 1.0;
    for it in 0..s.max_iter {
        nlp.update(&x, it);
        let (lo, hi) = nlp.con_bounds();
        let (q, cl, c0) = nlp.objective();
        let (q, cl) = (q.to_vec(), cl.to_vec());
        jac.clear();
        nlp.eval(&x, &mut c, &mut jac);
        let f = quad_obj(&q, &cl, c0, &x);
        let viol = violation(&c, &lo, &hi);
        if !f.is_finite()
            || c.iter().any(|v| !v.is_finite())
            || jac.iter().any(|t| !t.2.is_finite())
        {
            res.status = SqpStatus::QpFailed;
            break;
        }
        res.objective = f;
        res.violation = viol;
        res.x = x.clone();
        if viol <= s.accept_viol && best.as_ref().is_none_or(|b| f < b.1) {
            best = Some((x.clone(), f));
        }
        // Hessian: Q + conv(−Σ y ∇²c) + δI, fixed variables dropped.
        hess.clear();
        nlp.hessian(&x, &y, &mut hess);
        let mut w: BTreeMap<(usize, usize), f64> =
            hess_pattern.iter().map(|&ij| (ij, 0.0)).collect();
        for &(i, j, v) in &hess {
            if !(fixed[i] || fixed[j]) {
                *w.entry((i.min(j), i.max(j))).or_default() -= v;
            }
        }
        for &(i, j, v) in &q {
            *w.entry((i, j)).or_default() += v;
        }
        let hm = convexify(n, w, s.regularization);
        let g = grad_obj(&q, &cl, &x);
        jac.extend(jac_pattern.iter().map(|&(i, j)| (i, j, 0.0)));
        let parts = StepQp {
            h: &hm,
            g: &g,
            lo: &lo,
            hi: &hi,
            jac: &jac,
            x: &x,
            lb: &lb,
            ub: &ub,
            fixed: &fixed,
            s,
        };
        let qp = match solve_qp(backend, &parts, &c, warm_y.as_deref()) {
            Ok(qp) => qp,
            Err(st) => {
                res.status = st;
                break;
            }
        };
        res.qp_iterations += qp.iterations as u64;
        res.qp_fallbacks += qp.fell_back as u64;
        res.iterations = it as u64 + 1;
        let p = qp.p;
        y = qp.y;
        warm_y = Some(qp.y_all);
        let hp_norm = {
            let mut hp = vec![0.0; n];
            for (&(i, j), &v) in &hm {
                hp[i] += v * p[j];
                if i != j {
                    hp[j] += v * p[i];
                }
            }
            hp.iter().map(|v| v.abs()).fold(0.0, f64::max)
        };
        let pn = p.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let xn = x.iter().map(|v| v.abs()).fold(0.0, f64::max);
        res.step_norm = pn;
        res.kkt_residual = hp_norm;
        res.multipliers = y.clone();
        // The objective test: the full step's exact objective change (f is
        // quadratic) plus the first-order objective cost of removing the
        // remaining violation, against `obj_tol` relative.
        let xp: Vec<f64> = x.iter().zip(&p).map(|(a, b)| a + b).collect();
        let df = (quad_obj(&q, &cl, c0, &xp) - f).abs();
        let y_viol: f64 = (0..m)
            .map(|i| y[i].abs() * (lo[i] - c[i]).max(c[i] - hi[i]).max(0.0))
            .sum();
        let objective_settled =
            viol <= s.accept_viol && df + y_viol <= s.obj_tol * f.abs().max(1.0);
        let step_settled =
            viol <= s.feas_tol && (pn <= s.step_tol * (1.0 + xn) || hp_norm <= s.kkt_tol);
        if objective_settled || step_settled {
            res.status = SqpStatus::Converged;
            break;
        }
        // ℓ1 merit line search.
        let ymax = y.iter().map(|v| v.abs()).fold(0.0, f64::max);
        rho = rho.max(1.1 * ymax + 1e-6);
        let phi0 = f + rho * viol;
        let gp: f64 = g.iter().zip(&p).map(|(a, b)| a * b).sum();
        let dphi = gp - rho * viol;
        let mut alpha = 1.0;
        let mut accepted = false;
        let mut xt = vec![0.0; n];
        let mut ct = vec![0.0; m];
        let mut jt = vec![];
        while alpha >= s.min_alpha {
            for j in 0..n {
                xt[j] = (x[j] + alpha * p[j]).max(lb[j]).min(ub[j]);
            }
            jt.clear();
            nlp.eval(&xt, &mut ct, &mut jt);
            let phi = quad_obj(&q, &cl, c0, &xt) + rho * violation(&ct, &lo, &hi);
            if phi.is_finite() && phi <= phi0 + s.armijo * alpha * dphi.min(0.0) {
                accepted = true;
                break;
            }
            // A crawl (the last step was short too) from a nearly feasible
            // iterate: try the rejected full step's second-order correction
            // before backtracking (the Maratos effect: near a curved
            // constraint the merit rejects good full steps, every one). Only
            // there: elsewhere the correction is not needed, and far from
            // feasibility it is not local and can lead to another basin.
            let crawling = last_alpha <= CRAWL_ALPHA && viol <= s.accept_viol;
            let finite = ct.iter().all(|v| v.is_finite());
            if alpha == 1.0 && crawling && s.second_order_correction && finite {
                let mut jp = vec![0.0; m];
                for &(i, j, v) in &jac {
                    jp[i] += v * p[j];
                }
                let c_soc: Vec<f64> = (0..m).map(|i| ct[i] - jp[i]).collect();
                let soc = solve_qp(backend, &parts, &c_soc, warm_y.as_deref());
                if let Ok(soc) = soc {
                    res.qp_iterations += soc.iterations as u64;
                    res.qp_fallbacks += soc.fell_back as u64;
                    let mut xs = vec![0.0; n];
                    for j in 0..n {
                        xs[j] = (x[j] + soc.p[j]).max(lb[j]).min(ub[j]);
                    }
                    let mut cs = vec![0.0; m];
                    jt.clear();
                    nlp.eval(&xs, &mut cs, &mut jt);
                    let phi = quad_obj(&q, &cl, c0, &xs) + rho * violation(&cs, &lo, &hi);
                    if phi.is_finite() && phi <= phi0 + s.armijo * dphi.min(0.0) {
                        xt = xs;
                        accepted = true;
                        break;
                    }
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            res.status = SqpStatus::LineSearchFailed;
            break;
        }
        last_alpha = alpha;
        if s.trace {
            let jmax = (0..n).max_by(|&a, &b| p[a].abs().total_cmp(&p[b].abs()));
            eprintln!(
                "sqp it={it} f={f:.6} viol={viol:.2e} |p|={pn:.2e} (var {}) |Hp|={hp_norm:.2e} alpha={alpha:.3} rho={rho:.2e} qp_it={} {}",
                jmax.unwrap_or(0),
                qp.iterations,
                qp.detail
            );
        }
        x.copy_from_slice(&xt);
        if it + 1 == s.max_iter {
            // Evaluate the final iterate so `x`, objective and violation agree.
            nlp.eval(&x, &mut c, &mut jac);
            res.x = x.clone();
            res.objective = quad_obj(&q, &cl, c0, &x);
            res.violation = violation(&c, &lo, &hi);
            if res.violation <= 10.0 * s.feas_tol
                && best.as_ref().is_none_or(|b| res.objective < b.1)
            {
                best = Some((x.clone(), res.objective));
            }
        }
    }
    res.best_feasible = best;
    res
}

struct QpStep {
    p: Vec<f64>,
    /// Constraint multipliers in the SQP's convention (see [`solve_qp`]).
    y: Vec<f64>,
    /// Every row's multiplier as the backend returned it (the next warm start).
    y_all: Vec<f64>,
    iterations: u32,
    fell_back: bool,
    detail: String,
}

/// The step QP in OSQP form: rows `lo − c ≤ J p ≤ hi − c`, then one box row per
/// variable (`lb − x ≤ p ≤ ub − x`; `p_j = 0` for fixed variables). Multipliers
/// come back in OSQP's sign convention, the SQP's `y` is their negative.
/// The parts of an iteration's step QP that its second-order correction
/// shares: everything but the constraint values.
struct StepQp<'a> {
    h: &'a BTreeMap<(usize, usize), f64>,
    g: &'a [f64],
    lo: &'a [f64],
    hi: &'a [f64],
    jac: &'a [(usize, usize, f64)],
    x: &'a [f64],
    lb: &'a [f64],
    ub: &'a [f64],
    fixed: &'a [bool],
    s: &'a SqpSettings,
}

fn solve_qp(
    backend: &mut Option<Box<dyn QpBackend>>,
    qp_parts: &StepQp<'_>,
    c: &[f64],
    warm_y: Option<&[f64]>,
) -> Result<QpStep, SqpStatus> {
    let StepQp {
        h,
        g,
        lo,
        hi,
        jac,
        x,
        lb,
        ub,
        fixed,
        s,
    } = *qp_parts;
    let (n, m) = (x.len(), c.len());
    let mut d = QpData {
        n,
        p: h.iter().map(|(&(i, j), &v)| (i, j, v)).collect(),
        q: g.to_vec(),
        a: jac.to_vec(),
        l: (0..m).map(|i| lo[i] - c[i]).collect(),
        u: (0..m).map(|i| hi[i] - c[i]).collect(),
    };
    for j in 0..n {
        d.a.push((m + j, j, 1.0));
        if fixed[j] {
            d.l.push(0.0);
            d.u.push(0.0);
        } else {
            d.l.push(lb[j] - x[j]);
            d.u.push(ub[j] - x[j]);
        }
    }
    // Reuse the previous iteration's backend when it takes the new values in
    // place; otherwise set one up.
    let reused = backend.as_mut().is_some_and(|b| {
        b.update_matrices(&d.p, &d.a).is_ok()
            && b.update_bounds(&d.l, &d.u).is_ok()
            && b.update_q(&d.q).is_ok()
    });
    if !reused {
        *backend = Some(
            s.qp_backend
                .setup(&d, &s.qp)
                .map_err(|_| SqpStatus::QpFailed)?,
        );
    }
    let qp = backend.as_mut().expect("set up above");
    if let Some(y) = warm_y.filter(|y| y.len() == m + n) {
        qp.warm_start(&vec![0.0; n], y);
    }
    let sol = qp.solve(f64::INFINITY);
    match sol.status {
        QpStatus::Solved | QpStatus::Inaccurate => {}
        QpStatus::Infeasible => return Err(SqpStatus::QpInfeasible),
        _ => return Err(SqpStatus::QpFailed),
    }
    Ok(QpStep {
        p: sol.x,
        y: sol.y[..m].iter().map(|v| -v).collect(),
        y_all: sol.y,
        iterations: sol.iterations,
        fell_back: sol.fell_back,
        detail: sol.detail,
    })
}
