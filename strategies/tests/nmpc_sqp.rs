//! The SQP method on small NLPs with known solutions: a convex objective on a
//! nonlinear (circle) constraint, and a linear objective on the bilinear
//! constraint x·y ≥ 1 (the structure of P_m = v F_r). Also the iteration cap.

use ecoshift_strategies::nmpc::sqp::{solve, Nlp, SqpSettings, SqpStatus};
use ecoshift_strategies::qp::QpBackendKind;
use ecoshift_testkit::Circle;

/// min x + y  s.t. x·y ≥ 1, 0.1 ≤ x, y ≤ 10: optimum (1, 1), objective 2.
struct Bilinear;
impl Nlp for Bilinear {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        1
    }
    fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.1; 2], vec![10.0; 2])
    }
    fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![1.0], vec![f64::INFINITY])
    }
    fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64) {
        (&[], &[1.0, 1.0], 0.0)
    }
    fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>) {
        c[0] = x[0] * x[1];
        jac.push((0, 0, x[1]));
        jac.push((0, 1, x[0]));
    }
    fn hessian(&self, _x: &[f64], y: &[f64], h: &mut Vec<(usize, usize, f64)>) {
        h.push((0, 1, y[0]));
    }
}

#[test]
fn circle_converges_to_the_known_optimum() {
    circle_with(QpBackendKind::Clarabel);
}

/// The same SQP with OSQP solving its step QPs (a looser preset: ADMM).
#[test]
fn circle_converges_with_osqp_steps() {
    circle_with(QpBackendKind::Osqp);
}

fn circle_with(kind: QpBackendKind) {
    let settings = SqpSettings {
        qp_backend: kind,
        ..SqpSettings::default()
    };
    let r = solve(&mut Circle::unit(), &[0.0, 0.0], &settings);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    eprintln!(
        "{:?} x={:?} iters={} kkt={}",
        r.status, r.x, r.iterations, r.kkt_residual
    );
    assert_eq!(r.status, SqpStatus::Converged);
    assert!(
        (r.x[0] - s).abs() < 1e-5 && (r.x[1] - s).abs() < 1e-5,
        "{:?}",
        r.x
    );
    assert!((r.objective - 2.0 * (2.0 - s).powi(2)).abs() < 1e-5);
    // The multiplier of x² + y² ≤ 1 is (2 − s)/s (stationarity), sign: y ≤ 0 for an upper row.
    assert!(
        (r.multipliers[0] + (2.0 - s) / s).abs() < 1e-3,
        "{:?}",
        r.multipliers
    );
}

#[test]
fn bilinear_converges_from_an_infeasible_start() {
    let r = solve(&mut Bilinear, &[3.0, 0.2], &SqpSettings::default());
    eprintln!("{:?} x={:?} iters={}", r.status, r.x, r.iterations);
    assert_eq!(r.status, SqpStatus::Converged);
    assert!(
        (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4,
        "{:?}",
        r.x
    );
    assert!((r.objective - 2.0).abs() < 1e-4);
}

#[test]
fn iteration_cap_reports_max_iter() {
    let s = SqpSettings {
        max_iter: 1,
        ..Default::default()
    };
    let r = solve(&mut Bilinear, &[3.0, 0.2], &s);
    assert_eq!(r.status, SqpStatus::MaxIter);
    assert_eq!(r.iterations, 1);
}

/// An NLP whose evaluation turns NaN (a backend or model fault) stops the SQP
/// with `QpFailed`, never a panic or a NaN iterate.
#[test]
fn nan_from_the_model_is_a_status() {
    struct NanAfterStart;
    impl Nlp for NanAfterStart {
        fn n(&self) -> usize {
            1
        }
        fn m(&self) -> usize {
            1
        }
        fn var_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![-1.0], vec![1.0])
        }
        fn con_bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![f64::NEG_INFINITY], vec![0.5])
        }
        fn objective(&self) -> (&[(usize, usize, f64)], &[f64], f64) {
            (&[(0, 0, 2.0)], &[-1.0], 0.0)
        }
        fn eval(&self, x: &[f64], c: &mut [f64], jac: &mut Vec<(usize, usize, f64)>) {
            c[0] = if x[0] != 0.0 { f64::NAN } else { 0.0 };
            jac.push((0, 0, 1.0));
        }
        fn hessian(&self, _x: &[f64], _y: &[f64], _h: &mut Vec<(usize, usize, f64)>) {}
    }
    let r = solve(&mut NanAfterStart, &[0.0], &SqpSettings::default());
    assert_eq!(r.status, SqpStatus::QpFailed);
    assert!(r.x.iter().all(|v| v.is_finite()));
}
