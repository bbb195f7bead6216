//! Branch-and-bound on small problems whose optimum is known by enumeration.

use ecoshift_strategies::bnb::QpRelaxation;
use ecoshift_strategies::bnb::{
    self, BnbSettings, BnbStatus, ClarabelBackend, ClarabelOptions, RelaxStatus, RelaxationBackend,
};
use ecoshift_strategies::milp::{Problem, SosKind, SosSet, VarKind};
use ecoshift_strategies::qp::{QpBackendKind, QpOptions, TolerancePreset};
use ecoshift_testkit::{concave_pull, sos_choices};
use proptest::prelude::*;

/// Brute force: the best objective over all set choices (None if all infeasible).
fn enumerate(p: &Problem) -> Option<f64> {
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let mut best: Option<f64> = None;
    for z in sos_choices(p) {
        let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
        let mut ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
        for j in z {
            ub[j] = 0.0;
        }
        let r = be.solve(&lb, &ub, 10.0);
        if r.status == RelaxStatus::Solved {
            best = Some(best.map_or(r.objective, |b: f64| b.min(r.objective)));
        }
    }
    best
}

#[test]
fn sos2_branching_yields_adjacent_nonzeros() {
    let p = concave_pull();
    let mut be = ClarabelBackend::new(&p, ClarabelOptions::default()).unwrap();
    let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
    let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
    let root = be.solve(&lb, &ub, 10.0);
    assert!(
        !p.sets[0].satisfied(&root.x, 1e-5),
        "the root relaxation must violate SOS2 for this test to mean anything"
    );
    let s = BnbSettings {
        root_dive: false,
        ..Default::default()
    };
    let out = bnb::solve(&p, &mut be, &s, &[]);
    assert_eq!(out.status, BnbStatus::Optimal);
    let x = out.x.unwrap();
    let support = p.sets[0].support(&x, 1e-5);
    assert_eq!(support, vec![1, 2], "nonzeros {support:?} in {x:?}");
    assert!((out.objective.unwrap() - (-2.5 + 0.1 * 2.25)).abs() < 1e-5);
    assert!(out.nodes >= 2, "must have branched");
}

/// A random small problem: n_sets SOS1 "gear" sets choosing a coefficient for
/// y_k = Σ g_ki r_i x_k, and one SOS2 set shaping a convex-in-the-set cost.
fn random_problem(seed: &[f64], n_sets: usize) -> Problem {
    let mut p = Problem::new("random");
    let mut it = seed.iter().copied().cycle();
    let mut next = move || it.next().unwrap();
    let mut xs = vec![];
    for k in 0..n_sets {
        let (x, g) = ecoshift_testkit::add_gear_choice(&mut p, k);
        // x <= 2 - 3 g_0 + ... (gear-dependent upper bound, a big-M style row)
        let mut r = vec![(x, 1.0)];
        for (i, &gi) in g.iter().enumerate() {
            r.push((gi, -(next() * 3.0 - 1.5 + i as f64 * 0.2)));
        }
        p.add_row(format!("cap{k}"), r, -10.0, 0.5);
        for &gi in &g {
            p.c[gi] = next() - 0.5;
        }
        p.add_quad(x, x, 0.5 + next());
        p.c[x] = 2.0 * (next() - 0.5);
        xs.push(x);
    }
    // SOS2 over s = Σ x_k on breakpoints -4..4, with a non-convex pull on q.
    let s = p.add_var("s".into(), -4.0, 4.0, VarKind::Continuous);
    let mut r: Vec<(usize, f64)> = xs.iter().map(|&x| (x, 1.0)).collect();
    r.push((s, -1.0));
    p.add_row("s_def".into(), r, 0.0, 0.0);
    let bp: Vec<f64> = (0..5).map(|j| -4.0 + 2.0 * j as f64).collect();
    let lam: Vec<usize> = (0..5)
        .map(|j| p.add_var(format!("l{j}"), 0.0, 1.0, VarKind::Continuous))
        .collect();
    p.add_row(
        "lsum".into(),
        lam.iter().map(|&l| (l, 1.0)).collect(),
        1.0,
        1.0,
    );
    let mut r: Vec<(usize, f64)> = lam.iter().zip(&bp).map(|(&l, &b)| (l, b)).collect();
    r.push((s, -1.0));
    p.add_row("lv".into(), r, 0.0, 0.0);
    for (j, &l) in lam.iter().enumerate() {
        p.c[l] = -(next() * 2.0) * (j as f64 - 2.0).powi(2) * 0.3;
    }
    p.sets.push(SosSet {
        name: "lam".into(),
        kind: SosKind::Sos2,
        vars: lam,
        weights: bp,
    });
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]
    #[test]
    fn pruning_never_discards_the_optimum(seed in proptest::collection::vec(0.0f64..1.0, 16), n_sets in 1usize..4) {
        let p = random_problem(&seed, n_sets);
        let brute = enumerate(&p);
        let mut be = ClarabelBackend::new(&p, ClarabelOptions::default()).unwrap();
        check_against_enumeration(&p, brute, &mut be)?;
    }

    /// The same with OSQP relaxations: its inexact points, made into valid bounds
    /// by `qp::bound`, must not prune the optimum either.
    #[test]
    fn pruning_never_discards_the_optimum_with_osqp(seed in proptest::collection::vec(0.0f64..1.0, 16), n_sets in 1usize..4) {
        let p = random_problem(&seed, n_sets);
        let brute = enumerate(&p);
        let opts = QpOptions { preset: TolerancePreset::High, ..QpOptions::default() };
        let mut be = QpRelaxation::new(&p, QpBackendKind::Osqp, &opts).unwrap();
        check_against_enumeration(&p, brute, &mut be)?;
    }

    /// The same with `pdas` relaxations (warm-started from the parent node).
    #[test]
    fn pruning_never_discards_the_optimum_with_pdas(seed in proptest::collection::vec(0.0f64..1.0, 16), n_sets in 1usize..4) {
        let p = random_problem(&seed, n_sets);
        let brute = enumerate(&p);
        let opts = QpOptions { preset: TolerancePreset::High, ..QpOptions::default() };
        let mut be = QpRelaxation::new(&p, QpBackendKind::Pdas, &opts).unwrap();
        check_against_enumeration(&p, brute, &mut be)?;
    }
}

fn check_against_enumeration(
    p: &Problem,
    brute: Option<f64>,
    be: &mut dyn RelaxationBackend,
) -> Result<(), TestCaseError> {
    let s = BnbSettings {
        rel_gap: 1e-7,
        optimal_gap: 1e-6,
        ..Default::default()
    };
    let out = bnb::solve(p, be, &s, &[]);
    match brute {
        None => prop_assert_eq!(out.status, BnbStatus::Infeasible),
        Some(b) => {
            prop_assert!(
                matches!(out.status, BnbStatus::Optimal | BnbStatus::GapReached),
                "status {:?}",
                out.status
            );
            let f = out.objective.unwrap();
            prop_assert!(
                (f - b).abs() <= 1e-5 * b.abs().max(1.0),
                "bnb {} vs enumeration {}",
                f,
                b
            );
            let x = out.x.unwrap();
            prop_assert!(p.is_integral(&x, 1e-5, 1e-5));
            prop_assert!(
                out.bound <= b + 1e-5 * b.abs().max(1.0),
                "bound {} above the optimum {}",
                out.bound,
                b
            );
        }
    }
    Ok(())
}

/// Every set of `p` fixed to the choice `pick` (SOS1: member `pick % n`; SOS2:
/// the pair starting there): a restriction whose relaxation is integral.
fn full_restriction(p: &Problem, pick: &[f64]) -> bnb::Restriction {
    let mut r = vec![];
    for (k, s) in p.sets.iter().enumerate() {
        let n = s.vars.len();
        let u = pick[k % pick.len()];
        let keep: Vec<usize> = match s.kind {
            SosKind::Sos1 => vec![((u * n as f64) as usize).min(n - 1)],
            SosKind::Sos2 => {
                let i = ((u * (n - 1) as f64) as usize).min(n - 2);
                vec![i, i + 1]
            }
        };
        for (pos, &j) in s.vars.iter().enumerate() {
            if !keep.contains(&pos) {
                r.push((j, 0.0, 0.0));
            }
        }
        if s.kind == SosKind::Sos1 {
            // Integer members: the kept one at 1 (the sum row would force it).
            r.push((s.vars[keep[0]], 1.0, 1.0));
        }
    }
    r
}

/// The objective of restriction `r`'s relaxation when it is integral.
fn restricted_objective(p: &Problem, r: &bnb::Restriction) -> Option<f64> {
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let mut lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
    let mut ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
    for &(j, l, u) in r {
        lb[j] = lb[j].max(l);
        ub[j] = ub[j].min(u);
    }
    let res = be.solve(&lb, &ub, 10.0);
    (res.status == RelaxStatus::Solved && p.is_integral(&res.x, 1e-6, 1e-6))
        .then_some(res.objective)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]
    /// However little the search may do (a single node), the outcome is never
    /// worse than a seed that yields an integral plan, and its certified gap
    /// is never smaller than the true gap to the enumerated optimum.
    #[test]
    fn seeds_are_never_lost_and_the_gap_is_certified(
        seed in proptest::collection::vec(0.0f64..1.0, 16),
        pick in proptest::collection::vec(0.0f64..1.0, 4),
        n_sets in 1usize..4,
        max_nodes in 0u64..3,
    ) {
        let p = random_problem(&seed, n_sets);
        let Some(best) = enumerate(&p) else { return Ok(()) };
        let start = full_restriction(&p, &pick);
        let seeded = restricted_objective(&p, &start);
        let s = BnbSettings { max_nodes, ..Default::default() };
        let mut be = ClarabelBackend::new(&p, ClarabelOptions::default()).unwrap();
        let out = bnb::solve(&p, &mut be, &s, std::slice::from_ref(&start));
        let tol = 1e-6 * best.abs().max(1.0);
        prop_assert!(out.bound <= best + tol, "bound {} above the optimum {}", out.bound, best);
        prop_assert!(out.bound.is_finite(), "the root is solved first, so the bound is finite");
        if let Some(f_seed) = seeded {
            let f = out.objective.expect("a seed with an integral plan gives an incumbent");
            prop_assert!(f <= f_seed + tol, "incumbent {} worse than its seed {}", f, f_seed);
        }
        if let (Some(f), Some(gap)) = (out.objective, out.gap) {
            let true_gap = (f - best) / f.abs().max(1.0);
            prop_assert!(gap + 1e-6 >= true_gap, "certified gap {} below the true gap {}", gap, true_gap);
        }
    }

    /// A polisher's dive is kept only when it improves the incumbent: one that
    /// proposes a worse restriction leaves the outcome as good as without it.
    #[test]
    fn polishing_never_makes_the_incumbent_worse(
        seed in proptest::collection::vec(0.0f64..1.0, 16),
        pick in proptest::collection::vec(0.0f64..1.0, 4),
        other in proptest::collection::vec(0.0f64..1.0, 4),
        n_sets in 1usize..4,
    ) {
        let p = random_problem(&seed, n_sets);
        let start = full_restriction(&p, &pick);
        let proposal = full_restriction(&p, &other);
        let s = BnbSettings { max_nodes: 0, root_dive: false, ..Default::default() };
        let mut be = ClarabelBackend::new(&p, ClarabelOptions::default()).unwrap();
        let plain = bnb::solve(&p, &mut be, &s, std::slice::from_ref(&start));
        let mut calls = 0;
        let mut polisher = |_: &[f64]| {
            calls += 1;
            (calls == 1).then(|| proposal.clone())
        };
        let polished = bnb::solve_with(&p, &mut be, &s, std::slice::from_ref(&start), Some(&mut polisher));
        if let Some(f) = plain.objective {
            let g = polished.objective.expect("the seed's incumbent stays");
            prop_assert!(g <= f + 1e-9 * f.abs().max(1.0), "polished {} worse than {}", g, f);
            if let Some(fp) = restricted_objective(&p, &proposal) {
                prop_assert!(g <= fp + 1e-6 * fp.abs().max(1.0), "polished {} worse than its proposal {}", g, fp);
            }
        }
    }
}
