//! Where spacing violations happen (issue 15, 4a): the metric's violation time
//! (gap < d_min + h_min v on the true lead, every plant step) split into the part
//! the start state forces (the violation continuous from the run's first step)
//! and the rest, for every (suite, strategy-preset, vehicle) from the steps
//! files: the same groups and labels as the energy and safety tables (a preset is
//! its own row, never pooled with its strategy's default).

use super::ReportData;
use crate::metrics::SpacingLimits;
use crate::results::label;
use crate::results::{Paths, RunRow};
use crate::table::f64_col;
use anyhow::Result;
use polars::prelude::DataFrame;
use std::collections::BTreeMap;
use std::fmt::Write;

/// (violation continuous from the start [steps], later violation [steps],
/// the largest later shortfall below the bound [m]) of one run.
pub fn split(gap: &[f64], speed: &[f64], limits: SpacingLimits) -> (usize, usize, f64) {
    let short: Vec<f64> = gap
        .iter()
        .zip(speed)
        .map(|(g, v)| limits.d_min_m + limits.h_min_s * v - g)
        .collect();
    let viol = |s: f64| s > 1e-6;
    let start = short.iter().take_while(|s| viol(**s)).count();
    let later: Vec<f64> = short[start..]
        .iter()
        .copied()
        .filter(|s| viol(*s))
        .collect();
    let worst = later.iter().copied().fold(0.0, f64::max);
    (start, later.len(), worst)
}

pub fn section(paths: &Paths, data: &ReportData, strategies: &[&str]) -> Result<Option<String>> {
    table(data, strategies, |r| data.steps(paths, &r.key))
}

/// The section from each run's steps (`steps`: None for a run without them).
fn table(
    data: &ReportData,
    strategies: &[&str],
    steps: impl Fn(&RunRow) -> Option<DataFrame>,
) -> Result<Option<String>> {
    let mut agg: BTreeMap<Key, Acc> = BTreeMap::new();
    for r in data
        .rows
        .iter()
        .filter(|r| r.ok && strategies.contains(&r.strategy.as_str()))
    {
        let Some(df) = steps(r) else {
            continue;
        };
        let (Ok(g), Ok(v), Ok(t)) = (
            f64_col(&df, "gap_m"),
            f64_col(&df, "speed_m_s"),
            f64_col(&df, "time_s"),
        ) else {
            continue;
        };
        // The plant step, from the steps themselves.
        let dt = if t.len() > 1 { t[1] - t[0] } else { 0.0 };
        let (s, l, w) = split(&g, &v, data.spacing());
        let e = agg.entry(key(r)).or_insert((0, 0.0, 0.0, 0.0, 0.0));
        e.0 += 1;
        e.1 += r.metrics.violation_s;
        e.2 += s as f64 * dt;
        e.3 += l as f64 * dt;
        e.4 = e.4.max(w);
    }
    if agg.is_empty() {
        return Ok(None);
    }
    let mut md = String::from("### Spacing violation: start state vs the rest\n\nViolation = gap to the true lead below d_min + h_min v (5 m + 1.5 s), counted every plant step (the metric). *From the start*: the violation continuous from the run's first step, which no controller can avoid (the scenario's start state); *later*: everything else.\n\n| suite | strategy | vehicle | runs | violation [s] | from the start [s] | later [s] | worst later shortfall [m] |\n|---|---|---|---:|---:|---:|---:|---:|\n");
    for ((suite, strat, veh), (n, tot, s, l, w)) in &agg {
        writeln!(
            md,
            "| {suite} | {strat} | {veh} | {n} | {tot:.1} | {s:.1} | {l:.1} | {w:.2} |"
        )?;
    }
    md.push('\n');
    Ok(Some(md))
}

/// (suite, strategy-preset label, vehicle).
type Key = (String, String, String);
/// (runs, violation, from the start, later [s], worst later shortfall [m]).
type Acc = (usize, f64, f64, f64, f64);

fn key(r: &RunRow) -> Key {
    (r.suite.clone(), label(r), r.vehicle.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_start_forced_violation_from_later_violation() {
        // Bound at v = 10: 20 m. Start too close for 2 steps, fine, then 1 step 0.5 m short.
        let gap = [15.0, 18.0, 25.0, 19.5, 22.0];
        let v = [10.0; 5];
        let (s, l, w) = split(&gap, &v, SpacingLimits::default());
        assert_eq!((s, l), (2, 1));
        assert!((w - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_preset_is_its_own_row_as_in_the_other_tables() {
        use crate::report::test_rows::{data, row};
        use polars::prelude::*;
        let mut fit = row("dp-mpc", "s/a", "single-speed", 5.0, 100.0);
        fit.preset = "paper-fit".into();
        fit.key += "-fit";
        let d = data(vec![row("dp-mpc", "s/a", "single-speed", 5.0, 100.0), fit]);
        let steps = |_: &RunRow| {
            df!("gap_m" => [50.0, 50.0], "speed_m_s" => [10.0, 10.0], "time_s" => [0.0, 0.1]).ok()
        };
        let md = table(&d, &["dp-mpc"], steps).unwrap().unwrap();
        assert!(md.contains("| s | dp-mpc | single-speed | 1 |"), "{md}");
        assert!(
            md.contains("| s | dp-mpc-paper-fit | single-speed | 1 |"),
            "{md}"
        );
    }
}
