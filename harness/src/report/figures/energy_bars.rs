//! Energy per suite: one horizontal bar per strategy/vehicle in the strategy's
//! fixed colour ([`super::palette`]) and the vehicle's fill, the name level on
//! the left, value, run count and time-limited share at the bar's end, the
//! legend beside the panels.

use super::super::plot::{pe, render};
use super::super::tables::wh_per_km;
use super::super::ReportData;
use super::bars::{bar, row_mesh};
use super::legend::{legend, legend_height, legend_width, Sample};
use super::looks::{looks, slots};
use super::select::{run_label, time_limit_note};
use super::style::{Look, Style};
use super::Figure;
use crate::results::label;
use crate::results::RunRow;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// More distinct vehicles than this and the fill follows the base vehicle
/// (sweep variants of one base share it; the bar's name says which).
const FILLS: usize = 4;

pub struct Bar {
    pub name: String,
    pub wh_per_km: f64,
    pub look: Look,
    /// Beside the value: run count and time-limited share.
    pub note: String,
}

/// Each suite's bars, in name order.
pub type Suites = Vec<(String, Vec<Bar>)>;

/// The bars of each suite and the legend rows.
pub fn bars(data: &ReportData) -> (Suites, Vec<(String, Sample)>) {
    let ok: Vec<&RunRow> = data.rows.iter().filter(|r| r.ok).collect();
    let vehicles: std::collections::BTreeSet<&str> =
        ok.iter().map(|r| r.vehicle.as_str()).collect();
    let variant = |r: &RunRow| {
        if vehicles.len() > FILLS {
            r.vehicle_base.clone()
        } else {
            r.vehicle.clone()
        }
    };
    let mut by_suite: BTreeMap<&str, BTreeMap<String, Vec<&RunRow>>> = BTreeMap::new();
    for r in &ok {
        let by_name = by_suite.entry(r.suite.as_str()).or_default();
        by_name.entry(run_label(data, r)).or_default().push(r);
    }
    // One look per (strategy, vehicle or base) over the whole figure.
    let keys: Vec<(String, String)> = {
        let set: std::collections::BTreeSet<_> =
            ok.iter().map(|r| (label(r), variant(r))).collect();
        set.into_iter().collect()
    };
    let lk = looks(&keys);
    let look: BTreeMap<&(String, String), Look> = keys.iter().zip(lk.iter().copied()).collect();
    let suites = by_suite
        .into_iter()
        .map(|(suite, m)| {
            let bars = m
                .into_iter()
                .map(|(name, rs)| {
                    let n = rs.len();
                    let runs = if n == 1 { "run" } else { "runs" };
                    Bar {
                        wh_per_km: wh_per_km(&rs),
                        look: look[&(label(rs[0]), variant(rs[0]))],
                        note: format!("{n} {runs}{}", time_limit_note(rs.iter().copied())),
                        name,
                    }
                })
                .collect();
            (suite.to_owned(), bars)
        })
        .collect();
    let mut rows = vec![("colour: strategy".to_owned(), Sample::Heading)];
    let mut seen = std::collections::BTreeSet::new();
    for (k, l) in keys.iter().zip(&lk) {
        if seen.insert((k.0.clone(), l.colour.0, l.colour.1, l.colour.2)) {
            rows.push((
                k.0.clone(),
                Sample::Bar(Look {
                    colour: l.colour,
                    style: Style(0),
                }),
            ));
        }
    }
    rows.push((String::new(), Sample::Heading));
    rows.push(("fill: vehicle".to_owned(), Sample::Heading));
    for (v, s) in slots(keys.iter().map(|k| k.1.as_str())) {
        rows.push((
            v,
            Sample::Bar(Look {
                colour: RGBColor(90, 90, 90),
                style: s,
            }),
        ));
    }
    (suites, rows)
}

pub fn draw(data: &ReportData, dir: &Path) -> Figure {
    let (suites, rows) = bars(data);
    if suites.is_empty() {
        return Ok(None);
    }
    // Horizontal bars: each name is a y label written level beside its bar, so
    // long names never overlap or get cut, whatever their number.
    let chars = |s: &String| s.chars().count() as u32;
    let longest = suites
        .iter()
        .flat_map(|s| s.1.iter().map(|b| chars(&b.name)))
        .max()
        .unwrap_or(1);
    let label_area = 7 * longest + 16;
    let legend_w = legend_width(&rows, 70);
    let heights: Vec<u32> = suites.iter().map(|s| 24 * s.1.len() as u32 + 80).collect();
    let h = heights.iter().sum::<u32>().max(legend_height(rows.len()));
    let w = 1000 + label_area + legend_w;
    let md = render!(dir, "energy_bars", (w, h), |root| {
        let (mut rest, side) = root.split_horizontally(w - legend_w);
        for ((suite, bars), &height) in suites.iter().zip(&heights) {
            let (area, below) = rest.split_vertically(height);
            rest = below;
            let xmax = bars.iter().map(|b| b.wh_per_km).fold(0.0, f64::max) * 1.45;
            let n = bars.len();
            let mut c = ChartBuilder::on(&area)
                .caption(format!("{suite}: battery energy"), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(label_area)
                .build_cartesian_2d(0.0..xmax.max(1.0), -0.5f64..(n as f64 - 0.5))
                .map_err(pe)?;
            // Top to bottom in name order: row i sits at y = n-1-i.
            let names: Vec<String> = bars.iter().rev().map(|b| b.name.clone()).collect();
            let beside = row_mesh(&mut c, &names, "Wh/km")?;
            for (i, b) in bars.iter().enumerate() {
                let (y, v) = ((n - 1 - i) as f64, b.wh_per_km);
                bar(&mut c, v, y, xmax, b.look)?;
                let text = format!("{v:.1}  ({})", b.note);
                c.draw_series([Text::new(text, (v + xmax * 0.01, y), beside.clone())])
                    .map_err(pe)?;
            }
        }
        legend(&side, &rows)
    })?;
    Ok(Some(format!(
        "{md}Distance-weighted Wh/km per strategy and vehicle; beside each bar the number of runs behind it and, for strategies stopped at their time limit, the share of cycles that were (their plans are the best found within the budget, not optima). Colour = strategy and preset (the same in every figure of every report), fill = vehicle.\n\n"
    )))
}

#[cfg(test)]
#[path = "energy_bars_tests.rs"]
mod tests;
