//! Records the `plan` input of one control cycle of `relaxed-nmpc` or `nmpc`
//! in the harness closed loop (UKF-PW predictor), and of the cycles before it,
//! so a test can replay the chain with the strategy's warm start carried.
//!
//!   cargo run --release -p ecoshift --example record_cycle -- \
//!       SCENARIO VEHICLE STRATEGY TIME_S CHAIN OUT_DIR
//!
//! e.g. `th55-like/run-01 three-speed relaxed-nmpc 452.5 3 DIR` writes the
//! cycles at 449.5 .. 452.5 s. Deterministic (the loop and predictor are).

use ecoshift::registry::PredictorKind;
use ecoshift::sim::{run_closed_loop_observed, LoopSettings};
use ecoshift_models::closed_loop::{LoopObserver, PlanTiming};
use ecoshift_models::recorded::{self, RecordedCycle};
use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::strategy::{Plan, PlanInput, Strategy};
use ecoshift_models::Vehicle;
use ecoshift_strategies::nmpc::{Nmpc, RelaxedNmpc, RelaxedNmpcSettings};
use ecoshift_strategies::settings::StrategySettings;
use std::path::{Path, PathBuf};

/// Watches the harness loop and keeps every `plan` input its strategy was given.
struct Recorder {
    seen: Vec<RecordedCycle>,
    scenario: String,
    captured_with: String,
}

impl LoopObserver for Recorder {
    fn on_plan(&mut self, cycle: usize, input: &PlanInput<'_>, _: &mut Plan, _: PlanTiming) {
        let rec = RecordedCycle::capture(
            input,
            &self.scenario,
            cycle,
            "recorded",
            &self.captured_with,
        );
        self.seen.push(rec);
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let [scn, veh_name, strategy, time, chain, out] = &a[..] else {
        return Err("usage: record_cycle SCENARIO VEHICLE STRATEGY TIME_S CHAIN OUT_DIR".into());
    };
    let (time, chain): (f64, usize) = (time.parse()?, chain.parse()?);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let sc = load_scenario(&root.join(format!("scenarios/{scn}/manifest.toml")))?;
    let veh = Vehicle::load(&root.join(format!("vehicles/{veh_name}.toml")))?;
    let mut inner: Box<dyn Strategy> = match strategy.as_str() {
        "nmpc" => Box::new(Nmpc::default()),
        "relaxed-nmpc" => Box::new(RelaxedNmpc::new(
            RelaxedNmpcSettings::default().on_paper_loop().unwrap(),
        )),
        s => return Err(format!("strategy {s}: expected nmpc or relaxed-nmpc").into()),
    };
    let mut rec = Recorder {
        seen: vec![],
        scenario: scn.clone(),
        captured_with: format!("{veh_name} {strategy}"),
    };
    let mut pred = PredictorKind::UkfPw.build(&sc);
    run_closed_loop_observed(
        &sc,
        &veh,
        inner.as_mut(),
        pred.as_mut(),
        &LoopSettings::default(),
        &mut [&mut rec],
    );
    let at = rec
        .seen
        .iter()
        .position(|r| (r.ego.time_s - time).abs() < 1e-6)
        .ok_or_else(|| format!("no cycle at t = {time} s"))?;
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out)?;
    for r in &rec.seen[at.saturating_sub(chain)..=at] {
        recorded::write(&out.join(format!("{}.json", r.id)), r)?;
        println!(
            "{} t={:.1} s v={:.2} m/s",
            r.id, r.ego.time_s, r.ego.speed_m_s
        );
    }
    Ok(())
}
