//! Criterion wall-time benchmark on the recorded instance set, for people (the
//! CI gates use work and instruction counts instead, see `benches/gates.toml`):
//! one replayed solve (`prepare` + `plan` on a fresh strategy) per configuration
//! of `benches/gates.toml` and instance, with the same settings and node limits
//! as the work-count gate.
//!
//! `cargo bench -p ecoshift --bench recorded` measures the instruction gate's
//! representative instances; `ECOSHIFT_BENCH_ALL=1` every recorded instance;
//! `ECOSHIFT_BENCH_CONFIG=<name>` one configuration. Compare two commits with
//! criterion's baselines: `-- --save-baseline before` on the first, then
//! `-- --baseline before` on the second.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use ecoshift::gate::{replay, GateFile};
use ecoshift_models::recorded;
use ecoshift_models::Vehicle;
use std::path::Path;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let gates = GateFile::load(&root.join("benches/gates.toml")).unwrap();
    let set = recorded::read_dir(&root.join(&gates.work.instances)).unwrap();
    let all = std::env::var_os("ECOSHIFT_BENCH_ALL").is_some();
    let only = std::env::var("ECOSHIFT_BENCH_CONFIG").ok();
    let picked: Vec<_> = set
        .iter()
        .filter(|r| all || gates.instructions.instances.contains(&r.id))
        .collect();
    for cfg in &gates.configs {
        if only.as_ref().is_some_and(|o| o != &cfg.name) {
            continue;
        }
        let veh =
            Vehicle::load(&root.join("vehicles").join(format!("{}.toml", cfg.vehicle))).unwrap();
        let mut g = c.benchmark_group(&cfg.name);
        g.sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(3));
        for rec in &picked {
            g.bench_with_input(BenchmarkId::from_parameter(&rec.id), rec, |b, rec| {
                b.iter(|| {
                    let mut st = cfg.build(false).unwrap();
                    replay(st.as_mut(), rec, &veh, gates.work.time_limit_s)
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
