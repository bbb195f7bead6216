//! The report's "Paper vs ecoshift" table: the paper's headline numbers beside
//! ours, each eco-MPC figure naming the strategy behind it. Only experiments that
//! ran the paper's suites (paper-sumo, th55-like) get it, and only with the rows
//! they can fill.
//!
//! Every comparison is in the report's one sign convention (`compare`), so a
//! number here reads as the energy table's for the same runs; the solve time is
//! the solve-time table's own row (`solve_time::groups`); the "why" column gives
//! the measured causes (`paper_causes`) and its words follow their signs.

use super::compare::{change, paper_saving, signed_pct};
use super::paper_causes::{
    causes, dp_break_even, dp_equal_eta_why, dp_own_why, dp_vs_single, follower_why, time_limited,
    BREAK_EVEN_ELSEWHERE, THREE_SPEED_EQUAL_ETA,
};
use super::tables::{intensity_on, suite_intensity, wh_per_km};
use super::ReportData;
use super::{SINGLE_SPEED, THREE_SPEED};
use crate::metrics::format_duration;
use crate::results::label;
use crate::results::RunRow;
use std::fmt::Write;

/// The eco-driving MPCs whose three-speed runs the paper's saving compares.
const ECO_MPCS: [&str; 3] = ["miqp", "enum", "relaxed-nmpc"];

/// The suites the paper reports on, with their short names and the paper's
/// saving [%]; without a run on one, no row compares like with like.
const PAPER_SUITES: [(&str, &str, f64); 2] =
    [("paper-sumo", "SUMO", 12.01), ("th55-like", "TH55", 11.36)];

/// Rows of the table, and the quantities this experiment could not fill.
#[derive(Default)]
struct Rows {
    md: String,
    not_run: Vec<String>,
}

impl Rows {
    fn add(&mut self, quantity: &str, paper: &str, ours: Option<String>, why: &str) {
        match ours {
            Some(v) => {
                let _ = writeln!(self.md, "| {quantity} | {paper} | {v} | {why} |");
            }
            None => self.not_run.push(quantity.to_owned()),
        }
    }
}

/// Every eco MPC that ran on a suite's three-speed runs, each against the
/// single-speed `nmpc` on the same runs: (strategy, its Wh/km, nmpc's, runs).
fn ecos<'a>(data: &ReportData, suite: &str) -> Vec<(&'a str, f64, f64, usize)> {
    ECO_MPCS
        .into_iter()
        .filter_map(|e| {
            let scen: Vec<&str> = data
                .rows
                .iter()
                .filter(|r| r.ok && r.suite == suite && label(r) == e && r.vehicle == THREE_SPEED)
                .map(|r| r.scenario.as_str())
                .collect();
            let three = intensity_on(data, &scen, e, THREE_SPEED)?;
            let single = intensity_on(data, &scen, "nmpc", SINGLE_SPEED)?;
            Some((e, three, single, scen.len()))
        })
        .collect()
}

fn joined(parts: Vec<String>) -> Option<String> {
    (!parts.is_empty()).then(|| parts.join("; "))
}

pub fn paper_vs_ecoshift(data: &ReportData) -> Option<String> {
    let ran = |suite: &str| data.rows.iter().any(|r| r.suite == suite);
    if !PAPER_SUITES.iter().any(|(s, _, _)| ran(s)) {
        return None;
    }
    let budget = format_duration(super::solve_time::budget_s(data));
    let motor = "our plant uses the measured VW ID.3 map and pack (the paper's Autonomie model is unpublished), our P_aux, mu and limits are stated choices in vehicles/*.toml";
    let eco_note = "each eco MPC that ran on the suite's three-speed runs (miqp, enum, relaxed-nmpc) against the single-speed `nmpc` on the same runs";
    let mut rows = Rows::default();
    let mut context = Rows::default();
    for (suite, short, paper) in PAPER_SUITES {
        let eco = ecos(data, suite);
        let ours = joined(
            eco.iter()
                .map(|&(e, x, y, n)| format!("{} (`{e}`, {n} runs)", change(x, y)))
                .collect(),
        );
        // Time-limited cycles from the runs' own statuses: a `time-limit` plan is
        // the best incumbent, not an optimum.
        let tl: Vec<String> = eco
            .iter()
            .filter_map(|&(e, ..)| time_limited(data, suite, e, &budget))
            .collect();
        let tl = if tl.is_empty() {
            String::new()
        } else {
            format!("; {}", tl.join("; "))
        };
        let traffic = if suite == "paper-sumo" {
            "SUMO traffic is our regeneration (scenarios/README.md)"
        } else {
            "th55-like is a synthetic SUMO corridor, not the recorded road test"
        };
        let why = format!(
            "measured: {}{tl}. Also: {motor}; {traffic}; {eco_note}",
            causes(data, suite)
        );
        rows.add(
            &format!("{short}: 3-speed vs 1-speed energy"),
            &paper_saving(paper),
            ours,
            &why,
        );
        if suite == "paper-sumo" {
            rows.add(
                "SUMO: 1-speed `nmpc` Wh/km",
                "203.6",
                suite_intensity(data, suite, "nmpc", SINGLE_SPEED)
                    .map(|(x, n)| format!("{x:.1} ({n} runs)")),
                motor,
            );
            rows.add(
                "SUMO: 3-speed eco MPC Wh/km",
                "179.1",
                joined(
                    eco.iter()
                        .map(|&(e, x, _, n)| format!("{x:.1} ({e}, {n} runs)"))
                        .collect(),
                ),
                motor,
            );
        }
        if ran(suite) {
            context_rows(data, suite, short, &mut context);
        }
    }
    solve_row(data, &budget, &mut rows);
    rows.md += &context.md;
    rows.not_run.extend(context.not_run);
    let mut md = String::from("## Paper vs ecoshift\n\nIn the report's sign convention: negative = the three-speed (or the row's strategy) uses less energy than its reference. The context rows are ours, not the paper's: the oracle `dp` on each vehicle separates the gearbox from the controller.\n\n");
    if rows.md.is_empty() {
        md.push_str("This experiment ran no strategy these rows compare.\n");
    } else {
        md.push_str("| quantity | paper | ecoshift | why they differ |\n|---|---:|---:|---|\n");
        md.push_str(&rows.md);
    }
    if !rows.not_run.is_empty() {
        let _ = writeln!(
            md,
            "\nNot run in this experiment: {}.",
            rows.not_run.join("; ")
        );
    }
    md.push('\n');
    Some(md)
}

/// The oracle and follower rows of one suite: what the gearbox costs with ideal
/// control, with equal efficiency, where it breaks even, and without eco-driving.
fn context_rows(data: &ReportData, suite: &str, short: &str, rows: &mut Rows) {
    let own = dp_vs_single(data, suite, THREE_SPEED);
    rows.add(
        &format!("{short} context: oracle `dp`, 3-speed vs 1-speed"),
        "-",
        own.map(|(p, n)| format!("{} ({n} runs)", signed_pct(p))),
        &own.map_or(String::new(), |(p, _)| dp_own_why(p)),
    );
    let equal = dp_vs_single(data, suite, THREE_SPEED_EQUAL_ETA);
    rows.add(
        &format!(
            "{short} context: oracle `dp`, `{THREE_SPEED_EQUAL_ETA}` (equal efficiency) vs 1-speed"
        ),
        "-",
        equal.map(|(p, n)| format!("{} ({n} runs)", signed_pct(p))),
        &equal.map_or(String::new(), |(p, _)| dp_equal_eta_why(p)),
    );
    // Shown where the oracle ran on both vehicles (to say where the number is)
    // or where a sweep gives it (the sensitivity experiment's variants).
    let break_even = dp_break_even(data, suite);
    if own.is_some() || break_even.is_some() {
        let (cell, why) = match break_even {
            Some((x, br)) => (
                x,
                format!("where the oracle's 3-speed vs 1-speed crosses 0 as the three-speed's gearbox efficiency rises (the ID.3 map; linear between {br})"),
            ),
            None => (
                "-".to_owned(),
                format!("the break-even efficiency is {BREAK_EVEN_ELSEWHERE}"),
            ),
        };
        rows.add(
            &format!("{short} context: break-even 3-speed gearbox efficiency (`dp`)"),
            "-",
            Some(cell),
            &why,
        );
    }
    // Over the follower's three-speed runs, as the energy table's follower row.
    let f3: Vec<&RunRow> = data
        .rows
        .iter()
        .filter(|r| r.ok && r.suite == suite && label(r) == "follower" && r.vehicle == THREE_SPEED)
        .collect();
    let scen: Vec<&str> = f3.iter().map(|r| r.scenario.as_str()).collect();
    let fol = intensity_on(data, &scen, "follower", SINGLE_SPEED)
        .map(|one| format!("{} ({} runs)", change(wh_per_km(&f3), one), f3.len()));
    rows.add(
        &format!("{short} context: `follower` 3-speed vs 1-speed"),
        "-",
        fol,
        &follower_why(own.map(|(p, _)| p)),
    );
}

/// The solve-time table's own `miqp` / three-speed row: the same cycles, the
/// same mean, and how many of them stopped at the time limit.
fn solve_row(data: &ReportData, budget: &str, rows: &mut Rows) {
    let groups = super::solve_time::groups(data);
    let row = groups.get(&("miqp".to_owned(), THREE_SPEED.to_owned()));
    let ours = row.map(|g| {
        format!(
            "{} ms (`miqp` / `{THREE_SPEED}`, {} cycles over all suites: the solve-time table's row)",
            g.mean_cell(),
            g.cycles()
        )
    });
    let tl = row.map_or(0, |g| g.statuses.get("time-limit").copied().unwrap_or(0));
    let why = match row {
        Some(g) if tl > 0 => format!(
            "different solver and machine; {tl} of these {} cycles ended at the {budget} time limit without a certificate, so this mean is the budget, not a time to optimality",
            g.cycles()
        ),
        _ => "different solver and machine".to_owned(),
    };
    rows.add(
        "mean solve time per MPC cycle",
        "0.27 s (Gurobi, i7-8700)",
        ours,
        &why,
    );
}

#[cfg(test)]
#[path = "paper_table_tests.rs"]
mod tests;
