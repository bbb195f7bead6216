//! Diagnostics, not a check: the SQP's per-iteration trace (objective, violation,
//! step, KKT residual, line-search step, merit penalty) on one recorded cycle.
//! `cargo run --release -p ecoshift-strategies --example nmpc_trace -- [CYCLE.json] [VEHICLE]`
//! (defaults: `benches/instances/paper-sumo-run-01-c0085.json`, a red-light
//! approach, and `single-speed`).

use ecoshift_models::recorded::read;
use ecoshift_models::strategy::Strategy;
use ecoshift_models::Vehicle;
use ecoshift_strategies::nmpc::{Nmpc, NmpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::path::{Path, PathBuf};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("benches/instances/paper-sumo-run-01-c0085.json"));
    let veh_name = args.next().unwrap_or_else(|| "single-speed".into());
    let (rec, veh) = match (
        read(&path),
        Vehicle::load(&root.join(format!("vehicles/{veh_name}.toml"))),
    ) {
        (Ok(r), Ok(v)) => (r, v),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut settings = NmpcSettings::default();
    settings.sqp.trace = true;
    let mut nmpc = Nmpc::new(settings.on_paper_loop().unwrap());
    let input = rec.plan_input(&veh);
    nmpc.prepare(&input);
    let plan = nmpc.plan(&input);
    println!(
        "{} ({}): {} after {} SQP iterations, objective {:?}",
        rec.id,
        rec.situation,
        plan.status.as_str(),
        plan.stats.iterations,
        plan.stats.objective
    );
}
