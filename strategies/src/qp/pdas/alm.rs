//! The robust stage of `pdas`: semismooth Newton on the proximal augmented
//! Lagrangian (the method of QPALM, Hermans, Themelis and Patrinos, Math.
//! Prog. Comp. 2022), on the same KKT pattern and factorization.
//!
//! For an estimate (x̄, ȳ), penalties σᵢ and a proximal weight γ, the inner
//! problem is the unconstrained, convex, piecewise-quadratic
//!
//!   φ(x) = ½xᵀPx + qᵀx + ‖x − x̄‖²/(2γ) + Σᵢ σᵢ/2 · dist²_[lᵢ,uᵢ](Aᵢx + ȳᵢ/σᵢ),
//!
//! whose generalized Newton system, for the rows J outside their bounds, is the
//! working-set KKT system of `pdas` with −1/σᵢ on the (2,2) diagonal of J and
//! P + I/γ in the (1,1) block. Each step is the full Newton step when it
//! decreases φ enough (Armijo), else the exact minimiser along the ray (φ is
//! piecewise quadratic there), so every step descends and, unlike the block
//! exchange, the method cannot cycle; the regularization keeps inconsistent
//! or degenerate working sets solvable. Each outer step sets ȳ to the new
//! multipliers, raises σᵢ on rows whose violation did not shrink enough, and
//! tries the exact block exchange from there, which usually settles long
//! before the augmented Lagrangian meets the tolerances by itself.
//!
//! Why: from a poor start (the first SQP steps of a cycle) the plain block
//! exchange flips the MPC's chained jerk and box rows back and forth, and an
//! interior-point restart costs ten times a warm active-set solve. Whatever
//! answer comes out is certified by the exact working-set solve.

use super::{PdasQp, WorkingSolution, MU};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// Penalties σ: start, growth on a row that did not improve, cap.
const SIGMA_INIT: f64 = 1e2;
const SIGMA_GROWTH: f64 = 10.0;
const SIGMA_MAX: f64 = 1e10;
/// A row "improved" when its violation fell below this fraction of the last.
const IMPROVE: f64 = 0.25;
/// Proximal weight γ: start, growth per outer step, cap.
const GAMMA_INIT: f64 = 1e2;
const GAMMA_GROWTH: f64 = 10.0;
const GAMMA_MAX: f64 = 1e9;
/// The full Newton step is taken when it decreases φ by this fraction of
/// the first-order prediction (Armijo); otherwise the exact step.
const ARMIJO: f64 = 1e-4;
/// Newton steps over all outer iterations before giving up.
const NEWTON_MAX: u32 = 80;

/// The outcome: the last primal-dual point (ȳ-updated multipliers), whether it
/// met the primal and dual tolerances, and the Newton steps taken.
pub(super) struct AlmPoint {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub converged: bool,
    pub newton_steps: u32,
    /// An exact working-set solution found from an outer iterate on the way
    /// (see `alm_solve`), and the block-exchange steps all such tries took.
    pub polished: Option<WorkingSolution>,
    pub exchange_steps: u32,
}

impl PdasQp {
    /// Px (P symmetric, from its full triplets).
    fn p_times(&self, x: &[f64]) -> Vec<f64> {
        let mut px = vec![0.0; self.data.n];
        for &(i, j, v) in &self.p_full {
            px[i] += v * x[j];
        }
        px
    }

    fn at_times(&self, y: &[f64]) -> Vec<f64> {
        let mut aty = vec![0.0; self.data.n];
        for &(i, j, v) in &self.data.a {
            aty[j] += v * y[i];
        }
        aty
    }

    /// Set the (1,1) diagonal to P_jj + δ + extra (0 restores the exact-solve values).
    fn set_primal_shift(&mut self, extra: f64) {
        let vals: Vec<f64> = self
            .p_diag
            .iter()
            .map(|&p| self.kkt_vals[p] + extra)
            .collect();
        self.kkt.update_values(&self.p_diag, &vals);
    }

    /// The generalized Newton direction of φ for working rows `active`:
    /// (P + I/γ + A_Jᵀ Σ_J A_J) d = −g, through the KKT factorization.
    fn newton_direction(&mut self, active: &[bool], sigma: &[f64], g: &[f64]) -> Option<Vec<f64>> {
        let (n, m) = (self.data.n, self.data.m());
        let diag: Vec<f64> = (0..m)
            .map(|i| {
                if active[i] {
                    -1.0 / sigma[i]
                } else {
                    -1.0 / MU
                }
            })
            .collect();
        self.kkt.update_values(&self.diag_pos, &diag);
        self.kkt.refactor().ok()?;
        let mut rhs = vec![0.0; n + m];
        for j in 0..n {
            rhs[j] = -g[j];
        }
        self.kkt.solve(&mut rhs);
        rhs.truncate(n);
        rhs.iter().all(|v| v.is_finite()).then_some(rhs)
    }

    /// The step along d: the full one when it decreases φ enough, else the exact one.
    #[allow(clippy::too_many_arguments)]
    fn along(
        &self,
        d: &[f64],
        g: &[f64],
        z: &[f64],
        sigma: &[f64],
        gamma: f64,
        l: &[f64],
        u: &[f64],
    ) -> f64 {
        let mut ad = vec![0.0; self.data.m()];
        for &(i, j, v) in &self.data.a {
            ad[i] += v * d[j];
        }
        let pd = self.p_times(d);
        let curv: f64 = d.iter().zip(&pd).map(|(a, b)| a * (b + a / gamma)).sum();
        let slope0: f64 = d.iter().zip(g).map(|(a, b)| a * b).sum();
        // The full step first: it finds the next working set in one go where
        // the exact step would stop at the first row the direction crosses.
        let ray = Ray {
            curv,
            slope0,
            z,
            ad: &ad,
            sigma,
            l,
            u,
        };
        if ray.full_step_gain() <= ARMIJO * slope0 {
            return 1.0;
        }
        ray.exact_step()
    }

    /// Minimise the proximal augmented Lagrangian from (x0, y0) until the
    /// original QP's primal and dual residuals meet the tolerances, or the
    /// step budget or deadline is spent.
    pub(super) fn alm_solve(
        &mut self,
        x0: &[f64],
        y0: &[f64],
        dual_tol: f64,
        deadline: Instant,
    ) -> AlmPoint {
        let (n, m) = (self.data.n, self.data.m());
        let (l, u) = (self.data.l.clone(), self.data.u.clone());
        let row_tol: Vec<f64> = (0..m).map(|i| self.row_tol(i)).collect();
        let mut sigma = vec![SIGMA_INIT; m];
        let mut gamma = GAMMA_INIT;
        let (mut x, mut ybar) = (x0.to_vec(), y0.to_vec());
        let mut xbar = x.clone();
        let mut last_viol = vec![f64::INFINITY; m];
        let mut inner_tol = f64::INFINITY;
        let mut steps = 0u32;
        let mut exchange_steps = 0u32;
        self.set_primal_shift(1.0 / gamma);
        let outcome = loop {
            // Inner: Newton with exact line search on φ.
            let (yhat, grad_norm) = loop {
                let ax = self.row_values(&x);
                let (z, yhat, active) = shifted_rows(&ax, &ybar, &sigma, &l, &u);
                let mut g = self.p_times(&x);
                let aty = self.at_times(&yhat);
                for j in 0..n {
                    g[j] += self.data.q[j] + (x[j] - xbar[j]) / gamma + aty[j];
                }
                let gn = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                if gn <= inner_tol || steps >= NEWTON_MAX || Instant::now() >= deadline {
                    break (yhat, gn);
                }
                let Some(d) = self.newton_direction(&active, &sigma, &g) else {
                    break (yhat, f64::INFINITY);
                };
                steps += 1;
                let tau = self.along(&d, &g, &z, &sigma, gamma, &l, &u);
                for j in 0..n {
                    x[j] += tau * d[j];
                }
            };
            if !grad_norm.is_finite() {
                break AlmPoint {
                    x,
                    y: yhat,
                    converged: false,
                    newton_steps: steps,
                    polished: None,
                    exchange_steps,
                };
            }
            // Outer: residuals of the original QP at (x, ŷ).
            let ax = self.row_values(&x);
            let mut dual = self.p_times(&x);
            let aty = self.at_times(&yhat);
            for j in 0..n {
                dual[j] += self.data.q[j] + aty[j];
            }
            let dual_res = dual.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let viol: Vec<f64> = (0..m)
                .map(|i| (l[i] - ax[i]).max(ax[i] - u[i]).max(0.0))
                .collect();
            let primal_ok = (0..m).all(|i| viol[i] <= row_tol[i]);
            if primal_ok && dual_res <= dual_tol {
                break AlmPoint {
                    x,
                    y: yhat,
                    converged: true,
                    newton_steps: steps,
                    polished: None,
                    exchange_steps,
                };
            }
            // The block exchange usually settles from an outer iterate long
            // before the augmented Lagrangian meets the tolerances itself.
            self.set_primal_shift(0.0);
            self.guess_sides(&x, &yhat);
            let tried = self.exchange_steps(dual_tol, deadline);
            self.set_primal_shift(1.0 / gamma);
            match tried {
                Ok((w, k)) => {
                    break AlmPoint {
                        x,
                        y: yhat,
                        converged: true,
                        newton_steps: steps,
                        polished: Some(w),
                        exchange_steps: exchange_steps + k,
                    }
                }
                Err((_, k)) => exchange_steps += k,
            }
            if steps >= NEWTON_MAX || Instant::now() >= deadline {
                break AlmPoint {
                    x,
                    y: yhat,
                    converged: false,
                    newton_steps: steps,
                    polished: None,
                    exchange_steps,
                };
            }
            for i in 0..m {
                if viol[i] > row_tol[i] && viol[i] > IMPROVE * last_viol[i] {
                    sigma[i] = (sigma[i] * SIGMA_GROWTH).min(SIGMA_MAX);
                }
            }
            last_viol = viol;
            ybar = yhat;
            xbar.copy_from_slice(&x);
            inner_tol = (0.1 * grad_norm.max(dual_res)).max(0.5 * dual_tol);
            if gamma < GAMMA_MAX {
                gamma = (gamma * GAMMA_GROWTH).min(GAMMA_MAX);
                self.set_primal_shift(1.0 / gamma);
            }
        };
        self.set_primal_shift(0.0);
        outcome
    }
}

/// Row values shifted by the multiplier estimate, z = Ax + ȳ/σ; the
/// multipliers they imply, ŷ = σ (z − Π(z)); and which rows lie outside
/// their bounds (the Newton working set; equality rows always do).
fn shifted_rows(
    ax: &[f64],
    ybar: &[f64],
    sigma: &[f64],
    l: &[f64],
    u: &[f64],
) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
    let m = ax.len();
    let (mut z, mut yhat, mut active) = (vec![0.0; m], vec![0.0; m], vec![false; m]);
    for i in 0..m {
        z[i] = ax[i] + ybar[i] / sigma[i];
        let proj = z[i].max(l[i]).min(u[i]);
        yhat[i] = sigma[i] * (z[i] - proj);
        active[i] = l[i] == u[i] || z[i] < l[i] || z[i] > u[i];
    }
    (z, yhat, active)
}

/// φ along a ray x + τd, ψ(τ): the curvature dᵀ(P + I/γ)d of its quadratic
/// part and ψ'(0), the rows' shifted values z and changes A d, their
/// penalties σ and bounds.
#[derive(Clone, Copy)]
struct Ray<'a> {
    curv: f64,
    slope0: f64,
    z: &'a [f64],
    ad: &'a [f64],
    sigma: &'a [f64],
    l: &'a [f64],
    u: &'a [f64],
}

impl Ray<'_> {
    /// ψ(1) − ψ(0) along the ray: the quadratic part plus the change of each
    /// row's penalty σ/2·dist²(w, [l, u]).
    fn full_step_gain(&self) -> f64 {
        let (z, ad, sigma, l, u) = (self.z, self.ad, self.sigma, self.l, self.u);
        let (curv, slope0) = (self.curv, self.slope0);
        let dist = |w: f64, i: usize| (l[i] - w).max(w - u[i]).max(0.0);
        let mut gain = 0.5 * curv + slope0;
        for i in 0..z.len() {
            let (d0, d1) = (dist(z[i], i), dist(z[i] + ad[i], i));
            // slope0 holds the rows' first-order term σ a (z − Πz); the exact
            // change replaces it.
            let first = sigma[i] * ad[i] * (z[i] - z[i].max(l[i]).min(u[i]));
            gain += 0.5 * sigma[i] * (d1 * d1 - d0 * d0) - first;
        }
        gain
    }

    /// The exact minimiser τ ≥ 0 of φ(x + τd): ψ'(τ) = τ·curv + slope0 + Σᵢ σᵢ aᵢ
    /// (wᵢ − Π(wᵢ)), wᵢ = zᵢ + τaᵢ, is piecewise linear and nondecreasing; walk its
    /// breakpoints from τ = 0 to the sign change.
    fn exact_step(&self) -> f64 {
        let Ray {
            curv,
            slope0,
            z,
            ad,
            sigma,
            l,
            u,
        } = *self;
        if slope0 >= 0.0 {
            return 0.0;
        }
        // Slope of ψ' right after τ = 0, and the breakpoints with their slope changes.
        let mut slope = curv;
        let mut events: Vec<(f64, f64)> = vec![];
        for i in 0..z.len() {
            let a = ad[i];
            if a == 0.0 {
                continue;
            }
            let w = sigma[i] * a * a;
            let outside = z[i] < l[i]
                || z[i] > u[i]
                || (z[i] == l[i] && a < 0.0)
                || (z[i] == u[i] && a > 0.0);
            if outside {
                slope += w;
            }
            for (bound, entering) in [(l[i], a > 0.0), (u[i], a < 0.0)] {
                if bound.is_finite() {
                    let t = (bound - z[i]) / a;
                    if t > 0.0 {
                        events.push((t, if entering { -w } else { w }));
                    }
                }
            }
        }
        // Most steps stop after a few breakpoints: pop them in order from a heap
        // (built in linear time) instead of sorting all of them.
        let mut events: BinaryHeap<Breakpoint> = events.into_iter().map(Breakpoint).collect();
        let (mut tau, mut dpsi) = (0.0, slope0);
        while let Some(Breakpoint((t, change))) = events.pop() {
            let at_t = dpsi + slope * (t - tau);
            if at_t >= 0.0 {
                break;
            }
            tau = t;
            dpsi = at_t;
            slope += change;
        }
        if slope > 0.0 {
            tau - dpsi / slope
        } else {
            tau
        }
    }
}

/// A breakpoint (τ, slope change), ordered so the max-heap pops the smallest τ.
struct Breakpoint((f64, f64));

impl PartialEq for Breakpoint {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Breakpoint {}
impl PartialOrd for Breakpoint {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Breakpoint {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0 .0.total_cmp(&self.0 .0)
    }
}

#[cfg(test)]
mod tests {
    use super::Ray;

    /// One row, upper bound 1, penalty 5, curvature 1: ψ(τ) = ½τ² + τ·slope
    /// + 5/2·dist²_[−∞,1](z + aτ) up to a constant.
    fn one_row(slope0: f64, z: f64, a: f64, each: impl Fn(Ray<'_>)) {
        let (z, a) = ([z], [a]);
        each(Ray {
            curv: 1.0,
            slope0,
            z: &z,
            ad: &a,
            sigma: &[5.0],
            l: &[f64::NEG_INFINITY],
            u: &[1.0],
        });
    }

    /// ψ(τ) = ½τ² − 2τ + 5/2·dist²(τ): minimiser where τ − 2 + 5(τ − 1) = 0.
    #[test]
    fn exact_step_finds_the_root_past_a_kink() {
        one_row(-2.0, 0.0, 1.0, |r| {
            assert!((r.exact_step() - 7.0 / 6.0).abs() < 1e-12)
        });
        // No bound reached: the plain quadratic minimiser.
        one_row(-0.5, 0.0, 1.0, |r| {
            assert!((r.exact_step() - 0.5).abs() < 1e-12)
        });
        // An ascent direction takes no step.
        one_row(3.0, 2.0, -1.0, |r| assert_eq!(r.exact_step(), 0.0));
    }

    /// ψ(1) − ψ(0) for the same ψ, starting at z = 0.5 (inside) and at z = 2
    /// (outside, the row's first-order term σ a (z − Πz) = 5 in the slope).
    #[test]
    fn full_step_gain_is_the_exact_change() {
        let psi = |z: f64, t: f64| 0.5 * t * t - 2.0 * t + 2.5 * (z + t - 1.0f64).max(0.0).powi(2);
        one_row(-2.0, 0.5, 1.0, |r| {
            assert!((r.full_step_gain() - (psi(0.5, 1.0) - psi(0.5, 0.0))).abs() < 1e-12)
        });
        one_row(-2.0 + 5.0, 2.0, 1.0, |r| {
            assert!((r.full_step_gain() - (psi(2.0, 1.0) - psi(2.0, 0.0))).abs() < 1e-12)
        });
    }
}
