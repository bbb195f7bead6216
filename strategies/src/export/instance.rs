//! Our own instance format: JSON holding the exact [`Problem`], what our solver
//! found, and metadata (scenario, cycle, time, vehicle, formulation) as typed
//! JSON values: numbers are numbers.
//! `.ci/scip_check.py` reads `ours` from it to compare with SCIP.

use crate::error::Error;
use crate::milp::Problem;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// 2: `meta` values are JSON values (numbers as numbers); 1 had strings only.
pub const FORMAT_VERSION: u32 = 2;
/// Versions `read_instance` accepts: a version-1 file is a valid version-2 one.
const READABLE_VERSIONS: std::ops::RangeInclusive<u32> = 1..=FORMAT_VERSION;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OurResult {
    /// `optimal`, `gap-reached`, `time-limit`, `infeasible`, `numerical-failure`.
    pub status: String,
    pub objective: Option<f64>,
    pub bound: Option<f64>,
    pub gap: Option<f64>,
    pub nodes: u64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    pub format_version: u32,
    pub meta: BTreeMap<String, serde_json::Value>,
    pub ours: Option<OurResult>,
    pub problem: Problem,
}

impl Instance {
    /// `problem` and what our branch-and-bound found on it, in the current format.
    pub fn solved(
        meta: BTreeMap<String, serde_json::Value>,
        problem: Problem,
        outcome: &crate::bnb::BnbOutcome,
    ) -> Self {
        Instance {
            format_version: FORMAT_VERSION,
            meta,
            ours: Some(super::our_result(outcome)),
            problem,
        }
    }
}

pub fn write_instance(path: &Path, inst: &Instance) -> Result<(), Error> {
    let text = serde_json::to_string(inst).map_err(|e| Error::file(path, e))?;
    std::fs::write(path, text).map_err(|e| Error::file(path, e))
}

pub fn read_instance(path: &Path) -> Result<Instance, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::file(path, e))?;
    let inst: Instance = serde_json::from_str(&text).map_err(|e| Error::File {
        path: path.into(),
        line: Some(e.line()),
        reason: format!("column {}: {e}", e.column()),
    })?;
    if !READABLE_VERSIONS.contains(&inst.format_version) {
        return Err(Error::file(
            path,
            format!(
                "field `format_version`: expected 1 to {FORMAT_VERSION}, found {}",
                inst.format_version
            ),
        ));
    }
    inst.problem.validate().map_err(|e| Error::file(path, e))?;
    Ok(inst)
}
