//! Criterion benchmark of the `dp` solve (stage-cost table, backward recursion and
//! trajectory extraction) on `paper-sumo/run-01` (~130 s) for both vehicles and
//! both presets; the aim is <= 20 s per 130 s run on this 2-core machine.
//! `th55-like/run-01` (~18 min) at the coarse preset is included when present.

use criterion::{criterion_group, criterion_main, Criterion};
use ecoshift_models::plant::EgoState;
use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::Vehicle;
use ecoshift_strategies::dp::{DpSettings, DpSolution};
use ecoshift_strategies::settings::StrategySettings;
use std::path::Path;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut group = c.benchmark_group("dp_solve");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20))
        .warm_up_time(Duration::from_secs(1));
    let cases = [
        ("paper-sumo/run-01", "coarse"),
        ("paper-sumo/run-01", "fine"),
        ("th55-like/run-01", "coarse"),
    ];
    for (scenario, preset) in cases {
        let path = root.join("scenarios").join(scenario).join("manifest.toml");
        if !path.exists() {
            eprintln!("skipping {scenario}: not generated");
            continue;
        }
        let sc = load_scenario(&path).expect("scenario loads");
        for vname in ["single-speed", "three-speed"] {
            let veh = Vehicle::load(&root.join("vehicles").join(format!("{vname}.toml")))
                .expect("vehicle loads");
            let start = EgoState {
                time_s: sc.ego_start.time_s,
                pos_m: sc.ego_start.pos_m,
                speed_m_s: sc.ego_start.speed_m_s,
                accel_m_s2: 0.0,
                soc: veh.config.battery.initial_soc,
                gear: 0,
            };
            let settings = match preset {
                "fine" => DpSettings::fine(),
                _ => DpSettings::coarse(),
            }
            .on_paper_loop()
            .expect("a preset resolves");
            group.bench_function(format!("{scenario}/{vname}/{preset}"), |b| {
                b.iter(|| {
                    DpSolution::solve(&settings, &veh, &sc.lead, sc.end_time_s, start)
                        .expect("solves")
                        .predicted_energy_j
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
