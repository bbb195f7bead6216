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
//! the filter's interventions per strategy, marks a minimum gap at the filter's
//! floor, and [`filter_note`] points to the unfiltered counterpart experiment's
//! report (a report reads only its own results, so it cannot quote it).

use super::tables::label;
use super::ReportData;
use crate::runner::RunRow;
use crate::safety::signal::LINE_MARGIN_M;
use crate::safety::LEAD_WORST_DECEL_M_S2;
use std::collections::BTreeMap;
use std::fmt::Write;

type Key = (String, String, String);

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
    let header = format!(
        "| strategy | vehicle | runs | failed | collisions | min gap m | below d_min ({d} m) s | below d_min/2 s | fallbacks | interventions (steps) | cycles with one | red |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    );
    md += "### Over the suite\n\n";
    md += &header;
    let mut by_pair: BTreeMap<(String, String), Vec<&RunRow>> = BTreeMap::new();
    let mut by_scn: BTreeMap<Key, Vec<&RunRow>> = BTreeMap::new();
    for r in &data.rows {
        by_pair
            .entry((label(r), r.vehicle.clone()))
            .or_default()
            .push(r);
        by_scn
            .entry((r.scenario.clone(), label(r), r.vehicle.clone()))
            .or_default()
            .push(r);
    }
    for ((s, v), rs) in &by_pair {
        md += &format!("| {s} | {v} | {} |\n", cells(data, rs, true));
    }
    md += "\n### Per scenario\n\nMin gap: the smallest spacing to the true lead in the run. Distance: the ego's (a strategy that gives up and stands shows here).\n\n";
    md += "| scenario | strategy | vehicle | collisions | min gap m | below d_min s | below d_min/2 s | fallbacks | interventions (steps) | cycles with one | red | distance m |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for ((scn, s, v), rs) in &by_scn {
        let dist: f64 = rs
            .iter()
            .filter(|r| r.ok)
            .map(|r| r.metrics.distance_m)
            .sum();
        md += &format!(
            "| {scn} | {s} | {v} | {} | {dist:.0} |\n",
            cells(data, rs, false)
        );
    }
    md.push('\n');
    Some(md)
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

/// Experiments run with the filter on and their counterpart with it off, as
/// `experiments/stress.toml` names it.
const UNFILTERED_COUNTERPART: [(&str, &str); 1] = [("stress", "stress-unfiltered")];

/// What the filter was, what that means for the safety columns, and where the
/// unfiltered loop is reported.
pub fn filter_note(data: &ReportData) -> String {
    let on = data.rows.iter().filter(|r| r.safety_filter).count();
    if on == 0 {
        let mut s = String::from("The loop's safety filter was off in every run: the collisions and gaps are the controllers' own.");
        if let Some((f, _)) = UNFILTERED_COUNTERPART
            .iter()
            .find(|(_, off)| *off == data.experiment)
        {
            s += &format!(" The same suite with the filter on is the experiment `{f}`: `reports/{f}/report.md`.");
        }
        return s;
    }
    let state = if on == data.rows.len() {
        "on in every run"
    } else {
        "on in some runs only"
    };
    let floor = 0.5 * data.spacing().d_min_m;
    let mut s = format!(
        "The loop's safety filter was {state}: it overrides any command that would let the spacing fall below d_min / 2 = {floor:.1} m in the worst case, so with it on the collisions and minimum gaps measure the filter as much as the controller (a minimum gap marked *filter floor* is the filter's {floor:.1} m; *interventions*: the plant steps whose command it replaced, per strategy)."
    );
    match UNFILTERED_COUNTERPART
        .iter()
        .find(|(f, _)| *f == data.experiment)
    {
        Some((_, off)) => s += &format!(
            " What the controllers do without it is the experiment `{off}` (the same suite, filter off): `reports/{off}/report.md`; this report reads only its own results, so its collisions are not repeated here."
        ),
        None => s += " No experiment is known to rerun these runs with the filter off, so nothing here says what the controllers do without it.",
    }
    s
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
        assert!(md.contains("`reports/stress-unfiltered/report.md`"), "{md}");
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
