//! `cargo test` leaves nothing in the system temp folder: the directories
//! `ecoshift_tests::scratch` hands out are removed when the test process exits.

use std::process::Command;

const PROBE: &str = "ECOSHIFT_SCRATCH_PROBE";

/// Run by the test below in a child process: creates a scratch directory with a
/// file in it and prints its path.
#[test]
fn probe() {
    if std::env::var_os(PROBE).is_none() {
        return;
    }
    let d = ecoshift_tests::scratch("probe");
    std::fs::write(d.join("f.txt"), "x").unwrap();
    println!("SCRATCH={}", d.display());
}

#[test]
fn scratch_directories_are_removed_when_the_tests_exit() {
    let out = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "probe", "--nocapture", "--test-threads", "1"])
        .env(PROBE, "1")
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let dir = stdout
        .lines()
        .find_map(|l| l.split_once("SCRATCH=").map(|(_, d)| d.trim()))
        .unwrap_or_else(|| panic!("the probe printed no directory:\n{stdout}"));
    let dir = std::path::Path::new(dir);
    assert!(dir.starts_with(std::env::temp_dir()), "{}", dir.display());
    assert!(
        !dir.exists() && !dir.parent().unwrap().exists(),
        "{} is left behind after the tests exited",
        dir.display()
    );
}
