//! The MILP translation used by the HiGHS comparator (`milp::outer`), checked
//! without HiGHS (default build): the initial tangents under-estimate within
//! the stated ε, the SOS encodings admit exactly the SOS-feasible points, and
//! bad input is an error naming the culprit.

use ecoshift_strategies::milp::outer::outer_model;
use ecoshift_strategies::milp::{Problem, SosKind, SosSet, VarKind};

/// The largest `f(x) − max cuts(x)` on a fine grid of a one-variable block.
fn worst_underestimate(p: &Problem, eps: f64) -> f64 {
    let om = outer_model(p, eps, 10_000).unwrap();
    let e = &om.epigraphs[0];
    let j = e.vars[0];
    let (l, u) = (p.vars[j].lb, p.vars[j].ub);
    let mut worst: f64 = 0.0;
    for k in 0..=20_000 {
        let mut x = vec![0.0; om.milp.n_vars()];
        x[j] = l + (u - l) * k as f64 / 20_000.0;
        // the epigraph's lowest value allowed by the cuts at this x
        let t = om
            .milp
            .rows
            .iter()
            .filter(|r| r.coefs.iter().any(|c| c.0 == e.t))
            .map(|r| {
                r.lo - r
                    .coefs
                    .iter()
                    .filter(|c| c.0 != e.t)
                    .map(|c| c.1 * x[c.0])
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        worst = worst.max(e.value(&x) - t);
        assert!(t <= e.value(&x) + 1e-12, "a cut over-estimates at {}", x[j]);
    }
    worst
}

#[test]
fn initial_tangents_bound_the_error_by_eps() {
    let mut p = Problem::new("sq");
    let x = p.add_var("x".into(), -3.0, 7.0, VarKind::Continuous);
    p.add_quad(x, x, 2.5);
    for eps in [1e-2, 1e-4] {
        let w = worst_underestimate(&p, eps);
        assert!(w <= eps * (1.0 + 1e-9), "eps {eps}: worst {w}");
        assert!(w >= 0.5 * eps, "eps {eps}: grid is needlessly fine ({w})");
    }
}

/// All z in {0,1}^k with at most one 1.
fn one_hot(k: usize) -> Vec<Vec<f64>> {
    let mut v = vec![vec![0.0; k]];
    v.extend((0..k).map(|i| (0..k).map(|j| if i == j { 1.0 } else { 0.0 }).collect()));
    v
}

/// Whether some binary assignment makes the encoded rows hold at `x`.
fn encodable(p: &Problem, x: &[f64]) -> bool {
    let om = outer_model(p, 1e-3, 50).unwrap();
    let n = p.n_vars();
    let extra: Vec<usize> = (n..om.milp.n_vars())
        .filter(|&j| om.milp.vars[j].kind == VarKind::Integer)
        .collect();
    one_hot(extra.len()).into_iter().any(|z| {
        let mut y = x.to_vec();
        y.resize(om.milp.n_vars(), 0.0);
        for (&j, &v) in extra.iter().zip(&z) {
            y[j] = v;
        }
        om.milp
            .rows
            .iter()
            .filter(|r| r.name.starts_with("s_"))
            .all(|r| r.activity(&y) >= r.lo - 1e-12 && r.activity(&y) <= r.hi + 1e-12)
    })
}

fn with_set(kind: SosKind, lb: f64, ub: f64, ivars: bool) -> Problem {
    let mut p = Problem::new("sets");
    let k = if ivars {
        VarKind::Integer
    } else {
        VarKind::Continuous
    };
    let vars: Vec<usize> = (0..4)
        .map(|i| p.add_var(format!("m{i}"), lb, ub, k))
        .collect();
    p.sets.push(SosSet {
        name: "s_".into(),
        kind,
        weights: vec![1.0, 2.0, 3.0, 4.0],
        vars,
    });
    p
}

#[test]
fn sos_encodings_admit_exactly_the_sos_points() {
    let cases: &[(SosKind, [f64; 4], bool)] = &[
        (SosKind::Sos2, [0.3, 0.0, 0.7, 0.0], false), // not adjacent
        (SosKind::Sos2, [0.0, 0.5, 0.5, 0.0], true),
        (SosKind::Sos2, [0.0, 0.0, 0.5, 0.5], true),
        (SosKind::Sos2, [0.0, 0.0, -0.5, 0.0], true),
        (SosKind::Sos2, [0.0, 0.0, 0.0, 0.0], true),
        (SosKind::Sos2, [0.2, 0.0, 0.2, -0.6], false),
        (SosKind::Sos1, [0.0, -0.4, 0.0, 0.0], true),
        (SosKind::Sos1, [0.0, -0.4, 0.1, 0.0], false),
    ];
    for &(kind, x, ok) in cases {
        let p = with_set(kind, -1.0, 1.0, false);
        assert_eq!(
            p.sets[0].satisfied(&x, 0.0),
            ok,
            "{kind:?} {x:?} (test case)"
        );
        assert_eq!(encodable(&p, &x), ok, "{kind:?} {x:?}");
    }
    // SOS1 over binaries: one row, no new variables.
    let p = with_set(SosKind::Sos1, 0.0, 1.0, true);
    let om = outer_model(&p, 1e-3, 50).unwrap();
    assert_eq!(om.milp.n_vars(), 4);
    assert_eq!(om.milp.rows.len(), 1);
    assert!(encodable(&p, &[0.0, 1.0, 0.0, 0.0]));
    assert!(!encodable(&p, &[0.0, 1.0, 1.0, 0.0]));
}

#[test]
fn bad_input_is_an_error_naming_the_culprit() {
    let mut p = Problem::new("ncvx");
    let x = p.add_var("x".into(), -1.0, 1.0, VarKind::Continuous);
    let y = p.add_var("y".into(), -1.0, 1.0, VarKind::Continuous);
    p.add_quad(x, x, 1.0);
    p.add_quad(y, y, 1.0);
    p.add_quad(x, y, 3.0); // [[2, 3], [3, 2]] is indefinite
    let e = outer_model(&p, 1e-3, 50).unwrap_err().to_string();
    assert!(
        e.contains("not convex") && (e.contains("x") || e.contains("y")),
        "{e}"
    );
    p.q.pop();
    p.add_quad(x, y, 1.0); // [[2, 1], [1, 2]] is fine
    let om = outer_model(&p, 1e-3, 50).unwrap();
    assert_eq!(
        om.epigraphs.len(),
        2,
        "x and y: one block, two Cholesky squares"
    );
    // Σ ½ y_k² with y = Lᵀx reproduces ½ xᵀQx at any point.
    let mut pt = vec![0.0; om.milp.n_vars()];
    pt[x] = 0.7;
    pt[y] = -0.4;
    for r in om.milp.rows.iter().filter(|r| r.name.starts_with("oa_y")) {
        let yv = r.coefs[0].0;
        pt[yv] = -r.coefs[1..].iter().map(|c| c.1 * pt[c.0]).sum::<f64>();
    }
    let sum: f64 = om.epigraphs.iter().map(|e| e.value(&pt)).sum();
    assert!(
        (sum - p.objective(&pt[..2])).abs() < 1e-12,
        "{sum} vs {}",
        p.objective(&pt[..2])
    );

    let mut p = with_set(SosKind::Sos2, 0.0, 1.0, false);
    p.vars[2].ub = f64::INFINITY;
    let e = outer_model(&p, 1e-3, 50).unwrap_err().to_string();
    assert!(e.contains("s_") && e.contains("m2"), "{e}");
    assert!(outer_model(&p, 0.0, 50).is_err());
}
