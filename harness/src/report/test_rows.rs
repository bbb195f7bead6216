//! Hand-made results rows for the report's unit tests.

use super::ReportData;
use crate::metrics::RunMetrics;
use crate::results::RunRow;

/// A completed run; `dp` is marked oracle, as the runner marks it.
pub fn row(strategy: &str, scenario: &str, vehicle: &str, ms: f64, wh: f64) -> RunRow {
    RunRow {
        experiment: "t".into(),
        key: format!("{scenario}__{strategy}__{vehicle}"),
        scenario: scenario.into(),
        suite: scenario.split('/').next().unwrap_or("").into(),
        strategy: strategy.into(),
        preset: "default".into(),
        vehicle: vehicle.into(),
        vehicle_base: vehicle.into(),
        overrides: "{}".into(),
        predictor: "ukf-pw".into(),
        oracle: strategy == "dp",
        seed: 0,
        settings_hash: "0".into(),
        ok: true,
        error: String::new(),
        wall_s: 0.0,
        safety_filter: false,
        metrics: RunMetrics {
            solve_mean_ms: ms,
            wh_per_km: wh,
            energy_wh: wh,
            distance_m: 1000.0,
            ..RunMetrics::default()
        },
    }
}

pub fn data(rows: Vec<RunRow>) -> ReportData {
    ReportData {
        experiment: "t".into(),
        rows,
        cycles: None,
        provenance: None,
        figure_inputs: None,
        loop_settings: None,
        sweeps: vec![],
    }
}
