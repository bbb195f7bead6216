//! `ecoshift report` reports complete results only (issue 27): it fails, writing
//! nothing, for an experiment that does not exist, a results folder that is
//! absent or holds no completed run, or one missing runs of the experiment (a run
//! whose summary.json was deleted included), naming what is missing; with
//! `--allow-partial` the report lists the missing runs at its top. A report
//! removes the figures it did not draw this time.

mod common;
use common::repo;

use ecoshift::registry::StrategyKind;
use ecoshift::results::{file::EXPECTED_RUNS, Paths};
use ecoshift::resume::read_summaries;
use std::path::Path;
use std::process::Command;

/// `ecoshift --root <repo> --out <out> <args>`: (exit code, stdout, stderr).
fn ecoshift(out: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_ecoshift"))
        .arg("--root")
        .arg(repo())
        .arg("--out")
        .arg(out)
        .args(args)
        .env_remove("ECOSHIFT_ROOT")
        .env_remove("ECOSHIFT_OUT")
        .output()
        .expect("run ecoshift");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn no_experiment_or_no_results_fails_and_writes_no_report() {
    let out = tempfile::tempdir().unwrap();
    let (code, _, err) = ecoshift(out.path(), &["report", "nonexistent"]);
    assert_eq!(code, 1, "{err}");
    for needle in [
        "experiments/nonexistent.toml",
        "experiments: ",
        "quick",
        "paper",
    ] {
        assert!(err.contains(needle), "`{needle}` not in: {err}");
    }
    assert!(!out.path().join("reports/nonexistent").exists());

    // A real experiment without results: a fresh clone's `report quick`.
    let (code, _, err) = ecoshift(out.path(), &["report", "quick"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("results/quick") && err.contains("bench quick"),
        "{err}"
    );
    // An empty results folder: nothing to report, even with --allow-partial.
    std::fs::create_dir_all(out.path().join("results/quick")).unwrap();
    let (code, _, err) = ecoshift(out.path(), &["report", "quick", "--allow-partial"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no completed runs"), "{err}");
    assert!(
        !out.path().join("reports").exists(),
        "a failed report wrote"
    );
}

/// `experiments/quick.toml` cut to the follower on the drive cycles (4 runs).
fn bench(out: &Path) -> Paths {
    let mut exp = common::quick();
    exp.suites = vec!["cycles".into()];
    exp.strategies.retain(|s| s.kind == StrategyKind::Follower);
    let (paths, s) = common::bench(&exp, out, 2);
    assert_eq!((s.total, s.failed), (4, 0));
    paths
}

#[test]
fn missing_runs_fail_the_report_unless_partial_which_lists_them_and_stale_figures_go() {
    let out = tempfile::tempdir().unwrap();
    let paths = bench(out.path());
    let rows = read_summaries(&paths, "quick").unwrap();
    let victim = rows[1].key.clone();
    let summary = paths
        .results("quick")
        .join("runs")
        .join(&victim)
        .join("summary.json");
    std::fs::remove_file(&summary).unwrap();
    // A figure an earlier report drew that this experiment cannot draw.
    let figures = paths.reports("quick").join("figures");
    std::fs::create_dir_all(&figures).unwrap();
    let stale = figures.join("performance_profiles.png");
    std::fs::write(&stale, b"old").unwrap();
    let md_path = paths.reports("quick").join("report.md");

    let (code, _, err) = ecoshift(out.path(), &["report", "quick"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("1 of 4 runs") && err.contains(&victim) && err.contains("--allow-partial"),
        "{err}"
    );
    assert!(!md_path.exists(), "a refused report was written");

    // Results from before expected_runs.json: the recorded experiment.toml is
    // expanded instead, to the same keys.
    std::fs::remove_file(paths.results("quick").join(EXPECTED_RUNS)).unwrap();
    let e = format!(
        "{:#}",
        ecoshift::report::write_report(&paths, "quick", false).unwrap_err()
    );
    assert!(e.contains("1 of 4 runs") && e.contains(&victim), "{e}");

    let (code, stdout, err) = ecoshift(out.path(), &["report", "quick", "--allow-partial"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("partial: 1 of 4 runs missing"), "{stdout}");
    let md = std::fs::read_to_string(&md_path).unwrap();
    let top = &md[..md.find("## Energy").expect("energy table")];
    assert!(
        top.contains("Partial results") && top.contains("1 of the experiment's 4 runs"),
        "{top}"
    );
    assert!(top.contains(&format!("`{victim}`")), "{top}");
    assert!(md.contains("3 runs, 0 failed"), "{md}");
    assert!(!stale.exists(), "stale figure left beside the report");
    let profiles = &md[md
        .find("### Performance profiles")
        .expect("profiles section")..];
    let head: String = profiles.chars().take(200).collect();
    assert!(head.contains("Not drawn"), "{head}");
    assert!(!md.contains("(figures/performance_profiles.png)"));
    let drawn = figures.join("energy_bars.png");
    assert!(drawn.is_file() && md.contains("(figures/energy_bars.png)"));

    // The missing run done again: a complete report, no partial note.
    let again = bench(out.path());
    let c = ecoshift::report::write_report(&again, "quick", false).unwrap();
    assert!(c.missing.is_empty() && c.expected == 4);
    let md = std::fs::read_to_string(&md_path).unwrap();
    assert!(!md.contains("Partial results") && md.contains("4 runs, 0 failed"));
}
