//! The coarse grid nests in the fine one (same stages, half the speed step, so
//! half the position step): every coarse trajectory is a fine one, and the fine
//! optimum is never higher. Both optima are exact on their grids, so the value at
//! the start equals the energy of the extracted trajectory.

mod dp_support;

use dp_support::{scenario, vehicle};
use ecoshift_models::plant::EgoState;
use ecoshift_strategies::dp::{DpSettings, DpSolution};
use ecoshift_strategies::settings::StrategySettings;

fn lead(t: f64) -> f64 {
    // Cruise, slow down, speed up again: gives the optimizer something to do.
    match t {
        t if t < 15.0 => 12.0,
        t if t < 25.0 => 12.0 - 0.8 * (t - 15.0),
        t if t < 35.0 => 4.0,
        t if t < 45.0 => 4.0 + 1.0 * (t - 35.0),
        _ => 14.0,
    }
}

#[test]
fn the_fine_optimum_is_never_above_the_coarse_one() {
    for name in ["single-speed", "three-speed"] {
        let veh = vehicle(name);
        let sc = scenario(60.0, lead, 12.0, 5.0 + 18.0 + 4.0);
        let start = EgoState {
            time_s: 0.0,
            pos_m: sc.ego_start.pos_m,
            speed_m_s: 12.0,
            accel_m_s2: 0.0,
            soc: veh.config.battery.initial_soc,
            gear: 0,
        };
        let mut v0 = vec![];
        for s in [DpSettings::coarse(), DpSettings::fine()] {
            let s = s.on_paper_loop().unwrap();
            let sol = DpSolution::solve(&s, &veh, &sc.lead, sc.end_time_s, start).unwrap();
            let v = sol.value_at_start_j.expect("feasible");
            // Exact grid: the value is the trajectory's energy (up to the frozen SOC).
            let rel = (v - sol.predicted_energy_j).abs() / v.abs();
            assert!(
                rel < 1e-3,
                "{name}: value {v} vs trajectory {}",
                sol.predicted_energy_j
            );
            v0.push(v);
        }
        println!(
            "{name}: coarse {:.1} Wh, fine {:.1} Wh",
            v0[0] / 3600.0,
            v0[1] / 3600.0
        );
        assert!(
            v0[1] <= v0[0] + 1.0,
            "{name}: fine {} J > coarse {} J",
            v0[1],
            v0[0]
        );
    }
}
