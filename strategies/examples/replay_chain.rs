//! Diagnostics, not a check: replays a chain of recorded cycles (a directory,
//! in name order) through one `relaxed-nmpc` (or `nmpc`) so each cycle starts
//! warm from the one before, and prints each cycle's status and SQP figures.
//! `cargo run --release -p ecoshift-strategies --example replay_chain -- DIR VEHICLE [nmpc|relaxed-nmpc]`

use ecoshift_models::recorded::read_dir;
use ecoshift_models::strategy::Strategy;
use ecoshift_models::Vehicle;
use ecoshift_strategies::nmpc::{Nmpc, NmpcSettings, RelaxedNmpc, RelaxedNmpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::path::{Path, PathBuf};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let chain = read_dir(&PathBuf::from(&a[0])).expect("recorded cycles");
    let veh = Vehicle::load(&root.join(format!("vehicles/{}.toml", a[1]))).expect("vehicle");
    let trace = std::env::var_os("TRACE").is_some();
    let mut s: Box<dyn Strategy> = match a.get(2).map(String::as_str) {
        Some("nmpc") => {
            let mut st = NmpcSettings::default();
            st.sqp.trace = trace;
            Box::new(Nmpc::new(st.on_paper_loop().unwrap()))
        }
        _ => {
            let mut st = RelaxedNmpcSettings::default();
            st.nmpc.sqp.trace = trace;
            Box::new(RelaxedNmpc::new(st.on_paper_loop().unwrap()))
        }
    };
    for rec in &chain {
        let input = rec.plan_input(&veh);
        s.prepare(&input);
        let p = s.plan(&input);
        let x = |k: &str| p.stats.extra.get(k).copied().unwrap_or(f64::NAN);
        println!(
            "{} t={:.1}: {} after {} SQP iterations, sqp_status {}, violation {:.2e}, objective {:?}",
            rec.id, rec.ego.time_s, p.status.as_str(), p.stats.iterations,
            x("sqp_status"), x("sqp_violation"), p.stats.objective
        );
    }
}
