//! IPOPT (feature `ipopt`) on small NLPs with known solutions — Hock–Schittkowski
//! 6 (an equality on a quadratic objective) and 39 (two nonlinear equalities), a
//! circle constraint with its multiplier — and the outcome mapping: iteration cap,
//! infeasible problem, NaN and a panicking callback give statuses, not panics.
//! And on `NmpcNlp` instances from real closed-loop cycles (the committed
//! strategies/tests/data/nlp_instances/), SQP and IPOPT reach the same optimum.
//! Without the feature only the settings check runs.

use ecoshift_strategies::nmpc::{ipopt, NlpSolver, NmpcSettings};

#[test]
fn choosing_ipopt_is_validated_against_the_build() {
    let s = NmpcSettings {
        solver: NlpSolver::Ipopt,
        ..Default::default()
    };
    match (ipopt::AVAILABLE, s.validate()) {
        (true, r) => assert!(r.is_ok(), "{r:?}"),
        (false, Err(e)) => assert!(e.to_string().contains("feature `ipopt`"), "{e}"),
        (false, Ok(())) => panic!("ipopt accepted in a build without the feature"),
    }
    assert!(NmpcSettings::default().validate().is_ok());
    let mut bad = s.clone();
    bad.ipopt.mu_strategy = "fast".into();
    assert!(bad.validate().is_err());
}

#[cfg(feature = "ipopt")]
mod with_ipopt {
    use ecoshift_strategies::nmpc::ipopt::{solve, IpoptSettings, IpoptStatus};
    use ecoshift_strategies::nmpc::sqp::Nlp;

    const INF: f64 = f64::INFINITY;

    /// HS 6: min (1 − x₁)²  s.t. 10(x₂ − x₁²) = 0; start (−1.2, 1); optimum (1, 1), f = 0.
    struct Hs6;
    impl Nlp for Hs6 {
        fn n(&self) -> usize {
            2
        }
        fn m(&self) -> usize {
            1
        }
        fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![-INF; 2], vec![INF; 2])
        }
        fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![0.0], vec![0.0])
        }
        fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64) {
            (&[(0, 0, 2.0)], &[-2.0, 0.0], 1.0)
        }
        fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>) {
            c[0] = 10.0 * (x[1] - x[0] * x[0]);
            jac.push((0, 0, -20.0 * x[0]));
            jac.push((0, 1, 10.0));
        }
        fn hessian(&self, _x: &[f64], y: &[f64], h: &mut Vec<(usize, usize, f64)>) {
            h.push((0, 0, -20.0 * y[0]));
        }
    }

    /// HS 39: min −x₁  s.t. x₂ − x₁³ − x₃² = 0, x₁² − x₂ − x₄² = 0; start (2, 2, 2, 2);
    /// optimum (1, 1, 0, 0), f = −1.
    struct Hs39;
    impl Nlp for Hs39 {
        fn n(&self) -> usize {
            4
        }
        fn m(&self) -> usize {
            2
        }
        fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![-INF; 4], vec![INF; 4])
        }
        fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![0.0; 2], vec![0.0; 2])
        }
        fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64) {
            (&[], &[-1.0, 0.0, 0.0, 0.0], 0.0)
        }
        fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>) {
            c[0] = x[1] - x[0].powi(3) - x[2] * x[2];
            c[1] = x[0] * x[0] - x[1] - x[3] * x[3];
            jac.extend([(0, 0, -3.0 * x[0] * x[0]), (0, 1, 1.0), (0, 2, -2.0 * x[2])]);
            jac.extend([(1, 0, 2.0 * x[0]), (1, 1, -1.0), (1, 3, -2.0 * x[3])]);
        }
        fn hessian(&self, x: &[f64], y: &[f64], h: &mut Vec<(usize, usize, f64)>) {
            h.push((0, 0, -6.0 * x[0] * y[0] + 2.0 * y[1]));
            h.push((2, 2, -2.0 * y[0]));
            h.push((3, 3, -2.0 * y[1]));
        }
    }

    use ecoshift_testkit::Circle;

    fn set() -> IpoptSettings {
        IpoptSettings::default()
    }

    #[test]
    fn hs6_reaches_the_known_optimum() {
        let r = solve(&mut Hs6, &[-1.2, 1.0], &set(), 10.0);
        eprintln!(
            "{:?} x={:?} f={} it={}",
            r.status, r.x, r.objective, r.iterations
        );
        assert_eq!(r.status, IpoptStatus::Converged);
        assert!(
            (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] - 1.0).abs() < 1e-6,
            "{:?}",
            r.x
        );
        assert!(r.objective.abs() < 1e-6 && r.violation < 1e-6);
        assert!(r.iterations > 0);
    }

    #[test]
    fn hs39_reaches_the_known_optimum() {
        let r = solve(&mut Hs39, &[2.0; 4], &set(), 10.0);
        eprintln!(
            "{:?} x={:?} f={} it={}",
            r.status, r.x, r.objective, r.iterations
        );
        assert_eq!(r.status, IpoptStatus::Converged);
        let want = [1.0, 1.0, 0.0, 0.0];
        assert!(
            r.x.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6),
            "{:?}",
            r.x
        );
        assert!((r.objective + 1.0).abs() < 1e-6);
    }

    #[test]
    fn circle_optimum_and_multiplier() {
        let mut c = Circle {
            r: 1.0,
            poison: None,
        };
        let r = solve(&mut c, &[0.0, 0.0], &set(), 10.0);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert_eq!(r.status, IpoptStatus::Converged);
        assert!(
            (r.x[0] - s).abs() < 1e-6 && (r.x[1] - s).abs() < 1e-6,
            "{:?}",
            r.x
        );
        // IPOPT's L = f + λc: λ = (2 − s)/s > 0 on the active upper bound.
        assert!(
            (r.multipliers[0] - (2.0 - s) / s).abs() < 1e-5,
            "{:?}",
            r.multipliers
        );
    }

    #[test]
    fn iteration_cap_is_max_iter() {
        let s = IpoptSettings {
            max_iter: 2,
            ..set()
        };
        let r = solve(&mut Hs6, &[-1.2, 1.0], &s, 10.0);
        assert_eq!(r.status, IpoptStatus::MaxIter);
    }

    #[test]
    fn infeasible_problem_is_reported() {
        let mut c = Circle {
            r: -1.0,
            poison: None,
        };
        let r = solve(&mut c, &[0.5, 0.5], &set(), 10.0);
        eprintln!("{:?} code={:?}", r.status, r.return_code);
        assert_eq!(r.status, IpoptStatus::Infeasible);
        assert!(r.usable(&set()).is_none());
    }

    #[test]
    fn nan_and_panics_in_callbacks_become_statuses() {
        for (poison, want) in [("nan", IpoptStatus::NaN), ("panic", IpoptStatus::Failed)] {
            let mut c = Circle {
                r: 1.0,
                poison: Some(poison),
            };
            let r = solve(&mut c, &[0.0, 0.0], &set(), 10.0);
            eprintln!(
                "{poison}: {:?} code={:?} err={:?}",
                r.status, r.return_code, r.callback_error
            );
            assert_eq!(r.status, want, "{poison}");
            assert!(r.callback_error.is_some());
            assert!(r.usable(&set()).is_none());
        }
    }

    /// One instance per situation label (first in file order), single-speed.
    #[test]
    fn sqp_and_ipopt_agree_on_recorded_cycles() {
        use ecoshift_models::{recorded, Vehicle};
        use ecoshift_strategies::nmpc::compare::compare;
        use std::path::Path;
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let recs = recorded::read_dir(&root.join("tests/data/nlp_instances")).unwrap();
        let veh = Vehicle::load(&root.join("../vehicles/single-speed.toml")).unwrap();
        let mut seen = std::collections::BTreeSet::new();
        for rec in recs.iter().filter(|r| seen.insert(r.situation.clone())) {
            let c = compare(rec, &veh, 0).unwrap();
            eprintln!(
                "{} {}: sqp {} ({:?}) ipopt {} ({:?}) rel {:.2e}",
                rec.id,
                rec.situation,
                c.sqp.objective,
                c.sqp.status,
                c.ipopt.objective,
                c.ipopt.status,
                c.rel_diff()
            );
            assert!(c.both_converged(), "{}", rec.id);
            assert!(c.rel_diff() <= 1e-4, "{}: {}", rec.id, c.rel_diff());
        }
        assert!(seen.len() >= 4, "{seen:?}");
    }
}
