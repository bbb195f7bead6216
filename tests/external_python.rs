//! The paper's single-speed NMPC written in Python (CasADi + IPOPT,
//! `python/examples/casadi_nmpc.py`) through strategy `external`, against the
//! in-process `nmpc` on the same model and cost: paper-sumo/run-01, single-speed,
//! the paper's predictor. Needs casadi and numpy, so it is built only with the
//! tests crate's opt-in feature `python-controllers` (like HiGHS's `highs`);
//! `.ci/checks/python.sh` installs them and runs it with that feature. Its
//! transcript is validated against `docs/protocol.schema.json`
//! by `python/tools/validate_transcript.py` (needs jsonschema).

#![cfg(feature = "python-controllers")]

use ecoshift::registry::{PredictorKind, StrategyKind};
use ecoshift::results::{Paths, ResultsDir};
use ecoshift::runner::{write_run, RunOutput};
use ecoshift::sim::LoopSettings;
use ecoshift_tests::repo;

fn run(kind: StrategyKind, settings: toml::Table) -> RunOutput {
    let ls = LoopSettings::default();
    ecoshift_tests::run_one(
        kind,
        settings,
        "paper-sumo/run-01",
        "single-speed",
        PredictorKind::UkfPw,
        ls,
    )
}

#[test]
fn the_python_casadi_nmpc_matches_the_in_process_nmpc_within_half_a_percent() {
    let text = std::fs::read_to_string(repo().join("python/examples/casadi_nmpc.toml")).unwrap();
    let mut settings: toml::Table = text.parse().unwrap();
    // Paths in the example are from the repository root; the test runs in tests/.
    settings.insert("cwd".into(), repo().display().to_string().into());
    settings.insert("transcript".into(), true.into());
    let python = run(StrategyKind::External, settings);
    assert!(python.row.ok, "{}", python.row.error);
    let rust = run(StrategyKind::Nmpc, toml::Table::new());
    assert!(rust.row.ok, "{}", rust.row.error);
    let (p, r) = (python.row.metrics.wh_per_km, rust.row.metrics.wh_per_km);
    let rel = (p - r) / r;
    eprintln!(
        "casadi-nmpc {p:.3} Wh/km, nmpc {r:.3} Wh/km: {:+.3} %",
        100.0 * rel
    );
    assert!(rel.abs() <= 0.005, "casadi-nmpc {p} vs nmpc {r} Wh/km");
    assert_eq!(python.row.metrics.collisions, 0);
    assert!(python.cycles.iter().all(|c| !c.harness_fallback));

    // Every message of the real run against the schema.
    let tmp = tempfile::tempdir().unwrap();
    let dir = ResultsDir::new(&Paths::new(tmp.path().to_owned()), "test")
        .run(&python.row.key)
        .path()
        .to_owned();
    std::fs::create_dir_all(&dir).unwrap();
    write_run(&dir, &python).unwrap();
    let status = std::process::Command::new("python3")
        .arg(repo().join("python/tools/validate_transcript.py"))
        .arg(dir.join("protocol.jsonl"))
        .status()
        .unwrap();
    assert!(
        status.success(),
        "the transcript does not match docs/protocol.schema.json"
    );
}
