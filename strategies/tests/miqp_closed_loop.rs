//! The `miqp` strategy in a short closed loop behind a real lead trajectory: it
//! must plan every cycle with a success status, keep a positive gap, and report
//! its counters and McCormick gap.

use ecoshift_models::Vehicle;
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::testbed::closed_loop;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::{repo, scenario, vehicle};

#[test]
fn three_speed_follows_the_sumo_lead() {
    let veh = vehicle("three-speed");
    let sc = scenario("paper-sumo/run-01");
    let mut s = Miqp::new(MpcSettings::default().on_paper_loop().unwrap());
    let r = closed_loop(&veh, &sc, &mut s, 20.0, 1.0);
    for c in &r.cycles {
        let st = &c.plan.stats;
        eprintln!(
            "t={:6.1} v={:5.2} status={:?} nodes={} relax={} iters={} obj={:?} gap={:?} mc_max={:?} slack={:?} gears={:?}",
            c.ego.time_s, c.ego.speed_m_s, c.plan.status, st.nodes, st.relaxations, st.iterations,
            st.objective, st.mip_gap, st.mccormick_gap_max_w, st.slack_active_steps, &c.plan.gear[..10]
        );
    }
    assert!(r.cycles.iter().all(|c| c.plan.status.is_success()));
    assert!(r.min_gap_m > 0.0, "collision: min gap {}", r.min_gap_m);
    assert!(r.distance_m > 20.0);
}

/// Whole `paper-sumo/run-01` closed loops for both vehicles and a formulation
/// chosen by `MIQP_FORM` (`paper` default, `vf`, `piecewise`, `shared`):
/// plant energy, status counts, work counters and McCormick gaps. A
/// measurement, not a check: `--ignored --nocapture`.
#[test]
#[ignore]
fn paper_sumo_energy_and_counters() {
    use ecoshift_strategies::mpc::{CutoffForm, GearForm, McCormickForm};
    let form = std::env::var("MIQP_FORM").unwrap_or_else(|_| "paper".into());
    let tl: f64 = std::env::var("MIQP_TIME_LIMIT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let mut s = MpcSettings::default();
    match form.as_str() {
        "vf" => s.formulation.mccormick = McCormickForm::SpeedForce,
        "piecewise" => s.formulation.mccormick = McCormickForm::Piecewise,
        "shared" => s.formulation.cutoff = CutoffForm::SharedSos2,
        "hull" => s.formulation.gear = GearForm::Hull,
        "hull-pw" => {
            s.formulation.gear = GearForm::Hull;
            s.formulation.mccormick = McCormickForm::Piecewise;
        }
        _ => {}
    }
    let sc = scenario("paper-sumo/run-01");
    let vehicles =
        std::env::var("MIQP_VEHICLES").unwrap_or_else(|_| "three-speed,single-speed".into());
    for vname in vehicles.split(',') {
        let veh = Vehicle::load(&repo().join(format!("vehicles/{vname}.toml"))).unwrap();
        let mut m = Miqp::new(s.clone().on_paper_loop().unwrap());
        let dur = sc.end_time_s - sc.ego_start.time_s - 1.0;
        let r = closed_loop(&veh, &sc, &mut m, dur, tl);
        let mut counts = std::collections::BTreeMap::new();
        for c in &r.cycles {
            *counts.entry(c.plan.status.as_str()).or_insert(0) += 1;
        }
        let mut nodes: Vec<u64> = r.cycles.iter().map(|c| c.plan.stats.nodes).collect();
        nodes.sort();
        let mut mc: Vec<f64> = r
            .cycles
            .iter()
            .filter_map(|c| c.plan.stats.mccormick_gap_median_w)
            .collect();
        mc.sort_by(f64::total_cmp);
        let mcmax = r
            .cycles
            .iter()
            .filter_map(|c| c.plan.stats.mccormick_gap_max_w)
            .fold(0.0, f64::max);
        let relax: u64 = r.cycles.iter().map(|c| c.plan.stats.relaxations).sum();
        let iters: u64 = r.cycles.iter().map(|c| c.plan.stats.iterations).sum();
        let fallbacks = r
            .cycles
            .iter()
            .filter(|c| c.plan.stats.extra.contains_key("fallback"))
            .count();
        let slack: u32 = r
            .cycles
            .iter()
            .filter_map(|c| c.plan.stats.slack_active_steps)
            .sum();
        let model_e: f64 = r
            .cycles
            .iter()
            .filter_map(|c| c.plan.stats.extra.get("model_energy_j"))
            .sum();
        let model_eb: f64 = r
            .cycles
            .iter()
            .filter_map(|c| c.plan.stats.extra.get("model_energy_bilinear_j"))
            .sum();
        eprintln!(
            "{form} {vname} tl {tl}: {} cycles ({fallbacks} fallback plans), {:.1} m, energy {:.1} Wh = {:.1} Wh/km, min gap {:.2} m, statuses {:?}, nodes p50 {} max {}, relaxations {relax}, IPM iterations {iters}, McCormick gap median-of-medians {:.0} W, max {:.0} W, slack-active steps {slack}, planned energy (horizon sums) model {:.0} kJ vs bilinear {:.0} kJ",
            r.cycles.len(), r.distance_m, r.energy_j / 3600.0, r.energy_j / 3600.0 / (r.distance_m / 1000.0),
            r.min_gap_m, counts, nodes[nodes.len() / 2], nodes[nodes.len() - 1],
            mc.get(mc.len() / 2).copied().unwrap_or(f64::NAN), mcmax, model_e / 1e3, model_eb / 1e3
        );
    }
}
