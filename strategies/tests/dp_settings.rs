//! Bad settings are errors naming the field; a missing oracle is a status, not a
//! panic; any number of gears works; a shift penalty keeps the gear in the state.

mod dp_support;

use dp_support::{closed_loop, scenario, vehicle};
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::strategy::{PlanInput, SolveStatus, Strategy};
use ecoshift_strategies::dp::{Dp, DpSettings};
use ecoshift_strategies::settings::StrategySettings;

#[test]
fn bad_settings_name_the_field() {
    let bad = [
        DpSettings {
            stage_s: 0.25,
            ..DpSettings::coarse()
        },
        DpSettings {
            speed_step_m_s: -1.0,
            ..DpSettings::coarse()
        },
        DpSettings {
            stage_s: 0.3,
            ..DpSettings::coarse()
        },
        DpSettings {
            d_min_m: Some(3.0),
            ..DpSettings::coarse()
        },
    ];
    for (s, field) in bad
        .into_iter()
        .zip(["stage_s", "speed_step_m_s", "stage_s", "d_min_m"])
    {
        match s.on_paper_loop() {
            Err(e) => assert!(
                e.to_string().contains(&format!("`{field}`")),
                "expected an error naming {field}, got {e}"
            ),
            Ok(_) => panic!("expected a settings error on {field}"),
        }
    }
    assert!(DpSettings::fine().on_paper_loop().is_ok());
}

#[test]
fn without_the_oracle_the_plan_is_a_labelled_fallback() {
    let veh = vehicle("single-speed");
    let mut dp = Dp::new(DpSettings::coarse().on_paper_loop().unwrap());
    assert!(dp.needs_oracle());
    let sc = scenario(10.0, |_| 10.0, 10.0, 30.0);
    let ego = ecoshift_models::plant::EgoState {
        time_s: 0.0,
        pos_m: sc.ego_start.pos_m,
        speed_m_s: 10.0,
        accel_m_s2: 0.0,
        soc: 0.8,
        gear: 0,
    };
    let lead = LeadPrediction::held(0.0, 0.2, 2, 100.0, 10.0, "test");
    let input = PlanInput {
        ego,
        lead: &lead,
        vehicle: &veh,
        signals: &[],
        time_limit_s: 1.0,
        oracle: None,
    };
    let plan = dp.plan(&input);
    assert_eq!(plan.status, SolveStatus::Fallback);
    assert_eq!(plan.accel_m_s2.len(), plan.gear.len());
}

#[test]
fn a_shift_penalty_keeps_the_gear_in_the_state_and_cuts_shifts() {
    let veh = vehicle("three-speed");
    // A speed sweep across the gears' ranges.
    let sc = scenario(60.0, |t| 6.0 + 0.3 * t.min(40.0), 6.0, 5.0 + 9.0 + 5.0);
    let mut free = Dp::new(DpSettings::coarse().on_paper_loop().unwrap());
    let r_free = closed_loop(&sc, &veh, &mut free, 0, 5.0, 1.5);
    let mut pen = Dp::new(
        (DpSettings {
            shift_penalty_j: 2000.0,
            ..DpSettings::coarse()
        })
        .on_paper_loop()
        .unwrap(),
    );
    let r_pen = closed_loop(&sc, &veh, &mut pen, 0, 5.0, 1.5);
    assert_eq!(free.solution().unwrap().grid.state_gears, 1);
    assert_eq!(pen.solution().unwrap().grid.state_gears, 3);
    println!(
        "free shifts: {} ({:.1} Wh), penalised: {} ({:.1} Wh)",
        r_free.shifts,
        r_free.energy_j / 3600.0,
        r_pen.shifts,
        r_pen.energy_j / 3600.0
    );
    assert!(r_pen.shifts <= r_free.shifts);
    // Free shifts are the energy optimum (on the grid): never more energy.
    assert!(r_free.energy_j <= r_pen.energy_j * (1.0 + 1e-3));
    assert!(r_pen.min_excess_gap_m >= -1e-9 && r_free.min_excess_gap_m >= -1e-9);
}

#[test]
fn a_reused_strategy_re_solves_for_a_new_scenario() {
    let veh = vehicle("single-speed");
    let mut dp = Dp::new(DpSettings::coarse().on_paper_loop().unwrap());
    let a = scenario(20.0, |_| 10.0, 10.0, 25.0);
    let mut b = scenario(30.0, |_| 15.0, 15.0, 32.5);
    b.id = "test/other".into();
    closed_loop(&a, &veh, &mut dp, 0, 5.0, 1.5);
    assert_eq!(dp.solution().unwrap().grid.n_stages(), 20);
    let r = closed_loop(&b, &veh, &mut dp, 0, 5.0, 1.5);
    assert_eq!(dp.solution().unwrap().grid.n_stages(), 30);
    assert!(r.statuses.iter().all(|s| *s == SolveStatus::Optimal));
    assert!(r.min_excess_gap_m >= -1e-9);
}
