//! Behind a constant-speed lead from steady state, the DP is never worse than
//! steady cruising in the best gear, and with a constant-efficiency motor (convex
//! road load, no efficiency to exploit) it equals steady cruising.

mod dp_support;

use dp_support::{best_cruise, closed_loop, scenario, vehicle};
use ecoshift_models::motor::MotorMap;
use ecoshift_models::strategy::SolveStatus;
use ecoshift_strategies::dp::{Dp, DpSettings, Terminal};
use ecoshift_strategies::settings::StrategySettings;

const T: f64 = 60.0;
const S0: f64 = 5.0; // start excess gap over d_min + h_min v [m]

fn steady_start(v: f64) -> ecoshift_models::scenario::Scenario {
    scenario(T, |_| v, v, 5.0 + 1.5 * v + S0)
}

#[test]
fn never_worse_than_the_best_steady_cruise() {
    for name in ["three-speed", "single-speed"] {
        let veh = vehicle(name);
        // On-grid lead speeds (cruise is a grid path) and one between nodes.
        for (v, tol) in [(8.0, 1e-6), (15.0, 1e-6), (21.0, 1e-6), (13.37, 1e-2)] {
            let sc = steady_start(v);
            let (cruise, g) = best_cruise(&veh, v, T);
            let mut dp = Dp::new(DpSettings::coarse().on_paper_loop().unwrap());
            let r = closed_loop(&sc, &veh, &mut dp, g, 5.0, 1.5);
            assert!(r.statuses.iter().all(|s| *s == SolveStatus::Optimal));
            let predicted = dp.solution().unwrap().predicted_energy_j;
            println!(
                "{name} v={v}: cruise {cruise:.0} J (gear {}), dp replay {:.0} J, predicted {predicted:.0} J",
                g + 1,
                r.energy_j
            );
            assert!(
                r.energy_j <= cruise * (1.0 + tol),
                "{name} at {v} m/s: dp {} J > cruise {cruise} J",
                r.energy_j
            );
            // The plant replays exactly what the DP predicted.
            assert!((r.energy_j - predicted).abs() <= 1e-6 * cruise.abs() + 1e-3);
            assert!(r.min_excess_gap_m >= -1e-9);
        }
    }
}

#[test]
fn equals_steady_cruise_with_a_constant_efficiency_motor() {
    for name in ["three-speed", "single-speed"] {
        let mut veh = vehicle(name);
        let wmax = veh.config.motor.max_speed_rad_s;
        veh.motor = MotorMap::constant_efficiency(0.9, wmax, veh.envelope.peak_torque());
        for (v, tol) in [(10.0, 1e-6), (17.0, 1e-6), (13.37, 1e-2)] {
            let sc = steady_start(v);
            let (cruise, g) = best_cruise(&veh, v, T);
            // Off a speed node the DP must drive the nearest node speed (0.1 m/s faster
            // here, and accelerate to it): ~0.7 % on the coarse grid, hence 1 %.
            // Same end state as cruising: lead speed, no more excess gap than at the start
            // (a free end would let the DP coast on its kinetic energy).
            let settings = DpSettings {
                terminal: Terminal {
                    speed_tol_m_s: Some(0.11),
                    max_excess_gap_m: Some(S0),
                },
                ..DpSettings::coarse()
            };
            let mut dp = Dp::new(settings.on_paper_loop().unwrap());
            let r = closed_loop(&sc, &veh, &mut dp, g, 5.0, 1.5);
            assert!(r.statuses.iter().all(|s| *s == SolveStatus::Optimal));
            let rel = (r.energy_j - cruise) / cruise;
            println!(
                "{name} const-eta v={v}: cruise {cruise:.1} J, dp {:.1} J ({:+.4} %), end v {:.2} gap {:.2}",
                r.energy_j,
                100.0 * rel,
                r.final_speed_m_s,
                r.final_gap_m
            );
            assert!(
                rel.abs() <= tol,
                "{name} at {v} m/s: dp {} J vs cruise {cruise} J",
                r.energy_j
            );
        }
    }
}
