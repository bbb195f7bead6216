//! Records the NLP comparison set: runs `nmpc` (SQP) in the harness's closed loop
//! (UKF-PW predictor, signals observed as in experiments) on a few scenarios,
//! labels every control cycle with what the ego was doing, and writes a spread
//! of them per label as `RecordedCycle` files.
//!
//!   cargo run --release -p ecoshift --example record_nlp_instances -- OUT_DIR
//!
//! The committed set (strategies/tests/data/nlp_instances/) was written by this;
//! deterministic (the loop and the predictor are), so re-running reproduces it.

use ecoshift::registry::PredictorKind;
use ecoshift::sim::{run_closed_loop_observed, LoopSettings};
use ecoshift_models::closed_loop::{LoopObserver, PlanTiming};
use ecoshift_models::recorded::{self, RecordedCycle};
use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::scenario::Phase;
use ecoshift_models::strategy::{Plan, PlanInput};
use ecoshift_models::Vehicle;
use ecoshift_strategies::nmpc::Nmpc;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Watches the harness loop and captures every `plan` input of its strategy.
struct Recorder {
    seen: Vec<(String, RecordedCycle)>,
    scenario: String,
    captured_with: String,
}

/// What the ego is doing (the first matching label).
fn situation(input: &PlanInput<'_>) -> &'static str {
    let e = &input.ego;
    let red_ahead = input.signals.iter().any(|s| {
        let d = s.pos_m - e.pos_m;
        d > 0.0 && d < 150.0 && s.phase != Phase::Green
    });
    let gap = input.lead.pos_m[0] - e.pos_m;
    if e.speed_m_s < 0.2 {
        "stop"
    } else if e.speed_m_s < 5.0 && e.accel_m_s2 > 0.3 {
        "launch"
    } else if red_ahead && e.speed_m_s > 2.0 {
        "red-light-approach"
    } else if e.accel_m_s2 < -0.5 {
        "braking"
    } else if e.accel_m_s2.abs() < 0.15 && e.speed_m_s > 8.0 && gap > 30.0 {
        "cruise"
    } else {
        "following"
    }
}

impl LoopObserver for Recorder {
    fn on_plan(&mut self, cycle: usize, input: &PlanInput<'_>, _: &mut Plan, _: PlanTiming) {
        let sit = situation(input);
        let rec = RecordedCycle::capture(input, &self.scenario, cycle, sit, &self.captured_with);
        self.seen.push((sit.into(), rec));
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .ok_or("usage: record_nlp_instances OUT_DIR")?,
    );
    std::fs::create_dir_all(&out)?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // (scenario, vehicle, cycles to run, instances per label)
    let runs = [
        ("paper-sumo/run-01", "single-speed", 240, 2),
        ("paper-sumo/run-02", "single-speed", 240, 1),
        ("th55-like/run-01", "single-speed", 240, 1),
        ("cycles/udds", "single-speed", 200, 1),
        ("paper-sumo/run-03", "three-speed", 200, 1),
    ];
    let mut written = 0;
    for (scn, veh_name, cycles, per_label) in runs {
        let sc = load_scenario(&root.join(format!("scenarios/{scn}/manifest.toml")))?;
        let veh = Vehicle::load(&root.join(format!("vehicles/{veh_name}.toml")))?;
        let mut nmpc = Nmpc::default();
        let mut rec = Recorder {
            seen: vec![],
            scenario: scn.into(),
            captured_with: format!("{veh_name} nmpc"),
        };
        let mut pred = PredictorKind::UkfPw.build(&sc);
        let ls = LoopSettings {
            max_cycles: Some(cycles),
            ..Default::default()
        };
        run_closed_loop_observed(&sc, &veh, &mut nmpc, pred.as_mut(), &ls, &mut [&mut rec]);
        let mut by_label: BTreeMap<String, Vec<RecordedCycle>> = BTreeMap::new();
        for (l, r) in rec.seen {
            by_label.entry(l).or_default().push(r);
        }
        for (label, list) in &by_label {
            // Spread: evenly spaced occurrences (skipping the first cycle, a cold start).
            let list: Vec<_> = list.iter().filter(|r| r.cycle > 0).collect();
            for i in 0..per_label.min(list.len()) {
                let r = list[(2 * i + 1) * list.len() / (2 * per_label)];
                recorded::write(&out.join(format!("{}.json", r.id)), r)?;
                println!(
                    "{:40} {label:20} v={:5.2} a={:6.2}",
                    r.id, r.ego.speed_m_s, r.ego.accel_m_s2
                );
                written += 1;
            }
        }
    }
    println!("{written} instances written to {}", out.display());
    Ok(())
}
