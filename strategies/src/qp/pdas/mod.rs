//! The `pdas` backend: a primal-dual active-set method on one sparse LDLᵀ
//! factorization, warm-started from a primal-dual pair, with Clarabel behind it.
//!
//! For a guessed working set W (each row inactive, at its lower side, at its
//! upper side, or an equality) the QP's KKT conditions are one linear system,
//!
//!   [ P + δI   Aᵀ ] [x]   [ −q  ]      row i ∈ W:  A_i x − ε y_i = b_i
//!   [ A     −D   ] [y] = [ b_W ]      row i ∉ W:  y_i ≈ 0 (D_i = 1/μ huge),
//!
//! quasi-definite, so QDLDL factors it without pivoting. Its sparsity pattern
//! never changes: a new working set only rewrites the diagonal D, so the AMD
//! ordering and the symbolic factorization are made once, at setup, and each
//! active-set step is one numeric refactorization plus a few refinement solves
//! against the exact system (δ = ε = μ = 0). The working set is then corrected
//! all at once (rows that are violated join, rows whose multiplier has the
//! wrong sign leave) until the point satisfies every KKT condition within the
//! preset's tolerance — so a `Solved` answer is certified by its own residuals,
//! not by the iteration that found it.
//!
//! Why: in SQP and branch-and-bound the QPs come in sequences whose active sets
//! barely change, and an interior-point method cannot use that (it restarts
//! from the centre every time). Started from the previous solution, this
//! method usually needs one to three steps. When the block exchange does not
//! settle (from a poor start it can cycle, and a degenerate working set makes
//! its system inconsistent), the same start goes to [`alm`]: semismooth Newton
//! on the proximal augmented Lagrangian over the same factorization, which
//! cannot cycle, and whose answer is then polished and certified by the exact
//! working-set solve. Only when that fails too, or a factorization fails, does
//! the QP go to Clarabel (`QpSolution::fell_back`), which also answers
//! infeasibility.

mod alm;

use super::clarabel::ClarabelQp;
use super::{QpBackend, QpData, QpOptions, QpSolution, QpStatus};
use crate::error::Error;
use clarabel::algebra::CscMatrix;
use clarabel::qdldl::{QDLDLFactorisation, QDLDLSettingsBuilder};
use std::collections::{BTreeMap, HashMap};
use std::time::Instant;

/// Primal regularization δ, dual regularization ε of working rows, and the
/// weight μ = 1/D of rows outside the working set (all removed by refinement).
const DELTA: f64 = 1e-9;
const EPS: f64 = 1e-9;
const MU: f64 = 1e-10;
/// Refinement solves per active-set step (each one against the exact system).
const REFINE: usize = 4;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Free,
    Lower,
    Upper,
}

/// A working-set solve: the point, A x, and the exact KKT residual there.
struct WorkingSolution {
    x: Vec<f64>,
    y: Vec<f64>,
    ax: Vec<f64>,
    r: Vec<f64>,
}

pub struct PdasQp {
    data: QpData,
    opts: QpOptions,
    tol: f64,
    kkt: QDLDLFactorisation<f64>,
    /// Position of each row's (2,2) diagonal entry in the KKT matrix's values.
    diag_pos: Vec<usize>,
    /// The KKT matrix's values as set up (P + δI and A parts; the (2,2)
    /// diagonal is rewritten per working set), and where P's (i ≤ j) and A's
    /// (row, col) entries sit in them.
    kkt_vals: Vec<f64>,
    p_pos: HashMap<(usize, usize), usize>,
    a_pos: HashMap<(usize, usize), usize>,
    /// Every P and A position, and P's diagonal positions (fixed by the pattern).
    matrix_slots: Vec<usize>,
    p_diag: Vec<usize>,
    /// The (i, j) order of the last `update_matrices` call and where each
    /// entry sat: the SQP sends the same pattern in the same order every
    /// iteration, so the hash lookups are done once.
    slot_cache: Option<SlotCache>,
    /// Symmetric P as full (i, j, v) entries, for exact residuals.
    p_full: Vec<(usize, usize, f64)>,
    side: Vec<Side>,
    warm: Option<(Vec<f64>, Vec<f64>)>,
}

struct SlotCache {
    p_keys: Vec<(usize, usize)>,
    a_keys: Vec<(usize, usize)>,
    p_slots: Vec<usize>,
    a_slots: Vec<usize>,
}

fn same_keys(keys: &[(usize, usize)], t: &[(usize, usize, f64)]) -> bool {
    keys.len() == t.len() && keys.iter().zip(t).all(|(k, e)| *k == (e.0, e.1))
}

/// The KKT matrix's upper triangle in CSC with an explicit diagonal in every
/// column, and where each row's dual diagonal, each P entry and each A entry
/// sits in its values.
type Positions = (
    Vec<usize>,
    HashMap<(usize, usize), usize>,
    HashMap<(usize, usize), usize>,
);

fn kkt_pattern(d: &QpData) -> (CscMatrix<f64>, Positions) {
    let (n, m) = (d.n, d.m());
    let mut cols: Vec<BTreeMap<usize, f64>> = vec![BTreeMap::new(); n + m];
    for j in 0..n {
        cols[j].insert(j, DELTA);
    }
    for &(i, j, v) in &d.p {
        *cols[j].entry(i).or_default() += v;
    }
    for &(i, j, v) in &d.a {
        *cols[n + i].entry(j).or_default() += v;
    }
    for i in 0..m {
        cols[n + i].insert(n + i, -1.0 / MU);
    }
    let (mut colptr, mut rowval, mut nzval) = (vec![0], vec![], vec![]);
    let mut diag_pos = vec![0; m];
    let (mut p_pos, mut a_pos) = (HashMap::new(), HashMap::new());
    for (c, col) in cols.iter().enumerate() {
        for (&r, &v) in col {
            if c >= n && r == c {
                diag_pos[c - n] = nzval.len();
            } else if c >= n {
                a_pos.insert((c - n, r), nzval.len());
            } else {
                p_pos.insert((r, c), nzval.len());
            }
            rowval.push(r);
            nzval.push(v);
        }
        colptr.push(nzval.len());
    }
    (
        CscMatrix::new(n + m, n + m, colptr, rowval, nzval),
        (diag_pos, p_pos, a_pos),
    )
}

fn full_symmetric(p: &[(usize, usize, f64)]) -> Vec<(usize, usize, f64)> {
    let mut full = vec![];
    for &(i, j, v) in p {
        full.push((i, j, v));
        if i != j {
            full.push((j, i, v));
        }
    }
    full
}

impl PdasQp {
    pub fn new(d: &QpData, opts: &QpOptions) -> Result<Self, Error> {
        d.validate()?;
        let (k, (diag_pos, p_pos, a_pos)) = kkt_pattern(d);
        let kkt_vals = k.nzval.clone();
        let signs: Vec<i8> = (0..d.n + d.m())
            .map(|i| if i < d.n { 1 } else { -1 })
            .collect();
        let settings = QDLDLSettingsBuilder::default()
            .Dsigns(signs)
            .build()
            .map_err(|e| Error::solver("pdas", format!("qdldl settings: {e}")))?;
        let kkt = QDLDLFactorisation::new(&k, Some(settings))
            .map_err(|e| Error::solver("pdas", format!("KKT setup: {e}")))?;
        Ok(PdasQp {
            data: d.clone(),
            opts: *opts,
            tol: opts.preset.clarabel_tol(),
            kkt,
            diag_pos,
            kkt_vals,
            matrix_slots: p_pos.values().chain(a_pos.values()).copied().collect(),
            p_diag: (0..d.n).map(|j| p_pos[&(j, j)]).collect(),
            slot_cache: None,
            p_pos,
            a_pos,
            p_full: full_symmetric(&d.p),
            side: vec![Side::Free; d.m()],
            warm: None,
        })
    }

    /// Primal tolerance of row i: relative to its smaller finite bound.
    fn row_tol(&self, i: usize) -> f64 {
        let (l, u) = (self.data.l[i], self.data.u[i]);
        self.tol * (1.0 + l.abs().min(u.abs()).min(1e6))
    }

    /// Dual and stationarity tolerance: relative to the largest |q|.
    fn dual_tol(&self) -> f64 {
        self.tol * (1.0 + self.data.q.iter().fold(0.0f64, |a, v| a.max(v.abs())))
    }

    fn is_eq(&self, i: usize) -> bool {
        self.data.l[i] == self.data.u[i]
    }

    /// The working set a primal-dual pair suggests: a row is at a side when its
    /// multiplier says so, or, with a zero multiplier, when the point is on it.
    fn guess_sides(&mut self, x: &[f64], y: &[f64]) {
        let ax = self.row_values(x);
        for i in 0..self.data.m() {
            let (l, u) = (self.data.l[i], self.data.u[i]);
            let t = self.row_tol(i);
            self.side[i] = if y[i] > self.tol && u.is_finite() {
                Side::Upper
            } else if y[i] < -self.tol && l.is_finite() {
                Side::Lower
            } else if u.is_finite() && ax[i] >= u - t {
                Side::Upper
            } else if l.is_finite() && ax[i] <= l + t {
                Side::Lower
            } else {
                Side::Free
            };
        }
    }

    fn row_values(&self, x: &[f64]) -> Vec<f64> {
        let mut ax = vec![0.0; self.data.m()];
        for &(i, j, v) in &self.data.a {
            ax[i] += v * x[j];
        }
        ax
    }

    fn working(&self, i: usize) -> Option<f64> {
        let d = &self.data;
        if self.is_eq(i) {
            return Some(d.u[i]);
        }
        // A side whose bound was updated to infinity is no side.
        match self.side[i] {
            Side::Free => None,
            Side::Lower => Some(d.l[i]).filter(|b| b.is_finite()),
            Side::Upper => Some(d.u[i]).filter(|b| b.is_finite()),
        }
    }

    /// Exact KKT residuals of the working-set system at (x, y).
    fn residual(&self, x: &[f64], y: &[f64], ax: &[f64]) -> Vec<f64> {
        let (n, d) = (self.data.n, &self.data);
        let mut r = vec![0.0; n + d.m()];
        for j in 0..n {
            r[j] = -d.q[j];
        }
        for &(i, j, v) in &self.p_full {
            r[i] -= v * x[j];
        }
        for &(i, j, v) in &d.a {
            r[j] -= v * y[i];
        }
        for i in 0..d.m() {
            r[n + i] = self.working(i).map_or(0.0, |b| b - ax[i]);
        }
        r
    }

    /// Solve the working-set system (factorize, solve, refine). Returns the
    /// point, its row values A x and its exact residual; `None` when the
    /// factorization fails.
    fn solve_working_set(&mut self, dual_tol: f64) -> Option<WorkingSolution> {
        let (n, m) = (self.data.n, self.data.m());
        let diag: Vec<f64> = (0..m)
            .map(|i| {
                if self.working(i).is_some() {
                    -EPS
                } else {
                    -1.0 / MU
                }
            })
            .collect();
        self.kkt.update_values(&self.diag_pos, &diag);
        self.kkt.refactor().ok()?;
        let (mut x, mut y) = (vec![0.0; n], vec![0.0; m]);
        for round in 0..=REFINE + 1 {
            let ax = self.row_values(&x);
            let mut r = self.residual(&x, &y, &ax);
            if round > REFINE || r.iter().all(|v| v.abs() <= 1e-3 * dual_tol) {
                return Some(WorkingSolution { x, y, ax, r });
            }
            self.kkt.solve(&mut r);
            if r.iter().any(|v| !v.is_finite()) {
                return None;
            }
            for j in 0..n {
                x[j] += r[j];
            }
            for i in 0..m {
                if self.working(i).is_some() {
                    y[i] += r[n + i];
                }
            }
        }
        unreachable!("the last round returns")
    }

    /// Check every KKT condition; move the rows that break one. Returns whether
    /// (x, y) is a solution within tolerance, and how many rows moved.
    fn check_and_update(&mut self, w: &WorkingSolution, dual_tol: f64) -> (bool, usize) {
        let stationary = w.r.iter().all(|v| v.abs() <= dual_tol);
        let (mut ok, mut changed) = (stationary, 0);
        for i in 0..self.data.m() {
            if self.is_eq(i) {
                continue;
            }
            let (l, u, t) = (self.data.l[i], self.data.u[i], self.row_tol(i));
            let (ax, y) = (w.ax[i], w.y[i]);
            let new = match self.side[i] {
                Side::Upper if !u.is_finite() => Side::Free,
                Side::Lower if !l.is_finite() => Side::Free,
                Side::Upper if y < -dual_tol => Side::Free,
                Side::Lower if y > dual_tol => Side::Free,
                Side::Free if u.is_finite() && ax > u + t => Side::Upper,
                Side::Free if l.is_finite() && ax < l - t => Side::Lower,
                s => s,
            };
            if new != self.side[i] {
                self.side[i] = new;
                ok = false;
                changed += 1;
            }
        }
        (ok, changed)
    }

    /// Block exchanges from the current working set until every KKT
    /// condition holds (the solution and the steps taken), or why not.
    fn exchange_steps(
        &mut self,
        dual_tol: f64,
        deadline: Instant,
    ) -> Result<(WorkingSolution, u32), (&'static str, u32)> {
        let mut last_changes = usize::MAX;
        for step in 1..=self.opts.pdas_max_iter {
            let Some(w) = self.solve_working_set(dual_tol) else {
                return Err(("factorization failed", step));
            };
            let (ok, changed) = self.check_and_update(&w, dual_tol);
            if ok {
                return Ok((w, step));
            }
            // Block exchanges that grow instead of shrinking do not settle (on
            // the MPC they flip the jerk rows back and forth): stop now.
            if changed == 0 {
                return Err(("no progress", step));
            } else if changed > last_changes {
                return Err(("working set diverging", step));
            } else if Instant::now() >= deadline {
                return Err(("time limit", step));
            }
            last_changes = changed;
        }
        Err(("working set did not settle", self.opts.pdas_max_iter))
    }

    /// Whether (x, y) meets every KKT condition of the QP within tolerance:
    /// rows within bounds, stationarity, and multipliers only on rows at the
    /// matching bound.
    fn certified(&self, x: &[f64], y: &[f64], dual_tol: f64) -> bool {
        let ax = self.row_values(x);
        let mut r = vec![0.0; self.data.n];
        for j in 0..self.data.n {
            r[j] = self.data.q[j];
        }
        for &(i, j, v) in &self.p_full {
            r[i] += v * x[j];
        }
        for &(i, j, v) in &self.data.a {
            r[j] += v * y[i];
        }
        let stationary = r.iter().all(|v| v.abs() <= dual_tol);
        stationary
            && (0..self.data.m()).all(|i| {
                let (l, u, t) = (self.data.l[i], self.data.u[i], self.row_tol(i));
                let inside = ax[i] >= l - t && ax[i] <= u + t;
                let upper_ok = y[i] <= dual_tol || ax[i] >= u - t;
                let lower_ok = y[i] >= -dual_tol || ax[i] <= l + t;
                inside && upper_ok && lower_ok
            })
    }

    fn solved(&mut self, x: Vec<f64>, y: Vec<f64>, steps: u32, detail: String) -> QpSolution {
        self.warm = Some((x.clone(), y.clone()));
        QpSolution {
            status: QpStatus::Solved,
            objective: self.data.objective(&x),
            x,
            y,
            iterations: steps,
            certificate: None,
            detail,
            fell_back: false,
        }
    }

    fn fall_back(&mut self, time_limit_s: f64, steps: u32, why: &str) -> QpSolution {
        let mut s = match ClarabelQp::new(&self.data, &self.opts) {
            Ok(mut c) => c.solve(time_limit_s),
            Err(e) => QpSolution::failed(e.to_string()),
        };
        s.fell_back = true;
        s.iterations += steps;
        s.detail = format!("pdas: {why} after {steps} steps; clarabel: {}", s.detail);
        if s.has_point() {
            // The next warm start comes from Clarabel's answer.
            self.warm = Some((s.x.clone(), s.y.clone()));
        }
        s
    }
}

impl QpBackend for PdasQp {
    fn update_bounds(&mut self, l: &[f64], u: &[f64]) -> Result<(), Error> {
        super::check_row_bounds("pdas", self.data.m(), l, u)?;
        self.data.l.copy_from_slice(l);
        self.data.u.copy_from_slice(u);
        Ok(())
    }

    fn update_q(&mut self, q: &[f64]) -> Result<(), Error> {
        if q.len() != self.data.n || q.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver("pdas", "q of wrong length or not finite"));
        }
        self.data.q.copy_from_slice(q);
        Ok(())
    }

    fn update_matrices(
        &mut self,
        p: &[(usize, usize, f64)],
        a: &[(usize, usize, f64)],
    ) -> Result<(), Error> {
        let cached = self
            .slot_cache
            .as_ref()
            .is_some_and(|c| same_keys(&c.p_keys, p) && same_keys(&c.a_keys, a));
        if !cached {
            let slot = |pos: &HashMap<(usize, usize), usize>, i, j, what| {
                pos.get(&(i, j)).copied().ok_or_else(|| {
                    Error::solver(
                        "pdas",
                        format!("{what} entry ({i},{j}) outside the pattern"),
                    )
                })
            };
            let mut c = SlotCache {
                p_keys: p.iter().map(|e| (e.0, e.1)).collect(),
                a_keys: a.iter().map(|e| (e.0, e.1)).collect(),
                p_slots: Vec::with_capacity(p.len()),
                a_slots: Vec::with_capacity(a.len()),
            };
            for &(i, j, _) in p {
                if i > j {
                    return Err(Error::solver(
                        "pdas",
                        format!("P entry ({i},{j}) below the diagonal"),
                    ));
                }
                c.p_slots.push(slot(&self.p_pos, i, j, "P")?);
            }
            for &(i, j, _) in a {
                c.a_slots.push(slot(&self.a_pos, i, j, "A")?);
            }
            self.slot_cache = Some(c);
        }
        if p.iter().chain(a).any(|e| !e.2.is_finite()) {
            return Err(Error::solver("pdas", "P or A entry not finite"));
        }
        let mut vals = self.kkt_vals.clone();
        for &pos in &self.matrix_slots {
            vals[pos] = 0.0;
        }
        for &pos in &self.p_diag {
            vals[pos] = DELTA;
        }
        let c = self.slot_cache.as_ref().expect("set above");
        for (&pos, e) in c.p_slots.iter().zip(p) {
            vals[pos] += e.2;
        }
        for (&pos, e) in c.a_slots.iter().zip(a) {
            vals[pos] += e.2;
        }
        let all: Vec<usize> = (0..vals.len()).collect();
        self.kkt.update_values(&all, &vals);
        self.kkt_vals = vals;
        self.data.p = p.to_vec();
        self.data.a = a.to_vec();
        self.p_full = full_symmetric(p);
        Ok(())
    }

    fn warm_start(&mut self, x: &[f64], y: &[f64]) {
        if x.len() == self.data.n && y.len() == self.data.m() {
            self.warm = Some((x.to_vec(), y.to_vec()));
        }
    }

    fn solve(&mut self, time_limit_s: f64) -> QpSolution {
        let start = Instant::now();
        let deadline = start + std::time::Duration::from_secs_f64(time_limit_s.min(1e6));
        let (x0, y0) = self
            .warm
            .take()
            .unwrap_or_else(|| (vec![0.0; self.data.n], vec![0.0; self.data.m()]));
        self.guess_sides(&x0, &y0);
        let dual_tol = self.dual_tol();
        let (why, steps) = match self.exchange_steps(dual_tol, deadline) {
            Ok((w, steps)) => {
                return self.solved(
                    w.x,
                    w.y,
                    steps,
                    format!("pdas: KKT satisfied after {steps} steps"),
                )
            }
            Err(e) => e,
        };
        let left = |s: &Instant| (time_limit_s - s.elapsed().as_secs_f64()).max(1e-6);
        if why == "time limit" || why == "factorization failed" {
            return self.fall_back(left(&start), steps, why);
        }
        // The block exchange did not settle: minimise the augmented
        // Lagrangian from the same start, then certify its answer by an exact
        // working-set solve started there.
        let alm = self.alm_solve(&x0, &y0, dual_tol, deadline);
        let total = steps + alm.newton_steps + alm.exchange_steps;
        let head = format!(
            "pdas: {why} after {steps} steps; alm: {} Newton steps, {} exchange steps",
            alm.newton_steps, alm.exchange_steps
        );
        if let Some(w) = alm.polished {
            return self.solved(
                w.x,
                w.y,
                total,
                format!("{head}; settled from an outer iterate"),
            );
        }
        if !alm.converged {
            return self.fall_back(left(&start), total, &format!("{head}, not converged"));
        }
        self.guess_sides(&alm.x, &alm.y);
        match self.exchange_steps(dual_tol, deadline) {
            Ok((w, k)) => self.solved(
                w.x,
                w.y,
                total + k,
                format!("{head}; polished in {k} steps"),
            ),
            Err((_, k)) if self.certified(&alm.x, &alm.y, dual_tol) => self.solved(
                alm.x,
                alm.y,
                total + k,
                format!("{head}; its own KKT residuals certify it"),
            ),
            Err((polish, k)) => self.fall_back(
                left(&start),
                total + k,
                &format!("{head}; polishing: {polish}"),
            ),
        }
    }

    fn name(&self) -> &'static str {
        "pdas"
    }
}
