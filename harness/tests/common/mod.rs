//! What the harness's integration tests share: the repository they run from,
//! scratch directories, and benching a small experiment into one.
#![allow(dead_code)] // each test crate uses its own part

use ecoshift::experiment::Experiment;
use ecoshift::results::Paths;
use ecoshift::runner::{run_experiment, BenchOptions, BenchSummary};
use std::path::{Path, PathBuf};

/// The repository root (experiments/, scenarios/, vehicles/).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh directory under the system's temp dir, removed when dropped.
pub fn scratch() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("ecoshift-")
        .tempdir()
        .expect("temp dir")
}

/// `exp` benched with the repository's inputs into `out` (results/ and
/// reports/ below it), without progress bars.
pub fn bench(exp: &Experiment, out: &Path, jobs: usize) -> (Paths, BenchSummary) {
    let paths = Paths {
        root: repo(),
        out: out.to_owned(),
    };
    let opts = BenchOptions {
        rerun: false,
        jobs,
        progress: false,
        shard: None,
    };
    let s = run_experiment(exp, &paths, &opts).expect("bench");
    (paths, s)
}

/// `experiments/quick.toml`, for tests to cut down.
pub fn quick() -> Experiment {
    Experiment::load(&repo().join("experiments/quick.toml")).expect("quick.toml")
}
