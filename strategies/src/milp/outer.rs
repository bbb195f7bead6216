//! The same [`Problem`] as a pure MILP, for MILP solvers (the HiGHS comparator,
//! `crate::highs_oa`): no quadratic objective and no SOS sets, only bounds,
//! integrality and linear rows.
//!
//! * **Quadratic objective → epigraphs with tangent cuts.** The variables of `Q`
//!   split into connected blocks (two variables are joined by an off-diagonal
//!   entry). A one-variable block `a x²` keeps its variable; a larger block is
//!   made separable by its Cholesky factor, `½ xᵀQx = Σ_k ½ y_k²` with new
//!   variables `y = Lᵀx` (equality rows, bounds by interval arithmetic). Each
//!   square gets an epigraph variable `t ≥ 0` that replaces it in the objective,
//!   bounded below by tangents `t ≥ f(ȳ) + f'(ȳ)(y − ȳ)`. For a convex objective
//!   (checked: the factorization fails otherwise) every tangent under-estimates,
//!   so the MILP optimum is a *lower bound* on the MIQP optimum; a MILP-feasible
//!   point is MIQP-feasible (the rows are the same), so the true objective there
//!   is an *upper bound*.
//! * **Initial cuts (a priori accuracy).** A one-variable block `a x²` with finite
//!   bounds `[l, u]` gets tangents at `m + 1` equally spaced points, spacing `h`:
//!   between two neighbouring tangents the largest under-estimation is `a h²/4`
//!   (at the midpoint), so `h = 2 √(ε/a)` bounds the error by `ε = init_eps` over
//!   the whole box. Squares with an infinite bound (the spacing slacks) get
//!   tangents at the finite end (or 0) and geometric steps `h·2^k` away from it
//!   up to 1e6; no a priori bound there, the cut loop in `highs_oa` refines
//!   them (`cut_at`).
//! * **SOS1** over binaries (the gear sets: integers in [0, 1]) is just
//!   `Σ x ≤ 1`; over other members it gets one binary `z_i` per member with
//!   `l_i z_i ≤ x_i ≤ u_i z_i` and `Σ z ≤ 1`. **SOS2** gets one binary per
//!   segment (the λ-with-binaries formulation): member `i` (in the set's order) is
//!   bounded by `l_i, u_i` times `z_{i−1} + z_i`, and `Σ z ≤ 1`. Both encodings
//!   are exact (the same feasible x) and need finite member bounds.

use super::{Problem, Row, SosKind, VarKind};

/// One epigraph `t ≥ ½ x_Cᵀ Q_C x_C` in MILP variables (one variable: an MIQP
/// variable or a Cholesky combination `y`).
#[derive(Debug, Clone, PartialEq)]
pub struct Epigraph {
    /// Index of `t` in the MILP.
    pub t: usize,
    /// The block's variables (MILP indices).
    pub vars: Vec<usize>,
    /// The block's `Q` triplets (upper-triangular, ½ convention).
    pub q: Vec<(usize, usize, f64)>,
}

impl Epigraph {
    /// `f_C(x)` at a MILP point `x`.
    pub fn value(&self, x: &[f64]) -> f64 {
        super::quad_form(&self.q, x)
    }

    /// The tangent cut at `x̄` as a row `t − ∇fᵀx ≥ −f(x̄)` (f is homogeneous
    /// quadratic, so `f(x̄) − ∇fᵀx̄ = −f(x̄)`).
    pub fn cut_at(&self, x: &[f64], name: String) -> Row {
        let mut g: Vec<(usize, f64)> = self.vars.iter().map(|&j| (j, 0.0)).collect();
        let pos = |j: usize| self.vars.iter().position(|&v| v == j).unwrap();
        for &(i, j, v) in &self.q {
            if i == j {
                g[pos(i)].1 += v * x[i];
            } else {
                g[pos(i)].1 += v * x[j];
                g[pos(j)].1 += v * x[i];
            }
        }
        let mut coefs = vec![(self.t, 1.0)];
        coefs.extend(g.into_iter().filter(|c| c.1 != 0.0).map(|(j, a)| (j, -a)));
        Row {
            name,
            coefs,
            lo: -self.value(x),
            hi: f64::INFINITY,
        }
    }
}

/// The MILP and how it relates to the MIQP it came from.
#[derive(Debug, Clone)]
pub struct OuterModel {
    /// The MILP: the MIQP's variables first (same indices), then the epigraph
    /// variables and the SOS binaries. `q` and `sets` are empty.
    pub milp: Problem,
    /// Number of MIQP variables (a MILP solution's first `n` entries are the point).
    pub n: usize,
    pub epigraphs: Vec<Epigraph>,
    /// Tangent cuts placed before any solve.
    pub initial_cuts: usize,
}

/// Translate `p`. `init_eps` is the a priori under-estimation bound per
/// one-variable block with finite bounds; `max_initial_cuts` caps the tangents
/// per block (a block that would need more starts with a larger error, which the
/// cut loop then removes). Errors name the offending set or block.
pub fn outer_model(
    p: &Problem,
    init_eps: f64,
    max_initial_cuts: usize,
) -> Result<OuterModel, crate::error::Error> {
    p.validate()?;
    if init_eps.is_nan() || init_eps <= 0.0 {
        return Err(crate::error::Error::solver(
            "milp outer",
            format!("init_eps must be > 0 (got {init_eps})"),
        ));
    }
    let n = p.n_vars();
    let mut m = Problem {
        name: format!("{}-milp", p.name),
        vars: p.vars.clone(),
        rows: p.rows.clone(),
        c: p.c.clone(),
        q: vec![],
        c0: p.c0,
        sets: vec![],
    };
    let mut epigraphs = vec![];
    for (b, (vars, q)) in blocks(p)?.into_iter().enumerate() {
        let squares: Vec<Block> = if vars.len() == 1 {
            vec![(vars, q)]
        } else {
            let l = cholesky(p, &vars, &q)?;
            let k = vars.len();
            (0..k)
                .filter(|&c| l[c * k + c] > 0.0)
                .map(|c| {
                    // y_c = Σ_r L[r, c] x_r, r >= c
                    let terms: Vec<(usize, f64)> = (c..k)
                        .map(|r| (vars[r], l[r * k + c]))
                        .filter(|t| t.1 != 0.0)
                        .collect();
                    let (mut lo, mut hi) = (0.0, 0.0);
                    for &(j, a) in &terms {
                        let (xl, xu) = (p.vars[j].lb * a, p.vars[j].ub * a);
                        lo += xl.min(xu);
                        hi += xl.max(xu);
                    }
                    let lo = if lo.is_nan() { f64::NEG_INFINITY } else { lo };
                    let hi = if hi.is_nan() { f64::INFINITY } else { hi };
                    let y = m.add_var(format!("oa_y{b}_{c}"), lo, hi, VarKind::Continuous);
                    let mut row = vec![(y, 1.0)];
                    row.extend(terms.iter().map(|&(j, a)| (j, -a)));
                    m.add_row(format!("oa_y{b}_{c}"), row, 0.0, 0.0);
                    (vec![y], vec![(y, y, 1.0)])
                })
                .collect()
        };
        for (vars, q) in squares {
            let t = m.add_var(
                format!("oa_t{}", epigraphs.len()),
                0.0,
                f64::INFINITY,
                VarKind::Continuous,
            );
            m.c[t] = 1.0;
            epigraphs.push(Epigraph { t, vars, q });
        }
    }
    let mut initial_cuts = 0;
    for (b, e) in epigraphs.iter().enumerate() {
        for (k, pt) in initial_points(&m, e, init_eps, max_initial_cuts)
            .into_iter()
            .enumerate()
        {
            let mut x = vec![0.0; m.n_vars()];
            x[e.vars[0]] = pt;
            m.rows.push(e.cut_at(&x, format!("oa_init{b}_{k}")));
            initial_cuts += 1;
        }
    }
    for s in &p.sets {
        encode_set(&mut m, p, s)?;
    }
    Ok(OuterModel {
        milp: m,
        n,
        epigraphs,
        initial_cuts,
    })
}

/// A block of `Q`: its variables and its triplets.
type Block = (Vec<usize>, Vec<(usize, usize, f64)>);

/// Connected blocks of `Q`, each checked convex.
fn blocks(p: &Problem) -> Result<Vec<Block>, crate::error::Error> {
    let n = p.n_vars();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for &(i, j, _) in &p.q {
        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
        parent[a] = b;
    }
    let mut by_root: std::collections::BTreeMap<usize, Block> = Default::default();
    for &(i, j, v) in &p.q {
        let r = find(&mut parent, i);
        let e = by_root.entry(r).or_default();
        for k in [i, j] {
            if !e.0.contains(&k) {
                e.0.push(k);
            }
        }
        e.1.push((i, j, v));
    }
    let out: Vec<_> = by_root.into_values().collect();
    for (vars, q) in &out {
        cholesky(p, vars, q)?;
    }
    Ok(out)
}

/// Cholesky factor `L` (row-major, lower) of the block's dense matrix, with a
/// small relative tolerance for semidefinite blocks; an error if not convex.
fn cholesky(
    p: &Problem,
    vars: &[usize],
    q: &[(usize, usize, f64)],
) -> Result<Vec<f64>, crate::error::Error> {
    let k = vars.len();
    let pos = |j: usize| vars.iter().position(|&v| v == j).unwrap();
    let mut a = vec![0.0; k * k];
    for &(i, j, v) in q {
        let (r, c) = (pos(i), pos(j));
        a[r * k + c] += v;
        if r != c {
            a[c * k + r] += v;
        }
    }
    let scale = (0..k)
        .map(|i| a[i * k + i].abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    for col in 0..k {
        let mut d = a[col * k + col];
        for s in 0..col {
            d -= a[col * k + s] * a[col * k + s];
        }
        if d < -1e-9 * scale {
            return Err(crate::error::Error::solver(
                "milp outer",
                format!(
                    "objective is not convex on the block containing {}",
                    p.vars[vars[col]].name
                ),
            ));
        }
        let d = d.max(0.0).sqrt();
        a[col * k + col] = d;
        for r in col + 1..k {
            let mut x = a[r * k + col];
            for s in 0..col {
                x -= a[r * k + s] * a[col * k + s];
            }
            a[r * k + col] = if d > 0.0 { x / d } else { 0.0 };
        }
        for c in col + 1..k {
            a[col * k + c] = 0.0;
        }
    }
    Ok(a)
}

/// Tangent points of a one-variable epigraph placed before the first solve.
fn initial_points(m: &Problem, e: &Epigraph, eps: f64, max_cuts: usize) -> Vec<f64> {
    let j = e.vars[0];
    let (l, u) = (m.vars[j].lb, m.vars[j].ub);
    let a = 0.5 * e.q.iter().map(|t| t.2).sum::<f64>();
    let home = 0.0f64.clamp(l, u);
    if a <= 0.0 || u <= l {
        return vec![home];
    }
    let h = 2.0 * (eps / a).sqrt();
    if !(l.is_finite() && u.is_finite()) {
        // Geometric steps away from the finite end (or from 0) up to 1e6: no
        // accuracy bound, but the cut loop then starts close to the optimum
        // instead of halving its way there from a far vertex.
        let mut pts = vec![home];
        let mut step = h;
        while step <= 1e6 && pts.len() + 2 <= max_cuts.max(3) {
            if home + step <= u {
                pts.push(home + step);
            }
            if home - step >= l {
                pts.push(home - step);
            }
            step *= 2.0;
        }
        return pts;
    }
    let segs = (((u - l) / h).ceil() as usize).clamp(1, max_cuts.max(2) - 1);
    (0..=segs)
        .map(|k| l + (u - l) * k as f64 / segs as f64)
        .collect()
}

/// Encode one SOS set with binaries (see the module docs).
fn encode_set(m: &mut Problem, p: &Problem, s: &super::SosSet) -> Result<(), crate::error::Error> {
    // Storage order is the set's order (weights increase along it), as in
    // `SosSet::satisfied` and the branching.
    let members: Vec<usize> = s.vars.clone();
    let binary = |j: usize| {
        let v = &p.vars[j];
        v.kind == VarKind::Integer && v.lb >= 0.0 && v.ub <= 1.0
    };
    if s.kind == SosKind::Sos1 && members.iter().all(|&j| binary(j)) {
        m.add_row(
            format!("{}_sos1", s.name),
            members.iter().map(|&j| (j, 1.0)).collect(),
            f64::NEG_INFINITY,
            1.0,
        );
        return Ok(());
    }
    for &j in &members {
        let v = &p.vars[j];
        if !(v.lb.is_finite() && v.ub.is_finite()) {
            return Err(crate::error::Error::solver(
                "milp outer",
                format!(
                    "set {}: member {} has an infinite bound, cannot encode with binaries",
                    s.name, v.name
                ),
            ));
        }
    }
    // Binaries: one per member (SOS1) or per segment (SOS2); `owners[i]` are
    // the binaries that allow member i to be nonzero.
    let nz = match s.kind {
        SosKind::Sos1 => members.len(),
        SosKind::Sos2 => members.len().saturating_sub(1),
    };
    if nz == 0 {
        return Ok(());
    }
    let z: Vec<usize> = (0..nz)
        .map(|k| m.add_var(format!("{}_z{k}", s.name), 0.0, 1.0, VarKind::Integer))
        .collect();
    for (i, &j) in members.iter().enumerate() {
        let owners: Vec<usize> = match s.kind {
            SosKind::Sos1 => vec![z[i]],
            SosKind::Sos2 => [i.checked_sub(1), (i < nz).then_some(i)]
                .into_iter()
                .flatten()
                .map(|k| z[k])
                .collect(),
        };
        let (l, u) = (p.vars[j].lb, p.vars[j].ub);
        if u > 0.0 {
            let mut r = vec![(j, 1.0)];
            r.extend(owners.iter().map(|&k| (k, -u)));
            m.add_row(format!("{}_ub{i}", s.name), r, f64::NEG_INFINITY, 0.0);
        }
        if l < 0.0 {
            let mut r = vec![(j, 1.0)];
            r.extend(owners.iter().map(|&k| (k, -l)));
            m.add_row(format!("{}_lb{i}", s.name), r, 0.0, f64::INFINITY);
        }
    }
    m.add_row(
        format!("{}_one", s.name),
        z.iter().map(|&k| (k, 1.0)).collect(),
        f64::NEG_INFINITY,
        1.0,
    );
    Ok(())
}
