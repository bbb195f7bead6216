//! `expected_runs.json`: the key of every run of an experiment as it was benched.

use super::{file, ResultsDir};
use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

/// The key of every run of the experiment as
/// it was benched (all shards' runs), written when a bench starts and by every
/// gather. `report` compares the completed runs with it, so a results folder
/// moved away from the repository still knows which of its runs are missing.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ExpectedRuns {
    pub experiment: String,
    pub keys: Vec<String>,
}

pub fn write_expected_runs(results: &ResultsDir, exp: &str, keys: &[String]) -> Result<()> {
    let mut keys = keys.to_vec();
    keys.sort();
    crate::table::write_json(
        &results.file(file::EXPECTED_RUNS),
        &ExpectedRuns {
            experiment: exp.to_owned(),
            keys,
        },
    )
}

/// The recorded run keys (`Ok(None)` for results benched before they were
/// recorded; an error naming the file when it is damaged).
pub fn read_expected_runs(results: &ResultsDir, exp: &str) -> Result<Option<Vec<String>>> {
    let f = results.file(file::EXPECTED_RUNS);
    let bytes = match std::fs::read(&f) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => bail!("{}: cannot read: {e}", f.display()),
    };
    let rec: ExpectedRuns = serde_json::from_slice(&bytes).map_err(|e| {
        anyhow::anyhow!(
            "{}: not a list of expected runs: {e}; `bench {exp} --gather` rewrites it",
            f.display()
        )
    })?;
    if rec.experiment != exp {
        bail!(
            "{}: lists the runs of experiment `{}`, not `{exp}`; `bench {exp} --gather` rewrites it",
            f.display(),
            rec.experiment
        );
    }
    Ok(Some(rec.keys))
}
