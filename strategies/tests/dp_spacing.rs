//! The DP trajectory never violates the hard lower spacing bound
//! d_min + h_min v, neither in its own plant-exact stages nor when the plan is
//! replayed through the plant at 0.1 s; a start inside the bound is recovered.

mod dp_support;

use dp_support::{closed_loop, scenario, vehicle};
use ecoshift_models::strategy::SolveStatus;
use ecoshift_strategies::dp::{Dp, DpSettings};
use ecoshift_strategies::settings::StrategySettings;

/// Accelerate, cruise, brake hard to a stop, wait, go again.
fn stop_and_go(t: f64) -> f64 {
    match t {
        t if t < 10.0 => 1.5 * t,
        t if t < 30.0 => 15.0,
        t if t < 36.0 => 15.0 - 2.5 * (t - 30.0),
        t if t < 50.0 => 0.0,
        t if t < 60.0 => 1.2 * (t - 50.0),
        _ => 12.0,
    }
}

#[test]
fn replay_never_violates_the_lower_spacing_bound() {
    for name in ["three-speed", "single-speed"] {
        let veh = vehicle(name);
        let sc = scenario(80.0, stop_and_go, 0.0, 8.0);
        let mut dp = Dp::new(DpSettings::coarse().on_paper_loop().unwrap());
        let r = closed_loop(&sc, &veh, &mut dp, 0, 5.0, 1.5);
        let sol = dp.solution().unwrap();
        println!(
            "{name}: {:.1} Wh over {:.0} m, min excess gap {:.3} m, {} shifts",
            r.energy_j / 3600.0,
            r.distance_m,
            r.min_excess_gap_m,
            r.shifts
        );
        assert!(r.statuses.iter().all(|s| *s == SolveStatus::Optimal));
        assert!(
            r.min_excess_gap_m >= -1e-9,
            "replay violated: {}",
            r.min_excess_gap_m
        );
        assert!(sol
            .trajectory
            .iter()
            .all(|s| s.feasible && s.min_margin_m >= 0.0));
        for s in &sol.trajectory {
            assert!(s.gap_m >= 5.0 + 1.5 * s.speed_m_s - 1e-9, "{s:?}");
        }
        // It does move: the ego ends within the band behind the lead.
        assert!(r.distance_m > 600.0, "{}", r.distance_m);
    }
}

#[test]
fn a_start_inside_the_bound_is_recovered_at_the_recovery_rate() {
    let veh = vehicle("three-speed");
    // 12 m/s with a 20 m gap: 3 m inside d_min + h_min v = 23 m.
    let sc = scenario(40.0, |_| 12.0, 12.0, 20.0);
    let settings = DpSettings::coarse();
    let rate = settings.recovery_rate_m_s;
    let mut dp = Dp::new(settings.on_paper_loop().unwrap());
    let r = closed_loop(&sc, &veh, &mut dp, 1, 5.0, 1.5);
    assert!(r.statuses.iter().all(|s| *s == SolveStatus::Optimal));
    let sol = dp.solution().unwrap();
    for s in &sol.trajectory {
        // The relaxed floor: the start deficit, tightened at the recovery rate.
        let floor = (-3.0 + rate * s.time_s).min(0.0);
        let excess = s.gap_m - 5.0 - 1.5 * s.speed_m_s;
        assert!(excess >= floor - 1e-6, "{s:?}");
    }
    // Back inside the band once the floor has recovered (3 s at 1 m/s).
    assert!(sol
        .trajectory
        .iter()
        .filter(|s| s.time_s >= 4.0)
        .all(|s| s.gap_m >= 5.0 + 1.5 * s.speed_m_s - 1e-9));
}
