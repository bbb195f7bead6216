//! `bench --shard K/N` then `bench --gather`: the gathered tables equal a
//! single-process bench's, apart from the timing columns; a gather with runs
//! missing fails and names them (unless partial gathers are allowed).

use ecoshift::experiment::Experiment;
use ecoshift::registry::StrategyKind;
use ecoshift::results::{Paths, ResultsDir};
use ecoshift::runner::{gather_experiment, run_experiment, BenchOptions};
use ecoshift::shard::read_shard_records;
use ecoshift::shard::Shard;
use ecoshift_tests::{repo, scratch};
use std::collections::BTreeSet;
use std::path::Path;

/// Measured wall times (and the count of solves over the budget): the only
/// columns allowed to differ between two benches of deterministic strategies.
const TIMING: &[&str] = &[
    "wall_s",
    "solve_mean_ms",
    "solve_p50_ms",
    "solve_p95_ms",
    "solve_p99_ms",
    "solve_max_ms",
    "build_mean_ms",
    "over_budget",
    "build_s",
    "solve_s",
];

/// The follower and dp on one SUMO run, both vehicles: 4 fast, deterministic runs.
fn experiment() -> Experiment {
    let mut exp = Experiment::load(&repo().join("experiments/quick.toml")).unwrap();
    exp.suites = vec!["paper-sumo/run-01".into()];
    exp.strategies
        .retain(|s| matches!(s.kind, StrategyKind::Follower | StrategyKind::Dp));
    assert_eq!(exp.strategies.len(), 2);
    exp
}

fn opts(shard: Option<Shard>) -> BenchOptions {
    BenchOptions {
        rerun: false,
        jobs: 2,
        progress: false,
        shard,
    }
}

/// A CSV table without its timing columns: (header, rows).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_owned).collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !TIMING.contains(&header[i].as_str()))
        .collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            keep.iter().map(|&i| rec[i].to_owned()).collect()
        })
        .collect();
    (keep.iter().map(|&i| header[i].clone()).collect(), rows)
}

#[test]
fn shards_then_gather_equal_a_single_process_bench() {
    let exp = experiment();
    let single = Paths {
        root: repo(),
        out: scratch("shard-single"),
    };
    let s = run_experiment(&exp, &single, &opts(None)).unwrap();
    assert_eq!((s.total, s.failed), (4, 0));

    let sharded = Paths {
        root: repo(),
        out: scratch("shard-three"),
    };
    let dir = sharded.results("quick");
    let n = 3;
    let first = run_experiment(&exp, &sharded, &opts(Some(Shard { index: 1, count: n }))).unwrap();
    assert!(first.total >= 1);
    assert!(
        !dir.join("runs.csv").exists() && !dir.join("cycles.csv").exists(),
        "a shard must not write the gathered tables"
    );
    // Gathering now must fail and name the missing runs.
    let err = gather_experiment(&exp, &sharded, false)
        .unwrap_err()
        .to_string();
    assert!(err.contains("runs have no results"), "{err}");
    assert!(
        !dir.join("runs.csv").exists(),
        "a failed gather wrote tables"
    );
    let partial = gather_experiment(&exp, &sharded, true).unwrap();
    assert_eq!(partial.missing.len(), 4 - first.total);
    for k in &partial.missing {
        assert!(err.contains(k.as_str()), "{k} not named in: {err}");
    }

    for k in 2..=n {
        run_experiment(&exp, &sharded, &opts(Some(Shard { index: k, count: n }))).unwrap();
    }
    // Every run in exactly one shard.
    let records = read_shard_records(&ResultsDir::new(&sharded, "quick"));
    assert_eq!(records.len(), n);
    assert!(records.iter().all(|r| r.finished));
    let all: Vec<&String> = records.iter().flat_map(|r| &r.keys).collect();
    let set: BTreeSet<&String> = all.iter().copied().collect();
    assert_eq!((all.len(), set.len()), (4, 4));

    let g = gather_experiment(&exp, &sharded, false).unwrap();
    assert!(g.missing.is_empty());
    for f in ["runs.csv", "cycles.csv"] {
        let (ha, ra) = table(&single.results("quick").join(f));
        let (hb, rb) = table(&dir.join(f));
        assert_eq!(ha, hb, "{f}: columns");
        assert_eq!(ra.len(), rb.len(), "{f}: rows");
        for (i, (a, b)) in ra.iter().zip(&rb).enumerate() {
            assert_eq!(a, b, "{f}: row {i}");
        }
    }
    ecoshift::report::write_report(&sharded, "quick", false).unwrap();
    assert!(sharded.reports("quick").join("report.md").is_file());

    // A killed shard loses only its unfinished runs: drop one summary, rerun that
    // shard only, and the gather is complete and unchanged again.
    let victim = &records[0].keys[0];
    std::fs::remove_file(dir.join("runs").join(victim).join("summary.json")).unwrap();
    let err = gather_experiment(&exp, &sharded, false)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains(victim.as_str()) && err.contains(&format!("shard {}", records[0].shard)),
        "{err}"
    );
    let k: Shard = records[0].shard.parse().unwrap();
    let again = run_experiment(&exp, &sharded, &opts(Some(k))).unwrap();
    assert_eq!(again.ran, 1);
    gather_experiment(&exp, &sharded, false).unwrap();
    let (_, ra) = table(&single.results("quick").join("runs.csv"));
    let (_, rb) = table(&dir.join("runs.csv"));
    assert_eq!(ra, rb);
}
