//! `ecoshift report` on a results folder moved away from the repository: the
//! report and every figure come from that folder alone, and results from before
//! `figure_inputs.json` still report, naming the figures they cannot draw.

mod common;
use common::repo;

use ecoshift::registry::StrategyKind;
use std::path::Path;
use std::process::Command;

const EXP: &str = "report-moved";

/// A fresh directory, removed when dropped; derefs to its path.
fn scratch(name: &str) -> Dir {
    Dir(tempfile::Builder::new()
        .prefix(&format!("ecoshift-{name}-"))
        .tempdir()
        .expect("temp dir"))
}

struct Dir(tempfile::TempDir);

impl std::ops::Deref for Dir {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Dir {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let dest = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), dest).unwrap();
        }
    }
}

/// The follower and `nmpc` on one SUMO run, both vehicles: every figure but the
/// profiles (one optimizing strategy) has something to draw.
fn bench(out: &Path) {
    let mut exp = common::quick();
    exp.name = EXP.into();
    exp.suites = vec!["paper-sumo/run-01".into()];
    exp.strategies
        .retain(|s| matches!(s.kind, StrategyKind::Follower | StrategyKind::Nmpc));
    let (_, s) = common::bench(&exp, out, 2);
    assert_eq!((s.failed, s.ran), (0, 4));
}

/// Runs `ecoshift report` in `dir` with no repository to find, returning report.md.
fn report_in(dir: &Path) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_ecoshift"))
        .args(["report", EXP])
        .current_dir(dir)
        .env_remove("ECOSHIFT_ROOT")
        .env_remove("ECOSHIFT_OUT")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "report failed: {err}");
    std::fs::read_to_string(dir.join("reports").join(EXP).join("report.md")).unwrap()
}

fn section<'a>(md: &'a str, title: &str) -> &'a str {
    let start = md
        .find(title)
        .unwrap_or_else(|| panic!("no section {title}"));
    let rest = &md[start + title.len()..];
    &rest[..rest.find("\n### ").unwrap_or(rest.len())]
}

#[test]
fn report_reads_only_the_moved_results_folder() {
    let benched = scratch("report-benched");
    bench(&benched);
    let moved = scratch("report-moved");
    assert!(!moved.starts_with(repo().canonicalize().unwrap()));
    copy_dir(
        &benched.join("results").join(EXP),
        &moved.join("results").join(EXP),
    );
    std::fs::remove_dir_all(&benched).unwrap();
    assert!(!moved.join("vehicles").exists() && !moved.join("scenarios").exists());

    let md = report_in(&moved);
    let figures = moved.join("reports").join(EXP).join("figures");
    for f in [
        "energy_bars",
        "solve_time_cdf",
        "states_comparison",
        "operating_points",
        "power_fit_residual",
        "lead_signals",
    ] {
        for ext in ["png", "svg"] {
            let p = figures.join(format!("{f}.{ext}"));
            assert!(p.is_file(), "missing {}\n{md}", p.display());
        }
        assert!(
            md.contains(&format!("(figures/{f}.png)")),
            "{f} not linked:\n{md}"
        );
    }
    let profile = section(&md, "### Performance profiles");
    assert!(
        profile.contains("Not drawn: a profile needs two optimizing strategies"),
        "{profile}"
    );
    assert!(md.contains("## Paper vs ecoshift"), "paper-sumo ran:\n{md}");

    // Results from before figure_inputs.json: the report names what it cannot draw.
    let res = moved.join("results").join(EXP);
    std::fs::remove_file(res.join(ecoshift::results::file::FIGURE_INPUTS)).unwrap();
    let index = res.join("tables.json");
    let mut t: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(&index).unwrap()).unwrap();
    t.remove(ecoshift::results::file::FIGURE_INPUTS);
    std::fs::write(&index, serde_json::to_string(&t).unwrap()).unwrap();
    let old = report_in(&moved);
    for title in [
        "### States",
        "### Motor operating points",
        "### Residual",
        "### Lead trajectory",
    ] {
        let s = section(&old, title);
        assert!(
            s.contains("Not drawn:") && s.contains("figure_inputs.json is missing"),
            "{s}"
        );
    }
    assert!(old.contains("(figures/energy_bars.png)"));
    let _ = std::fs::remove_dir_all(&moved);
}
