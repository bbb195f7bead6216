//! `bench` under damage (issue 18): damaged run files are detected on resume and
//! exactly those runs redone to the same numbers; the report refuses damaged
//! files naming them; a write error names the path and loses no finished run.

use ecoshift::experiment::Experiment;
use ecoshift::results::Paths;
use ecoshift::resume::read_summaries;
use ecoshift::runner::{run_experiment, BenchOptions};
use ecoshift_tests::{repo, scratch};

fn setup(name: &str) -> (Paths, Experiment) {
    let paths = Paths {
        root: repo(),
        out: scratch(name),
    };
    let mut exp = Experiment::load(&repo().join("experiments/quick.toml")).unwrap();
    exp.suites = vec!["cycles".into()];
    exp.strategies
        .retain(|s| s.kind == ecoshift::registry::StrategyKind::Follower);
    (paths, exp)
}

fn opts() -> BenchOptions {
    BenchOptions {
        rerun: false,
        jobs: 2,
        progress: false,
        shard: None,
    }
}

fn flip_byte(path: &std::path::Path) {
    let mut b = std::fs::read(path).unwrap();
    let i = b.len() / 2;
    b[i] ^= 0x10;
    std::fs::write(path, b).unwrap();
}

#[test]
fn damaged_run_files_are_redone_and_never_reported() {
    let (paths, exp) = setup("damaged");
    run_experiment(&exp, &paths, &opts()).unwrap();
    let before = read_summaries(&paths, "quick").unwrap();
    assert_eq!(before.len(), 4);
    let runs = paths.results("quick").join("runs");
    let dir = |i: usize| runs.join(&before[i].key);
    // 0: summary truncated; 1: a byte of steps.parquet flipped; 2: a number in the
    // summary edited (still valid JSON); 3: cycles.parquet truncated.
    let s0 = dir(0).join("summary.json");
    let text = std::fs::read_to_string(&s0).unwrap();
    std::fs::write(&s0, &text[..text.len() / 2]).unwrap();
    flip_byte(&dir(1).join("steps.parquet"));
    let s2 = dir(2).join("summary.json");
    let text = std::fs::read_to_string(&s2).unwrap();
    let energy = format!("\"energy_wh\": {}", before[2].metrics.energy_wh);
    assert!(text.contains(&energy), "{text}");
    std::fs::write(&s2, text.replace(&energy, "\"energy_wh\": 1.5")).unwrap();
    let c3 = dir(3).join("cycles.parquet");
    let bytes = std::fs::read(&c3).unwrap();
    std::fs::write(&c3, &bytes[..bytes.len() - 10]).unwrap();

    // The report names the first damaged file it meets instead of showing it.
    let e = format!(
        "{:#}",
        ecoshift::report::write_report(&paths, "quick", false).unwrap_err()
    );
    assert!(
        e.contains(&paths.results("quick").display().to_string()),
        "{e}"
    );

    let again = run_experiment(&exp, &paths, &opts()).unwrap();
    assert_eq!(
        (again.ran, again.skipped),
        (4, 0),
        "all four damaged runs redone"
    );
    let after = read_summaries(&paths, "quick").unwrap();
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(a.key, b.key);
        assert_eq!(a.metrics.energy_wh, b.metrics.energy_wh, "{}", a.key);
    }
    // An undamaged folder resumes everything.
    assert_eq!(run_experiment(&exp, &paths, &opts()).unwrap().ran, 0);

    // A damaged gathered table: the report refuses it, a gather rebuilds it.
    flip_byte(&paths.results("quick").join("cycles.parquet"));
    let e = format!(
        "{:#}",
        ecoshift::report::write_report(&paths, "quick", false).unwrap_err()
    );
    assert!(
        e.contains("cycles.parquet") && e.contains("tables.json"),
        "{e}"
    );
    ecoshift::runner::gather_experiment(&exp, &paths, false).unwrap();
    ecoshift::report::write_report(&paths, "quick", false).unwrap();
}

#[test]
fn a_write_error_names_the_path_and_loses_no_finished_run() {
    let (paths, exp) = setup("writefault");
    run_experiment(&exp, &paths, &opts()).unwrap();
    let before = read_summaries(&paths, "quick").unwrap();
    // Two runs to redo, one of which cannot be written: its directory is a file.
    let runs = paths.results("quick").join("runs");
    let blocked = runs.join(&before[0].key);
    std::fs::remove_dir_all(&blocked).unwrap();
    std::fs::write(&blocked, b"in the way").unwrap();
    std::fs::remove_dir_all(runs.join(&before[1].key)).unwrap();
    let Err(e) = run_experiment(&exp, &paths, &opts()) else {
        panic!("a run that cannot be written must fail the bench");
    };
    let e = format!("{e:#}");
    assert!(e.contains(&blocked.display().to_string()), "{e}");
    // The other run was written; the two untouched ones were kept.
    let rows = read_summaries(&paths, "quick").unwrap();
    assert_eq!(rows.len(), 3, "{rows:?}");
    std::fs::remove_file(&blocked).unwrap();
    let again = run_experiment(&exp, &paths, &opts()).unwrap();
    assert_eq!(again.ran, 1);
    let after = read_summaries(&paths, "quick").unwrap();
    assert_eq!(before.len(), after.len());
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(a.metrics.energy_wh, b.metrics.energy_wh, "{}", a.key);
    }
}

/// Regression from the fuzz: `[loop]` numbers like `inf` or 0 loaded silently.
#[test]
fn an_experiment_with_absurd_loop_settings_is_named() {
    let text = std::fs::read_to_string(repo().join("experiments/quick.toml")).unwrap();
    let dir = scratch("loop-inf");
    for (bad, field) in [
        ("horizon_s = inf", "loop.horizon_s"),
        ("budget_s = nan", "loop.budget_s"),
        ("control_period_s = 0", "loop.control_period_s"),
    ] {
        // A copy of quick.toml: named as its `name` says.
        let p = dir.join("quick.toml");
        std::fs::write(&p, format!("{text}\n[loop]\n{}\n", loop_with(bad))).unwrap();
        let e = format!("{:#}", Experiment::load(&p).unwrap_err());
        assert!(e.contains("quick.toml") && e.contains(field), "{e}");
    }
}

/// A complete `[loop]` table with one line replaced.
fn loop_with(bad: &str) -> String {
    let key = bad.split(' ').next().unwrap();
    [
        "control_period_s = 1.0",
        "plant_dt_s = 0.1",
        "horizon_s = 10.0",
        "prediction_dt_s = 0.2",
        "budget_s = 1.0",
    ]
    .iter()
    .map(|l| if l.starts_with(key) { bad } else { l })
    .collect::<Vec<_>>()
    .join("\n")
}
