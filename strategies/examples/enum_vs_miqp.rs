//! Measurement, not a check: how often `enum`'s gear choice differs from
//! `miqp`'s, and what that costs in MPC objective, on recorded control cycles.
//!
//! `cargo run --release -p ecoshift-strategies --example enum_vs_miqp -- DIR [TIME_LIMIT_S]`
//! (default DIR `strategies/tests/data/nlp_instances`, time limit 5 s per solve,
//! three-speed vehicle). Both start cold on each cycle (no previous plan), so the
//! comparison is about the solvers, not about their warm starts. A `miqp` that
//! stops at its time limit is marked: its objective is then only an upper bound,
//! and `enum` may beat it.

use ecoshift_models::recorded::read_dir;
use ecoshift_models::strategy::Strategy;
use ecoshift_models::Vehicle;
use ecoshift_strategies::enumerate::Enum;
use ecoshift_strategies::miqp::Miqp;
use std::path::{Path, PathBuf};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut args = std::env::args().skip(1);
    let dir = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("strategies/tests/data/nlp_instances"));
    let limit: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let veh = Vehicle::load(&root.join("vehicles/three-speed.toml")).expect("three-speed vehicle");
    let cycles = match read_dir(&dir) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    println!("| cycle | situation | miqp status | enum status | miqp gears (first 1 s) | enum gears | objective miqp | objective enum | enum − miqp (rel) |");
    println!("|---|---|---|---|---|---|---:|---:|---:|");
    let (mut differ, mut n, mut costs) = (0, 0, vec![]);
    for rec in &cycles {
        let mut input = rec.plan_input(&veh);
        input.time_limit_s = limit;
        let (mut m, mut e) = (Miqp::default(), Enum::default());
        m.prepare(&input);
        let pm = m.plan(&input);
        e.prepare(&input);
        let pe = e.plan(&input);
        let first = |g: &[usize]| {
            g.iter()
                .take(5)
                .map(|x| (x + 1).to_string())
                .collect::<Vec<_>>()
                .join("")
        };
        let (om, oe) = (pm.stats.objective, pe.stats.objective);
        let rel = match (om, oe) {
            (Some(a), Some(b)) => (b - a) / a.abs().max(1.0),
            _ => f64::NAN,
        };
        n += 1;
        if pm.gear.first() != pe.gear.first() {
            differ += 1;
        }
        if rel.is_finite() {
            costs.push(rel);
        }
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:+.2e} |",
            rec.id,
            rec.situation,
            pm.status.as_str(),
            pe.status.as_str(),
            first(&pm.gear),
            first(&pe.gear),
            om.map_or("-".into(), |v| format!("{v:.3}")),
            oe.map_or("-".into(), |v| format!("{v:.3}")),
            rel
        );
    }
    costs.sort_by(f64::total_cmp);
    let med = costs.get(costs.len() / 2).copied().unwrap_or(f64::NAN);
    println!(
        "\nsummary: {n} cycles, applied gear differs on {differ}; enum − miqp objective (rel): median {med:+.2e}, max {:+.2e}, min {:+.2e}",
        costs.last().copied().unwrap_or(f64::NAN),
        costs.first().copied().unwrap_or(f64::NAN)
    );
}
