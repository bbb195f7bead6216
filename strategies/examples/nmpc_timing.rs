//! Measurement, not a check: `cargo run --release -p ecoshift-strategies --example
//! nmpc_timing [all|nmpc|nmpc-osqp|enum|miqp]` (env `DUR` = seconds of the run,
//! `RUNS` = comma-separated `paper-sumo/run-01`-style scenario names, `NMPC` = JSON
//! of `NmpcSettings` fields merged over the defaults, for both nmpc and
//! relaxed-nmpc). Per-cycle
//! `plan()` wall time (p50/p95), iterations and statuses of `nmpc`,
//! `relaxed-nmpc`, `enum` and `miqp` in the mpc testbed's closed loop behind
//! the recorded lead of `paper-sumo/run-01`. Speed is judged by criterion
//! benchmarks; this prints figures for the report.

use ecoshift_models::closed_loop::{self, LoopObserver, PlanTiming};
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::plant::{EgoState, StepRecord};
use ecoshift_models::prediction::Observation;
use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::scenario::Scenario;
use ecoshift_models::strategy::{Plan, PlanInput, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::enumerate::Enum;
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::testbed::truth_prediction;
use ecoshift_strategies::nmpc::{Nmpc, NmpcSettings, RelaxedNmpc, RelaxedNmpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::collections::BTreeMap;
use std::path::Path;

/// Watches the loop on one scenario: each cycle's `plan()` wall time (the loop
/// times it), state and plan, and each plant step's energy and true gap.
struct Timer<'a> {
    sc: &'a Scenario,
    times_ms: Vec<f64>,
    cycles: Vec<(EgoState, Plan)>,
    energy_j: f64,
    min_gap_m: f64,
}

impl LoopObserver for Timer<'_> {
    fn on_plan(&mut self, _: usize, input: &PlanInput<'_>, plan: &mut Plan, t: PlanTiming) {
        self.times_ms.push(t.solve_s * 1e3);
        self.cycles.push((input.ego, plan.clone()));
    }
    fn on_step(&mut self, _: &EgoState, step: &StepRecord, _: bool) {
        self.energy_j += step.energy_j;
        let (lead_pos, _) = self.sc.lead.at(step.time_s);
        self.min_gap_m = self.min_gap_m.min(lead_pos - step.pos_m);
    }
}

/// The mpc testbed's loop (`testbed::closed_loop`: the paper's grid, gear 0, the
/// lead at constant speed from its truth, whole control periods of `dur` s, a 1 s
/// budget), run directly so that a [`Timer`] can watch it. Returns the timer and
/// the distance driven [m].
fn timed_loop<'a>(
    veh: &Vehicle,
    sc: &'a Scenario,
    s: &mut dyn Strategy,
    dur: f64,
) -> (Timer<'a>, f64) {
    let g = LoopGrid::PAPER;
    let periods = (dur / g.control_period_s).floor();
    let spec = closed_loop::LoopSpec {
        grid: g,
        start: closed_loop::start_state(sc, veh, 0),
        end_time_s: sc.ego_start.time_s + periods * g.control_period_s,
        max_cycles: None,
        time_limit_s: 1.0,
    };
    let mut timer = Timer {
        sc,
        times_ms: vec![],
        cycles: vec![],
        energy_j: 0.0,
        min_gap_m: f64::INFINITY,
    };
    let mut predict = |obs: &Observation, _| truth_prediction(sc, obs.time_s);
    let end = closed_loop::run(sc, veh, s, &mut predict, &spec, &mut timer);
    (timer, end.pos_m - spec.start.pos_m)
}

fn pct(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * q).round() as usize]
}

fn run<S: Strategy>(name: &str, veh: &Vehicle, mut s: S, dur: f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let runs = std::env::var("RUNS").unwrap_or_else(|_| "paper-sumo/run-01".into());
    let mut times = vec![];
    let mut counts = BTreeMap::new();
    let (mut iters, mut qp_iters, mut fallbacks, mut shifts) = (vec![], vec![], 0.0, 0);
    let (mut energy_j, mut dist_m, mut min_gap) = (0.0, 0.0, f64::INFINITY);
    for run in runs.split(',') {
        let sc = load_scenario(&root.join(format!("scenarios/{run}/manifest.toml")))
            .unwrap_or_else(|e| panic!("{run}: {e}"));
        let (r, distance_m) = timed_loop(veh, &sc, &mut s, dur);
        times.extend_from_slice(&r.times_ms);
        for (ego, plan) in &r.cycles {
            *counts.entry(plan.status.as_str()).or_insert(0) += 1;
            if plan.status.as_str() != "optimal" {
                let x = |k: &str| plan.stats.extra.get(k).copied().unwrap_or(f64::NAN);
                eprintln!(
                    "  {run} t={:.1} s: {} after {} SQP iterations (sqp_status {}, violation {:.2e})",
                    ego.time_s,
                    plan.status.as_str(),
                    plan.stats.iterations,
                    x("sqp_status"),
                    x("sqp_violation")
                );
            }
            iters.push(plan.stats.iterations as f64);
            let qp = plan.stats.extra.get("qp_iterations").copied();
            qp_iters.push(qp.unwrap_or(f64::NAN));
            fallbacks += plan.stats.extra.get("qp_fallbacks").copied().unwrap_or(0.0);
        }
        // Shifts: changes of the gear the plant ran (the plans' first second).
        let ran: Vec<usize> = r
            .cycles
            .iter()
            .flat_map(|(_, plan)| plan.gear.iter().take(5).copied())
            .collect();
        shifts += ran.windows(2).filter(|w| w[0] != w[1]).count();
        energy_j += r.energy_j;
        dist_m += distance_m;
        min_gap = min_gap.min(r.min_gap_m);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    println!(
        "{name:28} {} cycles: plan p50 {:7.2} ms p95 {:7.2} p99 {:7.2} max {:7.2} ms | SQP it mean {:.1} p95 {:.0} | QP it/cycle {:.0}, fallbacks {fallbacks} | {:.2} Wh/km, {shifts} shifts | min gap {:.2} m | {counts:?}",
        times.len(),
        pct(&times, 0.5),
        pct(&times, 0.95),
        pct(&times, 0.99),
        pct(&times, 1.0),
        mean(&iters),
        pct(&iters, 0.95),
        mean(&qp_iters),
        energy_j / 3600.0 / (dist_m / 1000.0),
        min_gap,
    );
}

/// `NmpcSettings` from the `NMPC` environment variable (JSON merged over defaults).
fn nmpc_settings() -> NmpcSettings {
    match std::env::var("NMPC") {
        Ok(j) => serde_json::from_str(&j).unwrap_or_else(|e| panic!("NMPC: {e}")),
        Err(_) => NmpcSettings::default(),
    }
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dur: f64 = std::env::var("DUR")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    let ss = Vehicle::load(&root.join("vehicles/single-speed.toml")).expect("single-speed vehicle");
    let ts = Vehicle::load(&root.join("vehicles/three-speed.toml")).expect("three-speed vehicle");
    let want = |group: &str| which == "all" || which == group;
    if want("nmpc") {
        run(
            "nmpc single-speed",
            &ss,
            Nmpc::new(nmpc_settings().on_paper_loop().unwrap()),
            dur,
        );
        run(
            "nmpc three-speed (gear 1)",
            &ts,
            Nmpc::new(nmpc_settings().on_paper_loop().unwrap()),
            dur,
        );
    }
    if want("nmpc") || want("relaxed") {
        let hysteresis = std::env::var("HYST").ok().and_then(|h| h.parse().ok());
        let s = RelaxedNmpcSettings {
            nmpc: nmpc_settings(),
            shift_hysteresis: hysteresis.unwrap_or(RelaxedNmpcSettings::default().shift_hysteresis),
            ..Default::default()
        };
        run(
            "relaxed-nmpc three-speed",
            &ts,
            RelaxedNmpc::new(s.on_paper_loop().unwrap()),
            dur,
        );
    }
    if want("nmpc-osqp") {
        let mut s = ecoshift_strategies::nmpc::NmpcSettings::default();
        s.sqp.qp_backend = ecoshift_strategies::qp::QpBackendKind::Osqp;
        s.sqp.qp.preset = ecoshift_strategies::qp::TolerancePreset::Low;
        run(
            "nmpc single-speed (osqp)",
            &ss,
            Nmpc::new(s.on_paper_loop().unwrap()),
            dur,
        );
    }
    if want("enum") {
        run("enum single-speed", &ss, Enum::default(), dur);
        run("enum three-speed", &ts, Enum::default(), dur);
    }
    if want("miqp") {
        run("miqp single-speed", &ss, Miqp::default(), dur);
        run("miqp three-speed", &ts, Miqp::default(), dur);
    }
}
