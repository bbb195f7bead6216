//! The safety table (issue 18 section 2): per strategy and vehicle, over the
//! suite and per scenario, collisions, minimum gap, time below d_min and d_min / 2,
//! plan fallbacks, safety-filter interventions and red-light crossings.
//!
//! A pure function of the runs' rows. Shown when any run had the loop's safety
//! filter on or belongs to the `stress` suite; failed runs are counted, never
//! folded into the figures.
//!
//! With the filter on, "0 collisions" and a minimum gap of d_min / 2 measure the
//! filter, not the controller (issue 26 item 3): every safety table then counts
//! the filter's interventions per strategy and marks a minimum gap at the
//! filter's floor. An experiment that runs a strategy again with the filter off
//! (an entry with `safety_filter = false`, e.g. `experiments/stress.toml`) gets
//! both rows side by side, so the unfiltered collisions stand beside the
//! filtered ones.

use super::ReportData;
use crate::results::label;
use crate::results::RunRow;
use crate::safety::signal::LINE_MARGIN_M;
use crate::safety::LEAD_WORST_DECEL_M_S2;
use std::collections::BTreeMap;
use std::fmt::Write;

pub fn section(data: &ReportData) -> Option<String> {
    let show = data
        .rows
        .iter()
        .any(|r| r.safety_filter || r.suite == "stress");
    if !show {
        return None;
    }
    let d = data.spacing().d_min_m;
    let mut md = format!(
        "## Safety\n\nAgainst the true lead and the true signal states. When on, every 0.1 s plant step the loop's safety filter (harness/src/safety/) keeps the *measured* \
         spacing at or above d_min / 2 = {:.1} m under the worst case (ego braking with its friction \
         brakes alone after this step, the lead braking at {LEAD_WORST_DECEL_M_S2} m/s^2 from its \
         last measurement) and, from the SPaT received, stops the ego {LINE_MARGIN_M} m before a red \
         (or a yellow turning red before it arrives) when it still can; it replaces the command \
         by the largest acceleration that does, and counts each replaced step (*interventions*). *Fallbacks*: control cycles whose plan was unusable (replaced by \
         the IDM fallback) or not a successful solve (the strategy's own fallback plan). *Red*: stop lines crossed on red. *Failed*: runs that ended in an \
         error (none enter the other columns).\n\n{}\n\n",
        0.5 * d,
        filter_note(data)
    );
    // A strategy run with the filter and again without it (a per-entry
    // `safety_filter` override, its own preset) shows both rows side by side:
    // rows sort by strategy, vehicle, then filter on before off.
    let mixed = mixed_filter(data);
    let filter_col = |r: &RunRow| {
        if !mixed {
            String::new()
        } else if r.safety_filter {
            "on | ".into()
        } else {
            "off | ".into()
        }
    };
    let (fh, fa) = if mixed {
        ("filter | ", "---|")
    } else {
        ("", "")
    };
    md += "### Over the suite\n\n";
    md += &format!(
        "| strategy | vehicle | {fh}runs | failed | collisions | min gap m | below d_min ({d} m) s | below d_min/2 s | fallbacks | interventions (steps) | cycles with one | red |\n|---|---|{fa}---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    );
    let mut by_pair: BTreeMap<PairKey, Vec<&RunRow>> = BTreeMap::new();
    let mut by_scn: BTreeMap<(String, PairKey), Vec<&RunRow>> = BTreeMap::new();
    for r in &data.rows {
        let k = pair_key(r);
        by_pair.entry(k.clone()).or_default().push(r);
        by_scn.entry((r.scenario.clone(), k)).or_default().push(r);
    }
    for ((_, v, _, s), rs) in &by_pair {
        md += &format!(
            "| {s} | {v} | {}{} |\n",
            filter_col(rs[0]),
            cells(data, rs, true)
        );
    }
    md += "\n### Per scenario\n\nMin gap: the smallest spacing to the true lead in the run. Distance: the ego's (a strategy that gives up and stands shows here).\n\n";
    md += &format!(
        "| scenario | strategy | vehicle | {fh}collisions | min gap m | below d_min s | below d_min/2 s | fallbacks | interventions (steps) | cycles with one | red | distance m |\n|---|---|---|{fa}---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    );
    for ((scn, (_, v, _, s)), rs) in &by_scn {
        let dist: f64 = rs
            .iter()
            .filter(|r| r.ok)
            .map(|r| r.metrics.distance_m)
            .sum();
        md += &format!(
            "| {scn} | {s} | {v} | {}{} | {dist:.0} |\n",
            filter_col(rs[0]),
            cells(data, rs, false)
        );
    }
    md.push('\n');
    Some(md)
}

/// (strategy kind, vehicle, filter off, label): a strategy's filtered and
/// unfiltered presets next to each other, filtered first.
type PairKey = (String, String, bool, String);

fn pair_key(r: &RunRow) -> PairKey {
    (
        r.strategy.clone(),
        r.vehicle.clone(),
        !r.safety_filter,
        label(r),
    )
}

/// Some runs had the filter on and others off.
fn mixed_filter(data: &ReportData) -> bool {
    let on = data.rows.iter().filter(|r| r.safety_filter).count();
    on > 0 && on < data.rows.len()
}

/// The table cells of a group of runs (`counts`: lead with runs and failed).
fn cells(data: &ReportData, rs: &[&RunRow], counts: bool) -> String {
    let ok: Vec<&&RunRow> = rs.iter().filter(|r| r.ok).collect();
    let sum = |f: fn(&RunRow) -> f64| ok.iter().map(|r| f(r)).sum::<f64>();
    let mut out = String::new();
    if counts {
        let _ = write!(out, "{} | {} | ", rs.len(), rs.len() - ok.len());
    } else if ok.is_empty() {
        return format!("failed: {} | | | | | | |", rs[0].error.replace('|', "/"));
    }
    let _ = write!(
        out,
        "{} | {} | {:.1} | {:.1} | {} | {} | {} | {}",
        sum(|r| r.metrics.collisions as f64),
        min_gap_cell(data, rs),
        sum(|r| r.metrics.below_d_min_s),
        sum(|r| r.metrics.below_half_d_min_s),
        sum(|r| r.metrics.fallbacks as f64),
        sum(|r| r.metrics.safety_interventions as f64),
        sum(|r| r.metrics.safety_cycles as f64),
        sum(|r| r.metrics.red_crossings as f64),
    );
    out
}

/// What the filter was, and what that means for the safety columns.
pub fn filter_note(data: &ReportData) -> String {
    let on = data.rows.iter().filter(|r| r.safety_filter).count();
    if on == 0 {
        return String::from("The loop's safety filter was off in every run: the collisions and gaps are the controllers' own.");
    }
    let floor = 0.5 * data.spacing().d_min_m;
    let what = format!(
        "it overrides any command that would let the spacing fall below d_min / 2 = {floor:.1} m in the worst case, so with it on the collisions and minimum gaps measure the filter as much as the controller (a minimum gap marked *filter floor* is the filter's {floor:.1} m; *interventions*: the plant steps whose command it replaced, per strategy)"
    );
    if on == data.rows.len() {
        return format!(
            "The loop's safety filter was on in every run: {what}. No run of this experiment had it off, so nothing here says what the controllers do without it (an entry with `safety_filter = false` and a preset of its own adds that)."
        );
    }
    format!(
        "The loop's safety filter was on in {on} of the {} runs: {what}. The runs with it off (column *filter*: off; entries with `safety_filter = false`, each a preset of its own) are the controllers' own collisions and gaps, on the same scenarios.",
        data.rows.len()
    )
}

/// The smallest gap over the group's completed runs, marked where it is the
/// filter's floor (a filtered run ending at d_min / 2, within 5 mm).
pub fn min_gap_cell(data: &ReportData, rs: &[&RunRow]) -> String {
    let ok = rs.iter().filter(|r| r.ok);
    let (gap, filtered) = ok.fold((f64::INFINITY, false), |(g, f), r| {
        if r.metrics.min_gap_m < g {
            (r.metrics.min_gap_m, r.safety_filter)
        } else {
            (g, f || (r.metrics.min_gap_m == g && r.safety_filter))
        }
    });
    let floor = 0.5 * data.spacing().d_min_m;
    if filtered && gap <= floor + 0.005 {
        format!("{gap:.2} (filter floor)")
    } else {
        format!("{gap:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_rows::{data, row};

    fn filtered(strategy: &str, gap: f64, interventions: u32) -> RunRow {
        let mut r = row(
            strategy,
            "stress/emergency-brake",
            "single-speed",
            5.0,
            150.0,
        );
        r.safety_filter = true;
        r.metrics.min_gap_m = gap;
        r.metrics.safety_interventions = interventions;
        r
    }

    #[test]
    fn a_filtered_run_at_the_floor_is_marked_and_its_interventions_counted() {
        let mut d = data(vec![filtered("nmpc", 2.5, 30), filtered("dp", 10.0, 0)]);
        d.experiment = "stress".into();
        let md = section(&d).unwrap();
        let line = md.lines().find(|l| l.starts_with("| nmpc |")).unwrap();
        assert!(line.contains("| 2.50 (filter floor) |"), "{line}");
        assert!(line.contains("| 30 |"), "{line}");
        assert!(
            md.contains("nothing here says what the controllers do without it"),
            "{md}"
        );
        assert!(!md.contains("| filter |"), "{md}");
        let dp = md.lines().find(|l| l.starts_with("| dp |")).unwrap();
        assert!(dp.contains("| 10.00 |"), "{dp}");
        // The comfort table counts them too.
        let t = crate::report::tables::safety_comfort(&d);
        let line = t.lines().find(|l| l.contains("| nmpc |")).unwrap();
        assert!(
            line.contains("| 2.50 (filter floor) |") && line.contains("| 30 |"),
            "{line}"
        );
    }

    #[test]
    fn a_strategy_with_and_without_the_filter_sits_side_by_side() {
        let mut off = filtered("nmpc", 0.0, 0);
        off.safety_filter = false;
        off.preset = "unfiltered".into();
        off.metrics.collisions = 1;
        let d = data(vec![
            filtered("nmpc", 2.5, 30),
            off,
            filtered("dp", 10.0, 0),
            filtered("relaxed-nmpc", 2.5, 3),
        ]);
        let md = section(&d).unwrap();
        assert!(md.contains("on in 3 of the 4 runs"), "{md}");
        let suite: Vec<&str> = md
            .lines()
            .skip_while(|l| !l.starts_with("### Over the suite"))
            .filter(|l| l.starts_with("| ") && !l.starts_with("| strategy"))
            .take_while(|l| !l.starts_with("| scenario"))
            .collect();
        let names: Vec<&str> = suite
            .iter()
            .map(|l| l.split(" | ").next().unwrap())
            .collect();
        assert_eq!(
            names,
            ["| dp", "| nmpc", "| nmpc-unfiltered", "| relaxed-nmpc"],
            "{md}"
        );
        assert!(
            suite[1].contains("| on | ") && suite[1].contains("| 2.50 (filter floor) |"),
            "{}",
            suite[1]
        );
        // The unfiltered row: its collision and its 0 m gap, no floor mark.
        assert!(
            suite[2].contains("| off | 1 | 0 | 1 | 0.00 |"),
            "{}",
            suite[2]
        );
    }

    #[test]
    fn unfiltered_runs_are_not_marked() {
        let mut r = filtered("nmpc", 2.5, 0);
        r.safety_filter = false;
        let d = data(vec![r]);
        assert!(filter_note(&d).contains("off in every run"));
        let t = crate::report::tables::safety_comfort(&d);
        assert!(
            !t.contains("filter floor") && !t.contains("interventions"),
            "{t}"
        );
    }
}
