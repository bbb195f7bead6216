//! Measurement, not a check: the `miqp` strategy on every recorded instance,
//! cold (no previous plan) with the recorded 1 s budget, as the closed loop
//! calls it. Prints one row per instance and a summary: relaxations per second,
//! nodes, the certified gap (p50 / p90 / max) and statuses.
//!
//! `cargo run --release -p ecoshift-strategies --example miqp_realtime -- [VEHICLE] [BUDGET_S]`
//! (defaults: three-speed, 1 s). `MIQP_SETTINGS='{"seeds": {"dp_mpc": false}}'`
//! merges a JSON patch over the default settings (any `MpcSettings` field), so
//! the same source also measures an older tree that lacks a field.

use ecoshift_models::recorded::read_dir;
use ecoshift_models::strategy::Strategy;
use ecoshift_models::Vehicle;
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_strategies::settings::StrategySettings;
use serde_json::Value;
use std::path::Path;
use std::time::Instant;

fn merge(base: &mut Value, patch: Value) {
    match (base, patch) {
        (Value::Object(b), Value::Object(p)) => {
            for (k, v) in p {
                merge(b.entry(k).or_insert(Value::Null), v);
            }
        }
        (b, p) => *b = p,
    }
}

fn pct(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut args = std::env::args().skip(1);
    let vehicle = args.next().unwrap_or_else(|| "three-speed".into());
    let budget: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let settings = match std::env::var("MIQP_SETTINGS") {
        Err(_) => MpcSettings::default(),
        Ok(patch) => {
            let mut json = serde_json::to_value(MpcSettings::default()).expect("settings as JSON");
            // JSON has no infinity: the unlimited B&B clock reads back as null.
            json["bnb"]["time_limit_s"] = 1e9.into();
            merge(
                &mut json,
                serde_json::from_str(&patch).expect("MIQP_SETTINGS: JSON"),
            );
            serde_json::from_value(json).expect("MIQP_SETTINGS: settings")
        }
    };
    let veh = Vehicle::load(&root.join(format!("vehicles/{vehicle}.toml"))).expect("vehicle");
    let cycles = read_dir(&root.join("benches/instances")).expect("instances");
    println!("| id | status | objective | gap % | nodes | relax | solve ms | relax/s |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|");
    let (mut rate, mut gaps, mut nodes) = (vec![], vec![], vec![]);
    let mut statuses = std::collections::BTreeMap::<String, usize>::new();
    for rec in &cycles {
        let mut input = rec.plan_input(&veh);
        input.time_limit_s = budget;
        let mut m = Miqp::new(settings.clone().on_paper_loop().unwrap());
        m.prepare(&input);
        let t = Instant::now();
        let plan = m.plan(&input);
        let s = t.elapsed().as_secs_f64();
        let st = &plan.stats;
        let r = st.relaxations as f64 / s;
        rate.push(r);
        nodes.push(st.nodes as f64);
        let gap = st.mip_gap.unwrap_or(f64::INFINITY);
        gaps.push(gap);
        *statuses.entry(format!("{:?}", plan.status)).or_default() += 1;
        println!(
            "| {} | {:?} | {} | {:.3} | {} | {} | {:.0} | {:.1} |",
            rec.id,
            plan.status,
            st.objective.map_or("-".into(), |f| format!("{f:.4}")),
            100.0 * gap,
            st.nodes,
            st.relaxations,
            1e3 * s,
            r
        );
    }
    for v in [&mut rate, &mut gaps, &mut nodes] {
        v.sort_by(f64::total_cmp);
    }
    println!(
        "\n{vehicle}, {} instances, budget {budget} s: relaxations/s p50 {:.1}; nodes p50 {:.0}; \
         certified gap p50 {:.3} %, p90 {:.3} %, max {:.3} %; within 1 %: {}; statuses {:?}",
        cycles.len(),
        pct(&rate, 0.5),
        pct(&nodes, 0.5),
        100.0 * pct(&gaps, 0.5),
        100.0 * pct(&gaps, 0.9),
        100.0 * gaps[gaps.len() - 1],
        gaps.iter().filter(|&&g| g <= 0.01).count(),
        statuses
    );
}
