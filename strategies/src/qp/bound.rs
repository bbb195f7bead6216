//! Valid lower bounds from approximate primal-dual pairs (safe dual bounds).
//!
//! Branch-and-bound may prune a node only with a bound that holds for the exact
//! relaxation; a first-order solver's objective does not. For the QP in
//! [`super::QpData`] form, split rows into general rows G (bounds gl ≤ Gx ≤ gu)
//! and a variable box lb ≤ x ≤ ub. For any point x̂ and any multipliers y,
//! convexity gives ½xᵀPx ≥ x̂ᵀPx − ½x̂ᵀPx̂, and for every feasible x,
//! yᵢ(Gx)ᵢ ≤ hᵢ(yᵢ) = yᵢ·(yᵢ > 0 ? guᵢ : glᵢ). Hence, for feasible x,
//!
//!   f(x) ≥ −½x̂ᵀPx̂ − Σᵢ hᵢ(yᵢ) + min_{lb ≤ x ≤ ub} (Px̂ + q + Gᵀy)ᵀx,
//!
//! a separable minimum over the box. It is valid whatever x̂ and y are, and tight
//! (equal to the optimum) at an exact primal-dual solution. Multipliers on an
//! infinite side are clipped to zero first, and a reduced cost pointing at an
//! infinite variable bound makes the bound −∞ (no pruning) rather than wrong.
//!
//! The same argument with P = 0, q = 0 verifies an infeasibility certificate:
//! if −Σ hᵢ(δyᵢ) + min_box (Gᵀδy)ᵀx > 0, no x satisfies the rows and the box.

/// The split of a problem's rows into general rows and per-variable box rows.
#[derive(Debug, Clone)]
pub struct RowSplit {
    /// `box_row[j]`: the row holding `lb_j ≤ x_j ≤ ub_j`, if any.
    pub box_row: Vec<Option<usize>>,
    /// Which rows are box rows.
    pub is_box: Vec<bool>,
}

impl RowSplit {
    /// Treat every row with a single coefficient 1 on variable j as j's box (the
    /// first such row per variable; others stay general rows).
    pub fn detect(d: &super::QpData) -> Self {
        let m = d.m();
        let mut count = vec![0usize; m];
        let mut only: Vec<Option<(usize, f64)>> = vec![None; m];
        for &(i, j, v) in &d.a {
            count[i] += 1;
            only[i] = Some((j, v));
        }
        let mut box_row = vec![None; d.n];
        let mut is_box = vec![false; m];
        for i in 0..m {
            if let (1, Some((j, v))) = (count[i], only[i]) {
                if v == 1.0 && box_row[j].is_none() {
                    box_row[j] = Some(i);
                    is_box[i] = true;
                }
            }
        }
        RowSplit { box_row, is_box }
    }
}

/// Bound data: A triplets, P upper triplets, q, and the current row bounds.
pub struct BoundInput<'a> {
    pub n: usize,
    pub p: &'a [(usize, usize, f64)],
    pub q: &'a [f64],
    pub a: &'a [(usize, usize, f64)],
    pub l: &'a [f64],
    pub u: &'a [f64],
    pub split: &'a RowSplit,
}

impl<'a> BoundInput<'a> {
    /// The bound data of `d` with its rows split by `split`.
    pub fn of(d: &'a super::QpData, split: &'a RowSplit) -> Self {
        BoundInput {
            n: d.n,
            p: &d.p,
            q: &d.q,
            a: &d.a,
            l: &d.l,
            u: &d.u,
            split,
        }
    }
}

fn box_of(b: &BoundInput, j: usize) -> (f64, f64) {
    match b.split.box_row[j] {
        Some(r) => (b.l[r], b.u[r]),
        None => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// −Σ h(y) + min_box (r)ᵀx with r = c + Gᵀy (c given), multipliers clipped.
fn lagrangian_min(b: &BoundInput, c: Vec<f64>, y: &[f64]) -> f64 {
    let mut r = c;
    let mut total = 0.0;
    let yc: Vec<f64> = (0..b.l.len())
        .map(|i| {
            if b.split.is_box[i] {
                return 0.0;
            }
            let yi = y[i];
            if (yi > 0.0 && !b.u[i].is_finite()) || (yi < 0.0 && !b.l[i].is_finite()) {
                0.0
            } else {
                yi
            }
        })
        .collect();
    for &(i, j, v) in b.a {
        if !b.split.is_box[i] {
            r[j] += v * yc[i];
        }
    }
    for (i, &yi) in yc.iter().enumerate() {
        if yi > 0.0 {
            total -= yi * b.u[i];
        } else if yi < 0.0 {
            total -= yi * b.l[i];
        }
    }
    for (j, &rj) in r.iter().enumerate() {
        let (lb, ub) = box_of(b, j);
        total += if rj > 0.0 {
            rj * lb
        } else if rj < 0.0 {
            rj * ub
        } else {
            0.0
        };
    }
    if total.is_nan() {
        f64::NEG_INFINITY
    } else {
        total
    }
}

/// A valid lower bound on the QP's optimum from any `x_hat`, `y` (see module doc).
pub fn lower_bound(b: &BoundInput, x_hat: &[f64], y: &[f64]) -> f64 {
    let mut px = vec![0.0; b.n];
    for &(i, j, v) in b.p {
        px[i] += v * x_hat[j];
        if i != j {
            px[j] += v * x_hat[i];
        }
    }
    let half_xpx = 0.5 * px.iter().zip(x_hat).map(|(a, b)| a * b).sum::<f64>();
    let c: Vec<f64> = px.iter().zip(b.q).map(|(a, b)| a + b).collect();
    lagrangian_min(b, c, y) - half_xpx
}

/// Whether `cert` proves the rows and the box have no common point.
pub fn proves_infeasible(b: &BoundInput, cert: &[f64]) -> bool {
    lagrangian_min(b, vec![0.0; b.n], cert) > 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    // min ½x² + ½y² − x − y  s.t. x + y ≤ 1, 0 ≤ x, y ≤ 5: optimum 0.5, 0.5 → −0.75.
    fn input<'a>(
        split: &'a RowSplit,
        l: &'a [f64],
        u: &'a [f64],
        a: &'a [(usize, usize, f64)],
    ) -> BoundInput<'a> {
        BoundInput {
            n: 2,
            p: &[(0, 0, 1.0), (1, 1, 1.0)],
            q: &[-1.0, -1.0],
            a,
            l,
            u,
            split,
        }
    }

    #[test]
    fn tight_at_the_solution_and_valid_elsewhere() {
        let a = [(0, 0, 1.0), (0, 1, 1.0), (1, 0, 1.0), (2, 1, 1.0)];
        let split = RowSplit {
            box_row: vec![Some(1), Some(2)],
            is_box: vec![false, true, true],
        };
        let (l, u) = ([f64::NEG_INFINITY, 0.0, 0.0], [1.0, 5.0, 5.0]);
        let b = input(&split, &l, &u, &a);
        let exact = lower_bound(&b, &[0.5, 0.5], &[0.5, 0.0, 0.0]);
        assert!((exact + 0.75).abs() < 1e-12, "{exact}");
        for (x, y) in [
            ([0.4, 0.7], [0.3, 0.0, 0.0]),
            ([1.0, 0.0], [-2.0, 0.0, 0.0]),
            ([3.0, 3.0], [9.0, 0.0, 0.0]),
        ] {
            let lbnd = lower_bound(&b, &x, &y);
            assert!(lbnd <= -0.75 + 1e-12, "{x:?} {y:?}: {lbnd}");
        }
    }

    #[test]
    fn certificate_check() {
        // x ≥ 6 (row 0) with box x ≤ 5: infeasible; certificate y0 = −1.
        let a = [(0, 0, 1.0), (1, 0, 1.0)];
        let split = RowSplit {
            box_row: vec![Some(1)],
            is_box: vec![false, true],
        };
        let (l, u) = ([6.0, 0.0], [f64::INFINITY, 5.0]);
        let b = BoundInput {
            n: 1,
            p: &[],
            q: &[0.0],
            a: &a,
            l: &l,
            u: &u,
            split: &split,
        };
        assert!(proves_infeasible(&b, &[-1.0, 0.0]));
        assert!(!proves_infeasible(&b, &[1.0, 0.0]));
    }
}
