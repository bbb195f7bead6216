//! `emergency`: a strategy allowed to brake beyond its service limit when that
//! limit can no longer keep d_min behind the predicted lead. Behind a lead that
//! brakes at 8 m/s² (harder than the 3 m/s² service limit), the follower and
//! dp-mpc lose the gap without it and keep d_min / 2 with it; a lead that only
//! cruises never engages it.

use ecoshift_models::scenario::{Scenario, Trajectory};
use ecoshift_models::strategy::Strategy;
use ecoshift_strategies::dp_mpc::{DpMpc, DpMpcSettings};
use ecoshift_strategies::emergency::{widen, EmergencyBraking};
use ecoshift_strategies::follower::{Follower, FollowerSettings};
use ecoshift_strategies::mpc::testbed::{closed_loop, LoopResult};
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::vehicle;

const D_MIN_M: f64 = 5.0;

/// Both at 20 m/s, the lead `gap0` ahead; from t = 3 s it brakes at `bl` to a stop.
fn braking_lead(bl: f64, gap0: f64) -> Scenario {
    let t: Vec<f64> = (0..=300).map(|k| k as f64 * 0.1).collect();
    let at = |t: f64| {
        if t < 3.0 {
            (20.0 * t, 20.0)
        } else {
            let s = (t - 3.0).min(20.0 / bl);
            (60.0 + 20.0 * s - 0.5 * bl * s * s, (20.0 - bl * s).max(0.0))
        }
    };
    let lead = Trajectory {
        pos: t.iter().map(|&t| 100.0 + at(t).0).collect(),
        speed: t.iter().map(|&t| at(t).1).collect(),
        t,
    };
    ecoshift_testkit::synthetic_scenario("stress/test-brake", lead, 20.0, gap0, 30.0)
}

fn follower() -> Box<dyn Strategy> {
    Box::new(Follower::new(
        FollowerSettings::default().on_paper_loop().unwrap(),
    ))
}

fn dp_mpc() -> Box<dyn Strategy> {
    Box::new(DpMpc::new(DpMpcSettings::default().on_paper_loop().unwrap()).unwrap())
}

fn run(s: Box<dyn Strategy>, eb: bool, sc: &Scenario) -> LoopResult {
    let veh = vehicle("single-speed");
    let mut s = if eb {
        Box::new(EmergencyBraking::new(s, D_MIN_M))
    } else {
        s
    };
    closed_loop(&veh, sc, s.as_mut(), 25.0, 5.0)
}

fn engaged(r: &LoopResult) -> usize {
    r.cycles
        .iter()
        .filter(|c| c.plan.stats.extra.contains_key("emergency_braking"))
        .count()
}

#[test]
fn widening_reaches_the_friction_brakes_and_keeps_the_rest() {
    let v = vehicle("single-speed");
    let w = widen(&v);
    let full = -v.config.brakes.friction_max_n / v.mass();
    assert!((w.config.limits.accel_min_m_s2 - full).abs() < 1e-12);
    assert!(full < v.config.limits.accel_min_m_s2);
    assert!(w.config.limits.jerk_min_m_s3 < v.config.limits.jerk_min_m_s3);
    assert_eq!(
        w.config.limits.accel_max_m_s2,
        v.config.limits.accel_max_m_s2
    );
    assert_eq!(w.name(), v.name());
}

#[test]
fn behind_a_lead_braking_beyond_the_service_limit_the_gap_is_kept_only_with_it() {
    let sc = braking_lead(8.0, 40.0);
    for (name, make) in [
        ("follower", follower as fn() -> Box<dyn Strategy>),
        ("dp-mpc", dp_mpc),
    ] {
        let plain = run(make(), false, &sc);
        let eb = run(make(), true, &sc);
        eprintln!(
            "{name}: min gap {:.2} m without, {:.2} m with ({} emergency cycles)",
            plain.min_gap_m,
            eb.min_gap_m,
            engaged(&eb)
        );
        assert!(
            plain.min_gap_m < D_MIN_M / 2.0,
            "{name}: {:.2}",
            plain.min_gap_m
        );
        assert!(eb.min_gap_m >= D_MIN_M / 2.0, "{name}: {:.2}", eb.min_gap_m);
        assert!(engaged(&eb) > 0);
    }
}

#[test]
fn a_lead_braking_within_the_service_limit_engages_it_only_at_the_crawl() {
    // 2 m/s² from 20 m/s with 40 m of gap: the service limit suffices while
    // the ego brakes; only the follower's own creep to a stop d_min behind the
    // stopped lead (it ends 0.4 m inside d_min) may engage it, and at walking
    // pace the widened limit changes nothing measurable.
    let sc = braking_lead(2.0, 40.0);
    let plain = run(follower(), false, &sc);
    let eb = run(follower(), true, &sc);
    for c in &eb.cycles {
        if c.plan.stats.extra.contains_key("emergency_braking") {
            assert!(
                c.ego.speed_m_s < 2.0,
                "engaged at {:.2} m/s",
                c.ego.speed_m_s
            );
        }
    }
    assert!((plain.energy_j - eb.energy_j).abs() <= 1e-3 * plain.energy_j.abs());
    assert!((plain.min_gap_m - eb.min_gap_m).abs() < 0.1);
}
