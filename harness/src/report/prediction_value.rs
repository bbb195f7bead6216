//! The value of prediction (issue 25 item 2): each strategy's energy against its
//! lead prediction's RMSE at 10 s, from the oracle through the oracle degraded at
//! rising levels (`prediction_error` entries) to the real predictors. The RMSE is
//! the bench's record in `figure_inputs.json` ([`crate::prediction_value`]: open
//! loop, the runs' own predictor, seed and scenarios); the energy the runs'.

use super::tables::wh_per_km;
use super::ReportData;
use crate::prediction_value::PredictionPoint;
use crate::results::RunRow;
use anyhow::Result;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

/// One point of a (strategy, vehicle) curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub point: PredictionPoint,
    pub vehicle: String,
    pub runs: usize,
    pub wh_km: f64,
    /// The full-trip `dp` on the same vehicle and scenarios, when it ran them all.
    pub dp_wh_km: Option<f64>,
}

/// Table order: the oracle, its degradations by kind and level, then the real
/// predictors from the most to the least accurate.
fn order(p: &PredictionPoint) -> (u8, String, i64, i64) {
    let milli = |x: f64| (x * 1e3).round() as i64;
    match (&p.error, p.predictor.as_str()) {
        (None, "oracle") => (0, String::new(), 0, 0),
        (Some(e), _) => (1, e.kind.name().into(), milli(e.level), 0),
        (None, _) => (2, String::new(), milli(p.rmse_pos_m), 0),
    }
}

/// Every (entry, vehicle) with completed runs; empty without recorded points.
pub fn cells(data: &ReportData) -> Vec<Cell> {
    let Some(points) = data.figure_inputs.as_ref().map(|f| &f.prediction_points) else {
        return vec![];
    };
    // (strategy, preset, vehicle) -> completed runs
    let mut by: BTreeMap<(&str, &str, &str), Vec<&RunRow>> = BTreeMap::new();
    for r in data.rows.iter().filter(|r| r.ok) {
        by.entry((&r.strategy, &r.preset, &r.vehicle))
            .or_default()
            .push(r);
    }
    let mut out = Vec::new();
    for p in points {
        for ((s, pr, v), rows) in &by {
            if *s != p.strategy || *pr != p.preset {
                continue;
            }
            let dp: Option<Vec<&RunRow>> = rows
                .iter()
                .map(|r| {
                    by.get(&("dp", "default", v))
                        .and_then(|d| d.iter().find(|d| d.scenario == r.scenario).copied())
                })
                .collect();
            out.push(Cell {
                point: p.clone(),
                vehicle: (*v).to_owned(),
                runs: rows.len(),
                wh_km: wh_per_km(rows),
                dp_wh_km: dp.map(|d| wh_per_km(&d)),
            });
        }
    }
    out.sort_by(|a, b| order(&a.point).cmp(&order(&b.point)));
    out
}

/// The section's Markdown with its figure; None unless the bench recorded points.
pub fn section(data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let cells = cells(data);
    if cells.is_empty() {
        return Ok(None);
    }
    // Columns: (strategy, vehicle) in name order; rows: predictor labels in table order.
    let mut cols: Vec<(String, String)> = cells
        .iter()
        .map(|c| (c.point.strategy.clone(), c.vehicle.clone()))
        .collect();
    cols.sort();
    cols.dedup();
    let mut labels: Vec<String> = Vec::new();
    for c in &cells {
        if !labels.contains(&c.point.label()) {
            labels.push(c.point.label());
        }
    }
    let h = cells[0].point.horizon_s;
    let mut md = String::from("## Value of prediction: energy against the prediction's error\n\n");
    let _ = write!(
        md,
        "Each strategy behind the oracle (the true lead over the horizon), the oracle degraded by a controlled, seeded error at rising levels, and the real predictors. *RMSE @ {h} s*: the predicted lead position's RMSE {h} s ahead, recorded by the bench from the runs' own predictor, seed and scenarios, open loop (a reference ego where the true lead was h_min earlier, less d_min; a prediction every control period): for the oracle and its degradations, which read the truth by time alone, this is the error the runs saw; for `ukf-pw` and `cf-rollout` it is their error behind the reference ego, not behind each run's. Degradations (`prediction/src/degraded.rs`): *noise* L m/s = a random walk on the predicted speed whose std is L at 10 s, integrated into the position, drawn afresh each prediction; *delay* L s = the lead's speed profile as it was L s earlier, anchored at its true position now; *bias* L % = the lead assumed L % faster. Their σ is the injected error's, so the MPC's β σ band matches it. Cells: Wh/km (distance-weighted over the runs), in brackets the energy above the full-trip `dp` on the same vehicle and scenarios where it ran them.\n\n"
    );
    md.push_str(&format!(
        "| predictor | RMSE @ {h} s [m] | RMSE speed @ {h} s [m/s] |"
    ));
    for (s, v) in &cols {
        let _ = write!(md, " {s} / {v} |");
    }
    md.push_str("\n|---|---:|---:|");
    md.push_str(&"---:|".repeat(cols.len()));
    md.push('\n');
    for l in &labels {
        let first = cells
            .iter()
            .find(|c| &c.point.label() == l)
            .expect("a cell");
        let rmse: Vec<f64> = cells
            .iter()
            .filter(|c| &c.point.label() == l)
            .map(|c| c.point.rmse_pos_m)
            .collect();
        // Entries of one label on other scenarios may differ: show the range.
        let (lo, hi) = rmse
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        let rmse = if hi - lo < 5e-3 {
            format!("{lo:.2}")
        } else {
            format!("{lo:.2}–{hi:.2}")
        };
        let _ = write!(md, "| {l} | {rmse} | {:.2} |", first.point.rmse_speed_m_s);
        for (s, v) in &cols {
            let cell = cells
                .iter()
                .find(|c| &c.point.label() == l && &c.point.strategy == s && &c.vehicle == v);
            let text = match cell {
                None => "-".to_owned(),
                Some(c) => match c.dp_wh_km {
                    Some(dp) => format!("{:.1} ({:+.2} %)", c.wh_km, 100.0 * (c.wh_km - dp) / dp),
                    None => format!("{:.1}", c.wh_km),
                },
            };
            let _ = write!(md, " {text} |");
        }
        md.push('\n');
    }
    let runs: std::collections::BTreeSet<usize> = cells.iter().map(|c| c.runs).collect();
    let runs: Vec<String> = runs.iter().map(usize::to_string).collect();
    let _ = writeln!(
        md,
        "\n{} run(s) per cell; seeds {:?}; {} predictions scored per RMSE.\n",
        runs.join("/"),
        cells[0].point.seeds,
        cells[0].point.n
    );
    md.push_str(&super::figures::prediction_value_fig::draw(&cells, dir)?);
    md.push_str("One panel per vehicle; a line per strategy and degradation through its levels (starting at the oracle, RMSE 0), the real predictors as labelled markers in the strategy's colour; the grey line is the full-trip `dp`.\n\n");
    Ok(Some(md))
}

#[cfg(test)]
#[path = "prediction_value_tests.rs"]
mod tests;
