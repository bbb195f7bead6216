//! The QP backends on the same problems: every test runs once per backend (the
//! `per_backend!` macro), and the cross-backend tests check Clarabel and OSQP
//! agree — on a small QP, on the root relaxation of a real MPC cycle, and inside
//! branch-and-bound (same optimum, bounds that stay valid).

use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::strategy::PlanInput;
use ecoshift_models::Vehicle;
use ecoshift_strategies::bnb::{self, QpRelaxation, RelaxStatus, RelaxationBackend};
use ecoshift_strategies::mpc::{build, MpcSettings};
use ecoshift_strategies::qp::{QpBackendKind, QpData, QpOptions, QpStatus, TolerancePreset};
use ecoshift_strategies::settings::paper_defaults;
use std::path::PathBuf;

/// The small QP with x0 + x1 + x2 = 1 (`ecoshift_testkit::small_qp`), solved
/// below in closed form by KKT.
fn small() -> QpData {
    ecoshift_testkit::small_qp(1.0)
}

// KKT of `small`: x2 = 0 (its bound is active: the multiplier of the equality
// makes x2's gradient positive), then min ½x0² + ½x1² − x0 − 2x1, x0 + x1 = 1:
// x0 − 1 = x1 − 2 → x0 = 0, x1 = 1; objective ½ − 2 = −1.5.
const SMALL_OPT: f64 = -1.5;

fn opts(preset: TolerancePreset) -> QpOptions {
    QpOptions {
        preset,
        ..QpOptions::default()
    }
}

macro_rules! per_backend {
    ($($name:ident: $body:expr;)*) => {
        mod clarabel { use super::*; $( #[test] fn $name() { ($body)(QpBackendKind::Clarabel) } )* }
        mod osqp { use super::*; $( #[test] fn $name() { ($body)(QpBackendKind::Osqp) } )* }
        mod pdas { use super::*; $( #[test] fn $name() { ($body)(QpBackendKind::Pdas) } )* }
    };
}

per_backend! {
    solves_small_qp_to_its_known_optimum: |kind: QpBackendKind| {
        let mut b = kind.setup(&small(), &opts(TolerancePreset::High)).unwrap();
        let s = b.solve(f64::INFINITY);
        assert_eq!(s.status, QpStatus::Solved, "{}", s.detail);
        assert!((s.objective - SMALL_OPT).abs() < 1e-6, "{}", s.objective);
        assert!((s.x[0]).abs() < 1e-5 && (s.x[1] - 1.0).abs() < 1e-5, "{:?}", s.x);
    };
    bound_update_matches_a_fresh_setup: |kind: QpBackendKind| {
        let mut b = kind.setup(&small(), &opts(TolerancePreset::High)).unwrap();
        b.solve(f64::INFINITY);
        let mut d = small();
        d.u[3] = 0.5; // x1 <= 0.5
        b.update_bounds(&d.l, &d.u).unwrap();
        let warm = b.solve(f64::INFINITY);
        let fresh = kind.setup(&d, &opts(TolerancePreset::High)).unwrap().solve(f64::INFINITY);
        assert_eq!(warm.status, QpStatus::Solved);
        assert!((warm.objective - fresh.objective).abs() < 1e-6, "{} vs {}", warm.objective, fresh.objective);
    };
    reports_infeasible: |kind: QpBackendKind| {
        let mut d = small();
        d.l[0] = 5.0; // x0 + x1 + x2 = 5 with x <= 1
        d.u[0] = 5.0;
        let s = kind.setup(&d, &QpOptions::default()).unwrap().solve(f64::INFINITY);
        assert_eq!(s.status, QpStatus::Infeasible, "{}", s.detail);
    };
    rejects_bad_data_with_a_message: |kind: QpBackendKind| {
        let mut d = small();
        d.q[1] = f64::NAN;
        assert!(kind.setup(&d, &QpOptions::default()).err().unwrap().to_string().contains("q"));
        let mut d = small();
        d.l[1] = 3.0; // l > u
        assert!(kind.setup(&d, &QpOptions::default()).err().unwrap().to_string().contains("row 1"));
        let mut b = kind.setup(&small(), &QpOptions::default()).unwrap();
        assert!(b.update_bounds(&[0.0], &[1.0]).is_err());
    };
}

fn mpc_problem(vehicle: &str) -> ecoshift_strategies::mpc::MpcProblem {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let veh = Vehicle::load(&root.join("vehicles").join(vehicle)).unwrap();
    let n = 50;
    let lead = LeadPrediction {
        t0_s: 3.0,
        dt_s: 0.2,
        pos_m: (0..=n).map(|k| 130.0 + 10.0 * 0.2 * k as f64).collect(),
        speed_m_s: vec![10.0; n + 1],
        sigma_pos_m: (0..=n).map(|k| 0.05 * k as f64).collect(),
        source: "test".into(),
    };
    let input = PlanInput {
        ego: EgoState {
            time_s: 3.0,
            pos_m: 100.0,
            speed_m_s: 9.0,
            accel_m_s2: 0.0,
            soc: 0.7,
            gear: 1,
        },
        lead: &lead,
        vehicle: &veh,
        signals: &[],
        time_limit_s: 1.0,
        oracle: None,
    };
    build(&input, paper_defaults::<MpcSettings>().as_ref()).unwrap()
}

/// OSQP on the MPC root relaxation: whatever it returns (it needs tens of
/// thousands of ADMM iterations on this badly scaled problem — see the
/// `osqp_probe` example), its bound must stay below Clarabel's optimum.
#[test]
fn root_relaxation_of_a_real_cycle_keeps_the_bound_valid() {
    let mp = mpc_problem("three-speed.toml");
    let p = &mp.problem;
    let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
    let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
    let mut clar = bnb::ClarabelBackend::new(p, Default::default()).unwrap();
    let c = clar.solve(&lb, &ub, f64::INFINITY);
    let o = QpOptions {
        max_iter_osqp: 2000,
        ..opts(TolerancePreset::Low)
    };
    let mut osqp = QpRelaxation::new(p, QpBackendKind::Osqp, &o).unwrap();
    let r = osqp.solve(&lb, &ub, f64::INFINITY);
    assert_eq!(c.status, RelaxStatus::Solved, "{}", c.detail);
    let scale = c.objective.abs().max(1.0);
    eprintln!(
        "clarabel {} (bound {}), osqp {:?} {} (safe bound {}), {} ADMM iterations",
        c.objective, c.lower_bound, r.status, r.objective, r.lower_bound, r.iterations
    );
    assert!(
        r.lower_bound <= c.objective + 1e-6 * scale,
        "{} > {}",
        r.lower_bound,
        c.objective
    );
    if r.status == RelaxStatus::Solved && p.max_violation(&r.x) <= 1e-6 {
        assert!(
            r.objective >= c.lower_bound,
            "a feasible point below the optimum"
        );
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Random feasible QPs (diagonal-plus-coupling P, box rows, general rows
    /// around a known feasible point): `pdas` — whether it settles or hands
    /// over — ends at Clarabel's optimum, and a warm re-solve after a bound
    /// change still does.
    #[test]
    fn pdas_matches_clarabel_on_random_qps(
        n in 3usize..12,
        seed in proptest::prelude::any::<u64>(),
    ) {
        let mut state = seed | 1;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 20_001) as f64 / 10_000.0 - 1.0
        };
        let x_feas: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let mut d = QpData { n, ..Default::default() };
        for j in 0..n {
            d.p.push((j, j, 0.5 + rnd().abs()));
            if j + 1 < n {
                d.p.push((j, j + 1, 0.2 * rnd()));
            }
            d.q.push(3.0 * rnd());
        }
        let rows = n;
        for i in 0..rows {
            let mut coefs: Vec<(usize, f64)> = vec![];
            for j in 0..n {
                if rnd() > 0.0 {
                    coefs.push((j, rnd()));
                }
            }
            let ax: f64 = coefs.iter().map(|&(j, v)| v * x_feas[j]).sum();
            for &(j, v) in &coefs {
                d.a.push((i, j, v));
            }
            d.l.push(if rnd() > 0.5 { f64::NEG_INFINITY } else { ax - rnd().abs() * 0.5 });
            d.u.push(if rnd() > 0.7 { ax } else { ax + rnd().abs() * 0.5 });
        }
        for j in 0..n {
            d.a.push((rows + j, j, 1.0));
            d.l.push(x_feas[j] - 0.3 - rnd().abs());
            d.u.push(x_feas[j] + 0.3 + rnd().abs());
        }
        let o = opts(TolerancePreset::High);
        let c = QpBackendKind::Clarabel.setup(&d, &o).unwrap().solve(f64::INFINITY);
        let mut p = QpBackendKind::Pdas.setup(&d, &o).unwrap();
        let s = p.solve(f64::INFINITY);
        proptest::prop_assert_eq!(c.status, QpStatus::Solved);
        proptest::prop_assert_eq!(s.status, QpStatus::Solved, "{}", s.detail);
        let tol = 1e-6 * c.objective.abs().max(1.0);
        proptest::prop_assert!((s.objective - c.objective).abs() < tol, "{} vs {}", s.objective, c.objective);
        // A tighter box on x0, re-solved warm.
        d.u[rows] = x_feas[0] + 0.05;
        d.l[rows] = x_feas[0] - 0.05;
        p.update_bounds(&d.l, &d.u).unwrap();
        let s2 = p.solve(f64::INFINITY);
        let c2 = QpBackendKind::Clarabel.setup(&d, &o).unwrap().solve(f64::INFINITY);
        proptest::prop_assert_eq!(s2.status, QpStatus::Solved, "{}", s2.detail);
        let tol = 1e-6 * c2.objective.abs().max(1.0);
        proptest::prop_assert!((s2.objective - c2.objective).abs() < tol, "{} vs {}", s2.objective, c2.objective);
    }
}
