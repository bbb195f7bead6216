//! The per-variant table of a sweep experiment: for every (suite, strategy) the
//! energy and shifts per km of each vehicle variant, and the energy change
//! against the base vehicle's first variant on the same scenarios (e.g. the
//! shift-model ablation: `shift=0s` vs `shift=0.5s`).

use super::tables::label;
use super::tables::wh_per_km;
use super::ReportData;
use crate::runner::RunRow;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Markdown, or None when no row comes from a sweep variant.
pub fn section(data: &ReportData) -> Option<String> {
    let ok: Vec<&RunRow> = data.rows.iter().filter(|r| r.ok).collect();
    if !ok.iter().any(|r| r.vehicle.contains('@')) {
        return None;
    }
    // (suite, strategy, base) -> variant -> rows, variants in name order.
    let mut g: BTreeMap<(String, String, String), BTreeMap<String, Vec<&RunRow>>> = BTreeMap::new();
    for r in &ok {
        g.entry((r.suite.clone(), label(r), r.vehicle_base.clone()))
            .or_default()
            .entry(r.vehicle.clone())
            .or_default()
            .push(r);
    }
    let mut md = String::from("### Every variant: energy and shifts\n\nDistance-weighted over a variant's runs. *vs first variant*: energy against the named first variant (in name order) of the same base vehicle and strategy, on the scenarios both ran.\n\n| suite | strategy | vehicle variant | runs | Wh/km | shifts per km | vs first variant |\n|---|---|---|---:|---:|---:|---:|\n");
    for ((suite, strat, _), variants) in &g {
        let (first_name, first) = variants
            .iter()
            .next()
            .map(|(n, r)| (n.clone(), r.clone()))
            .unwrap_or_default();
        for (name, rows) in variants {
            let km: f64 = rows.iter().map(|r| r.metrics.distance_m).sum::<f64>() / 1000.0;
            let shifts: f64 = rows.iter().map(|r| r.metrics.gear_shifts as f64).sum();
            let common: Vec<&RunRow> = rows
                .iter()
                .copied()
                .filter(|r| first.iter().any(|f| f.scenario == r.scenario))
                .collect();
            let base: Vec<&RunRow> = first
                .iter()
                .copied()
                .filter(|f| common.iter().any(|r| r.scenario == f.scenario))
                .collect();
            let vs = if common.is_empty() {
                "-".to_owned()
            } else {
                format!(
                    "{:+.2} % vs `{first_name}`",
                    (wh_per_km(&common) / wh_per_km(&base) - 1.0) * 100.0
                )
            };
            let _ = writeln!(
                md,
                "| {suite} | {strat} | {name} | {} | {:.1} | {:.2} | {vs} |",
                rows.len(),
                wh_per_km(rows),
                shifts / km
            );
        }
    }
    md.push('\n');
    Some(md)
}
