//! Where a result came from: commit, machine, time.

use crate::results::Paths;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Provenance {
    pub commit: String,
    pub dirty: bool,
    pub machine: String,
    pub cpus: usize,
    pub os: String,
    pub ecoshift_version: String,
    pub generated_unix_s: u64,
}

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = std::process::Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
}

impl Provenance {
    /// `dirty` says whether the checkout differs from its commit *outside the
    /// tool's own outputs* (results/ and reports/ under `paths.out`): a bench
    /// rewrites a committed report when it ends, and that must not mark every
    /// later bench's results as built from uncommitted code.
    pub fn collect(paths: &Paths) -> Self {
        let root = paths.root.as_path();
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
            })
            .unwrap_or_else(|| "unknown".into());
        Provenance {
            commit: git(root, &["rev-parse", "--short=12", "HEAD"])
                .unwrap_or_else(|| "unknown".into()),
            dirty: dirty_outside_outputs(paths),
            machine: cpu,
            cpus: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            os: std::env::consts::OS.to_owned(),
            ecoshift_version: env!("CARGO_PKG_VERSION").to_owned(),
            generated_unix_s: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
        }
    }
}

/// Tracked changes in the checkout at `paths.root`, leaving out the outputs.
fn dirty_outside_outputs(paths: &Paths) -> bool {
    let mut args = vec![
        "status".to_owned(),
        "--porcelain".into(),
        "--untracked-files=no".into(),
        "--".into(),
        ".".into(),
    ];
    for out in [paths.results_root(), paths.reports_root()] {
        if let Ok(rel) = out.strip_prefix(&paths.root) {
            args.push(format!(":(exclude){}", rel.display()));
        }
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    git(&paths.root, &args).is_some_and(|s| !s.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A throwaway git checkout, removed when dropped.
    struct Checkout(std::path::PathBuf);
    impl Drop for Checkout {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn a_rewritten_report_is_not_an_uncommitted_change_but_code_is() {
        let dir = std::env::temp_dir().join(format!("ecoshift-provenance-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let repo = Checkout(dir.clone());
        std::fs::create_dir_all(dir.join("reports/x")).unwrap();
        std::fs::create_dir_all(dir.join("src")).unwrap();
        std::fs::write(dir.join("reports/x/report.md"), "old").unwrap();
        std::fs::write(dir.join("src/lib.rs"), "old").unwrap();
        let run = |args: &[&str]| {
            let ok = std::process::Command::new("git")
                .arg("-C")
                .arg(&dir)
                .args(["-c", "user.name=t", "-c", "user.email=t@t"])
                .args(args)
                .output()
                .is_ok_and(|o| o.status.success());
            assert!(ok, "git {args:?}");
        };
        run(&["init", "-q"]);
        run(&["add", "."]);
        run(&["commit", "-qm", "x"]);
        let paths = Paths::new(dir.clone());
        assert!(!Provenance::collect(&paths).dirty, "a clean checkout");
        std::fs::write(dir.join("reports/x/report.md"), "new").unwrap();
        assert!(!Provenance::collect(&paths).dirty, "a rewritten report");
        std::fs::write(dir.join("src/lib.rs"), "new").unwrap();
        assert!(Provenance::collect(&paths).dirty, "changed code");
        drop(repo);
    }
}
