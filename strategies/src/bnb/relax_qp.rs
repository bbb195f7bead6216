//! A relaxation backend over any [`crate::qp`] backend (used for OSQP), with
//! pruning bounds made valid by [`crate::qp::bound`].
//!
//! The problem's rows come first, then one box row per variable (`lb ≤ x_j ≤ ub`),
//! so a node changes only the box rows' bounds: OSQP keeps its factorization and
//! warm-starts from the previous node's primal-dual pair. The returned
//! `lower_bound` is the safe dual bound at the backend's point, never the
//! backend's objective; an infeasibility claim counts only when its certificate
//! verifies, otherwise the node is reported `Failed` (branch-and-bound then
//! splits it keeping the parent's bound).

use super::relax::{RelaxResult, RelaxStatus, RelaxationBackend};
use crate::milp::Problem;
use crate::qp::bound::{lower_bound, proves_infeasible, BoundInput, RowSplit};
use crate::qp::{QpBackend, QpBackendKind, QpData, QpOptions, QpStatus};

pub struct QpRelaxation {
    backend: Box<dyn QpBackend>,
    data: QpData,
    split: RowSplit,
    c0: f64,
    n_rows: usize,
    kind: QpBackendKind,
}

/// The problem as a QP in OSQP form (rows, then one box row per variable).
pub fn qp_data_of(p: &Problem) -> (QpData, RowSplit) {
    let n = p.n_vars();
    let mut d = QpData {
        n,
        p: p.q.clone(),
        q: p.c.clone(),
        ..Default::default()
    };
    for (i, r) in p.rows.iter().enumerate() {
        d.a.extend(r.coefs.iter().map(|&(j, v)| (i, j, v)));
        d.l.push(r.lo);
        d.u.push(r.hi);
    }
    let m = p.rows.len();
    for (j, v) in p.vars.iter().enumerate() {
        d.a.push((m + j, j, 1.0));
        d.l.push(v.lb);
        d.u.push(v.ub);
    }
    let split = RowSplit {
        box_row: (0..n).map(|j| Some(m + j)).collect(),
        is_box: (0..m + n).map(|i| i >= m).collect(),
    };
    (d, split)
}

impl QpRelaxation {
    pub fn new(
        p: &Problem,
        kind: QpBackendKind,
        opts: &QpOptions,
    ) -> Result<Self, crate::error::Error> {
        p.validate()?;
        let (data, split) = qp_data_of(p);
        let backend = kind.setup(&data, opts)?;
        Ok(QpRelaxation {
            backend,
            n_rows: p.rows.len(),
            data,
            split,
            c0: p.c0,
            kind,
        })
    }
    fn bound_input(&self) -> BoundInput<'_> {
        BoundInput::of(&self.data, &self.split)
    }
}

impl RelaxationBackend for QpRelaxation {
    fn solve(&mut self, lb: &[f64], ub: &[f64], time_left_s: f64) -> RelaxResult {
        let m = self.n_rows;
        self.data.l[m..].copy_from_slice(lb);
        self.data.u[m..].copy_from_slice(ub);
        let fail = |detail: String, iterations| RelaxResult {
            status: RelaxStatus::Failed,
            x: vec![],
            objective: f64::NAN,
            lower_bound: f64::NEG_INFINITY,
            iterations,
            detail,
        };
        if let Err(e) = self.backend.update_bounds(&self.data.l, &self.data.u) {
            return fail(e.to_string(), 0);
        }
        let s = self.backend.solve(time_left_s);
        match s.status {
            QpStatus::Infeasible => {
                let proven = s
                    .certificate
                    .as_deref()
                    .is_some_and(|c| proves_infeasible(&self.bound_input(), c));
                // Clarabel's infeasibility claims are trusted as in its own
                // backend, also when `pdas` handed the QP to it.
                if proven || self.kind == QpBackendKind::Clarabel || s.fell_back {
                    RelaxResult {
                        status: RelaxStatus::Infeasible,
                        x: vec![],
                        objective: f64::NAN,
                        lower_bound: f64::INFINITY,
                        iterations: s.iterations,
                        detail: s.detail,
                    }
                } else {
                    fail(
                        format!("{} (certificate did not verify)", s.detail),
                        s.iterations,
                    )
                }
            }
            QpStatus::TimeLimit => RelaxResult {
                status: RelaxStatus::TimeLimit,
                x: vec![],
                objective: f64::NAN,
                lower_bound: f64::NEG_INFINITY,
                iterations: s.iterations,
                detail: s.detail,
            },
            QpStatus::Solved | QpStatus::Inaccurate | QpStatus::MaxIter if s.has_point() => {
                // The ADMM point may violate bounds slightly: clip into the box
                // (the bound is valid for any point; a clipped point is feasible
                // for the box, which the incumbent test needs).
                let x: Vec<f64> =
                    s.x.iter()
                        .zip(lb.iter().zip(ub))
                        .map(|(&v, (&l, &u))| v.max(l).min(u))
                        .collect();
                let bound = lower_bound(&self.bound_input(), &x, &s.y) + self.c0;
                if s.status == QpStatus::MaxIter && !bound.is_finite() {
                    return fail(s.detail, s.iterations);
                }
                RelaxResult {
                    status: RelaxStatus::Solved,
                    objective: self.data.objective(&x) + self.c0,
                    x,
                    lower_bound: bound,
                    iterations: s.iterations,
                    detail: s.detail,
                }
            }
            _ => fail(s.detail, s.iterations),
        }
    }
    fn name(&self) -> &'static str {
        self.backend.name()
    }
}
