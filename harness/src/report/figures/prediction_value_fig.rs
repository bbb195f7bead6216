//! The value-of-prediction curve (drawn for [`crate::report::prediction_value`]):
//! Wh/km against the prediction's RMSE at 10 s, one panel per vehicle (their
//! energies differ by a quarter, which would flatten both on one axis). A line per
//! (strategy, degradation kind) through the oracle (RMSE 0) and its levels, in the
//! strategy's fixed colour, dash = kind; each real predictor a marker of its own
//! shape in the strategy's colour, named by the legend (text beside the markers
//! sat on each other where two predictors' RMSEs are close); the full-trip `dp`
//! a grey line.

use super::super::plot::{pe, render};
use super::super::prediction_value::Cell;
use super::legend::{legend, legend_height, legend_width, Sample};
use super::palette::colour;
use super::style::{line, markers, Look, Marker, Style};
use anyhow::Result;
use plotters::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

const PANEL_W: u32 = 620;
const H: u32 = 560;
/// A real predictor's marker: style slots from 1 (triangle, square, cross), the
/// circle (slot 0) being the degraded lines' points.
fn marker(i: usize) -> Style {
    Style(1 + i % 3)
}

/// (strategy, kind) -> [(rmse, Wh/km)] through the oracle, sorted by RMSE, of one vehicle.
pub fn lines(cells: &[&Cell]) -> BTreeMap<(String, String), Vec<(f64, f64)>> {
    let kinds: BTreeSet<&str> = cells
        .iter()
        .filter_map(|c| c.point.error.map(|e| e.kind.name()))
        .collect();
    let mut out: BTreeMap<(String, String), Vec<(f64, f64)>> = BTreeMap::new();
    for c in cells.iter().filter(|c| c.point.predictor == "oracle") {
        let on: Vec<&str> = match c.point.error {
            Some(e) => vec![e.kind.name()],
            None => kinds.iter().copied().collect(),
        };
        for k in on {
            out.entry((c.point.strategy.clone(), k.to_owned()))
                .or_default()
                .push((c.point.rmse_pos_m, c.wh_km));
        }
    }
    for v in out.values_mut() {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

pub fn draw(cells: &[Cell], dir: &Path) -> Result<String> {
    let vehicles: BTreeSet<&str> = cells.iter().map(|c| c.vehicle.as_str()).collect();
    let vehicles: Vec<&str> = vehicles.into_iter().collect();
    let strategies: BTreeSet<&str> = cells.iter().map(|c| c.point.strategy.as_str()).collect();
    let kinds: BTreeSet<String> = cells
        .iter()
        .filter_map(|c| c.point.error.map(|e| e.kind.name().to_owned()))
        .collect();
    let kinds: Vec<String> = kinds.into_iter().collect();
    let real: BTreeSet<&str> = cells
        .iter()
        .filter(|c| c.point.predictor != "oracle")
        .map(|c| c.point.predictor.as_str())
        .collect();
    let real: Vec<&str> = real.into_iter().collect();
    let look = |s: &str, k: usize| Look {
        colour: colour(s),
        style: Style(k),
    };
    let mut rows: Vec<(String, Sample)> = Vec::new();
    for s in &strategies {
        for (k, kind) in kinds.iter().enumerate() {
            rows.push((format!("{s}: oracle + {kind}"), Sample::Line(look(s, k))));
        }
    }
    for (i, p) in real.iter().enumerate() {
        let grey = Look {
            colour: RGBColor(90, 90, 90),
            style: marker(i),
        };
        rows.push((p.to_string(), Sample::Point(grey)));
    }
    rows.push(("full-trip dp (grey)".into(), Sample::Heading));
    let legend_w = legend_width(&rows, 70);
    let w = PANEL_W * vehicles.len() as u32 + legend_w;
    let h = H.max(legend_height(rows.len()));
    let x_hi = cells.iter().map(|c| c.point.rmse_pos_m).fold(1.0, f64::max) * 1.12;
    render!(dir, "prediction_value", (w, h), |root| {
        let (plots, side) = root.split_horizontally(PANEL_W * vehicles.len() as u32);
        let panels = plots.split_evenly((1, vehicles.len()));
        for (panel, v) in panels.iter().zip(&vehicles) {
            let mine: Vec<&Cell> = cells.iter().filter(|c| c.vehicle == *v).collect();
            let ys = mine
                .iter()
                .flat_map(|c| [Some(c.wh_km), c.dp_wh_km])
                .flatten();
            let (lo, hi) = ys.fold((f64::MAX, f64::MIN), |(l, h), y| (l.min(y), h.max(y)));
            let pad = 0.08 * (hi - lo).max(1.0);
            let mut ch = ChartBuilder::on(panel)
                .caption(format!("{v}"), ("sans-serif", 17))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..x_hi, (lo - pad)..(hi + pad))
                .map_err(pe)?;
            ch.configure_mesh()
                .x_desc("RMSE of the predicted lead position 10 s ahead [m]")
                .y_desc("Wh/km")
                .draw()
                .map_err(pe)?;
            if let Some(dp) = mine.iter().find_map(|c| c.dp_wh_km) {
                ch.draw_series(LineSeries::new(
                    [(0.0, dp), (x_hi, dp)],
                    RGBColor(150, 150, 150).stroke_width(2),
                ))
                .map_err(pe)?;
            }
            for ((s, kind), pts) in lines(&mine) {
                let k = kinds.iter().position(|x| *x == kind).unwrap_or(0);
                line(&mut ch, pts.clone(), look(&s, k))?;
                markers(&mut ch, pts, Marker::Circle, 3, colour(&s))?;
            }
            for c in mine.iter().filter(|c| c.point.predictor != "oracle") {
                let i = real
                    .iter()
                    .position(|p| *p == c.point.predictor)
                    .unwrap_or(0);
                let at = (c.point.rmse_pos_m, c.wh_km);
                markers(
                    &mut ch,
                    [at],
                    marker(i).point(),
                    6,
                    colour(&c.point.strategy),
                )?;
            }
        }
        legend(&side, &rows)
    })
}
