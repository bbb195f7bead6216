//! The gap decomposition (issue 26 item 4): a real-time controller's energy above
//! the full-trip DP split into steps, each the difference of two runs of the same
//! experiment over the same scenarios, so the steps add up to the whole gap:
//!
//! | step | difference |
//! |---|---|
//! | horizon | `dp-mpc-oracle` (true lead, 10 s horizon) − `dp` (true lead, whole trip) |
//! | prediction | `dp-mpc` (behind the experiment's predictor) − `dp-mpc-oracle` |
//! | model | `dp-mpc-paper-fit` (the paper's fitted power model) − `dp-mpc` (plant costs) |
//! | solver | the controller − `dp-mpc-paper-fit` (same prediction, same model) |
//!
//! Every step is taken over the scenarios the controller ran (miqp: two), so a
//! row's steps sum to its own gap. `dp-mpc` itself has no model or solver step.

use super::tables::wh_per_km;
use super::ReportData;
use crate::results::label;
use crate::results::RunRow;
use anyhow::Result;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::Path;

/// The runs of each step's reference, by strategy label.
const DP: &str = "dp";
const ORACLE: &str = "dp-mpc-oracle";
const PREDICTED: &str = "dp-mpc";
const NAIVE: &str = "dp-mpc-constant-speed";
const PAPER_FIT: &str = "dp-mpc-paper-fit";

/// One row: a controller on a (suite, vehicle), its steps in Wh/km.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    pub suite: String,
    pub vehicle: String,
    pub controller: String,
    pub runs: usize,
    pub dp_wh_km: f64,
    pub horizon: f64,
    pub prediction: f64,
    /// The prediction step had the lead been predicted at constant speed.
    pub prediction_naive: Option<f64>,
    pub model: Option<f64>,
    pub solver: Option<f64>,
    pub total: f64,
}

/// Every controller's split; empty when the experiment lacks the references.
pub fn splits(data: &ReportData) -> Vec<Split> {
    // (suite, vehicle, label) -> scenario -> row
    let mut by: BTreeMap<(String, String, String), BTreeMap<String, &RunRow>> = BTreeMap::new();
    for r in data.rows.iter().filter(|r| r.ok) {
        by.entry((r.suite.clone(), r.vehicle.clone(), label(r)))
            .or_default()
            .insert(r.scenario.clone(), r);
    }
    let mut out = Vec::new();
    let pairs: BTreeSet<(String, String)> =
        by.keys().map(|(s, v, _)| (s.clone(), v.clone())).collect();
    for (suite, vehicle) in pairs {
        let get = |l: &str| by.get(&(suite.clone(), vehicle.clone(), l.to_owned()));
        let (Some(dp), Some(oracle), Some(pred)) = (get(DP), get(ORACLE), get(PREDICTED)) else {
            continue;
        };
        let fit = get(PAPER_FIT);
        let mut controllers: Vec<String> = vec![PREDICTED.into()];
        controllers.extend(
            by.keys()
                .filter(|(s, v, l)| {
                    s == &suite
                        && v == &vehicle
                        && ![DP, ORACLE, PREDICTED, NAIVE, "follower"].contains(&l.as_str())
                        && !l.ends_with("-oracle")
                })
                .map(|(_, _, l)| l.clone()),
        );
        for c in controllers {
            let Some(runs) = get(&c) else { continue };
            let needs_fit = c != PREDICTED;
            // The scenarios every reference of this row ran, and the controller.
            let scen: Vec<&String> = runs
                .keys()
                .filter(|s| dp.contains_key(*s) && oracle.contains_key(*s) && pred.contains_key(*s))
                .filter(|s| !needs_fit || fit.is_some_and(|f| f.contains_key(*s)))
                .collect();
            if scen.is_empty() {
                continue;
            }
            let e = |m: &BTreeMap<String, &RunRow>| -> Option<f64> {
                let rs: Option<Vec<&RunRow>> = scen.iter().map(|s| m.get(*s).copied()).collect();
                rs.map(|rs| wh_per_km(&rs))
            };
            let (Some(e_dp), Some(e_or), Some(e_pr), Some(e_c)) =
                (e(dp), e(oracle), e(pred), e(runs))
            else {
                continue;
            };
            let e_fit = if needs_fit { fit.and_then(e) } else { None };
            out.push(Split {
                suite: suite.clone(),
                vehicle: vehicle.clone(),
                controller: c.clone(),
                runs: scen.len(),
                dp_wh_km: e_dp,
                horizon: e_or - e_dp,
                prediction: e_pr - e_or,
                prediction_naive: get(NAIVE).and_then(e).map(|n| n - e_or),
                model: e_fit.map(|f| f - e_pr),
                solver: e_fit.map(|f| e_c - f),
                total: e_c - e_dp,
            });
        }
    }
    out
}

fn cell(x: Option<f64>, dp: f64) -> String {
    x.map_or("-".into(), |x| {
        format!("{x:+.1} ({:+.1} %)", 100.0 * x / dp)
    })
}

/// The section's Markdown with its figure; None when the experiment has no
/// decomposition.
pub fn section(data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let rows = splits(data);
    if rows.is_empty() {
        return Ok(None);
    }
    let mut md = String::from("## Gap decomposition: where the energy above the optimum goes\n\n");
    md.push_str("Energy above the full-trip DP (true lead, whole trip: the bound under its own constraints), in Wh/km and in % of the DP, split into steps that add up: **horizon** = `dp-mpc-oracle` − `dp` (the same DP every second over the 10 s horizon, still on the true lead); **prediction** = `dp-mpc` − `dp-mpc-oracle` (behind the experiment's predictor instead of the true lead; in brackets the same step behind a constant-speed lead); **model** = `dp-mpc-paper-fit` − `dp-mpc` (optimizing the paper's fitted power model instead of the plant's own costs); **solver** = the controller − `dp-mpc-paper-fit` (same prediction, same model, a different optimizer). Each row takes every step over the scenarios that controller ran. A negative step is possible: the DP is the optimum only under its own spacing constraints, and a controller that spends more time below d_min + h_min v than it can undercut it (the energy table's *gap to dp* says where).\n\n");
    md.push_str("| suite | vehicle | controller | runs | dp Wh/km | horizon | prediction (constant speed) | model | solver | total above dp |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for s in &rows {
        let naive = s
            .prediction_naive
            .map_or(String::new(), |n| format!(" ({n:+.1})"));
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.1} | {} | {}{naive} | {} | {} | {} |",
            s.suite,
            s.vehicle,
            s.controller,
            s.runs,
            s.dp_wh_km,
            cell(Some(s.horizon), s.dp_wh_km),
            cell(Some(s.prediction), s.dp_wh_km),
            cell(s.model, s.dp_wh_km),
            cell(s.solver, s.dp_wh_km),
            cell(Some(s.total), s.dp_wh_km),
        );
    }
    md.push('\n');
    md.push_str(&super::figures::decomposition_fig::draw(&rows, dir)?);
    md.push_str("Each bar starts at the DP's energy (0) and lays the steps end to end in the table's order; a negative step goes back to the left. The black tick is the controller's total above the DP.\n\n");
    Ok(Some(md))
}

#[cfg(test)]
mod tests {
    use super::super::test_rows::{data, row};
    use super::*;

    fn preset(mut r: RunRow, p: &str) -> RunRow {
        r.preset = p.into();
        r
    }

    #[test]
    fn the_steps_add_up_to_the_gap_over_the_controllers_own_runs() {
        let mut rows = Vec::new();
        for (s, k) in [("s/a", 0.0), ("s/b", 10.0)] {
            rows.push(row("dp", s, "v", 1.0, 100.0 + k));
            rows.push(preset(row("dp-mpc", s, "v", 1.0, 102.0 + k), "oracle"));
            rows.push(row("dp-mpc", s, "v", 1.0, 110.0 + k));
            rows.push(preset(row("dp-mpc", s, "v", 1.0, 115.0 + k), "paper-fit"));
            rows.push(row("nmpc", s, "v", 1.0, 112.0 + k));
        }
        // miqp ran on one scenario only: its steps are taken there.
        rows.push(row("miqp", "s/a", "v", 1.0, 120.0));
        let out = splits(&data(rows));
        let get = |c: &str| out.iter().find(|s| s.controller == c).unwrap();
        let nmpc = get("nmpc");
        assert_eq!(nmpc.runs, 2);
        assert!((nmpc.horizon - 2.0).abs() < 1e-9);
        assert!((nmpc.prediction - 8.0).abs() < 1e-9);
        assert!((nmpc.model.unwrap() - 5.0).abs() < 1e-9);
        // nmpc beats dp-mpc-paper-fit: a negative solver step.
        assert!((nmpc.solver.unwrap() + 3.0).abs() < 1e-9);
        let miqp = get("miqp");
        assert_eq!((miqp.runs, miqp.dp_wh_km), (1, 100.0));
        for s in &out {
            let sum = s.horizon + s.prediction + s.model.unwrap_or(0.0) + s.solver.unwrap_or(0.0);
            let own = if s.controller == "dp-mpc" {
                s.horizon + s.prediction
            } else {
                sum
            };
            assert!((own - s.total).abs() < 1e-9, "{s:?}");
        }
        assert_eq!(get("dp-mpc").model, None);
        assert!(out.iter().all(|s| s.controller != "dp-mpc-oracle"));
    }

    #[test]
    fn no_section_without_the_oracle_reference() {
        let rows = vec![
            row("dp", "s/a", "v", 1.0, 100.0),
            row("dp-mpc", "s/a", "v", 1.0, 110.0),
        ];
        let dir = tempfile::tempdir().unwrap();
        assert!(section(&data(rows), dir.path()).unwrap().is_none());
    }
}
