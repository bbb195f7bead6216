//! The per-variant table of a sweep experiment: for every (suite, strategy) the
//! energy and shifts per km of each vehicle variant, and the energy change
//! against the base vehicle's first variant on the same scenarios, variants in
//! the order the experiment lists its sweep points (e.g. the shift-model
//! ablation: `shift=0.5s` against `shift=0s`, its first value).

use super::tables::wh_per_km;
use super::ReportData;
use crate::results::label;
use crate::results::RunRow;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Markdown, or None when no row comes from a sweep variant.
pub fn section(data: &ReportData) -> Option<String> {
    let ok: Vec<&RunRow> = data.rows.iter().filter(|r| r.ok).collect();
    if !ok.iter().any(|r| r.vehicle.contains('@')) {
        return None;
    }
    // (suite, strategy, base) -> (listed position, variant) -> rows.
    type Variants<'a> = BTreeMap<(usize, String), Vec<&'a RunRow>>;
    let mut g: BTreeMap<(String, String, String), Variants> = BTreeMap::new();
    for r in &ok {
        g.entry((r.suite.clone(), label(r), r.vehicle_base.clone()))
            .or_default()
            .entry((listed_position(data, r), r.vehicle.clone()))
            .or_default()
            .push(r);
    }
    let mut md = String::from("### Every variant: energy and shifts\n\nDistance-weighted over a variant's runs. *vs first variant*: energy against the first variant of the same base vehicle and strategy, as the experiment lists its sweep points (its first value of each sweep), on the scenarios both ran.\n\n| suite | strategy | vehicle variant | runs | Wh/km | shifts per km | vs first variant |\n|---|---|---|---:|---:|---:|---:|\n");
    for ((suite, strat, _), variants) in &g {
        let (first_name, first) = variants
            .iter()
            .next()
            .map(|((_, n), r)| (n.clone(), r.clone()))
            .unwrap_or_default();
        for ((_, name), rows) in variants {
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

/// Where the experiment lists a run's vehicle variant: its index among the
/// variants of its base vehicle (sweep values in the order given); variants the
/// recorded experiment does not produce (or results without one) sort after, by
/// name.
fn listed_position(data: &ReportData, r: &RunRow) -> usize {
    crate::sweep::variants(&r.vehicle_base, &data.sweeps)
        .ok()
        .and_then(|vs| vs.iter().position(|v| v.name == r.vehicle))
        .unwrap_or(usize::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_rows::{data, row};

    fn variant(v: &str, wh: f64) -> RunRow {
        let mut r = row("dp", "paper-sumo/run-01", v, 5.0, wh);
        r.vehicle_base = "three-speed".into();
        r
    }

    #[test]
    fn the_reference_is_the_first_listed_sweep_value_not_the_first_name() {
        // In name order `shift=0.5s` < `shift=0s`; the experiment lists 0 first.
        let mut d = data(vec![
            variant("three-speed@shift=0.5s", 110.0),
            variant("three-speed@shift=0s", 100.0),
        ]);
        d.sweeps = vec![crate::sweep::Sweep {
            name: "shift".into(),
            field: "transmission.shift_time_s".into(),
            values: vec![toml::Value::Float(0.0), toml::Value::Float(0.5)],
            labels: Some(vec!["0s".into(), "0.5s".into()]),
            vehicles: None,
        }];
        let md = section(&d).unwrap();
        let rows: Vec<&str> = md
            .lines()
            .filter(|l| l.starts_with("| paper-sumo"))
            .collect();
        assert!(
            rows[0].contains("| three-speed@shift=0s |")
                && rows[0].contains("+0.00 % vs `three-speed@shift=0s`"),
            "{md}"
        );
        assert!(
            rows[1].contains("| three-speed@shift=0.5s |")
                && rows[1].contains("+10.00 % vs `three-speed@shift=0s`"),
            "{md}"
        );
        // Without the recorded experiment: name order, as before.
        d.sweeps.clear();
        let md = section(&d).unwrap();
        assert!(md.contains("-9.09 % vs `three-speed@shift=0.5s`"), "{md}");
    }
}
