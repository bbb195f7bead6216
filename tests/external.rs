//! Strategy `external` through the real closed loop: a well-behaved controller,
//! and each way a controller can misbehave (`tests/external/controller.py MODE`)
//! giving a failed run whose reason names the command and the cycle, or (late
//! and unusable plans) the harness's fallback for that cycle.

use ecoshift::experiment::StrategySpec;
use ecoshift::registry::{PredictorKind, StrategyKind};
use ecoshift::results::{Paths, ResultsDir};
use ecoshift::runner::{write_run, RunOutput};
use ecoshift::sim::LoopSettings;
use ecoshift_models::strategy::SolveStatus;
use ecoshift_tests::repo;

const CYCLES: usize = 8;

fn controller(mode: &str) -> toml::Table {
    let script = repo().join("tests/external/controller.py");
    let mut t = toml::Table::new();
    t.insert(
        "command".into(),
        toml::Value::Array(vec![
            "python3".into(),
            script.display().to_string().into(),
            mode.into(),
        ]),
    );
    t
}

fn run_with(settings: toml::Table, budget_s: f64) -> RunOutput {
    let ls = LoopSettings {
        max_cycles: Some(CYCLES),
        budget_s,
        ..LoopSettings::default()
    };
    ecoshift_tests::run_one(
        StrategyKind::External,
        settings,
        "paper-sumo/run-01",
        "single-speed",
        PredictorKind::ConstantSpeed,
        ls,
    )
}

fn run(mode: &str) -> RunOutput {
    run_with(controller(mode), 1.0)
}

fn artifact<'a>(out: &'a RunOutput, name: &str) -> &'a [u8] {
    &out.artifacts
        .iter()
        .find(|a| a.name == name)
        .unwrap_or_else(|| panic!("no artifact {name}"))
        .bytes
}

/// The run failed, and its reason contains every one of `words`.
fn fails_with(mode: &str, words: &[&str]) {
    let out = run(mode);
    assert!(!out.row.ok, "{mode}: the run should have failed");
    for w in words {
        assert!(
            out.row.error.contains(w),
            "{mode}: `{w}` not in: {}",
            out.row.error
        );
    }
    assert!(out.row.error.contains("controller.py"), "{}", out.row.error);
    // What the child wrote to stderr is kept, even for a failed run.
    let stderr = String::from_utf8_lossy(artifact(&out, "controller.stderr")).into_owned();
    assert!(
        stderr.contains("hello from the test controller"),
        "{stderr}"
    );
}

#[test]
fn a_well_behaved_controller_runs_like_any_strategy() {
    let mut s = controller("gap");
    s.insert("transcript".into(), true.into());
    let out = run_with(s, 1.0);
    assert!(out.row.ok, "{}", out.row.error);
    assert_eq!(out.cycles.len(), CYCLES);
    assert!(out
        .cycles
        .iter()
        .all(|c| c.status == SolveStatus::Rule && !c.harness_fallback));
    assert_eq!(out.row.metrics.collisions, 0);
    let stderr = String::from_utf8_lossy(artifact(&out, "controller.stderr")).into_owned();
    assert!(
        stderr.contains("end received"),
        "the child was told the run ended: {stderr}"
    );
    let info: serde_json::Value =
        serde_json::from_slice(artifact(&out, "controller.json")).unwrap();
    assert_eq!(info["name"], "test-gap");
    assert_eq!(info["exit"], "exit status: 0");
    let transcript = String::from_utf8_lossy(artifact(&out, "protocol.jsonl")).into_owned();
    // hello, ready, 8 × (cycle, plan), end.
    assert_eq!(transcript.lines().count(), 2 + 2 * CYCLES + 1);
    // The controller's stats reach the cycle table.
    assert!(out.cycles.iter().all(|c| c.objective.is_none()));

    // Its files land in the run folder and are covered by the resume digests.
    let tmp = tempfile::tempdir().unwrap();
    let paths = Paths::new(tmp.path().to_owned());
    let dir = ResultsDir::new(&paths, "test")
        .run(&out.row.key)
        .path()
        .to_owned();
    std::fs::create_dir_all(&dir).unwrap();
    write_run(&dir, &out).unwrap();
    for f in ["controller.stderr", "controller.json", "protocol.jsonl"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    assert!(matches!(
        ecoshift::resume::check_run(&dir, &out.row.key),
        ecoshift::resume::RunState::Complete(_)
    ));
    std::fs::write(dir.join("controller.stderr"), b"tampered").unwrap();
    assert!(matches!(
        ecoshift::resume::check_run(&dir, &out.row.key),
        ecoshift::resume::RunState::Corrupt(_)
    ));
}

#[test]
fn a_crash_fails_the_run_naming_the_cycle_and_the_exit() {
    fails_with(
        "crash",
        &["cycle 3", "exit status: 3", "crashing at cycle 3"],
    );
}

#[test]
fn a_hang_is_killed_after_the_reply_timeout() {
    let mut s = controller("hang");
    s.insert("reply_timeout_s".into(), 1.0.into());
    let t0 = std::time::Instant::now();
    let out = run_with(s, 1.0);
    assert!(!out.row.ok);
    assert!(
        out.row.error.contains("cycle 3") && out.row.error.contains("no reply within 1 s"),
        "{}",
        out.row.error
    );
    // Killed, not waited for (the script sleeps an hour).
    assert!(t0.elapsed().as_secs() < 600);
}

#[test]
fn garbage_on_stdout_fails_the_run_showing_the_line() {
    fails_with(
        "garbage",
        &["cycle 3", "not a message of protocol 1", "this is not json"],
    );
}

#[test]
fn an_early_exit_fails_the_run() {
    fails_with(
        "early-exit",
        &["cycle 3", "closed its stdout", "exit status: 0"],
    );
}

#[test]
fn an_error_reply_fails_the_run_with_its_message() {
    fails_with("error", &["cycle 3", "solver license expired"]);
}

#[test]
fn a_plan_for_another_cycle_is_a_protocol_error() {
    fails_with("wrong-cycle", &["cycle 3", "answers cycle 10"]);
}

#[test]
fn a_controller_of_another_protocol_version_is_refused() {
    fails_with("bad-hello", &["hello", "protocol 99"]);
}

#[test]
fn a_missing_program_is_a_clear_error() {
    let mut s = toml::Table::new();
    s.insert(
        "command".into(),
        toml::Value::Array(vec!["./no-such-controller".into()]),
    );
    let out = run_with(s, 1.0);
    assert!(!out.row.ok);
    assert!(
        out.row
            .error
            .contains("`./no-such-controller` could not be started"),
        "{}",
        out.row.error
    );
}

#[test]
fn a_late_reply_is_over_budget_and_replaced_by_the_fallback() {
    let out = run_with(controller("late"), 0.25);
    assert!(out.row.ok, "{}", out.row.error);
    let late = &out.cycles[3];
    assert_eq!(late.status, SolveStatus::Fallback);
    assert!(late.solve_s >= 0.5, "{}", late.solve_s);
    assert!(out.row.metrics.over_budget >= 1);
    assert!(
        out.cycles
            .iter()
            .filter(|c| c.status == SolveStatus::Fallback)
            .count()
            == 1
    );
}

#[test]
fn an_unusable_plan_gets_the_harness_fallback_for_that_cycle_only() {
    let out = run("bad-plan");
    assert!(out.row.ok, "{}", out.row.error);
    let flagged: Vec<usize> = out
        .cycles
        .iter()
        .filter(|c| c.harness_fallback)
        .map(|c| c.cycle)
        .collect();
    assert_eq!(flagged, vec![3]);
}

#[test]
fn a_chatty_stderr_never_blocks_the_child_and_is_kept_capped() {
    let out = run("chatty");
    assert!(out.row.ok, "{}", out.row.error);
    let stderr = artifact(&out, "controller.stderr");
    assert!(
        stderr.len() >= 8 << 20 && stderr.len() < (8 << 20) + 100,
        "{}",
        stderr.len()
    );
    assert!(String::from_utf8_lossy(&stderr[stderr.len() - 60..]).contains("cut at 8 MiB"));
}

#[test]
fn settings_are_checked_when_the_experiment_loads() {
    let g = LoopSettings::default().grid();
    let e = StrategyKind::External
        .build(&toml::Table::new(), &g)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("`command`"), "{e}");
    let mut s = controller("gap");
    s.insert("reply_timeout_s".into(), 0.0.into());
    let e = StrategyKind::External
        .build(&s, &g)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("`reply_timeout_s`"), "{e}");
    let mut s = controller("gap");
    s.insert("comand".into(), "x".into());
    let e = StrategyKind::External
        .build(&s, &g)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("unknown field `comand`"), "{e}");
    // Building starts nothing: the process starts with the run.
    StrategyKind::External
        .build(&controller("crash"), &g)
        .unwrap();
}

#[test]
fn in_a_bench_a_crashing_controller_is_a_failed_row_and_the_other_runs_go_on() {
    use ecoshift::experiment::Experiment;
    use ecoshift::resume::read_summaries;
    use ecoshift::runner::{run_experiment, BenchOptions};
    let tmp = tempfile::tempdir().unwrap();
    let paths = Paths {
        root: repo(),
        out: tmp.path().to_owned(),
    };
    let mut exp = Experiment::load(&repo().join("experiments/quick.toml")).unwrap();
    exp.suites = vec!["paper-sumo/run-01".into()];
    exp.vehicles = vec!["single-speed".into()];
    exp.loop_settings.max_cycles = Some(CYCLES);
    let spec = |preset: &str, settings| StrategySpec::new(StrategyKind::External, preset, settings);
    exp.strategies.retain(|s| s.kind == StrategyKind::Follower);
    exp.strategies.push(spec("gap", controller("gap")));
    exp.strategies.push(spec("crash", controller("crash")));
    let opts = BenchOptions {
        rerun: false,
        jobs: 2,
        progress: false,
        shard: None,
    };
    let summary = run_experiment(&exp, &paths, &opts).unwrap();
    assert_eq!((summary.total, summary.failed), (3, 1));
    let rows = read_summaries(&paths, "quick").unwrap();
    let crash = rows.iter().find(|r| r.preset == "crash").unwrap();
    assert!(
        !crash.ok && crash.error.contains("cycle 3"),
        "{}",
        crash.error
    );
    assert!(rows.iter().filter(|r| r.preset != "crash").all(|r| r.ok));
    // The failed run's folder keeps the controller's stderr.
    let stderr = ResultsDir::new(&paths, "quick")
        .run(&crash.key)
        .file("controller.stderr");
    let text = std::fs::read_to_string(stderr).unwrap();
    assert!(text.contains("crashing at cycle 3"), "{text}");
}
