//! `enum` against the `miqp` solve on the same instances: on the single-speed
//! vehicle the family is one schedule, so the objectives must agree; on the
//! three-speed vehicle the family is a subset of all schedules, so `enum` can
//! never beat the exact MIQP (and constant-gear-only `enum` can never beat the
//! full family). Plus a short closed loop and bad input.

use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::strategy::{PlanInput, SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::enumerate::{schedules, Enum, EnumSettings};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_strategies::settings::StrategySettings;
use std::path::Path;

fn vehicle(name: &str) -> Vehicle {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    Vehicle::load(&root.join(format!("vehicles/{name}.toml"))).unwrap()
}

fn lead(gap: f64, v: f64) -> LeadPrediction {
    LeadPrediction {
        t0_s: 0.0,
        dt_s: 0.2,
        pos_m: (0..=50).map(|k| gap + v * 0.2 * k as f64).collect(),
        speed_m_s: vec![v; 51],
        sigma_pos_m: (0..=50).map(|k| 0.05 * k as f64).collect(),
        source: "test".into(),
    }
}

fn input<'a>(veh: &'a Vehicle, lead: &'a LeadPrediction, v0: f64) -> PlanInput<'a> {
    ecoshift_testkit::start_input(veh, lead, v0, 30.0)
}

fn solve(s: &mut dyn Strategy, i: &PlanInput<'_>) -> (SolveStatus, f64) {
    s.prepare(i);
    let p = s.plan(i);
    eprintln!(
        "{:?} obj={:?} extra={:?}",
        p.status, p.stats.objective, p.stats.extra
    );
    (p.status, p.stats.objective.unwrap_or(f64::NAN))
}

#[test]
fn single_gear_enum_equals_the_miqp() {
    let veh = vehicle("single-speed");
    for (gap, v, v0) in [(25.0, 12.0, 10.0), (15.0, 6.0, 9.0), (35.0, 15.0, 14.0)] {
        let l = lead(gap, v);
        let i = input(&veh, &l, v0);
        let (se, oe) = solve(
            &mut Enum::new(EnumSettings::default().on_paper_loop().unwrap()),
            &i,
        );
        let (sm, om) = solve(
            &mut Miqp::new(MpcSettings::default().on_paper_loop().unwrap()),
            &i,
        );
        assert!(se.is_success() && sm.is_success(), "{se:?} {sm:?}");
        let tol = 2e-4 * om.abs().max(1.0);
        assert!((oe - om).abs() <= tol, "enum {oe} vs miqp {om}");
    }
}

#[test]
fn three_speed_enum_is_bounded_by_the_miqp() {
    // A 4 s horizon keeps every branch-and-bound small in a debug build.
    let veh = vehicle("three-speed");
    let l = lead(25.0, 12.0);
    let i = input(&veh, &l, 10.0);
    let mpc = MpcSettings {
        horizon_s: Some(4.0),
        ..Default::default()
    };
    let mut miqp = Miqp::new(mpc.clone().on_paper_loop().unwrap());
    miqp.prepare(&i);
    let pm = miqp.plan(&i);
    let (sm, om, bound) = (
        pm.status,
        pm.stats.objective.unwrap(),
        pm.stats.extra["bound"],
    );
    eprintln!("miqp {sm:?} {om} bound {bound}");
    let es = |shift_steps: Vec<usize>, threads: usize| EnumSettings {
        mpc: mpc.clone(),
        shift_steps: Some(shift_steps),
        threads,
        ..Default::default()
    };
    let (se, oe) = solve(
        &mut Enum::new(es(vec![0, 3, 6, 10, 15], 1).on_paper_loop().unwrap()),
        &i,
    );
    let (sc, oc) = solve(&mut Enum::new(es(vec![], 1).on_paper_loop().unwrap()), &i);
    let (sp, op) = solve(
        &mut Enum::new(es(vec![0, 3, 6, 10, 15], 2).on_paper_loop().unwrap()),
        &i,
    );
    assert!(se.is_success() && sc.is_success() && sp.is_success());
    let tol = 2e-4 * om.abs().max(1.0);
    // The MIQP's proven bound is below every schedule's optimum.
    assert!(oe >= bound - tol, "enum {oe} below the miqp bound {bound}");
    if sm == SolveStatus::Optimal || sm == SolveStatus::GapReached {
        assert!(oe >= om - tol, "enum {oe} below the exact miqp {om}");
    }
    assert!(
        oc >= oe - tol,
        "constant-only {oc} below the full family {oe}"
    );
    assert!((op - oe).abs() <= tol, "parallel {op} vs sequential {oe}");
}

#[test]
fn schedule_family() {
    let s = schedules(50, 3, 1, &[0, 10, 60]);
    // 3 constant + up/down at k = 10 (k = 0 duplicates the constant gears, 60 >= N).
    assert_eq!(s.len(), 5);
    assert!(s.contains(&[vec![1; 10], vec![2; 40]].concat()));
    assert_eq!(schedules(50, 1, 0, &[5, 10]).len(), 1);
}

#[test]
fn nan_prediction_gives_a_status() {
    let veh = vehicle("three-speed");
    let mut l = lead(25.0, 12.0);
    l.speed_m_s[3] = f64::NAN;
    let i = input(&veh, &l, 10.0);
    let mut e = Enum::default();
    e.prepare(&i);
    let p = e.plan(&i);
    assert_eq!(p.status, SolveStatus::Fallback);
    assert_eq!(p.accel_m_s2.len(), 50);
}
