//! Energy per suite: one bar per strategy/vehicle, coloured by the vehicle's role
//! (orange: one gear, blue: several), drawn horizontally: the name level on the
//! left, the value and run count at the bar's end, so no two labels overlap.

use super::super::plot::{pe, render};
use super::super::tables::wh_per_km;
use super::super::ReportData;
use super::select::{run_label, vehicle_colour};
use super::Figure;
use crate::runner::RunRow;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::path::Path;

struct Bar {
    name: String,
    wh_per_km: f64,
    colour: RGBColor,
    runs: usize,
}

pub fn draw(data: &ReportData, dir: &Path) -> Figure {
    let mut by_suite: BTreeMap<String, BTreeMap<String, Vec<&RunRow>>> = BTreeMap::new();
    for r in data.rows.iter().filter(|r| r.ok) {
        by_suite
            .entry(r.suite.clone())
            .or_default()
            .entry(run_label(data, r))
            .or_default()
            .push(r);
    }
    if by_suite.is_empty() {
        return Ok(None);
    }
    let suites: Vec<(String, Vec<Bar>)> = by_suite
        .into_iter()
        .map(|(s, m)| {
            let bars = m
                .into_iter()
                .map(|(name, rs)| Bar {
                    wh_per_km: wh_per_km(&rs),
                    colour: vehicle_colour(data, &rs[0].vehicle),
                    runs: rs.len(),
                    name,
                })
                .collect();
            (s, bars)
        })
        .collect();
    // Horizontal bars: each name is a y label written level beside its bar, so
    // long names never overlap or get cut, whatever their number.
    let longest = suites
        .iter()
        .flat_map(|s| s.1.iter().map(|b| b.name.chars().count()))
        .max()
        .unwrap_or(1) as u32;
    let label_area = 7 * longest + 16;
    let heights: Vec<u32> = suites.iter().map(|s| 24 * s.1.len() as u32 + 80).collect();
    let h: u32 = heights.iter().sum();
    let w = 900 + label_area;
    let md = render!(dir, "energy_bars", (w, h), |root| {
        let mut rest = root.clone();
        for ((suite, bars), &height) in suites.iter().zip(&heights) {
            let (area, below) = rest.split_vertically(height);
            rest = below;
            let xmax = bars.iter().map(|b| b.wh_per_km).fold(0.0, f64::max) * 1.25;
            let n = bars.len();
            let mut c = ChartBuilder::on(&area)
                .caption(format!("{suite}: battery energy"), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(label_area)
                .build_cartesian_2d(0.0..xmax.max(1.0), -0.5f64..(n as f64 - 0.5))
                .map_err(pe)?;
            // Top to bottom in the table's order: row i sits at y = n-1-i.
            let names: Vec<String> = bars.iter().rev().map(|b| b.name.clone()).collect();
            c.configure_mesh()
                .disable_y_mesh()
                .y_labels(n)
                .y_label_style(("sans-serif", 12))
                .y_label_formatter(&|y| {
                    names
                        .get(y.round() as usize)
                        .filter(|_| (y - y.round()).abs() < 1e-6)
                        .cloned()
                        .unwrap_or_default()
                })
                .x_desc("Wh/km")
                .draw()
                .map_err(pe)?;
            let beside = ("sans-serif", 12)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center));
            for (i, b) in bars.iter().enumerate() {
                let (y, v) = ((n - 1 - i) as f64, b.wh_per_km);
                c.draw_series(std::iter::once(Rectangle::new(
                    [(0.0, y - 0.38), (v, y + 0.38)],
                    b.colour.filled(),
                )))
                .map_err(pe)?;
                let runs = if b.runs == 1 { "run" } else { "runs" };
                let text = format!("{v:.1}  ({} {runs})", b.runs);
                c.draw_series(std::iter::once(Text::new(
                    text,
                    (v + xmax * 0.01, y),
                    beside.clone(),
                )))
                .map_err(pe)?;
            }
        }
        Ok(())
    })?;
    Ok(Some(format!(
        "{md}Distance-weighted Wh/km per strategy and vehicle, with the number of runs behind each bar in brackets. Orange: a one-gear vehicle; blue: a multi-gear one (variants such as `three-speed-eta93` share the colour; the name under the bar says which).\n\n"
    )))
}
