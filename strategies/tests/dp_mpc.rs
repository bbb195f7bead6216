//! `dp-mpc`: receding-horizon DP on the predicted lead.
//!
//! * With the true future as its prediction, behind a constant-speed lead, its
//!   closed-loop energy matches the offline `dp` (the oracle bound on the same
//!   grid) within the grid error.
//! * It plans from the prediction only: a prediction that lies changes the plan,
//!   and handing it the true scenario as `oracle` changes nothing.
//! * Bad settings are errors naming the field.
//! * Plans are finite, 10 s of 0.2 s steps, valid gears, and a short closed loop
//!   behind a lead that brakes and accelerates never collides.

mod dp_support;

use dp_support::{closed_loop_with, scenario, true_prediction, vehicle};
use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::scenario::Scenario;
use ecoshift_models::strategy::{Plan, PlanInput, SolveStatus, Strategy};
use ecoshift_strategies::dp::{Dp, DpSettings, Terminal};
use ecoshift_strategies::dp_mpc::{DpMpc, DpMpcSettings};
use ecoshift_strategies::settings::StrategySettings;

/// Constant-speed lead at `v`, ego at `v0` with gap `gap0`, for 60 s.
fn constant_lead(v: f64, v0: f64, gap0: f64) -> Scenario {
    scenario(60.0, move |_| v, v0, gap0)
}

fn input<'a>(
    ego: EgoState,
    lead: &'a LeadPrediction,
    veh: &'a ecoshift_models::Vehicle,
) -> PlanInput<'a> {
    PlanInput {
        ego,
        lead,
        vehicle: veh,
        signals: &[],
        time_limit_s: 1.0,
        oracle: None,
    }
}

fn ego_at(sc: &Scenario, gear: usize, veh: &ecoshift_models::Vehicle) -> EgoState {
    EgoState {
        time_s: sc.ego_start.time_s,
        pos_m: sc.ego_start.pos_m,
        speed_m_s: sc.ego_start.speed_m_s,
        accel_m_s2: 0.0,
        soc: veh.config.battery.initial_soc,
        gear,
    }
}

/// Tolerances of the match with `dp`, on the energy per metre driven. Both price
/// the same plant stage costs on the same grid (0.2 m/s speed nodes, 1 s
/// stages) and both end moving with the lead. What separates them:
/// * `dp` sees the trip's end and drops to the back of the band there (up to
///   10 m less driven, a one-off saving no causal controller can time): hence
///   per metre;
/// * each re-plan starts from the plant's exact state between grid nodes (first
///   stage simulated, cost-to-go interpolated);
/// * the receding horizon's end: with `dp`'s own kind of end condition (the
///   speed node nearest the lead's, final gap priced at the cruise energy per
///   metre) the rest is grid rounding of the transient: 1 % (measured 0.01-0.7 %;
///   an end that lets every look-ahead cash in 0.5 m/s of speed shows ~4.6 %);
/// * with the default end (speed free, its kinetic energy priced at 1 J/J short
///   of the lead's and 0.8 J/J above) the horizon also trades a little speed
///   against those prices: 1.5 % (measured 0.25-1.06 %).
const MATCH_TOL_NODE_END: f64 = 0.01;
const MATCH_TOL_PRICED_END: f64 = 0.015;

fn node_end() -> DpMpcSettings {
    DpMpcSettings {
        terminal: Terminal {
            speed_tol_m_s: Some(0.0),
            max_excess_gap_m: None,
        },
        terminal_kinetic_price_below: 0.0,
        terminal_kinetic_price_above: 0.0,
        ..Default::default()
    }
}

#[test]
fn matches_offline_dp_with_the_true_prediction() {
    type Case = (&'static str, fn() -> DpMpcSettings, f64);
    let cases: [Case; 2] = [
        ("node end", node_end, MATCH_TOL_NODE_END),
        ("priced end", DpMpcSettings::default, MATCH_TOL_PRICED_END),
    ];
    for name in ["three-speed", "single-speed"] {
        let veh = vehicle(name);
        // Steady start inside the band; a start slower than the lead; one faster.
        for (v, v0, gap0) in [(15.0, 15.0, 30.0), (15.0, 12.0, 30.0), (12.0, 14.0, 40.0)] {
            let sc = constant_lead(v, v0, gap0);
            let gear0 = 1.min(veh.n_gears() - 1);
            // The same end condition as dp-mpc's node-end horizons: the nearest speed node.
            let mut dp = Dp::new(
                (DpSettings {
                    terminal: Terminal {
                        speed_tol_m_s: Some(0.1 + 1e-9),
                        max_excess_gap_m: None,
                    },
                    ..DpSettings::coarse()
                })
                .on_paper_loop()
                .unwrap(),
            );
            let r_dp = dp_support::closed_loop(&sc, &veh, &mut dp, gear0, 5.0, 1.5);
            for (label, settings, tol) in cases {
                let mut mpc = DpMpc::new(settings().on_paper_loop().unwrap()).unwrap();
                let r = closed_loop_with(
                    &sc,
                    &veh,
                    &mut mpc,
                    gear0,
                    ecoshift_models::grid::SpacingLimits::PAPER,
                    &true_prediction,
                    &mut |_: &Plan| {},
                );
                let per_m = |x: &dp_support::Replay| x.energy_j / x.distance_m;
                let rel = (per_m(&r) - per_m(&r_dp)) / per_m(&r_dp);
                println!(
                    "{name} {label} lead {v} ego {v0} gap {gap0}: dp {:.0} J {:.2} J/m, dp-mpc {:.0} J {:.2} J/m ({:+.3} %), \
                     end gap dp {:.1} mpc {:.1}, end v dp {:.2} mpc {:.2}",
                    r_dp.energy_j,
                    per_m(&r_dp),
                    r.energy_j,
                    per_m(&r),
                    100.0 * rel,
                    r_dp.final_gap_m,
                    r.final_gap_m,
                    r_dp.final_speed_m_s,
                    r.final_speed_m_s
                );
                assert!(r.statuses.iter().all(|s| *s == SolveStatus::Optimal));
                assert!(r.min_excess_gap_m >= -1e-6, "{}", r.min_excess_gap_m);
                assert!(
                    rel.abs() <= tol,
                    "{name} {label} lead {v} ego {v0}: dp-mpc {} J/m vs dp {} J/m",
                    per_m(&r),
                    per_m(&r_dp)
                );
            }
        }
    }
}

/// The lead as predicted, 8 m closer and 2 m/s slower than the truth.
fn lying_prediction(sc: &Scenario, t: f64) -> LeadPrediction {
    let mut p = true_prediction(sc, t);
    for (k, (pos, v)) in p.pos_m.iter_mut().zip(p.speed_m_s.iter_mut()).enumerate() {
        *pos -= 8.0 + 2.0 * k as f64 * p.dt_s;
        *v -= 2.0;
    }
    p.source = "liar".into();
    p
}

#[test]
fn plans_from_the_prediction_only() {
    let veh = vehicle("three-speed");
    let sc = constant_lead(15.0, 15.0, 35.0);
    let ego = ego_at(&sc, 1, &veh);
    let truth = true_prediction(&sc, 0.0);
    let lie = lying_prediction(&sc, 0.0);
    let mut mpc = DpMpc::new(DpMpcSettings::default().on_paper_loop().unwrap()).unwrap();
    assert!(!mpc.needs_oracle());
    let honest = mpc.plan(&input(ego, &truth, &veh));
    let lied = mpc.plan(&input(ego, &lie, &veh));
    assert_eq!(honest.status, SolveStatus::Optimal);
    assert_eq!(lied.status, SolveStatus::Optimal);
    println!(
        "truth: {:?}\nlie:   {:?}",
        honest.accel_m_s2, lied.accel_m_s2
    );
    assert_ne!(
        honest.accel_m_s2, lied.accel_m_s2,
        "a lying prediction must change the plan"
    );
    // The lie says the lead is closer and slower: the plan must brake harder early.
    let sum = |p: &Plan| p.accel_m_s2.iter().take(10).sum::<f64>();
    assert!(sum(&lied) < sum(&honest));
    // The true scenario handed over as `oracle` is never read.
    let other = constant_lead(25.0, 15.0, 80.0);
    let with_oracle = mpc.plan(&PlanInput {
        oracle: Some(&other),
        ..input(ego, &truth, &veh)
    });
    assert_eq!(with_oracle.accel_m_s2, honest.accel_m_s2);
    assert_eq!(with_oracle.gear, honest.gear);
    // And in closed loop the liar drives differently (further back, less energy).
    let run = |p: &dyn Fn(&Scenario, f64) -> LeadPrediction| {
        let mut m = DpMpc::new(DpMpcSettings::default().on_paper_loop().unwrap()).unwrap();
        closed_loop_with(
            &sc,
            &veh,
            &mut m,
            1,
            ecoshift_models::grid::SpacingLimits::PAPER,
            p,
            &mut |_: &Plan| {},
        )
    };
    let a = run(&true_prediction);
    let b = run(&lying_prediction);
    println!(
        "closed loop: truth {:.0} J gap {:.1}; liar {:.0} J gap {:.1}",
        a.energy_j, a.final_gap_m, b.energy_j, b.final_gap_m
    );
    assert!(b.final_gap_m > a.final_gap_m + 1.0);
}

#[test]
fn bad_settings_name_the_field() {
    let cases: Vec<(&str, DpMpcSettings)> = vec![
        (
            "stage_s",
            DpMpcSettings {
                stage_s: 0.3,
                ..Default::default()
            },
        ),
        (
            "stage_s",
            DpMpcSettings {
                stage_s: -1.0,
                ..Default::default()
            },
        ),
        (
            "speed_step_m_s",
            DpMpcSettings {
                speed_step_m_s: 0.0,
                ..Default::default()
            },
        ),
        (
            "horizon_s",
            DpMpcSettings {
                horizon_s: Some(9.5),
                ..Default::default()
            },
        ),
        (
            "plan_dt_s",
            DpMpcSettings {
                plan_dt_s: Some(0.3),
                ..Default::default()
            },
        ),
        (
            "beta",
            DpMpcSettings {
                beta: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "d_min_m",
            DpMpcSettings {
                d_min_m: Some(-5.0),
                ..Default::default()
            },
        ),
        (
            "soc_rebuild_tol",
            DpMpcSettings {
                soc_rebuild_tol: -0.1,
                ..Default::default()
            },
        ),
    ];
    for (field, s) in cases {
        let err = s
            .on_paper_loop()
            .err()
            .expect("bad settings must be rejected");
        let msg = err.to_string();
        println!("{msg}");
        assert!(
            msg.contains(&format!("`{field}`")),
            "error for {field} does not name it: {msg}"
        );
    }
    for name in DpMpcSettings::PRESETS {
        let s = DpMpcSettings::preset(name).unwrap();
        assert!(
            DpMpc::new(s.on_paper_loop().unwrap()).is_ok(),
            "preset {name}"
        );
    }
    assert!(DpMpcSettings::preset("nope").is_none());
}

#[test]
fn plans_are_valid_and_a_short_closed_loop_is_safe() {
    // The lead cruises, brakes to a stop, waits and pulls away again.
    let speed = |t: f64| match t {
        t if t < 10.0 => 14.0,
        t if t < 17.0 => 14.0 - 2.0 * (t - 10.0),
        t if t < 25.0 => 0.0,
        t if t < 35.0 => 1.5 * (t - 25.0),
        _ => 15.0,
    };
    for name in ["three-speed", "single-speed"] {
        let veh = vehicle(name);
        let sc = scenario(50.0, speed, 14.0, 32.0);
        let constant_speed = |sc: &Scenario, t: f64| {
            let (p, v) = sc.lead.at(t);
            LeadPrediction {
                t0_s: t,
                dt_s: 0.2,
                pos_m: (0..=50).map(|k| p + v * k as f64 * 0.2).collect(),
                speed_m_s: vec![v; 51],
                sigma_pos_m: (0..=50).map(|k| 0.1 * k as f64 * 0.2).collect(),
                source: "constant-speed".into(),
            }
        };
        for preset in ["default", "paper-fit"] {
            let mut mpc = DpMpc::new(
                (DpMpcSettings::preset(preset).unwrap())
                    .on_paper_loop()
                    .unwrap(),
            )
            .unwrap();
            let ng = veh.n_gears();
            let mut plans = 0;
            let r = closed_loop_with(
                &sc,
                &veh,
                &mut mpc,
                0,
                ecoshift_models::grid::SpacingLimits::PAPER,
                &constant_speed,
                &mut |p: &Plan| {
                    plans += 1;
                    assert_eq!(p.dt_s, 0.2);
                    assert_eq!(p.accel_m_s2.len(), 50);
                    assert_eq!(p.gear.len(), 50);
                    assert_eq!(p.friction_brake_n.len(), 50);
                    assert!(p
                        .accel_m_s2
                        .iter()
                        .chain(&p.friction_brake_n)
                        .all(|v| v.is_finite()));
                    assert!(p.gear.iter().all(|&g| g < ng));
                },
            );
            let bad = r.statuses.iter().filter(|s| !s.is_success()).count();
            println!(
                "{name} {preset}: {plans} plans, {bad} not optimal, {:.0} J, min excess gap {:.2} m, {} shifts, table builds {}",
                r.energy_j, r.min_excess_gap_m, r.shifts, mpc.table_builds
            );
            assert_eq!(plans, 50);
            assert_eq!(mpc.table_builds, 1);
            // No collision; the band's lower bound (d_min + h v) held within 1 m
            // (the prediction is constant speed, the lead brakes at 2 m/s^2).
            assert!(r.min_excess_gap_m > -1.0, "{}", r.min_excess_gap_m);
            assert!(r.energy_j.is_finite() && r.energy_j > 0.0);
            assert!(r.distance_m > 300.0);
        }
    }
}
