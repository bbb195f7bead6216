//! `ecoshift export`: the instance lands under the global `--out` (never in the
//! output root itself), its JSON metadata are numbers where they are numbers, and
//! the bound the branch-and-bound certified stands beside its gap.

mod common;
use common::repo;

use std::process::Command;

#[test]
fn export_writes_typed_json_under_the_out_root_and_says_it_runs_miqp() {
    let dir = tempfile::Builder::new()
        .prefix("ecoshift-export-")
        .tempdir()
        .unwrap();
    let out = dir.path().join("out");
    // As a user with ECOSHIFT_OUT set: the variable must not leak into export's
    // own destination (it once dropped the files into the output root).
    let o = Command::new(env!("CARGO_BIN_EXE_ecoshift"))
        .env("ECOSHIFT_OUT", &out)
        .arg("--root")
        .arg(repo())
        .args([
            "export",
            "--scenario",
            "cycles/udds",
            "--cycle",
            "0",
            "--vehicle",
            "single-speed",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(
        stderr.contains("running miqp in closed loop over cycles 0..=0"),
        "{stderr}"
    );
    let file = out.join("instances/cycles+udds__c000__single-speed.json");
    assert!(file.is_file(), "no {}", file.display());
    let root_files: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .collect();
    assert!(
        root_files.is_empty(),
        "files in the out root: {root_files:?}"
    );

    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(v["format_version"], 2);
    assert_eq!(v["meta"]["cycle"], 0);
    assert!(v["meta"]["time_s"].is_f64(), "{}", v["meta"]);
    assert_eq!(v["meta"]["scenario"], "cycles/udds");
    let ours = &v["ours"];
    if !ours["gap"].is_null() {
        let (obj, bound, gap) = (
            ours["objective"].as_f64().unwrap(),
            ours["bound"].as_f64().expect("a gap without its bound"),
            ours["gap"].as_f64().unwrap(),
        );
        // The gap is (objective - bound) / max(|objective|, 1) (bnb's definition).
        let expect = (obj - bound) / obj.abs().max(1.0);
        assert!((gap - expect).abs() < 1e-9, "gap {gap} vs {expect}");
    }
}
