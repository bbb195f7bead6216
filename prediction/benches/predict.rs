//! One prediction of the lead over 10 s on the 0.2 s grid: `ukf-pw` (filter
//! update: time update over 1 s, grid move, measurement update; then the
//! propagation) and `cf-rollout` (parameter update, then the nine-member IDM
//! ensemble over the observed chain). Each is warmed up on a synthetic
//! signalized platoon (all vehicles connected, the light red ahead) so the
//! measured call is a typical one.
//!
//! Two measurements of the same call: wall time (criterion's default) and the
//! thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), because the build machine is
//! shared and wall time there includes time spent descheduled.

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use ecoshift_models::prediction::{Observation, Predictor};
use ecoshift_models::scenario::observe::observe;
use ecoshift_prediction::eval::{ego_reference, with_cv_share, EvalSettings};
use ecoshift_prediction::{CfRollout, PwConfig, UkfPw};

#[path = "../tests/common/mod.rs"]
mod common;

/// Thread CPU time in nanoseconds.
struct CpuTime;

fn thread_cpu_ns() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec into the pointer we own.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

impl Measurement for CpuTime {
    type Intermediate = f64;
    type Value = f64;
    fn start(&self) -> f64 {
        thread_cpu_ns()
    }
    fn end(&self, i: f64) -> f64 {
        thread_cpu_ns() - i
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, v: &f64) -> f64 {
        *v
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NsFormatter
    }
}

struct NsFormatter;

impl ValueFormatter for NsFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (d, unit) = if typical < 1e3 {
            (1.0, "ns (cpu)")
        } else if typical < 1e6 {
            (1e3, "µs (cpu)")
        } else {
            (1e6, "ms (cpu)")
        };
        values.iter_mut().for_each(|v| *v /= d);
        unit
    }
    fn scale_throughputs(&self, _: f64, _: &Throughput, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v = 1e9 / *v);
        "calls/s (cpu)"
    }
    fn scale_for_machines(&self, _: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn warmed_up<P: Predictor>(mut p: P) -> (P, Observation) {
    let sc = with_cv_share(&common::Platoon::default().scenario(), 1.0, 1);
    let set = EvalSettings::default();
    let t_bench = 30.0;
    for k in 0..t_bench as usize {
        let t = k as f64;
        let (ep, ev) = ego_reference(&sc, t, &set);
        p.predict(&observe(&sc, t, ep, ev), 10.0, 0.2);
    }
    let (ep, ev) = ego_reference(&sc, t_bench, &set);
    let obs = observe(&sc, t_bench, ep, ev);
    assert!(!obs.connected.is_empty() && !obs.signals.is_empty());
    (p, obs)
}

/// Each predictor's typical call, timed by `c`'s measurement (`what`: its name).
fn predictors<M: Measurement + 'static>(c: &mut Criterion<M>, what: &str) {
    let (ukf, obs) = warmed_up(UkfPw::new(PwConfig::default()));
    c.bench_function(&format!("ukf-pw predict (update + 10 s) {what}"), |b| {
        b.iter_batched(
            || ukf.clone(),
            |mut q| q.predict(&obs, 10.0, 0.2),
            BatchSize::SmallInput,
        )
    });
    let (cf, obs) = warmed_up(CfRollout::default());
    c.bench_function(&format!("cf-rollout predict (update + 10 s) {what}"), |b| {
        b.iter_batched(
            || cf.clone(),
            |mut q| q.predict(&obs, 10.0, 0.2),
            BatchSize::SmallInput,
        )
    });
}

fn wall(c: &mut Criterion) {
    predictors(c, "wall");
}

fn cpu(c: &mut Criterion<CpuTime>) {
    predictors(c, "cpu");
}

criterion_group! {
    name = wall_time;
    config = Criterion::default().sample_size(50);
    targets = wall
}
criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(CpuTime).sample_size(50);
    targets = cpu
}
criterion_main!(wall_time, cpu_time);
