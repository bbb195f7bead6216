//! The gap decomposition as stacked bars: one horizontal bar per (suite, vehicle,
//! controller), its steps (horizon, prediction, model, solver) laid end to end
//! from the DP's energy at 0, a negative step drawn back to the left, and the
//! controller's total above the DP marked by a black tick and its value.

use super::super::decomposition::Split;
use super::super::plot::{pe, render, PALETTE};
use super::bars::row_mesh;
use super::legend::{legend, legend_height, Sample};
use super::style::{Look, Style};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// The steps in stacking order with their colours (steps are not strategies, so
/// they take the non-strategy palette).
const STEPS: [(&str, usize); 4] = [
    ("horizon", 7),
    ("prediction", 1),
    ("model", 4),
    ("solver", 9),
];

/// A split's steps in stacking order (None: the step does not apply to the row).
pub fn steps(s: &Split) -> [Option<f64>; 4] {
    [Some(s.horizon), Some(s.prediction), s.model, s.solver]
}

/// Each step's [from, to) along the axis, starting at 0 (the DP).
pub fn segments(s: &Split) -> Vec<(usize, f64, f64)> {
    let mut at = 0.0;
    let mut out = Vec::new();
    for (k, step) in steps(s).into_iter().enumerate() {
        if let Some(d) = step {
            out.push((k, at, at + d));
            at += d;
        }
    }
    out
}

pub fn draw(rows: &[Split], dir: &Path) -> Result<String> {
    let names: Vec<String> = rows
        .iter()
        .map(|s| format!("{} / {} / {}", s.suite, s.vehicle, s.controller))
        .collect();
    let segs: Vec<Vec<(usize, f64, f64)>> = rows.iter().map(segments).collect();
    let ends = segs.iter().flatten().flat_map(|&(_, a, b)| [a, b]);
    let (lo, hi) = ends.fold((0.0f64, 1.0f64), |(l, h), x| (l.min(x), h.max(x)));
    let span = hi - lo;
    let (lo, hi) = (lo - 0.05 * span, hi + 0.25 * span);
    let n = rows.len();
    let longest = names.iter().map(|s| s.chars().count()).max().unwrap_or(1) as u32;
    let label_area = 7 * longest + 16;
    let legend_rows: Vec<(String, Sample)> = STEPS
        .iter()
        .map(|(name, c)| {
            (
                name.to_string(),
                Sample::Bar(Look {
                    colour: PALETTE[*c],
                    style: Style(0),
                }),
            )
        })
        .collect();
    let legend_w = 140;
    let h = (22 * n as u32 + 110).max(legend_height(legend_rows.len()));
    let w = 900 + label_area + legend_w;
    render!(dir, "gap_decomposition", (w, h), |root| {
        let (area, side) = root.split_horizontally(w - legend_w);
        let mut c = ChartBuilder::on(&area)
            .caption(
                "energy above the full-trip DP, step by step",
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(label_area)
            .build_cartesian_2d(lo..hi, -0.5f64..(n as f64 - 0.5))
            .map_err(pe)?;
        let labels: Vec<String> = names.iter().rev().cloned().collect();
        let beside = row_mesh(
            &mut c,
            &labels,
            "Wh/km above dp (0 = the full-trip optimum)",
        )?;
        for (i, (s, seg)) in rows.iter().zip(&segs).enumerate() {
            let y = (n - 1 - i) as f64;
            for &(k, a, b) in seg {
                let (x0, x1) = (a.min(b), a.max(b));
                c.draw_series([Rectangle::new(
                    [(x0, y - 0.35), (x1, y + 0.35)],
                    PALETTE[STEPS[k].1].filled(),
                )])
                .map_err(pe)?;
            }
            c.draw_series([PathElement::new(
                vec![(s.total, y - 0.45), (s.total, y + 0.45)],
                BLACK.stroke_width(2),
            )])
            .map_err(pe)?;
            let right = seg.iter().flat_map(|&(_, a, b)| [a, b]).fold(0.0, f64::max);
            let text = format!(
                "{:+.1} ({:+.1} %, {} runs)",
                s.total,
                100.0 * s.total / s.dp_wh_km,
                s.runs
            );
            c.draw_series([Text::new(text, (right + 0.01 * span, y), beside.clone())])
                .map_err(pe)?;
        }
        c.draw_series([PathElement::new(
            vec![(0.0, -0.5), (0.0, n as f64 - 0.5)],
            BLACK.stroke_width(1),
        )])
        .map_err(pe)?;
        legend(&side, &legend_rows)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_segments_lay_the_steps_end_to_end_and_end_at_the_total() {
        let s = Split {
            suite: "s".into(),
            vehicle: "v".into(),
            controller: "nmpc".into(),
            runs: 2,
            dp_wh_km: 100.0,
            horizon: 2.0,
            prediction: 8.0,
            prediction_naive: None,
            model: Some(5.0),
            solver: Some(-3.0),
            total: 12.0,
        };
        let seg = segments(&s);
        assert_eq!(seg.len(), 4);
        assert_eq!(seg[0], (0, 0.0, 2.0));
        for w in seg.windows(2) {
            assert_eq!(w[0].2, w[1].1, "a gap between steps");
        }
        assert!((seg[3].2 - s.total).abs() < 1e-12);
        let colours: std::collections::BTreeSet<usize> = STEPS.iter().map(|s| s.1).collect();
        assert_eq!(colours.len(), STEPS.len(), "two steps share a colour");
    }
}
