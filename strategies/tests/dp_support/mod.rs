//! Shared by the `dp_*` tests: the strategies' synthetic loop (`mpc::testbed`,
//! which drives the one closed loop: re-plan every 1 s, apply the plan at 0.1 s
//! plant steps with `Plan::command_at`) summarised, and synthetic scenarios.
#![allow(dead_code)]

use ecoshift_models::grid::SpacingLimits;
use ecoshift_models::plant::{Command, EgoState, Plant};
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::scenario::{Scenario, Trajectory};
use ecoshift_models::strategy::{SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::mpc::testbed;
pub use ecoshift_testkit::vehicle;

/// A scenario whose lead follows `speed(t)` sampled every 0.1 s, the ego starting
/// `gap0` behind it at `v0`.
pub fn scenario(duration_s: f64, speed: impl Fn(f64) -> f64, v0: f64, gap0: f64) -> Scenario {
    let mut lead = Trajectory::default();
    let n = (duration_s / 0.1).round() as usize;
    let mut pos = 100.0;
    for k in 0..=n {
        let t = k as f64 * 0.1;
        if k > 0 {
            pos += 0.5 * (speed(t - 0.1) + speed(t)) * 0.1;
        }
        lead.t.push(t);
        lead.pos.push(pos);
        lead.speed.push(speed(t));
    }
    ecoshift_testkit::synthetic_scenario("test/synthetic", lead, v0, gap0, duration_s)
}

pub struct Replay {
    pub energy_j: f64,
    pub distance_m: f64,
    /// min over plant steps of gap - (d_min + h_min v) [m].
    pub min_excess_gap_m: f64,
    pub final_speed_m_s: f64,
    pub final_gap_m: f64,
    pub statuses: Vec<SolveStatus>,
    pub shifts: usize,
}

/// Closed loop on the plant: re-plan every `period_s`, apply at 0.1 s steps.
/// The strategy gets a constant-speed prediction (`mpc::testbed`), which the
/// oracle `dp` does not read; [`closed_loop_with`] takes any predictor.
pub fn closed_loop(
    sc: &Scenario,
    vehicle: &Vehicle,
    strategy: &mut dyn Strategy,
    gear0: usize,
    d_min: f64,
    h_min: f64,
) -> Replay {
    // The oracle `dp` never reads the prediction; it still gets a well-formed one.
    closed_loop_with(
        sc,
        vehicle,
        strategy,
        gear0,
        SpacingLimits {
            d_min_m: d_min,
            h_min_s: h_min,
        },
        &testbed::truth_prediction,
        &mut |_: &ecoshift_models::strategy::Plan| {},
    )
}

/// The true lead over the paper's prediction grid (an oracle prediction, σ = 0).
pub fn true_prediction(sc: &Scenario, t: f64) -> LeadPrediction {
    let grid = ecoshift_models::grid::Grid::PAPER;
    let n = grid.steps();
    let (pos_m, speed_m_s) = (0..=n)
        .map(|k| sc.lead.at(t + k as f64 * grid.dt_s))
        .unzip();
    LeadPrediction {
        t0_s: t,
        dt_s: grid.dt_s,
        pos_m,
        speed_m_s,
        sigma_pos_m: vec![0.0; n + 1],
        source: "oracle".into(),
    }
}

/// [`closed_loop`] with any predictor, each plan shown to `inspect`: the
/// strategies' one synthetic loop (`mpc::testbed::run`), summarised.
#[allow(clippy::too_many_arguments)]
pub fn closed_loop_with(
    sc: &Scenario,
    vehicle: &Vehicle,
    strategy: &mut dyn Strategy,
    gear0: usize,
    spacing: SpacingLimits,
    predict: &dyn Fn(&Scenario, f64) -> LeadPrediction,
    inspect: &mut dyn FnMut(&ecoshift_models::strategy::Plan),
) -> Replay {
    let mut statuses = vec![];
    let out = testbed::run(
        vehicle,
        sc,
        strategy,
        testbed::LoopSpec {
            gear0,
            end_time_s: sc.end_time_s,
            time_limit_s: 1.0,
            predict,
            inspect: &mut |p| {
                statuses.push(p.status);
                inspect(p)
            },
        },
    );
    let min_excess_gap_m = out
        .steps
        .iter()
        .map(|s| sc.lead.at(s.time_s).0 - s.pos_m - spacing.d_min_m - spacing.h_min_s * s.speed_m_s)
        .fold(f64::INFINITY, f64::min);
    let shifts = std::iter::once(gear0)
        .chain(out.steps.iter().map(|s| s.gear))
        .collect::<Vec<_>>()
        .windows(2)
        .filter(|w| w[0] != w[1])
        .count();
    Replay {
        energy_j: out.energy_j,
        distance_m: out.distance_m,
        min_excess_gap_m,
        final_speed_m_s: out.end.speed_m_s,
        final_gap_m: sc.lead.at(out.end.time_s).0 - out.end.pos_m,
        statuses,
        shifts,
    }
}

/// Plant energy of cruising at `v` for `duration_s` in `gear` (None if the gear cannot).
pub fn cruise_energy(vehicle: &Vehicle, v: f64, gear: usize, duration_s: f64) -> Option<f64> {
    if vehicle.ratio(gear) * v > vehicle.config.motor.max_speed_rad_s {
        return None;
    }
    let mut plant = Plant::new(
        vehicle,
        EgoState {
            time_s: 0.0,
            pos_m: 0.0,
            speed_m_s: v,
            accel_m_s2: 0.0,
            soc: vehicle.config.battery.initial_soc,
            gear,
        },
    );
    let mut e = 0.0;
    for _ in 0..(duration_s / 0.1).round() as usize {
        e += plant
            .step(
                Command {
                    accel_m_s2: 0.0,
                    gear,
                    friction_brake_n: 0.0,
                },
                0.1,
            )
            .energy_j;
    }
    Some(e)
}

/// Best steady-cruise energy over the gears, and that gear.
pub fn best_cruise(vehicle: &Vehicle, v: f64, duration_s: f64) -> (f64, usize) {
    (0..vehicle.n_gears())
        .filter_map(|g| cruise_energy(vehicle, v, g, duration_s).map(|e| (e, g)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("some gear can cruise")
}
