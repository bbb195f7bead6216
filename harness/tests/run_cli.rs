//! `ecoshift run`: `--experiment` reproduces a bench row (its loop, predictor,
//! seed and the chosen entry's settings); a run in which every cycle fell back
//! fails, and every run prints its fallback count.

mod common;
use common::{repo, scratch};

use ecoshift::experiment::Experiment;
use ecoshift::results::Paths;
use ecoshift::resume::read_summaries;
use std::path::Path;
use std::process::Command;

/// A small experiment with a non-default loop, predictor and seed, and two
/// dp-mpc entries whose settings differ.
const EXP: &str = r#"name = "run-repro"
suites = ["cycles/udds"]
vehicles = ["three-speed"]
predictor = "ukf-pw"
seeds = [3]

[loop]
budget_s = 0.5
max_cycles = 12
d_min_m = 6.0

[[strategies]]
kind = "dp-mpc"
preset = "default"

[[strategies]]
kind = "dp-mpc"
preset = "paper-fit"
settings = { base = "paper-fit" }
"#;

fn ecoshift(root: &Path, out: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_ecoshift"))
        .arg("--root")
        .arg(root)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn run_with_experiment_reproduces_the_bench_row() {
    let dir = scratch();
    let file = dir.path().join("run-repro.toml");
    std::fs::write(&file, EXP).unwrap();
    let exp = Experiment::load(&file).unwrap();
    let (bench_paths, s) = common::bench(&exp, &dir.path().join("bench"), 1);
    assert_eq!((s.total, s.failed), (2, 0));
    let rows = read_summaries(&bench_paths, "run-repro").unwrap();
    let out = dir.path().join("run");
    for preset in ["default", "paper-fit"] {
        let row = rows.iter().find(|r| r.preset == preset).unwrap();
        let (code, stdout, stderr) = ecoshift(
            &repo(),
            &out,
            &[
                "run",
                "--experiment",
                file.to_str().unwrap(),
                "--strategy",
                "dp-mpc",
                "--preset",
                preset,
                "--scenario",
                "cycles/udds",
                "--vehicle",
                "three-speed",
                "--save",
            ],
        );
        assert_eq!(code, Some(0), "{stdout}\n{stderr}");
        let adhoc = Paths {
            root: repo(),
            out: out.clone(),
        };
        let ran = read_summaries(&adhoc, "adhoc").unwrap();
        let mine = ran
            .iter()
            .find(|r| r.key == row.key)
            .unwrap_or_else(|| panic!("no adhoc run with the bench key {}: {ran:?}", row.key));
        assert_eq!(mine.metrics.n_cycles, 12, "max_cycles from [loop]");
        assert_eq!(
            mine.metrics.energy_wh, row.metrics.energy_wh,
            "{preset}: run and bench differ"
        );
        let wh = format!("= {:.1} Wh/km", row.metrics.wh_per_km);
        assert!(stdout.contains(&wh), "{stdout} lacks `{wh}`");
        assert!(stdout.contains("fallbacks  0 of 12 cycles"), "{stdout}");
    }
    // The two entries differ in settings, hence in key (its settings hash): each
    // run above matched its own entry's key.
    assert_ne!(rows[0].key, rows[1].key);
}

#[test]
fn run_defaults_to_the_papers_predictor_and_takes_max_cycles_and_seed() {
    let dir = scratch();
    let (code, stdout, stderr) = ecoshift(
        &repo(),
        dir.path(),
        &[
            "run",
            "--strategy",
            "follower",
            "--scenario",
            "udds",
            "--vehicle",
            "three-speed",
            "--max-cycles",
            "5",
            "--seed",
            "7",
        ],
    );
    assert_eq!(code, Some(0), "{stdout}\n{stderr}");
    assert!(
        stdout.lines().next().unwrap().ends_with("predictor ukf-pw"),
        "{stdout}"
    );
    assert!(stdout.contains("solve      5 cycles"), "{stdout}");
    assert!(stdout.contains("fallbacks  0 of 5 cycles"), "{stdout}");
}

#[test]
fn an_unknown_preset_names_the_experiments_presets() {
    let dir = scratch();
    let (code, _, stderr) = ecoshift(
        &repo(),
        dir.path(),
        &[
            "run",
            "--experiment",
            "paper",
            "--strategy",
            "dp-mpc",
            "--preset",
            "nope",
            "--scenario",
            "udds",
            "--vehicle",
            "three-speed",
        ],
    );
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("preset `nope`") && stderr.contains("default, paper-fit"),
        "{stderr}"
    );
}

#[test]
fn a_run_where_every_cycle_fell_back_fails() {
    // dp on the cut-in: the lead change makes every cycle infeasible.
    let dir = scratch();
    let (code, stdout, stderr) = ecoshift(
        &repo(),
        dir.path(),
        &[
            "run",
            "--strategy",
            "dp",
            "--scenario",
            "stress/cut-in",
            "--vehicle",
            "three-speed",
        ],
    );
    assert_eq!(code, Some(1), "{stdout}\n{stderr}");
    let n = stdout
        .lines()
        .find_map(|l| l.strip_prefix("fallbacks  "))
        .unwrap_or_else(|| panic!("no fallbacks line:\n{stdout}"));
    let (k, rest) = n.split_once(" of ").unwrap();
    assert!(rest.starts_with(k), "every cycle fell back: {n}");
    assert!(stderr.contains("fell back"), "{stderr}");
}

#[test]
fn a_missing_vehicle_is_one_error_listing_the_vehicles() {
    let dir = scratch();
    for args in [
        &[
            "run",
            "--strategy",
            "follower",
            "--scenario",
            "udds",
            "--vehicle",
            "nope",
        ][..],
        &["fit-power", "--vehicle", "nope"][..],
    ] {
        let (code, stdout, stderr) = ecoshift(&repo(), dir.path(), args);
        assert_eq!(code, Some(1), "{stdout}\n{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.contains("no vehicle `nope`")
                && stderr.contains("vehicles/nope.toml")
                && stderr.contains("single-speed, three-speed"),
            "{stderr}"
        );
        assert!(stderr.matches("os error").count() <= 1, "{stderr}");
    }
}
