//! The Clarabel backend: OSQP-form rows become Clarabel cones once, at setup.
//!
//! Rows with `l == u` go to the zero cone; every finite side of the other rows is
//! a row of the nonnegative cone (`aᵀx ≤ u`, `−aᵀx ≤ −l`). Which rows are
//! equalities and which sides are finite is fixed at setup: updates that change
//! it are rejected (`Err`), because they would change the KKT structure. Bound
//! updates only rewrite `b`, so Clarabel reuses its symbolic factorization
//! (presolve and zero-dropping are off, as Clarabel requires for data updates).

use super::{QpBackend, QpData, QpOptions, QpSolution, QpStatus};
use crate::error::Error;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// How a cone row maps back to an OSQP row: `y[row] += sign · z`.
#[derive(Debug, Clone, Copy)]
struct ConeRow {
    row: usize,
    sign: f64,
}

pub struct ClarabelQp {
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
    data: QpData,
    rows: Vec<ConeRow>,
    /// The first `n_eq` cone rows are the zero cone (equality rows).
    n_eq: usize,
    b: Vec<f64>,
}

fn cone_rows(d: &QpData) -> (Vec<ConeRow>, usize) {
    let m = d.m();
    let mut rows = vec![];
    for i in (0..m).filter(|&i| d.l[i] == d.u[i]) {
        rows.push(ConeRow { row: i, sign: 1.0 });
    }
    let n_eq = rows.len();
    for i in (0..m).filter(|&i| d.l[i] != d.u[i]) {
        if d.u[i].is_finite() {
            rows.push(ConeRow { row: i, sign: 1.0 });
        }
        if d.l[i].is_finite() {
            rows.push(ConeRow { row: i, sign: -1.0 });
        }
    }
    (rows, n_eq)
}

fn rhs(rows: &[ConeRow], n_eq: usize, l: &[f64], u: &[f64], b: &mut Vec<f64>) {
    b.clear();
    for (k, r) in rows.iter().enumerate() {
        b.push(if k < n_eq || r.sign > 0.0 {
            u[r.row]
        } else {
            -l[r.row]
        });
    }
}

impl ClarabelQp {
    pub fn new(d: &QpData, opts: &QpOptions) -> Result<Self, Error> {
        d.validate()?;
        let (rows, n_eq) = cone_rows(d);
        let mut by_row: Vec<Vec<(usize, f64)>> = vec![vec![]; d.m()];
        for &(i, j, v) in &d.a {
            by_row[i].push((j, v));
        }
        let (mut ii, mut jj, mut vv) = (vec![], vec![], vec![]);
        for (k, r) in rows.iter().enumerate() {
            for &(j, v) in &by_row[r.row] {
                ii.push(k);
                jj.push(j);
                vv.push(r.sign * v);
            }
        }
        let a = CscMatrix::new_from_triplets(rows.len(), d.n, ii, jj, vv);
        let (pi, pj, pv) =
            d.p.iter()
                .fold((vec![], vec![], vec![]), |mut acc, &(i, j, v)| {
                    acc.0.push(i);
                    acc.1.push(j);
                    acc.2.push(v);
                    acc
                });
        let p = CscMatrix::new_from_triplets(d.n, d.n, pi, pj, pv);
        let mut b = vec![];
        rhs(&rows, n_eq, &d.l, &d.u, &mut b);
        let tol = opts.preset.clarabel_tol();
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(opts.max_iter_clarabel)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .build()
            .map_err(|e| Error::solver("clarabel", format!("settings: {e:?}")))?;
        let cones = [
            SupportedConeT::ZeroConeT(n_eq),
            SupportedConeT::NonnegativeConeT(rows.len() - n_eq),
        ];
        let solver = DefaultSolver::new(&p, &d.q, &a, &b, &cones, settings.clone())
            .map_err(|e| Error::solver("clarabel", format!("setup: {e}")))?;
        Ok(ClarabelQp {
            solver,
            settings,
            data: d.clone(),
            rows,
            n_eq,
            b,
        })
    }
}

impl QpBackend for ClarabelQp {
    fn update_bounds(&mut self, l: &[f64], u: &[f64]) -> Result<(), Error> {
        let d = &self.data;
        if l.len() != d.m() || u.len() != d.m() {
            return Err(Error::solver(
                "clarabel",
                format!("{} / {} bounds for {} rows", l.len(), u.len(), d.m()),
            ));
        }
        for i in 0..d.m() {
            let same_kind = (l[i] == u[i]) == (d.l[i] == d.u[i])
                && l[i].is_finite() == d.l[i].is_finite()
                && u[i].is_finite() == d.u[i].is_finite();
            if !same_kind || l[i] > u[i] || l[i].is_nan() || u[i].is_nan() {
                return Err(Error::solver(
                    "clarabel",
                    format!(
                        "row {i} bounds [{}, {}] change the structure set up with [{}, {}]",
                        l[i], u[i], d.l[i], d.u[i]
                    ),
                ));
            }
        }
        rhs(&self.rows, self.n_eq, l, u, &mut self.b);
        self.data.l.copy_from_slice(l);
        self.data.u.copy_from_slice(u);
        self.solver
            .update_b(&self.b)
            .map_err(|e| Error::solver("clarabel", format!("update_b: {e:?}")))
    }

    fn update_q(&mut self, q: &[f64]) -> Result<(), Error> {
        if q.len() != self.data.n || q.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver("clarabel", "q of wrong length or not finite"));
        }
        self.data.q.copy_from_slice(q);
        self.solver
            .update_q(&self.data.q)
            .map_err(|e| Error::solver("clarabel", format!("update_q: {e:?}")))
    }

    fn warm_start(&mut self, _x: &[f64], _y: &[f64]) {}

    fn solve(&mut self, time_limit_s: f64) -> QpSolution {
        let t = if time_limit_s.is_finite() {
            time_limit_s.max(1e-6)
        } else {
            f64::INFINITY
        };
        if (t - self.settings.time_limit).abs() > 1e-9
            || t.is_infinite() != self.settings.time_limit.is_infinite()
        {
            self.settings.time_limit = t;
            if self.solver.update_settings(self.settings.clone()).is_err() {
                return QpSolution::failed("clarabel: time limit update refused");
            }
        }
        let solver = &mut self.solver;
        if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| solver.solve())).is_err() {
            return QpSolution::failed("clarabel panicked");
        }
        let s = &self.solver.solution;
        let status = match s.status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::Inaccurate,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                QpStatus::Infeasible
            }
            SolverStatus::MaxIterations => QpStatus::MaxIter,
            SolverStatus::MaxTime => QpStatus::TimeLimit,
            _ => QpStatus::Failed,
        };
        let usable = matches!(status, QpStatus::Solved | QpStatus::Inaccurate);
        if usable && s.x.iter().chain(&s.z).any(|v| !v.is_finite()) {
            return QpSolution::failed("clarabel returned non-finite values");
        }
        let mut y = vec![0.0; self.data.m()];
        if usable {
            for (k, r) in self.rows.iter().enumerate() {
                y[r.row] += r.sign * s.z[k];
            }
        }
        QpSolution {
            status,
            objective: if usable {
                self.data.objective(&s.x)
            } else {
                f64::NAN
            },
            x: if usable { s.x.clone() } else { vec![] },
            y: if usable { y } else { vec![] },
            iterations: s.iterations,
            certificate: None,
            detail: format!("{:?}", s.status),
            fell_back: false,
        }
    }

    fn name(&self) -> &'static str {
        "clarabel"
    }
}
