//! Dolan–Moré performance profiles of the optimizing strategies, on mean solve
//! time (log axis) and on energy (linear: the ratios stay near 1), over the
//! problems [`super::problems`] selects.

use super::super::plot::{pe, render};
use super::super::ReportData;
use super::legend::{legend, legend_height, legend_width, Sample};
use super::looks::looks;
use super::problems::{ratios, select, MIN_PROBLEMS};
use super::select::optimizing;
use super::style::{line, Look};
use super::Figure;
use crate::results::label;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::collections::BTreeSet;
use std::path::Path;

/// Round ticks for the log axis: 1, 2, 5 per decade (finer on a short axis).
fn log_ticks(hi: f64) -> Vec<f64> {
    if hi < 3.0 {
        let fine = [1.0, 1.1, 1.2, 1.3, 1.5, 1.7, 2.0, 2.5, 3.0];
        return fine.into_iter().filter(|t| *t <= hi).collect();
    }
    let decades = 0..=(hi.log10().ceil() as i32);
    let all = decades.flat_map(|d| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(d)));
    all.filter(|t| *t <= hi).collect()
}

/// Fraction of problems within tau of the best, sampled over the axis.
fn curve(rs: &[f64], hi: f64, log: bool) -> Vec<(f64, f64)> {
    let n = rs.len() as f64;
    (0..=300)
        .map(|k| {
            let f = k as f64 / 300.0;
            let tau = if log {
                hi.powf(f)
            } else {
                1.0 + (hi - 1.0) * f
            };
            let within = rs.iter().filter(|&&x| x <= tau * (1.0 + 1e-12)).count();
            (tau, within as f64 / n)
        })
        .collect()
}

fn panel<DB, X>(
    mut c: ChartContext<'_, DB, Cartesian2d<X, RangedCoordf64>>,
    x_desc: &str,
    x_fmt: fn(&f64) -> String,
    curves: Vec<Vec<(f64, f64)>>,
    looks: &[Look],
) -> anyhow::Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    c.configure_mesh()
        .x_desc(x_desc)
        .y_desc("fraction of problems")
        .x_labels(8)
        .x_label_formatter(&x_fmt)
        .draw()
        .map_err(pe)?;
    for (pts, look) in curves.into_iter().zip(looks) {
        line(&mut c, pts, *look)?;
    }
    Ok(())
}

pub fn draw(data: &ReportData, dir: &Path) -> Figure {
    let sel = select(&data.rows);
    if sel.strategies.len() < 2 || sel.problems.is_empty() {
        let ran: BTreeSet<String> = data
            .rows
            .iter()
            .filter(|r| optimizing(r))
            .map(label)
            .collect();
        if ran.is_empty() {
            return Ok(None);
        }
        let ran: Vec<String> = ran.into_iter().collect();
        anyhow::bail!("a profile needs two optimizing strategies (not `follower`, not an oracle) that ran the same problems; this experiment has {}.", ran.join(", "));
    }
    // One line per strategy label over every profiled vehicle: the colour is the label's own.
    let keys: Vec<(String, String)> = sel
        .strategies
        .iter()
        .map(|s| (s.clone(), String::new()))
        .collect();
    let look = looks(&keys);
    let rows: Vec<(String, Sample)> = sel
        .strategies
        .iter()
        .zip(&look)
        .map(|(s, l)| (s.clone(), Sample::Line(*l)))
        .collect();
    let legend_w = legend_width(&rows, 70);
    let h = legend_height(rows.len()).max(520);
    let panels = [
        ("mean solve time", ratios(&sel, |x| x.0), true),
        ("energy (Wh/km)", ratios(&sel, |x| x.1), false),
    ];
    let md = render!(dir, "performance_profiles", (1130 + legend_w, h), |root| {
        let (plots, side) = root.split_horizontally(1130);
        for (area, (title, rs, log)) in plots.split_evenly((1, 2)).iter().zip(&panels) {
            let top = rs
                .iter()
                .flatten()
                .copied()
                .filter(|r| r.is_finite())
                .fold(1.0, f64::max);
            // The axis ends just past the worst finite ratio: the curves fill it.
            let hi = if *log {
                (top * 1.15).max(1.5)
            } else {
                (top * 1.02).max(1.05)
            };
            let curves = rs.iter().map(|v| curve(v, hi, *log)).collect();
            let mut c = ChartBuilder::on(area);
            c.caption(format!("Performance profile: {title}"), ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(50);
            if *log {
                let x = (1.0..hi).log_scale().with_key_points(log_ticks(hi));
                let c = c.build_cartesian_2d(x, 0.0..1.05).map_err(pe)?;
                let fmt = |x: &f64| format!("{x}");
                panel(c, "ratio to the best, tau (log)", fmt, curves, &look)?;
            } else {
                // Round linear ticks: a log axis over ratios this close to 1 has none past 1.
                let c = c.build_cartesian_2d(1.0..hi, 0.0..1.05).map_err(pe)?;
                let fmt = |x: &f64| format!("{x:.2}");
                panel(c, "ratio to the best, tau", fmt, curves, &look)?;
            }
        }
        legend(&side, &rows)
    })?;
    let dropped = if sel.dropped.is_empty() {
        String::new()
    } else {
        let each: Vec<String> = sel
            .dropped
            .iter()
            .zip(&sel.dropped_ran)
            .map(|(s, n)| format!("{s} ({n} of them)"))
            .collect();
        format!(
            " Not profiled, as they ran too few of these problems (the profile keeps the most strategies that share at least {MIN_PROBLEMS} problems, else the set covering most strategy-problem pairs): {}.",
            each.join(", ")
        )
    };
    Ok(Some(format!(
        "{md}A *problem* is one closed-loop drive (scenario, vehicle, seed) that every profiled strategy ran: {} here. On each, a strategy's ratio tau is its mean solve time per cycle (left) or its Wh/km (right) over the best profiled strategy's; a curve is the fraction of problems on which the strategy is within tau of the best (a failed run never is). Only optimizing strategies are profiled: the rule-based `follower` and oracle runs (`dp`) never are. Colour = strategy and preset (the same in every figure).{dropped}\n\n",
        sel.problems.len()
    )))
}

#[cfg(test)]
mod tests {
    use super::log_ticks;

    #[test]
    fn log_ticks_are_round() {
        assert_eq!(log_ticks(30.0), [1.0, 2.0, 5.0, 10.0, 20.0]);
    }
}
