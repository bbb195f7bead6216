//! Solve time per cycle of the optimizing strategies (empirical CDF, log time),
//! the loop's budget marked. The follower (microseconds, rule-based) and oracle
//! runs (`dp`, solved offline) are left out: they are not real-time solves.

use super::super::plot::{pe, render};
use super::super::tables::label;
use super::super::ReportData;
use super::select::{optimizing, vehicle_label};
use super::style::{legend, line, looks};
use super::Figure;
use crate::runner::RunRow;
use crate::table::{f64_col, str_col};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// A series whose fastest cycle is above this fraction of the budget ran every
/// cycle to its time limit.
const AT_BUDGET: f64 = 0.95;

/// Solve times [ms] per (strategy, vehicle label), from the cycles table.
fn solve_times(data: &ReportData) -> BTreeMap<(String, String), Vec<f64>> {
    let mut out: BTreeMap<(String, String), Vec<f64>> = BTreeMap::new();
    let Some(c) = &data.cycles else { return out };
    let (Ok(keys), Ok(solve)) = (str_col(c, "key"), f64_col(c, "solve_s")) else {
        return out;
    };
    let by_key: BTreeMap<&str, &RunRow> = data
        .rows
        .iter()
        .filter(|r| optimizing(r))
        .map(|r| (r.key.as_str(), r))
        .collect();
    for (k, t) in keys.iter().zip(solve) {
        if let Some(r) = by_key.get(k.as_str()) {
            let series = (label(r), vehicle_label(data, &r.vehicle));
            out.entry(series).or_default().push(t * 1e3);
        }
    }
    for v in out.values_mut() {
        v.sort_by(f64::total_cmp);
    }
    out
}

pub fn draw(data: &ReportData, dir: &Path) -> Figure {
    let st = solve_times(data);
    if st.is_empty() {
        return Ok(None);
    }
    let budget_ms = data.loop_settings.as_ref().map(|l| l.budget_s * 1e3);
    let lo = st
        .values()
        .flat_map(|v| v.first())
        .fold(f64::INFINITY, |a, b| a.min(*b))
        .max(1e-3);
    let hi = st
        .values()
        .flat_map(|v| v.last())
        .fold(budget_ms.unwrap_or(0.0) * 1.5, |a, b| a.max(*b))
        .max(lo * 10.0);
    let keys: Vec<(String, String)> = st.keys().cloned().collect();
    let (look, grid) = looks(&keys);
    let entries: Vec<(String, _)> = keys
        .iter()
        .zip(&look)
        .map(|((s, v), l)| (format!("{s}/{v}"), *l))
        .collect();
    let md = render!(dir, "solve_time_cdf", (1150, 560), |root| {
        let (plot, side) = root.split_horizontally(880);
        let mut c = ChartBuilder::on(&plot)
            .caption("Solve time per MPC cycle", ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d((lo..hi).log_scale(), 0.0..1.0)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("solve time [ms] (log)")
            .y_desc("fraction of cycles")
            .draw()
            .map_err(pe)?;
        for (v, l) in st.values().zip(&look) {
            let n = v.len() as f64;
            let pts = v
                .iter()
                .enumerate()
                .map(|(k, t)| (t.max(lo), (k + 1) as f64 / n))
                .collect();
            line(&mut c, pts, *l)?;
        }
        // Neutral and drawn last, thin, so it names no strategy and hides none
        // of the time-limited ones that end on it (the caption lists those).
        if let Some(b) = budget_ms {
            c.draw_series(DashedLineSeries::new(
                vec![(b, 0.0), (b, 1.0)],
                3,
                6,
                BLACK.mix(0.6).stroke_width(1),
            ))
            .map_err(pe)?;
        }
        legend(&side, &entries)
    })?;
    let reading = if grid {
        " Colour = strategy, line style = vehicle."
    } else {
        ""
    };
    let budget = budget_ms.map_or(String::new(), |b| {
        let on_budget: Vec<&str> = entries
            .iter()
            .zip(st.values())
            .filter(|(_, v)| v.first().is_some_and(|&t| t >= AT_BUDGET * b))
            .map(|((name, _), _)| name.as_str())
            .collect();
        let hidden = if on_budget.len() > 1 {
            format!(
                " Every cycle of {} ends at the budget: their lines lie on top of each other there (solve-time table).",
                on_budget.join(", ")
            )
        } else {
            String::new()
        };
        format!(" The thin grey dashed line is the loop's {b:.0} ms budget.{hidden}")
    });
    Ok(Some(format!(
        "{md}Cycles of the optimizing strategies only: the rule-based `follower` (microseconds) and oracle runs (`dp`, solved offline on the true lead) are left out.{reading}{budget}\n\n"
    )))
}
