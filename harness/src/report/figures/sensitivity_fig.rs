//! The gearbox-efficiency sensitivity figure of one suite (drawn for
//! [`crate::report::sensitivity`]): three-speed energy vs single-speed against
//! the three-speed's gearbox efficiency, one line per (motor map, strategy).
//! Colour = strategy (its fixed colour), line style and marker = motor map; the
//! break-even crossings are labelled with their map, stacked where they would
//! overlap, and the legend sits beside the plot.

use super::super::breakeven::{break_even, BreakEven};
use super::super::plot::{pe, render};
use super::labels::label_levels;
use super::legend::{legend, legend_height, legend_width, Sample};
use super::looks::looks;
use super::style::{line, markers, Look};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// (suite, motor map, strategy label) -> [(efficiency, % vs reference, runs)].
pub type Line<'a> = (&'a (String, String, String), &'a Vec<(f64, f64, usize)>);

const X: std::ops::Range<f64> = 0.82..0.98;
/// Plot width [px]; a label character's width in efficiency units (13 px text).
const PLOT_W: u32 = 1000;
const CHAR_DX: f64 = (0.98 - 0.82) * 7.5 / 900.0;

pub fn draw(suite: &str, lines: &[Line<'_>], dir: &Path) -> Result<String> {
    let ys = lines.iter().flat_map(|(_, p)| p.iter().map(|q| q.1));
    let (lo, hi) = ys.fold((0.0f64, 0.0f64), |(l, h), y| (l.min(y), h.max(y)));
    let (lo, hi) = (lo - 3.0, hi + 3.0 + 0.06 * (hi - lo));
    let keys: Vec<(String, String)> = lines
        .iter()
        .map(|(k, _)| (k.2.clone(), k.1.clone()))
        .collect();
    let look: Vec<Look> = looks(&keys);
    let rows: Vec<(String, Sample)> = lines
        .iter()
        .zip(&look)
        .map(|((k, p), l)| {
            let runs: std::collections::BTreeSet<usize> = p.iter().map(|q| q.2).collect();
            let runs: Vec<String> = runs.iter().map(usize::to_string).collect();
            let one = runs.len() == 1 && runs[0] == "1";
            let name = format!(
                "{} / {} ({} run{} per point)",
                k.2,
                k.1,
                runs.join("/"),
                if one { "" } else { "s" }
            );
            (name, Sample::Line(*l))
        })
        .collect();
    let crossings: Vec<(f64, String, Look)> = lines
        .iter()
        .zip(&look)
        .filter_map(|((k, p), l)| {
            let xy: Vec<(f64, f64)> = p.iter().map(|q| (q.0, q.1)).collect();
            match break_even(&xy)? {
                BreakEven::At { x, .. } => Some((x, format!("{} {} {x:.3}", k.2, k.1), *l)),
                _ => None,
            }
        })
        .collect();
    // Each label centred over its crossing, padded by one character.
    let spans: Vec<(f64, f64)> = crossings
        .iter()
        .map(|(x, t, _)| {
            let half = CHAR_DX * (t.chars().count() as f64 + 1.0) / 2.0;
            (x - half, x + half)
        })
        .collect();
    let levels = label_levels(&spans);
    let legend_w = legend_width(&rows, 70);
    let h = legend_height(rows.len()).max(650);
    let name = format!("sensitivity_{suite}");
    render!(dir, name, (PLOT_W + legend_w, h), |root| {
        let (plot, side) = root.split_horizontally(PLOT_W);
        let mut ch = ChartBuilder::on(&plot)
            .caption(format!("{suite}: three-speed energy vs single-speed [%] against three-speed gearbox efficiency"), ("sans-serif", 17))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(X, lo..hi)
            .map_err(pe)?;
        ch.configure_mesh()
            .x_desc("three-speed gearbox efficiency (single-speed: 0.93, grey line)")
            .y_desc("three-speed vs single-speed energy [%]")
            .draw()
            .map_err(pe)?;
        ch.draw_series(LineSeries::new(
            [(X.start, 0.0), (X.end, 0.0)],
            BLACK.stroke_width(2),
        ))
        .map_err(pe)?;
        ch.draw_series(LineSeries::new(
            [(0.93, lo), (0.93, hi)],
            RGBColor(150, 150, 150),
        ))
        .map_err(pe)?;
        for ((_, pts), l) in lines.iter().zip(&look) {
            let xy: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
            line(&mut ch, xy.clone(), *l)?;
            let m = l.style.point();
            markers(&mut ch, xy, m, 4, l.colour)?;
        }
        let step = (hi - lo) * 0.045;
        for (((x, text, l), level), span) in crossings.iter().zip(&levels).zip(&spans) {
            ch.draw_series([Cross::new((*x, 0.0), 6, l.colour.stroke_width(2))])
                .map_err(pe)?;
            // On a white box so the lines it crosses do not garble it.
            let y = step * (1.0 + *level as f64);
            let boxed = [(span.0, y + step * 0.05), (span.1, y - step * 0.75)];
            ch.draw_series([Rectangle::new(boxed, WHITE.mix(0.9).filled())])
                .map_err(pe)?;
            let font = ("sans-serif", 13).into_font().color(&l.colour);
            ch.draw_series([Text::new(text.clone(), (span.0 + CHAR_DX / 2.0, y), font)])
                .map_err(pe)?;
        }
        legend(&side, &rows)
    })
}
