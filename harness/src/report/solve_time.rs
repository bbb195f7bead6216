//! The report's solve-time table, and the one aggregation behind it
//! ([`groups`]): the paper table's solve-time figures are read from the same
//! groups (issue 26 item 2), so the two can never disagree.

use super::ReportData;
use crate::metrics::{
    format_duration, over_budget, over_budget_rule, percentile, GapStats, OVER_BUDGET_TOLERANCE_S,
};
use crate::results::label;
use crate::results::RunRow;
use crate::table::{f64_col, str_col};
use std::collections::BTreeMap;
use std::fmt::Write;

/// One row of the solve-time table: every control cycle of a (strategy-preset,
/// vehicle) pooled over every suite the experiment ran.
#[derive(Debug, Clone, Default)]
pub struct SolveRow {
    /// Solve times [ms], sorted.
    pub solve_ms: Vec<f64>,
    /// Build times [ms], in cycle order.
    pub build_ms: Vec<f64>,
    /// Cycles over the budget (build + solve, past the tolerance).
    pub over: usize,
    /// Cycles per solve status.
    pub statuses: BTreeMap<String, usize>,
    pub gaps: Vec<f64>,
}

impl SolveRow {
    pub fn cycles(&self) -> usize {
        self.solve_ms.len()
    }
    pub fn mean_ms(&self) -> f64 {
        self.solve_ms.iter().sum::<f64>() / self.solve_ms.len() as f64
    }
    /// The mean as the table prints it (the paper table quotes this string).
    pub fn mean_cell(&self) -> String {
        format!("{:.2}", self.mean_ms())
    }
    pub fn p50_ms(&self) -> f64 {
        percentile(&self.solve_ms, 0.5)
    }
}

/// The loop's budget (the default loop's for results recorded without it) [s].
pub fn budget_s(data: &ReportData) -> f64 {
    data.loop_settings
        .as_ref()
        .map_or(crate::sim::LoopSettings::default().budget_s, |l| l.budget_s)
}

/// The solve-time table's rows, by (strategy-preset label, vehicle); empty
/// without a cycles table.
pub fn groups(data: &ReportData) -> BTreeMap<(String, String), SolveRow> {
    let mut g: BTreeMap<(String, String), SolveRow> = BTreeMap::new();
    let Some(c) = &data.cycles else { return g };
    // Older results have no gap column; their gaps read as absent.
    let gaps = f64_col(c, "mip_gap").unwrap_or_default();
    let (Ok(keys), Ok(solve), Ok(build), Ok(status)) = (
        str_col(c, "key"),
        f64_col(c, "solve_s"),
        f64_col(c, "build_s"),
        str_col(c, "status"),
    ) else {
        return g;
    };
    let budget = budget_s(data);
    let by_key: BTreeMap<&str, &RunRow> = data.rows.iter().map(|r| (r.key.as_str(), r)).collect();
    for i in 0..keys.len() {
        let Some(r) = by_key.get(keys[i].as_str()) else {
            continue;
        };
        let e = g.entry((label(r), r.vehicle.clone())).or_default();
        e.solve_ms.push(solve[i] * 1e3);
        e.build_ms.push(build[i] * 1e3);
        // Counted on the (solve, build) pair before the solve times are sorted.
        e.over += usize::from(over_budget(solve[i] + build[i], budget));
        *e.statuses.entry(status[i].clone()).or_default() += 1;
        if let Some(&gap) = gaps.get(i) {
            e.gaps.push(gap);
        }
    }
    for e in g.values_mut() {
        e.solve_ms.sort_by(f64::total_cmp);
    }
    g
}

pub fn solve_time(data: &ReportData) -> String {
    let budget_s = budget_s(data);
    let rule = over_budget_rule(budget_s);
    let budget = format_duration(budget_s);
    let tol = format_duration(OVER_BUDGET_TOLERANCE_S);
    let mut md = format!("## Solve time\n\nWall time of `Strategy::plan` only (problem building is timed separately), one core per run, every control cycle of a strategy and vehicle pooled over all the experiment's suites. Shifted geometric mean with a 10 ms shift. Budget: {budget} per cycle. *Over budget*: cycles whose build + solve time exceeds the budget by more than {tol} ({rule}); a strategy stopped at its time limit ends one node or iteration after it, which the tolerance allows.\n\nCertified gap: the plan's relative gap to its proven bound, (objective − bound) / max(|objective|, 1), for branch-and-bound strategies (p50 / p90 / max over cycles).\n\n| strategy | vehicle | cycles | mean ms | p50 | p95 | p99 | max | sgm10 | build mean ms | over budget ({rule}) | certified gap p50 / p90 / max | statuses |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n");
    for ((s, v), row) in groups(data) {
        let t = &row.solve_ms;
        let gap = GapStats::of(row.gaps.iter().copied()).map_or("-".to_owned(), |g| {
            format!(
                "{:.2} / {:.2} / {:.2} %",
                100.0 * g.p50,
                100.0 * g.p90,
                100.0 * g.max
            )
        });
        let stat = row
            .statuses
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            md,
            "| {s} | {v} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {gap} | {stat} |",
            t.len(),
            row.mean_cell(),
            row.p50_ms(),
            percentile(t, 0.95),
            percentile(t, 0.99),
            t.last().copied().unwrap_or(f64::NAN),
            shifted_geomean(t, 10.0),
            row.build_ms.iter().sum::<f64>() / row.build_ms.len() as f64,
            row.over,
        );
    }
    md.push('\n');
    md
}

/// Shifted geometric mean with shift `s` (same unit as the data).
pub fn shifted_geomean(xs: &[f64], s: f64) -> f64 {
    (xs.iter().map(|x| (x + s).ln()).sum::<f64>() / xs.len() as f64).exp() - s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_rows::{data, row};
    use crate::report::THREE_SPEED;
    use polars::prelude::*;

    #[test]
    fn solve_time_gives_the_certified_gap_of_bnb_strategies_only() {
        let mut d = data(vec![
            row("miqp", "s/r", THREE_SPEED, 1000.0, 190.0),
            row("nmpc", "s/r", THREE_SPEED, 5.0, 185.0),
        ]);
        let (m, n) = ("s/r__miqp__three-speed", "s/r__nmpc__three-speed");
        d.cycles = Some(
            df!(
                "key" => [m, m, m, m, n],
                "solve_s" => [1.0, 1.0, 1.0, 1.0, 0.005],
                "build_s" => [0.0, 0.0, 0.0, 0.0, 0.0],
                "status" => ["time-limit", "time-limit", "time-limit", "time-limit", "optimal"],
                "mip_gap" => [Some(0.002), Some(0.004), Some(0.2), None, None],
            )
            .unwrap(),
        );
        let md = solve_time(&d);
        let line = |who: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| {who} ")))
                .unwrap()
                .to_owned()
        };
        assert!(
            line("miqp").contains("| 0.40 / 20.00 / 20.00 % |"),
            "{}",
            line("miqp")
        );
        assert!(line("nmpc").contains("| - |"), "{}", line("nmpc"));
        // Results without the column still report.
        d.cycles = Some(d.cycles.take().unwrap().drop("mip_gap").unwrap());
        assert!(solve_time(&d).contains("| miqp "));
    }

    #[test]
    fn solve_time_counts_over_budget_past_the_stated_tolerance() {
        let mut d = data(vec![row("miqp", "s/r", THREE_SPEED, 1000.0, 190.0)]);
        let m = "s/r__miqp__three-speed";
        // Stopped at the 1 s limit 7 ms and 18 ms late (within the tolerance), once
        // 45 ms late, once early; the largest solve has the smallest build.
        d.cycles = Some(
            df!(
                "key" => [m, m, m, m],
                "solve_s" => [1.007, 1.016, 0.300, 1.045],
                "build_s" => [0.0, 0.002, 0.004, 0.0],
                "status" => ["time-limit", "time-limit", "optimal", "time-limit"],
            )
            .unwrap(),
        );
        let md = solve_time(&d);
        assert!(md.contains("| over budget (> 1 s + 20 ms) |"), "{md}");
        assert!(md.contains("by more than 20 ms"), "{md}");
        let line = md.lines().find(|l| l.starts_with("| miqp ")).unwrap();
        let cols: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!(cols[11], "1", "{line}");
    }
}
