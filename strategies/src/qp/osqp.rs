//! The OSQP backend (the pure-Rust `osqp-rust` translation of OSQP 0.6): ADMM
//! with a cached factorization of the KKT matrix, so bound and cost updates and
//! warm-started re-solves are cheap — the property receding-horizon control and
//! branch-and-bound want.
//!
//! OSQP treats infinite bounds natively (±1e30 internally). `osqp-rust` panics on
//! an update it cannot apply and on unknown status codes, so inputs are checked
//! before every call and calls run under `catch_unwind`: a panic becomes
//! `QpStatus::Failed`, never a crash of the closed loop.

use super::bound::{self, BoundInput, RowSplit};
use super::csc::from_triplets;
use super::{QpBackend, QpData, QpOptions, QpSolution, QpStatus};
use crate::error::Error;
use osqp_rust::{CscMatrix, Problem, Settings, Status};
use std::borrow::Cow;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Duration;

pub struct OsqpQp {
    problem: Problem,
    data: QpData,
}

fn csc(nrows: usize, ncols: usize, t: &[(usize, usize, f64)]) -> CscMatrix<'static> {
    let (indptr, indices, data) = from_triplets(ncols, t);
    CscMatrix {
        nrows,
        ncols,
        indptr: Cow::Owned(indptr),
        indices: Cow::Owned(indices),
        data: Cow::Owned(data),
    }
}

impl OsqpQp {
    pub fn new(d: &QpData, opts: &QpOptions) -> Result<Self, Error> {
        d.validate()?;
        let eps = opts.preset.osqp_eps();
        let settings = Settings::default()
            .verbose(std::env::var_os("ECOSHIFT_OSQP_VERBOSE").is_some())
            .eps_abs(eps)
            .eps_rel(eps)
            .max_iter(opts.max_iter_osqp)
            .polish(opts.osqp_polish)
            // OSQP's automatic rho-update interval is a fraction of the measured
            // setup time, which makes iteration counts depend on machine load; a
            // fixed interval keeps every solve deterministic.
            .adaptive_rho_interval(Some(25))
            .warm_start(true);
        let p = csc(d.n, d.n, &d.p);
        let a = csc(d.m(), d.n, &d.a);
        let problem = catch_unwind(AssertUnwindSafe(|| {
            Problem::new(&p, &d.q, &a, &d.l, &d.u, &settings)
        }))
        .map_err(|_| Error::solver("osqp", "setup panicked"))?
        .map_err(|e| Error::solver("osqp", format!("setup: {e:?}")))?;
        Ok(OsqpQp {
            problem,
            data: d.clone(),
        })
    }
}

impl OsqpQp {
    /// OSQP's own infeasibility test often does not fire before the iteration
    /// cap here; its multipliers then grow along a certificate direction, which
    /// [`bound::proves_infeasible`] checks exactly.
    fn certifies_infeasible(&self, y: &[f64]) -> bool {
        if y.len() != self.data.m() || y.iter().any(|v| !v.is_finite()) {
            return false;
        }
        let split = RowSplit::detect(&self.data);
        bound::proves_infeasible(&BoundInput::of(&self.data, &split), y)
    }
}

impl QpBackend for OsqpQp {
    fn update_bounds(&mut self, l: &[f64], u: &[f64]) -> Result<(), Error> {
        let m = self.data.m();
        if l.len() != m || u.len() != m {
            return Err(Error::solver(
                "osqp",
                format!("{} / {} bounds for {m} rows", l.len(), u.len()),
            ));
        }
        if let Some(i) = (0..m).find(|&i| !(l[i] <= u[i])) {
            return Err(Error::solver(
                "osqp",
                format!("row {i} bounds [{}, {}]", l[i], u[i]),
            ));
        }
        let problem = &mut self.problem;
        catch_unwind(AssertUnwindSafe(|| problem.update_bounds(l, u)))
            .map_err(|_| Error::solver("osqp", "update_bounds panicked"))?;
        self.data.l.copy_from_slice(l);
        self.data.u.copy_from_slice(u);
        Ok(())
    }

    fn update_q(&mut self, q: &[f64]) -> Result<(), Error> {
        if q.len() != self.data.n || q.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver("osqp", "q of wrong length or not finite"));
        }
        let problem = &mut self.problem;
        catch_unwind(AssertUnwindSafe(|| problem.update_lin_cost(q)))
            .map_err(|_| Error::solver("osqp", "update_lin_cost panicked"))?;
        self.data.q.copy_from_slice(q);
        Ok(())
    }

    fn warm_start(&mut self, x: &[f64], y: &[f64]) {
        if x.len() == self.data.n
            && y.len() == self.data.m()
            && x.iter().chain(y).all(|v| v.is_finite())
        {
            let problem = &mut self.problem;
            let _ = catch_unwind(AssertUnwindSafe(|| problem.warm_start(x, y)));
        }
    }

    fn solve(&mut self, time_limit_s: f64) -> QpSolution {
        let problem = &mut self.problem;
        let limit =
            (time_limit_s.is_finite()).then(|| Duration::from_secs_f64(time_limit_s.max(1e-6)));
        if catch_unwind(AssertUnwindSafe(|| problem.update_time_limit(limit))).is_err() {
            return QpSolution::failed("osqp time limit update panicked");
        }
        let data = &self.data;
        let problem = &mut self.problem;
        let out = catch_unwind(AssertUnwindSafe(|| {
            let st = problem.solve();
            let iterations = st.iter();
            let (status, sol) = match &st {
                Status::Solved(s) => (QpStatus::Solved, Some(s)),
                Status::SolvedInaccurate(s) => (QpStatus::Inaccurate, Some(s)),
                Status::MaxIterationsReached(s) => (QpStatus::MaxIter, Some(s)),
                Status::TimeLimitReached(s) => (QpStatus::TimeLimit, Some(s)),
                Status::PrimalInfeasible(_) | Status::PrimalInfeasibleInaccurate(_) => {
                    (QpStatus::Infeasible, None)
                }
                _ => (QpStatus::Failed, None),
            };
            let certificate = match &st {
                Status::PrimalInfeasible(c) | Status::PrimalInfeasibleInaccurate(c) => {
                    Some(c.delta_y().to_vec())
                }
                _ => None,
            };
            let (x, y) = sol.map_or((vec![], vec![]), |s| (s.x().to_vec(), s.y().to_vec()));
            QpSolution {
                status,
                objective: if x.is_empty() {
                    f64::NAN
                } else {
                    data.objective(&x)
                },
                x,
                y,
                iterations,
                certificate,
                detail: format!("osqp {status:?}"),
                fell_back: false,
            }
        }));
        match out {
            Ok(s) if s.status == QpStatus::MaxIter && self.certifies_infeasible(&s.y) => {
                QpSolution {
                    status: QpStatus::Infeasible,
                    x: vec![],
                    certificate: Some(s.y),
                    y: vec![],
                    objective: f64::NAN,
                    iterations: s.iterations,
                    detail: "osqp MaxIter; diverging multipliers certify infeasibility".into(),
                    fell_back: false,
                }
            }
            Ok(s) if s.x.iter().chain(&s.y).any(|v| !v.is_finite()) => {
                QpSolution::failed("osqp returned non-finite values")
            }
            Ok(s) => s,
            Err(_) => QpSolution::failed("osqp panicked"),
        }
    }

    fn name(&self) -> &'static str {
        "osqp"
    }
}
