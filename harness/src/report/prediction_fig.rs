//! RMSE of the predicted lead position vs horizon, per predictor and CV share.
//! A predictor whose RMSE does not change with the share (it reads no connected
//! vehicle) is drawn once; one that reads them is drawn per share, 50 % bold.

use super::plot::{pe, render, PALETTE};
use anyhow::Result;
use ecoshift_prediction::eval::EvalTable;
use plotters::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

pub fn prediction_figure(t: &EvalTable, dir: &Path, suite: &str) -> Result<String> {
    let mut lines = Series::new();
    for r in &t.rows {
        lines
            .entry((r.predictor.clone(), (r.cv_share * 100.0).round() as i64))
            .or_default()
            .push((r.horizon_s, r.rmse_pos_m, r.rmse_speed_m_s));
    }
    let pmax = t
        .rows
        .iter()
        .map(|r| r.rmse_pos_m)
        .filter(|v| v.is_finite())
        .fold(1.0, f64::max)
        * 1.1;
    let vmax = t
        .rows
        .iter()
        .map(|r| r.rmse_speed_m_s)
        .filter(|v| v.is_finite())
        .fold(0.5, f64::max)
        * 1.1;
    let hmax = t.rows.iter().map(|r| r.horizon_s).fold(1.0, f64::max);
    let preds: Vec<String> = {
        let mut p: Vec<String> = lines.keys().map(|k| k.0.clone()).collect();
        p.dedup();
        p
    };
    let per_share = reading_connected(&lines);
    render!(dir, "rmse_vs_horizon", (1200, 520), |root| {
        let parts = root.split_evenly((1, 2));
        for (area, (title, idx, ymax)) in parts.iter().zip([
            ("position RMSE [m]", 1usize, pmax),
            ("speed RMSE [m/s]", 2, vmax),
        ]) {
            let mut c = ChartBuilder::on(area)
                .caption(format!("{suite}: lead {title}"), ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(55)
                .build_cartesian_2d(0.0..hmax + 0.5, 0.0..ymax)
                .map_err(pe)?;
            c.configure_mesh()
                .x_desc("horizon [s]")
                .y_desc(title)
                .draw()
                .map_err(pe)?;
            for ((pred, share), pts) in &lines {
                let pi = preds.iter().position(|p| p == pred).unwrap_or(0);
                let col = PALETTE[pi % PALETTE.len()];
                let per_share = per_share.contains(pred);
                let style = if *share == 50 || !per_share {
                    col.stroke_width(2)
                } else {
                    col.mix(0.45).stroke_width(1)
                };
                if !per_share && *share != 50 {
                    continue; // it reads no connected vehicle: drawn once
                }
                let data: Vec<(f64, f64)> = pts
                    .iter()
                    .map(|p| (p.0, if idx == 1 { p.1 } else { p.2 }))
                    .collect();
                c.draw_series(LineSeries::new(data, style))
                    .map_err(pe)?
                    .label(if per_share {
                        format!("{pred} {share} % CV")
                    } else {
                        pred.clone()
                    })
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(pe)?;
        }
        Ok(())
    })
}

type Series = BTreeMap<(String, i64), Vec<(f64, f64, f64)>>;

/// The predictors whose series differ between connected-vehicle shares.
fn reading_connected(lines: &Series) -> BTreeSet<String> {
    let mut first: BTreeMap<&str, &Vec<(f64, f64, f64)>> = BTreeMap::new();
    let mut out = BTreeSet::new();
    for ((pred, _), pts) in lines {
        match first.get(pred.as_str()) {
            Some(f) if *f != pts => {
                out.insert(pred.clone());
            }
            Some(_) => {}
            None => {
                first.insert(pred, pts);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_predictor_whose_rmse_moves_with_the_share_is_drawn_per_share() {
        let mut lines = Series::new();
        for (share, rmse) in [(0, 13.6), (50, 13.1), (100, 14.4)] {
            lines.insert(("cf-rollout".into(), share), vec![(10.0, rmse, 2.0)]);
            lines.insert(("constant-speed".into(), share), vec![(10.0, 43.9, 8.4)]);
        }
        let got = reading_connected(&lines);
        assert_eq!(got, BTreeSet::from(["cf-rollout".to_string()]));
    }
}
