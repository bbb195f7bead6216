//! The results folder: where every file of an experiment's results lives
//! ([`ResultsDir`], [`RunDir`]: each file named once here), and what a run is
//! ([`RunSpec`], its key) and what it leaves ([`RunRow`]). At the bottom of the
//! harness: the runner writes these, resume checks them, the report and the
//! figure inputs read them, and none of those is needed to name a file.
//!
//! Layout under `results/<experiment>/`:
//! * `runs/<key>/steps.parquet`, `runs/<key>/cycles.parquet`, then
//!   `runs/<key>/summary.json` last: a run is complete iff its summary exists
//!   and vouches for its tables ([`crate::resume`]), so an interrupted bench
//!   loses only the runs in flight and a damaged run is redone;
//! * `runs.parquet` / `runs.csv` and `cycles.parquet` / `cycles.csv`, gathered
//!   from the per-run files after every bench, and `tables.json` (their digests);
//! * `experiment.toml` (the exact configuration), `expected_runs.json` (every
//!   key of the experiment, all shards), `provenance.json` and
//!   `figure_inputs.json` (what the report draws besides the runs, [`crate::figure_inputs`]);
//! * with `--shard K/N` ([`crate::shard`]), only that shard's `runs/<key>/` and
//!   `shards/<K>-of-<N>.json` (its keys, host, job, whether it finished).

mod expected;
mod row;
mod spec;

pub use expected::{read_expected_runs, write_expected_runs, ExpectedRuns};
pub use row::{label, RunRow};
pub use spec::{overrides_json, RunSpec};

use std::path::{Path, PathBuf};

/// Where the repository's data lives (the workspace root by default).
#[derive(Debug, Clone)]
pub struct Paths {
    /// Inputs: vehicles/, scenarios/, experiments/.
    pub root: PathBuf,
    /// Outputs: results/ and reports/ go under here (normally `root`).
    pub out: PathBuf,
}

impl Paths {
    pub fn new(root: PathBuf) -> Self {
        Paths {
            out: root.clone(),
            root,
        }
    }
    pub fn scenarios(&self) -> PathBuf {
        self.root.join("scenarios")
    }
    pub fn vehicle(&self, name: &str) -> PathBuf {
        let p = PathBuf::from(name);
        if p.extension().is_some_and(|e| e == "toml") {
            p
        } else {
            self.root.join("vehicles").join(format!("{name}.toml"))
        }
    }
    /// Where every experiment's results go.
    pub fn results_root(&self) -> PathBuf {
        self.out.join("results")
    }
    /// Where every experiment's report goes.
    pub fn reports_root(&self) -> PathBuf {
        self.out.join("reports")
    }
    pub fn results(&self, exp: &str) -> PathBuf {
        self.results_root().join(exp)
    }
    pub fn reports(&self, exp: &str) -> PathBuf {
        self.reports_root().join(exp)
    }
    pub fn experiment(&self, name: &str) -> PathBuf {
        self.root.join("experiments").join(format!("{name}.toml"))
    }
}

/// File names inside a results folder (also the keys of `tables.json` and of a
/// summary's digests, so they are part of the format).
pub mod file {
    pub const EXPERIMENT: &str = "experiment.toml";
    pub const EXPECTED_RUNS: &str = "expected_runs.json";
    pub const PROVENANCE: &str = "provenance.json";
    pub const FIGURE_INPUTS: &str = "figure_inputs.json";
    pub const TABLES: &str = "tables.json";
    pub const RUNS_PARQUET: &str = "runs.parquet";
    pub const RUNS_CSV: &str = "runs.csv";
    pub const CYCLES_PARQUET: &str = "cycles.parquet";
    pub const CYCLES_CSV: &str = "cycles.csv";
    /// Per run, in `runs/<key>/`.
    pub const SUMMARY: &str = "summary.json";
    pub const STEPS_PARQUET: &str = "steps.parquet";
}

/// `results/<experiment>/`.
#[derive(Debug, Clone)]
pub struct ResultsDir {
    dir: PathBuf,
}

impl ResultsDir {
    pub fn new(paths: &Paths, experiment: &str) -> Self {
        ResultsDir {
            dir: paths.results(experiment),
        }
    }
    /// A results folder wherever it is (e.g. one copied away from its repository).
    pub fn at(dir: &Path) -> Self {
        ResultsDir {
            dir: dir.to_owned(),
        }
    }
    pub fn path(&self) -> &Path {
        &self.dir
    }
    /// `name` (one of [`file`]) in the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
    pub fn runs(&self) -> PathBuf {
        self.dir.join("runs")
    }
    pub fn run(&self, key: &str) -> RunDir {
        RunDir {
            dir: self.runs().join(key),
        }
    }
    pub fn shards(&self) -> PathBuf {
        self.dir.join("shards")
    }
}

/// `results/<experiment>/runs/<key>/`.
#[derive(Debug, Clone)]
pub struct RunDir {
    dir: PathBuf,
}

impl RunDir {
    pub fn at(dir: &Path) -> Self {
        RunDir {
            dir: dir.to_owned(),
        }
    }
    pub fn path(&self) -> &Path {
        &self.dir
    }
    /// `name` (one of [`file`], or an artifact's name) in the run's folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
    pub fn summary(&self) -> PathBuf {
        self.file(file::SUMMARY)
    }
    pub fn steps(&self) -> PathBuf {
        self.file(file::STEPS_PARQUET)
    }
    pub fn cycles(&self) -> PathBuf {
        self.file(file::CYCLES_PARQUET)
    }
}
