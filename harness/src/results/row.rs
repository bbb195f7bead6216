//! The per-run results row: one fixed schema for `summary.json`, `runs.parquet`
//! and the report.

use crate::metrics::RunMetrics;
use serde::{Deserialize, Serialize};

/// The per-run results row (fixed schema: identity, outcome, metrics).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunRow {
    pub experiment: String,
    pub key: String,
    pub scenario: String,
    pub suite: String,
    pub strategy: String,
    pub preset: String,
    pub vehicle: String,
    /// The vehicle file a sweep variant is built from (= `vehicle` otherwise).
    #[serde(default)]
    pub vehicle_base: String,
    /// The exact sweep overrides of this run as JSON `{field: value}` (`{}` if none).
    #[serde(default)]
    pub overrides: String,
    pub predictor: String,
    /// The strategy or predictor read the true future.
    pub oracle: bool,
    pub seed: u64,
    pub settings_hash: String,
    pub ok: bool,
    pub error: String,
    pub wall_s: f64,
    /// The loop's safety filter was on (`[loop] safety_filter`).
    #[serde(default)]
    pub safety_filter: bool,
    #[serde(flatten)]
    pub metrics: RunMetrics,
}

/// How every table and figure names a run's strategy: `strategy` for the
/// default preset, else `strategy-preset` (the palette keys on it).
pub fn label(r: &RunRow) -> String {
    if r.preset == "default" {
        r.strategy.clone()
    } else {
        format!("{}-{}", r.strategy, r.preset)
    }
}
