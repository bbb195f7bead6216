//! `nmpc` and `relaxed-nmpc` in short closed loops (the mpc testbed: plant at
//! 0.1 s, plan every 1 s) behind a constant-speed lead: no collision, every cycle
//! planned by the solver (no fallback), and bad input (a NaN prediction) gives a
//! status, not a panic. Per-cycle times and iterations are printed (measurement
//! only; speed is checked by benchmarks, not here).

use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::scenario::{Scenario, Trajectory};
use ecoshift_models::strategy::{PlanInput, SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::mpc::testbed::closed_loop;
use ecoshift_strategies::nmpc::{Nmpc, NmpcSettings, RelaxedNmpc, RelaxedNmpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::collections::BTreeMap;

use ecoshift_testkit::vehicle;

/// Lead at constant `v_lead` from position 100, the ego `gap0` behind at `v0`.
fn constant_lead(duration_s: f64, v_lead: f64, v0: f64, gap0: f64) -> Scenario {
    let n = (duration_s / 0.1).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * 0.1).collect();
    let lead = Trajectory {
        pos: t.iter().map(|&t| 100.0 + v_lead * t).collect(),
        speed: vec![v_lead; n + 1],
        t,
    };
    ecoshift_testkit::synthetic_scenario("test/constant", lead, v0, gap0, duration_s)
}

fn report(
    name: &str,
    r: &ecoshift_strategies::mpc::testbed::LoopResult,
) -> BTreeMap<&'static str, usize> {
    let mut counts = BTreeMap::new();
    for c in &r.cycles {
        *counts.entry(c.plan.status.as_str()).or_insert(0) += 1;
        eprintln!(
            "{name} t={:5.1} v={:5.2} a0={:6.3} g={} status={:?} iters={} obj={:?} kkt={:?}",
            c.ego.time_s,
            c.ego.speed_m_s,
            c.plan.accel_m_s2[0],
            c.plan.gear[0],
            c.plan.status,
            c.plan.stats.iterations,
            c.plan.stats.objective,
            c.plan.stats.extra.get("sqp_kkt_residual"),
        );
    }
    eprintln!(
        "{name}: min gap {:.2} m, distance {:.1} m, energy {:.0} J, {counts:?}",
        r.min_gap_m, r.distance_m, r.energy_j
    );
    counts
}

#[test]
fn nmpc_follows_a_constant_speed_lead_without_collision() {
    for vname in ["single-speed", "three-speed"] {
        let veh = vehicle(vname);
        let sc = constant_lead(40.0, 12.0, 8.0, 20.0);
        let mut s = Nmpc::new(NmpcSettings::default().on_paper_loop().unwrap());
        let r = closed_loop(&veh, &sc, &mut s, 25.0, 5.0);
        let counts = report(vname, &r);
        assert!(
            r.min_gap_m > 0.0,
            "{vname}: collision, min gap {}",
            r.min_gap_m
        );
        assert!(r.distance_m > 150.0, "{vname}: only {} m", r.distance_m);
        assert!(
            r.cycles
                .iter()
                .all(|c| !c.plan.stats.extra.contains_key("fallback")),
            "{vname}: a cycle fell back: {counts:?}"
        );
        assert!(
            counts.get("optimal").copied().unwrap_or(0) * 2 > r.cycles.len(),
            "{vname}: {counts:?}"
        );
    }
}

#[test]
fn relaxed_nmpc_follows_without_collision() {
    let veh = vehicle("three-speed");
    let sc = constant_lead(30.0, 12.0, 8.0, 20.0);
    let mut s = RelaxedNmpc::new(RelaxedNmpcSettings::default().on_paper_loop().unwrap());
    let r = closed_loop(&veh, &sc, &mut s, 15.0, 5.0);
    let counts = report("relaxed", &r);
    assert!(r.min_gap_m > 0.0, "collision, min gap {}", r.min_gap_m);
    assert!(
        r.cycles
            .iter()
            .all(|c| !c.plan.stats.extra.contains_key("fallback")),
        "{counts:?}"
    );
}

#[test]
fn nan_prediction_gives_a_status_not_a_panic() {
    let veh = vehicle("single-speed");
    let mut lead = LeadPrediction {
        t0_s: 0.0,
        dt_s: 0.2,
        pos_m: (0..=50).map(|k| 30.0 + 2.0 * k as f64).collect(),
        speed_m_s: vec![10.0; 51],
        sigma_pos_m: vec![0.0; 51],
        source: "test".into(),
    };
    lead.pos_m[7] = f64::NAN;
    let input = start_input(&lead, &veh);
    let mut a: Box<dyn Strategy> = Box::new(Nmpc::default());
    let mut b: Box<dyn Strategy> = Box::new(RelaxedNmpc::new(
        ecoshift_strategies::settings::paper_defaults(),
    ));
    for s in [&mut a, &mut b] {
        s.prepare(&input);
        let p = s.plan(&input);
        assert_eq!(p.status, SolveStatus::Fallback);
        assert_eq!(p.stats.extra.get("bad_input"), Some(&1.0));
        assert_eq!(p.accel_m_s2.len(), 50);
        assert!(p.accel_m_s2.iter().all(|a| a.is_finite()));
    }
}

/// An SQP that may not converge (one iteration allowed) reports `NotConverged`
/// and still hands the loop a finite plan; the loop goes on without collision.
#[test]
fn non_convergence_is_a_status_and_the_loop_goes_on() {
    let veh = vehicle("single-speed");
    let sc = constant_lead(8.0, 10.0, 12.0, 25.0);
    let mut s = NmpcSettings::default();
    s.sqp.max_iter = 1;
    let mut nmpc = Nmpc::new(s.on_paper_loop().unwrap());
    let r = closed_loop(&veh, &sc, &mut nmpc, 8.0, 1.0);
    let counts = report("nmpc max_iter=1", &r);
    assert!(counts.contains_key("not-converged"), "{counts:?}");
    assert!(r.min_gap_m > 0.0, "collision: {}", r.min_gap_m);
    for c in &r.cycles {
        assert!(c.plan.accel_m_s2.iter().all(|a| a.is_finite()));
    }
}

/// A lead stopped 2 m ahead of an ego at 10 m/s: no plan keeps the spacing. The
/// soft spacing rows make it a slack-priced optimum (or a stated failure), never
/// a panic or a non-finite plan.
#[test]
fn infeasible_start_is_a_status() {
    let veh = vehicle("single-speed");
    let lead = LeadPrediction::held(0.0, 0.2, 51, 2.0, 0.0, "test");
    let input = start_input(&lead, &veh);
    let mut a: Box<dyn Strategy> = Box::new(Nmpc::default());
    let mut b: Box<dyn Strategy> = Box::new(RelaxedNmpc::new(
        RelaxedNmpcSettings::default().on_paper_loop().unwrap(),
    ));
    for s in [&mut a, &mut b] {
        s.prepare(&input);
        let p = s.plan(&input);
        assert_eq!(p.accel_m_s2.len(), 50);
        assert!(p.accel_m_s2.iter().all(|a| a.is_finite()));
        if p.status.is_success() {
            // The plan brakes (from the first step, within the jerk limit) and
            // pays for the violated spacing in slack.
            assert!(p.stats.slack_active_steps.unwrap_or(0) > 0, "{:?}", p.stats);
            let hardest = p.accel_m_s2.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                p.accel_m_s2[0] < 0.0 && hardest < -2.0,
                "{:?}",
                p.accel_m_s2
            );
        }
    }
}

/// The plan input at t = 0 with the ego at 0 m, 10 m/s, no signals, 1 s budget.
fn start_input<'a>(lead: &'a LeadPrediction, veh: &'a Vehicle) -> PlanInput<'a> {
    ecoshift_testkit::start_input(veh, lead, 10.0, 1.0)
}

/// The battery energy of the steps from `from_s` on [J].
fn energy_from_j(r: &ecoshift_strategies::mpc::testbed::LoopResult, from_s: f64) -> f64 {
    r.steps
        .iter()
        .filter(|s| s.time_s >= from_s)
        .map(|s| s.energy_j)
        .sum()
}

#[test]
fn with_the_braking_rows_nmpc_cruises_behind_a_steady_lead_without_a_per_second_dither() {
    // The rows hold over the executed second only. If the plan's spacing
    // targets ask for less than the rows, or its last seconds may regenerate
    // kinetic energy for free, every cycle plans to close in after its first
    // second and the rows brake it back inside it: a 1 s limit cycle of ±0.5
    // m/s² at 22 m/s (th55-like). Targets no closer than the rows and the
    // terminal kinetic value remove it (289 kJ against the paper MPC's 284 kJ;
    // without either fix 326-330 kJ).
    let veh = vehicle("three-speed");
    let sc = constant_lead(60.0, 22.0, 22.0, 78.0);
    let mut settings = NmpcSettings::default();
    settings.mpc.lead_brake_m_s2 = Some(4.5);
    settings.mpc.terminal_kinetic_value = true;
    let mut s = Nmpc::new(settings.on_paper_loop().unwrap());
    let r = closed_loop(&veh, &sc, &mut s, 40.0, 5.0);
    report("brake-safe cruise", &r);
    let charging = r
        .steps
        .iter()
        .filter(|s| s.time_s >= 15.0 && s.battery_power_w < 0.0)
        .count();
    let energy_j = energy_from_j(&r, 15.0);
    let mut paper = Nmpc::new(NmpcSettings::default().on_paper_loop().unwrap());
    let paper_j = energy_from_j(&closed_loop(&veh, &sc, &mut paper, 40.0, 5.0), 15.0);
    eprintln!(
        "cruise from 15 s: {energy_j:.0} J ({charging} steps charging), paper's MPC {paper_j:.0} J"
    );
    assert_eq!(charging, 0, "regenerative braking in steady cruise");
    assert!(
        energy_j < 1.05 * paper_j,
        "{energy_j:.0} J against {paper_j:.0} J"
    );
    assert!(r.min_gap_m > 60.0, "min gap {:.1} m", r.min_gap_m);
}
