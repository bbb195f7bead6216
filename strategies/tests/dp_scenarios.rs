//! DP energy on the committed scenarios, at both presets, replayed through the
//! plant (ignored by default: run with `--release -- --ignored --nocapture`).
//!
//! Selection by environment: `DP_SCENARIOS` (comma-separated `suite/run`, default
//! every committed scenario),
//! `DP_VEHICLES` (default `single-speed,three-speed`), `DP_PRESETS` (default
//! `coarse,fine`). Asserts only what must hold: the replay keeps the lower spacing
//! bound and matches the DP's own prediction. Times are printed, never asserted.

mod dp_support;

use dp_support::{closed_loop, vehicle};
use ecoshift_models::scenario::manifest::{discover, load_scenario};
use ecoshift_strategies::dp::{Dp, DpSettings};
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::repo as root;
use std::time::Instant;

fn list(var: &str, default: &[&str]) -> Vec<String> {
    std::env::var(var)
        .map(|s| s.split(',').map(|x| x.trim().to_string()).collect())
        .unwrap_or_else(|_| default.iter().map(|s| s.to_string()).collect())
}

#[test]
#[ignore = "minutes in release; prints the DP energy table"]
fn dp_energy_on_committed_scenarios() {
    let default: Vec<String> = discover(&root().join("scenarios"))
        .expect("scenarios directory")
        .into_iter()
        .map(|(id, _)| id)
        .collect();
    let default: Vec<&str> = default.iter().map(|s| s.as_str()).collect();
    let scenarios = list("DP_SCENARIOS", &default);
    let vehicles = list("DP_VEHICLES", &["single-speed", "three-speed"]);
    let presets = list("DP_PRESETS", &["coarse", "fine"]);
    println!("| scenario | vehicle | preset | km | Wh | Wh/km | predicted Wh | min excess gap m | infeasible stages | jerk relaxed | shifts | solve s | replay s | value MB |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for id in &scenarios {
        let path = root().join("scenarios").join(id).join("manifest.toml");
        if !path.exists() {
            println!("| {id} | - | - | missing | | | | | | | | | | |");
            continue;
        }
        let sc = load_scenario(&path).expect("scenario loads");
        for vname in &vehicles {
            let veh = vehicle(vname);
            for p in &presets {
                let settings = match p.as_str() {
                    "fine" => DpSettings::fine(),
                    _ => DpSettings::coarse(),
                };
                let settings = settings.on_paper_loop().unwrap();
                let spacing = settings.grid().spacing;
                let (d_min, h_min) = (spacing.d_min_m, spacing.h_min_s);
                let mut dp = Dp::new(settings);
                let t = Instant::now();
                let r = closed_loop(&sc, &veh, &mut dp, 0, d_min, h_min);
                let wall = t.elapsed().as_secs_f64();
                let sol = dp.solution().expect("solved");
                let st = &sol.stats;
                let solve_s = st.stage_cost_s + st.backward_s + st.forward_s;
                let (infeasible, jerk) = sol.counts();
                let km = r.distance_m / 1000.0;
                println!(
                    "| {id} | {vname} | {p} | {km:.3} | {:.1} | {:.1} | {:.1} | {:.3} | {infeasible} | {jerk} | {} | {solve_s:.2} | {:.2} | {:.1} |",
                    r.energy_j / 3600.0,
                    r.energy_j / 3600.0 / km,
                    sol.predicted_energy_j / 3600.0,
                    r.min_excess_gap_m,
                    r.shifts,
                    wall - solve_s,
                    st.value_bytes as f64 / 1e6,
                );
                if sc.ego_start_is_inside_band(d_min, h_min) {
                    assert!(r.min_excess_gap_m >= -1e-6, "{id} {vname} {p}");
                }
                assert!(
                    (r.energy_j - sol.predicted_energy_j).abs() <= 1e-6 * r.energy_j.abs() + 1.0,
                    "{id} {vname} {p}: replay {} J vs predicted {} J",
                    r.energy_j,
                    sol.predicted_energy_j
                );
            }
        }
    }
}

trait StartBand {
    fn ego_start_is_inside_band(&self, d_min: f64, h_min: f64) -> bool;
}
impl StartBand for ecoshift_models::scenario::Scenario {
    fn ego_start_is_inside_band(&self, d_min: f64, h_min: f64) -> bool {
        let gap = self.lead.at(self.ego_start.time_s).0 - self.ego_start.pos_m;
        gap >= d_min + h_min * self.ego_start.speed_m_s
    }
}
