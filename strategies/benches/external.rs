//! Criterion benchmark of the external-controller protocol's overhead: one
//! `plan` call of strategy `external` (encode the cycle, write it to the child,
//! the child parses it and replies, read and parse the plan) against
//! `tests/external/controller.py echo`, a Python controller that does nothing
//! else, on recorded cycles of `benches/instances/`. The target is a
//! round trip <= 0.5 ms p50; compare with the Python NMPC's own solve time.

use criterion::{criterion_group, criterion_main, Criterion};
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::recorded;
use ecoshift_models::strategy::Strategy;
use ecoshift_models::Vehicle;
use ecoshift_strategies::external::{External, ExternalSettings};
use std::path::Path;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let veh = Vehicle::load(&root.join("vehicles/single-speed.toml")).expect("vehicle loads");
    let script = root.join("tests/external/controller.py");
    let settings = ExternalSettings {
        command: vec![
            "python3".into(),
            script.display().to_string(),
            "echo".into(),
        ],
        ..ExternalSettings::default()
    };
    settings.validate().expect("settings");
    let mut group = c.benchmark_group("external_round_trip");
    group
        .sample_size(50)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    for id in ["paper-sumo-run-01-c0007", "paper-sumo-run-01-c0085"] {
        let cycle = recorded::read(&root.join(format!("benches/instances/{id}.json")))
            .expect("recorded cycle");
        let mut ext = External::new(settings.clone(), LoopGrid::PAPER);
        ext.begin(&veh, 1.0);
        assert!(ext.fault().is_none(), "{:?}", ext.fault());
        let input = cycle.plan_input(&veh);
        group.bench_function(id, |b| b.iter(|| ext.plan(&input)));
        assert!(ext.fault().is_none(), "{:?}", ext.fault());
        ext.finish();
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
