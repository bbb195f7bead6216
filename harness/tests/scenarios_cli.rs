//! `scenarios list` and `scenarios validate` on a scenarios folder with broken
//! runs: every scenario is listed or checked, each broken one with its error, and
//! the command fails at the end. A recording cut short (the lead never reaches
//! the road's end) is an error, not a warning.

mod common;
use common::{repo, scratch};

use std::io::{Read, Write};
use std::path::Path;
use std::process::Command;

fn copy(from: &Path, to: &Path, files: &[&str]) {
    std::fs::create_dir_all(to).unwrap();
    for f in files {
        std::fs::copy(from.join(f), to.join(f)).unwrap();
    }
}

/// `paper-sumo/run-01` as suite `cut`, its FCD cut cleanly after t = 59.9 s.
fn cut_run(scenarios: &Path) {
    let src = repo().join("scenarios/paper-sumo/run-01");
    let dst = scenarios.join("cut/run-01");
    copy(&src, &dst, &["tls.xml.gz"]);
    let mut fcd = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(src.join("fcd.xml.gz")).unwrap())
        .read_to_string(&mut fcd)
        .unwrap();
    let cut = fcd
        .find("<timestep time=\"60.00\">")
        .expect("a 60 s timestep");
    let mut f = std::fs::File::create(dst.join("fcd.xml")).unwrap();
    f.write_all(fcd[..cut].as_bytes()).unwrap();
    f.write_all(b"</fcd-export>\n").unwrap();
    let m = std::fs::read_to_string(src.join("manifest.toml"))
        .unwrap()
        .replace("suite = \"paper-sumo\"", "suite = \"cut\"")
        .replace("fcd = \"fcd.xml.gz\"", "fcd = \"fcd.xml\"");
    std::fs::write(dst.join("manifest.toml"), m).unwrap();
}

/// A root with `cycles/udds` (good), `broken/bad-a` (an unknown field),
/// `broken/bad-b` (a missing cycle file) and, with `cut`, `cut/run-01`.
fn fixture(cut: bool) -> tempfile::TempDir {
    let root = scratch();
    let sc = root.path().join("scenarios");
    std::fs::create_dir_all(root.path().join("vehicles")).unwrap();
    let udds = repo().join("scenarios/cycles/udds");
    copy(
        &udds,
        &sc.join("cycles/udds"),
        &["manifest.toml", "udds.csv"],
    );
    let m = std::fs::read_to_string(udds.join("manifest.toml")).unwrap();
    copy(&udds, &sc.join("broken/bad-a"), &["udds.csv"]);
    std::fs::write(
        sc.join("broken/bad-a/manifest.toml"),
        m.replace("name = \"udds\"", "name = \"bad-a\"\ncolour = \"red\""),
    )
    .unwrap();
    std::fs::create_dir_all(sc.join("broken/bad-b")).unwrap();
    std::fs::write(
        sc.join("broken/bad-b/manifest.toml"),
        m.replace("name = \"udds\"", "name = \"bad-b\""),
    )
    .unwrap();
    if cut {
        cut_run(&sc);
    }
    root
}

fn ecoshift(root: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ecoshift"))
        .arg("--root")
        .arg(root)
        .args(args)
        .env_remove("ECOSHIFT_OUT")
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn list_prints_every_scenario_and_the_broken_ones_with_their_errors() {
    let root = fixture(false);
    let (code, out, err) = ecoshift(root.path(), &["scenarios", "list"]);
    assert_ne!(code, Some(0), "a broken scenario fails the list\n{out}");
    let line = |id: &str| out.lines().find(|l| l.starts_with(id)).map(str::to_owned);
    let good = line("cycles/udds").unwrap_or_else(|| panic!("udds not listed:\n{out}"));
    assert!(!good.contains("error"), "{good}");
    let a = line("broken/bad-a").unwrap_or_else(|| panic!("bad-a not listed:\n{out}"));
    assert!(a.contains("error") && a.contains("colour"), "{a}");
    let b = line("broken/bad-b").unwrap_or_else(|| panic!("bad-b not listed:\n{out}"));
    assert!(b.contains("error") && b.contains("udds.csv"), "{b}");
    assert!(
        err.contains("2 of 3 scenarios cannot be loaded") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn validate_reports_every_broken_scenario_not_only_the_first() {
    let root = fixture(false);
    let (code, out, err) = ecoshift(root.path(), &["scenarios", "validate"]);
    assert_eq!(code, Some(1), "{out}\n{err}");
    for id in ["broken/bad-a", "broken/bad-b"] {
        assert!(
            out.contains(&format!("FAIL  {id}")),
            "{id} not reported:\n{out}"
        );
    }
    assert!(out.contains("ok    cycles/udds"), "{out}");
    assert!(out.contains("colour") && out.contains("udds.csv"), "{out}");
    assert!(err.contains("2 of 3 scenarios have errors"), "{err}");
}

#[test]
fn a_recording_cut_before_the_road_end_is_an_error() {
    let root = fixture(true);
    let (code, out, err) = ecoshift(root.path(), &["scenarios", "validate", "cut"]);
    assert_eq!(
        code,
        Some(1),
        "a cut trace must fail validation\n{out}\n{err}"
    );
    assert!(
        out.contains("FAIL  cut/run-01") && out.contains("TraceReachesRoadEnd"),
        "{out}"
    );
    assert!(
        out.contains("error:") && out.contains("road_length_m = 1800"),
        "{out}"
    );
}

#[test]
fn the_committed_recordings_reach_the_road_end() {
    let root = repo();
    let (code, out, err) = ecoshift(&root, &["scenarios", "validate", "paper-sumo"]);
    assert_eq!(code, Some(0), "{out}\n{err}");
    assert!(!out.contains("TraceReachesRoadEnd"), "{out}");
}
