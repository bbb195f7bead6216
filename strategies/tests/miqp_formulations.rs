//! Exactness of the default formulation's changes, on recorded control cycles
//! (`benches/instances/`) cut to short horizons so branch-and-bound proves
//! optimality:
//! * the cutoff on the v² set λ (`cutoff = "shared-sos2"`) has the same optimum as
//!   the cutoff's own SOS2 set τ, under either McCormick form;
//! * the default is the speed-force formulation and the paper presets keep the
//!   motor's (w, T) McCormick box (a different relaxation of w_m·T_m = v·F_r, so
//!   their optima differ; both are reported side by side by `bench realtime`).

use ecoshift_models::recorded::read_dir;
use ecoshift_models::Vehicle;
use ecoshift_strategies::bnb::BnbStatus;
use ecoshift_strategies::mpc::settings::{CutoffForm, Formulation, McCormickForm};
use ecoshift_strategies::mpc::solve::solve_once;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_testkit::repo;

/// Proven optimum of one recorded cycle over `horizon_s` under `f`.
fn optimum(id: &str, vehicle: &str, f: Formulation, horizon_s: f64) -> f64 {
    let veh = Vehicle::load(&repo().join(format!("vehicles/{vehicle}.toml"))).unwrap();
    let set = read_dir(&repo().join("benches/instances")).unwrap();
    let rec = set.iter().find(|r| r.id == id).unwrap();
    let input = rec.plan_input(&veh);
    let mut bnb = MpcSettings::default().bnb;
    bnb.rel_gap = 1e-7;
    let s = MpcSettings::builder()
        .horizon_s(horizon_s)
        .formulation(f)
        .bnb(bnb)
        .build()
        .unwrap();
    let (_mp, sol) = solve_once(&input, s.as_ref(), 120.0).unwrap();
    assert!(
        matches!(
            sol.outcome.status,
            BnbStatus::Optimal | BnbStatus::GapReached
        ),
        "{id} {vehicle} {}: {:?}",
        f.label(),
        sol.outcome.status
    );
    sol.outcome.objective.unwrap()
}

const CYCLES: [&str; 4] = [
    "paper-sumo-run-01-c0085", // red-light approach: speeds through the cutoff
    "paper-sumo-run-04-c0016",
    "paper-sumo-run-07-c0015",
    "paper-sumo-run-01-c0056", // following
];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1.0)
}

#[test]
fn cutoff_on_the_speed_set_has_the_same_optimum_as_its_own_set() {
    for id in CYCLES {
        for mc in [McCormickForm::SpeedForce, McCormickForm::MotorBox] {
            let own = Formulation {
                cutoff: CutoffForm::Sos2,
                mccormick: mc,
                ..Formulation::default()
            };
            let shared = Formulation {
                cutoff: CutoffForm::SharedSos2,
                ..own
            };
            let (a, b) = (
                optimum(id, "three-speed", own, 1.0),
                optimum(id, "three-speed", shared, 1.0),
            );
            assert!(rel(a, b) <= 1e-6, "{id} {mc:?}: own set {a}, shared {b}");
        }
    }
}

#[test]
fn default_is_the_speed_force_formulation_and_paper_presets_keep_the_motor_box() {
    let d = Formulation::default();
    assert_eq!(d.mccormick, McCormickForm::SpeedForce);
    assert_eq!(d.cutoff, CutoffForm::SharedSos2);
    assert_eq!(Formulation::paper().mccormick, McCormickForm::MotorBox);
    assert_eq!(Formulation::paper().cutoff, CutoffForm::Sos2);
    assert_eq!(
        Formulation::paper_literal().mccormick,
        McCormickForm::MotorBox
    );
    assert_eq!(d.label(), "tight-m/cutoff-shared/eta-split/mc-vf");
}
