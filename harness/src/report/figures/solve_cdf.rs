//! Solve time per cycle of the optimizing strategies (empirical CDF, log time),
//! the loop's budget marked in neutral grey. The follower (microseconds,
//! rule-based) and oracle runs (`dp`, solved offline) are left out: they are
//! not real-time solves. Colour = strategy, line style = vehicle; a sweep's many
//! variants of one vehicle are pooled into one line per strategy and base vehicle.

use super::super::plot::{pe, render};
use super::super::ReportData;
use super::cdf_series::{coinciding, series, Series};
use super::legend::{legend, legend_height, legend_width, Sample};
use super::looks::looks;
use super::style::line;
use super::Figure;
use plotters::prelude::*;
use std::path::Path;

/// A series whose fastest cycle is above this fraction of the budget ran every
/// cycle to its time limit.
const AT_BUDGET: f64 = 0.95;

pub fn draw(data: &ReportData, dir: &Path) -> Figure {
    let (st, pooled) = series(data);
    if st.is_empty() {
        return Ok(None);
    }
    let budget_ms = data.loop_settings.as_ref().map(|l| l.budget_s * 1e3);
    let lo = st
        .iter()
        .flat_map(|s| s.times.first())
        .fold(f64::INFINITY, |a, b| a.min(*b))
        .max(1e-3);
    let hi = st
        .iter()
        .flat_map(|s| s.times.last())
        .fold(budget_ms.unwrap_or(0.0) * 1.5, |a, b| a.max(*b))
        .max(lo * 10.0);
    let keys: Vec<(String, String)> = st
        .iter()
        .map(|s| (s.label.clone(), s.vehicle.clone()))
        .collect();
    let look = looks(&keys);
    let rows: Vec<(String, Sample)> = st
        .iter()
        .zip(&look)
        .map(|(s, l)| (s.legend(), Sample::Line(*l)))
        .collect();
    let legend_w = legend_width(&rows, 60);
    let h = legend_height(rows.len()).max(560);
    let md = render!(dir, "solve_time_cdf", (900 + legend_w, h), |root| {
        let (plot, side) = root.split_horizontally(900);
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
        for (s, l) in st.iter().zip(&look) {
            let n = s.times.len() as f64;
            let pts = s
                .times
                .iter()
                .enumerate()
                .map(|(k, t)| (t.max(lo), (k + 1) as f64 / n));
            line(&mut c, pts.collect(), *l)?;
        }
        // Neutral and drawn last, thin, so it names no strategy and hides none
        // of the time-limited ones that end on it (the caption lists those).
        if let Some(b) = budget_ms {
            let grey = RGBColor(110, 110, 110).stroke_width(1);
            c.draw_series(DashedLineSeries::new(vec![(b, 0.0), (b, 1.0)], 3, 6, grey))
                .map_err(pe)?;
        }
        legend(&side, &rows)
    })?;
    let at_budget = |s: &Series| {
        budget_ms.is_some_and(|b| s.times.first().is_some_and(|&t| t >= AT_BUDGET * b))
    };
    let budget = budget_ms.map_or(String::new(), |b| {
        let on: Vec<String> = st.iter().filter(|s| at_budget(s)).map(Series::name).collect();
        let hidden = if on.len() > 1 {
            format!(" Every cycle of {} ends at the budget: their lines lie on top of each other there (solve-time table).", on.join(", "))
        } else {
            String::new()
        };
        format!(" The thin grey dashed line is the loop's {b:.0} ms budget.{hidden}")
    });
    let same: Vec<String> = coinciding(&st)
        .into_iter()
        .filter(|(a, b)| !(at_budget(&st[*a]) && at_budget(&st[*b])))
        .map(|(a, b)| format!("{} and {}", st[a].name(), st[b].name()))
        .collect();
    let same = if same.is_empty() {
        String::new()
    } else {
        format!(" Nearly the same distribution (every decile within 3 %), so one line covers the other: {}.", same.join("; "))
    };
    let pooled = if pooled {
        " The experiment sweeps vehicle variants: each line pools a strategy's variants of one base vehicle (how many in brackets; per-variant times in the solve-time table)."
    } else {
        ""
    };
    Ok(Some(format!(
        "{md}Cycles of the optimizing strategies only: the rule-based `follower` (microseconds) and oracle runs (`dp`, solved offline on the true lead) are left out. Colour = strategy and preset (the same in every figure), line style = vehicle; the legend gives each line's runs and, for strategies stopped at their time limit, the share of cycles that were.{pooled}{budget}{same}\n\n"
    )))
}
