//! Every strategy, through the real closed loop, on real drive cycles.

use ecoshift::registry::{PredictorKind, StrategyKind};
use ecoshift::sim::LoopSettings;

fn run(kind: StrategyKind, scenario: &str, vehicle: &str) -> ecoshift::runner::RunOutput {
    run_for(kind, scenario, vehicle, None)
}

fn run_for(
    kind: StrategyKind,
    scenario: &str,
    vehicle: &str,
    max_cycles: Option<usize>,
) -> ecoshift::runner::RunOutput {
    let ls = LoopSettings {
        max_cycles,
        ..LoopSettings::default()
    };
    ecoshift_tests::run_one(
        kind,
        ecoshift_tests::test_settings(kind),
        scenario,
        vehicle,
        PredictorKind::ConstantSpeed,
        ls,
    )
}

#[test]
fn the_follower_never_collides_on_the_cycles() {
    for cycle in ["udds", "hwfet"] {
        for vehicle in ["single-speed", "three-speed"] {
            let out = run(StrategyKind::Follower, cycle, vehicle);
            assert!(out.row.ok, "{}", out.row.error);
            let m = &out.row.metrics;
            assert_eq!(m.collisions, 0, "{cycle} {vehicle}");
            assert!(
                m.min_gap_m > 0.0,
                "{cycle} {vehicle}: min gap {}",
                m.min_gap_m
            );
            // It keeps up with the lead: it ends within a few hundred metres.
            assert!(
                m.final_gap_m < 100.0,
                "{cycle} {vehicle}: fell {} m behind",
                m.final_gap_m
            );
            assert!(
                m.wh_per_km > 50.0 && m.wh_per_km < 400.0,
                "{cycle} {vehicle}: {} Wh/km",
                m.wh_per_km
            );
        }
    }
}

#[test]
fn three_gears_shift_and_one_gear_never_does() {
    let one = run(StrategyKind::Follower, "udds", "single-speed");
    let three = run(StrategyKind::Follower, "udds", "three-speed");
    assert_eq!(one.row.metrics.gear_shifts, 0);
    assert!(three.row.metrics.gear_shifts > 0);
    assert!(three.steps.iter().any(|s| s.step.gear == 2));
}

// Every registered strategy (one test each), on a red-light approach of a SUMO
// platoon run (the first 25 s: launch, cruise and the approach to the first
// signal) in debug builds.
ecoshift_tests::every_strategy!(runs_on_every_vehicle, |kind: StrategyKind| {
    for vehicle in ["single-speed", "three-speed"] {
        let out = run_for(kind, "paper-sumo/run-01", vehicle, Some(25));
        assert!(out.row.ok, "{kind:?} {vehicle}: {}", out.row.error);
        assert!(out.row.metrics.energy_wh.is_finite());
        assert_eq!(out.row.metrics.collisions, 0, "{kind:?} {vehicle}");
        assert!(out
            .steps
            .iter()
            .all(|s| s.step.speed_m_s >= 0.0 && s.step.speed_m_s <= 32.0 + 1e-9));
    }
});

#[test]
fn the_same_inputs_give_the_same_results() {
    let a = run(StrategyKind::Follower, "hwfet", "three-speed");
    let b = run(StrategyKind::Follower, "hwfet", "three-speed");
    assert_eq!(a.row.metrics.energy_wh, b.row.metrics.energy_wh);
    assert_eq!(a.steps.len(), b.steps.len());
}
