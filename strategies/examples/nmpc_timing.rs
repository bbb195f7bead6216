//! Measurement, not a check: `cargo run --release -p ecoshift-strategies --example
//! nmpc_timing [all|nmpc|nmpc-osqp|enum|miqp]` (env `DUR` = seconds of the run). Per-cycle
//! `plan()` wall time (p50/p95), iterations and statuses of `nmpc`,
//! `relaxed-nmpc`, `enum` and `miqp` in the mpc testbed's closed loop behind
//! the recorded lead of `paper-sumo/run-01`. Speed is judged by criterion
//! benchmarks; this prints figures for the report.

use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::strategy::{Plan, PlanInput, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::enumerate::Enum;
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::testbed::closed_loop;
use ecoshift_strategies::nmpc::{Nmpc, RelaxedNmpc};
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

struct Timed<S> {
    inner: S,
    times: Vec<f64>,
}
impl<S: Strategy> Strategy for Timed<S> {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        self.inner.prepare(input)
    }
    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let t = Instant::now();
        let p = self.inner.plan(input);
        self.times.push(t.elapsed().as_secs_f64() * 1e3);
        p
    }
}

fn pct(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * q).round() as usize]
}

fn run<S: Strategy>(name: &str, veh: &Vehicle, s: S, dur: f64) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let sc = load_scenario(&root.join("scenarios/paper-sumo/run-01/manifest.toml")).unwrap();
    let mut t = Timed {
        inner: s,
        times: vec![],
    };
    let r = closed_loop(veh, &sc, &mut t, dur, 1.0);
    let mut counts = BTreeMap::new();
    let mut iters = vec![];
    for c in &r.cycles {
        *counts.entry(c.plan.status.as_str()).or_insert(0) += 1;
        iters.push(c.plan.stats.iterations as f64);
    }
    println!(
        "{name:28} {} cycles: plan p50 {:7.2} ms p95 {:7.2} ms max {:7.2} ms | iterations p50 {:.0} p95 {:.0} | {:.1} Wh/km | min gap {:.2} m | {counts:?}",
        r.cycles.len(),
        pct(&t.times, 0.5),
        pct(&t.times, 0.95),
        pct(&t.times, 1.0),
        pct(&iters, 0.5),
        pct(&iters, 0.95),
        r.energy_j / 3600.0 / (r.distance_m / 1000.0),
        r.min_gap_m,
    );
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
        run("nmpc single-speed", &ss, Nmpc::default(), dur);
        run("nmpc three-speed (gear 1)", &ts, Nmpc::default(), dur);
        run(
            "relaxed-nmpc three-speed",
            &ts,
            RelaxedNmpc::new(Default::default()),
            dur,
        );
    }
    if want("nmpc-osqp") {
        let mut s = ecoshift_strategies::nmpc::NmpcSettings::default();
        s.sqp.qp_backend = ecoshift_strategies::qp::QpBackendKind::Osqp;
        s.sqp.qp.preset = ecoshift_strategies::qp::TolerancePreset::Low;
        run("nmpc single-speed (osqp)", &ss, Nmpc::new(s), dur);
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
