//! QP relaxation backends for branch-and-bound: the trait, and Clarabel.
//!
//! A backend is built once per problem (once per control cycle) and then solves
//! the continuous relaxation for many bound vectors. The Clarabel backend writes
//! every finite variable bound as a row of A, so a node changes only `b`
//! (`DefaultSolver::update_b`), never the KKT structure: the symbolic analysis and
//! equilibration are done once. That needs `presolve_enable = false` and
//! `input_sparse_dropzeros = false` (Clarabel refuses data updates otherwise).
//!
//! Valid bounds from an inexact solver: an interior-point method stops with
//! primal and dual objectives within `tol_gap_abs + tol_gap_rel·|obj|`; the
//! backend reports `lower_bound = min(primal, dual) − that margin` (the reduced
//! tolerances when Clarabel says `AlmostSolved`), and branch-and-bound prunes
//! only with `lower_bound`. Fixed bounds (lb == ub, as branching produces) are
//! widened by `fix_widen` on each side: that relaxes the node, so its bound stays
//! valid, while keeping a strict interior for the interior-point method. A
//! relaxation that fails numerically is retried with a wider box, then with
//! Clarabel's reduced tolerances (and the correspondingly larger margin).

use crate::error::Error;
use crate::milp::Problem;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelaxStatus {
    Solved,
    Infeasible,
    /// Numerical failure, iteration limit or unboundedness.
    Failed,
    /// Clarabel's own time limit was reached.
    TimeLimit,
}

#[derive(Debug, Clone)]
pub struct RelaxResult {
    pub status: RelaxStatus,
    pub x: Vec<f64>,
    /// Primal objective including the constant term.
    pub objective: f64,
    /// A valid lower bound on the relaxation's optimum (see module doc).
    pub lower_bound: f64,
    pub iterations: u32,
    /// The backend's own status word (e.g. Clarabel's `InsufficientProgress`).
    pub detail: String,
}

/// Solves the continuous relaxation of one problem under changing variable bounds.
pub trait RelaxationBackend {
    /// Solve with bounds `lb`, `ub` (same length as the problem's variables) and at
    /// most `time_left_s` seconds.
    fn solve(&mut self, lb: &[f64], ub: &[f64], time_left_s: f64) -> RelaxResult;
    fn name(&self) -> &'static str;
}

/// Tolerances of the Clarabel backend.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClarabelOptions {
    pub tol_gap_abs: f64,
    pub tol_gap_rel: f64,
    pub tol_feas: f64,
    pub max_iter: u32,
    /// Half-width of the box that replaces a fixed bound lb == ub.
    pub fix_widen: f64,
    /// Widening used for one retry when a relaxation fails numerically. Both
    /// widenings must stay below the branch-and-bound's `sos_tol` and `int_tol`.
    pub retry_widen: f64,
    /// Iterative refinement of each KKT solve: at most this many steps (Clarabel's
    /// default 10). Refinement only polishes the Newton direction; termination is
    /// still judged on Clarabel's own residuals and duality gap, so the bound of
    /// the module doc stays valid whatever this is. Measured on 10 recorded
    /// full-horizon instances (3 nodes each): 0 steps is 1.8x faster, but root
    /// bounds then move by up to 4e-5 relative, so the default keeps Clarabel's.
    pub refine_max_iter: u32,
    /// Stop refining below this relative residual (Clarabel's default 1e-13).
    pub refine_reltol: f64,
    /// Print Clarabel's iteration log (diagnostics only).
    pub verbose: bool,
}

impl Default for ClarabelOptions {
    fn default() -> Self {
        ClarabelOptions {
            tol_gap_abs: 1e-7,
            tol_gap_rel: 1e-7,
            tol_feas: 1e-7,
            max_iter: 100,
            fix_widen: 1e-7,
            retry_widen: 5e-7,
            refine_max_iter: 10,
            refine_reltol: 1e-13,
            verbose: false,
        }
    }
}

pub struct ClarabelBackend {
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
    opts: ClarabelOptions,
    n: usize,
    c0: f64,
    /// b for the problem's own rows (unchanging); bound rows follow.
    b: Vec<f64>,
    /// Row of A holding `x_j <= ub_j` and `-x_j <= -lb_j`, if the bound is finite.
    ub_row: Vec<Option<usize>>,
    lb_row: Vec<Option<usize>>,
    /// Fixed in the problem (an equality row in the zero cone).
    fixed: Vec<bool>,
}

impl ClarabelBackend {
    /// Build the solver for `p`. Every variable that branching may change must
    /// have finite bounds in `p` (otherwise it has no bound row to update).
    pub fn new(p: &Problem, opts: ClarabelOptions) -> Result<Self, Error> {
        p.validate()?;
        let n = p.n_vars();
        let (mut ii, mut jj, mut vv, mut b) = (vec![], vec![], vec![], vec![]);
        let mut m = 0usize;
        let mut push_row =
            |coefs: &mut dyn Iterator<Item = (usize, f64)>, rhs: f64, m: &mut usize| {
                for (j, a) in coefs {
                    ii.push(*m);
                    jj.push(j);
                    vv.push(a);
                }
                b.push(rhs);
                *m += 1;
            };
        let (mut ub_row, mut lb_row) = (vec![None; n], vec![None; n]);
        // Zero cone first: equality rows, then variables fixed in the problem
        // itself (e.g. the initial state) as x_j = value; updated like bounds.
        for r in p.rows.iter().filter(|r| r.is_equality()) {
            push_row(&mut r.coefs.iter().copied(), r.lo, &mut m);
        }
        for (j, v) in p.vars.iter().enumerate() {
            if v.lb == v.ub {
                ub_row[j] = Some(m);
                push_row(&mut std::iter::once((j, 1.0)), v.ub, &mut m);
            }
        }
        let n_eq = m;
        for r in p.rows.iter().filter(|r| !r.is_equality()) {
            if r.hi.is_finite() {
                push_row(&mut r.coefs.iter().copied(), r.hi, &mut m);
            }
            if r.lo.is_finite() {
                push_row(&mut r.coefs.iter().map(|&(j, a)| (j, -a)), -r.lo, &mut m);
            }
        }
        for (j, v) in p.vars.iter().enumerate() {
            if v.lb == v.ub {
                continue;
            }
            if v.ub.is_finite() {
                ub_row[j] = Some(m);
                push_row(&mut std::iter::once((j, 1.0)), v.ub, &mut m);
            }
            if v.lb.is_finite() {
                lb_row[j] = Some(m);
                push_row(&mut std::iter::once((j, -1.0)), -v.lb, &mut m);
            }
        }
        let a = CscMatrix::new_from_triplets(m, n, ii, jj, vv);
        let mut qsum: BTreeMap<(usize, usize), f64> = BTreeMap::new();
        for &(i, j, v) in &p.q {
            *qsum.entry((i, j)).or_default() += v;
        }
        let (qi, qj, qv): (Vec<_>, Vec<_>, Vec<_>) = qsum
            .into_iter()
            .map(|((i, j), v)| (i, j, v))
            .fold((vec![], vec![], vec![]), |mut acc, (i, j, v)| {
                acc.0.push(i);
                acc.1.push(j);
                acc.2.push(v);
                acc
            });
        let pm = CscMatrix::new_from_triplets(n, n, qi, qj, qv);
        let cones = [
            SupportedConeT::ZeroConeT(n_eq),
            SupportedConeT::NonnegativeConeT(m - n_eq),
        ];
        let settings = DefaultSettingsBuilder::default()
            .verbose(opts.verbose)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(opts.max_iter)
            .tol_gap_abs(opts.tol_gap_abs)
            .tol_gap_rel(opts.tol_gap_rel)
            .tol_feas(opts.tol_feas)
            .iterative_refinement_max_iter(opts.refine_max_iter)
            .iterative_refinement_reltol(opts.refine_reltol)
            .build()
            .map_err(|e| Error::solver("clarabel", format!("settings: {e:?}")))?;
        let solver = DefaultSolver::new(&pm, &p.c, &a, &b, &cones, settings.clone())
            .map_err(|e| Error::solver("clarabel", format!("setup: {e}")))?;
        Ok(ClarabelBackend {
            solver,
            settings,
            opts,
            n,
            c0: p.c0,
            b,
            ub_row,
            lb_row,
            fixed: p.vars.iter().map(|v| v.lb == v.ub).collect(),
        })
    }
}

impl RelaxationBackend for ClarabelBackend {
    fn solve(&mut self, lb: &[f64], ub: &[f64], time_left_s: f64) -> RelaxResult {
        let r = self.solve_widened(lb, ub, time_left_s, self.opts.fix_widen);
        if r.status != RelaxStatus::Failed {
            return r;
        }
        // One retry with fixed bounds widened further: still a relaxation of the
        // node (so its bound stays valid), with a roomier interior.
        let mut r2 = self.solve_widened(lb, ub, time_left_s, self.opts.retry_widen);
        r2.iterations += r.iterations;
        if r2.status != RelaxStatus::Failed {
            return r2;
        }
        // Last try: the reduced tolerances (the bound margin grows with them).
        let normal = self.settings.clone();
        let mut loose = normal.clone();
        loose.tol_gap_abs = normal.reduced_tol_gap_abs;
        loose.tol_gap_rel = normal.reduced_tol_gap_rel;
        loose.tol_feas = normal.reduced_tol_feas;
        if self.solver.update_settings(loose.clone()).is_err() {
            return r2;
        }
        self.settings = loose;
        let mut r3 = self.solve_widened(lb, ub, time_left_s, self.opts.retry_widen);
        r3.iterations += r2.iterations;
        let _ = self.solver.update_settings(normal.clone());
        self.settings = normal;
        r3
    }
    fn name(&self) -> &'static str {
        "clarabel"
    }
}

impl ClarabelBackend {
    fn solve_widened(&mut self, lb: &[f64], ub: &[f64], time_left_s: f64, w: f64) -> RelaxResult {
        for j in 0..self.n {
            if self.lb_row[j].is_none() && self.fixed[j] {
                if let Some(r) = self.ub_row[j] {
                    self.b[r] = 0.5 * (lb[j] + ub[j]);
                }
                continue;
            }
            let (mut l, mut u) = (lb[j], ub[j]);
            if u - l < 2.0 * w {
                let mid = 0.5 * (l + u);
                l = mid - w;
                u = mid + w;
            }
            if let Some(r) = self.ub_row[j] {
                self.b[r] = u;
            }
            if let Some(r) = self.lb_row[j] {
                self.b[r] = -l;
            }
        }
        let fail = |status| RelaxResult {
            status,
            x: vec![],
            objective: f64::NAN,
            lower_bound: f64::NEG_INFINITY,
            iterations: 0,
            detail: "update failed".into(),
        };
        if self.solver.update_b(&self.b).is_err() {
            return fail(RelaxStatus::Failed);
        }
        let t = time_left_s.max(1e-6);
        if t.is_finite() && (t - self.settings.time_limit).abs() > 1e-9 {
            self.settings.time_limit = t;
            if self.solver.update_settings(self.settings.clone()).is_err() {
                return fail(RelaxStatus::Failed);
            }
        }
        self.solver.solve();
        let s = &self.solver.solution;
        let (p, d) = (s.obj_val + self.c0, s.obj_val_dual + self.c0);
        let margin = |abs: f64, rel: f64| abs + rel * p.abs().max(d.abs());
        let status = match s.status {
            SolverStatus::Solved => RelaxStatus::Solved,
            SolverStatus::AlmostSolved => RelaxStatus::Solved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                RelaxStatus::Infeasible
            }
            SolverStatus::MaxTime => RelaxStatus::TimeLimit,
            _ => RelaxStatus::Failed,
        };
        let lower_bound = match s.status {
            SolverStatus::Solved => {
                p.min(d) - margin(self.settings.tol_gap_abs, self.settings.tol_gap_rel)
            }
            SolverStatus::AlmostSolved => {
                let st = &self.settings;
                p.min(d) - margin(st.reduced_tol_gap_abs, st.reduced_tol_gap_rel)
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => f64::INFINITY,
            _ => f64::NEG_INFINITY,
        };
        if status == RelaxStatus::Solved && !(p.is_finite() && d.is_finite()) {
            return fail(RelaxStatus::Failed);
        }
        RelaxResult {
            status,
            x: if status == RelaxStatus::Solved {
                s.x.clone()
            } else {
                vec![]
            },
            objective: p,
            lower_bound,
            iterations: s.iterations,
            detail: format!("{:?}", s.status),
        }
    }
}
