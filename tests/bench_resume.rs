//! `bench`: results land as tables, a second run resumes, and an interrupted run
//! (a run whose summary never got written) is redone to the same numbers.

use ecoshift::experiment::Experiment;
use ecoshift::results::Paths;
use ecoshift::resume::read_summaries;
use ecoshift::runner::{run_experiment, BenchOptions};
use ecoshift_tests::{repo, scratch};

fn quick_paths(name: &str) -> Paths {
    Paths {
        root: repo(),
        out: scratch(name),
    }
}

/// `experiments/quick.toml` cut down to the follower on the drive cycles, so the
/// test exercises the runner, not the solvers.
fn small_experiment() -> Experiment {
    let mut exp = Experiment::load(&repo().join("experiments/quick.toml")).unwrap();
    exp.suites = vec!["cycles".into()];
    exp.strategies
        .retain(|s| s.kind == ecoshift::registry::StrategyKind::Follower);
    assert_eq!(exp.strategies.len(), 1);
    exp
}

fn opts(rerun: bool) -> BenchOptions {
    BenchOptions {
        rerun,
        jobs: 2,
        progress: false,
        shard: None,
    }
}

#[test]
fn bench_writes_tables_resumes_and_recovers_from_interruption() {
    let paths = quick_paths("resume");
    let exp = small_experiment();
    let first = run_experiment(&exp, &paths, &opts(false)).unwrap();
    assert_eq!(first.failed, 0);
    assert!(first.ran >= 4 && first.skipped == 0);
    let dir = paths.results("quick");
    for f in [
        "runs.parquet",
        "runs.csv",
        "cycles.parquet",
        "cycles.csv",
        "experiment.toml",
        "provenance.json",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let before = read_summaries(&paths, "quick").unwrap();

    let second = run_experiment(&exp, &paths, &opts(false)).unwrap();
    assert_eq!(second.ran, 0, "a second bench must resume everything");

    // Simulate a kill mid-run: the summary is written last, so drop one.
    let victim = &before[0].key;
    std::fs::remove_file(dir.join("runs").join(victim).join("summary.json")).unwrap();
    let third = run_experiment(&exp, &paths, &opts(false)).unwrap();
    assert_eq!(third.ran, 1);
    let after = read_summaries(&paths, "quick").unwrap();
    assert_eq!(before.len(), after.len());
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(a.key, b.key);
        assert_eq!(a.metrics.energy_wh, b.metrics.energy_wh, "{}", a.key);
    }
    ecoshift::report::write_report(&paths, "quick", false).unwrap();
    assert!(paths.reports("quick").join("report.md").is_file());
}

#[test]
fn a_failing_run_is_a_row_not_a_crash() {
    let paths = quick_paths("failing");
    let mut exp = small_experiment();
    exp.name = "broken".into();
    exp.vehicles = vec!["no-such-vehicle".into()];
    let s = run_experiment(&exp, &paths, &opts(false)).unwrap();
    assert_eq!(s.failed, s.ran);
    let rows = read_summaries(&paths, "broken").unwrap();
    assert!(
        !rows.is_empty()
            && rows
                .iter()
                .all(|r| !r.ok && r.error.contains("no-such-vehicle"))
    );
    // Failures are charged the time limit.
    assert!(rows.iter().all(|r| r.metrics.solve_p50_ms == 1000.0));
}
