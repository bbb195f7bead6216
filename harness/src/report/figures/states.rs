//! The paper's state comparison: speed, spacing, gear and torque over time for
//! an eco strategy on the multi-speed vehicle against the single-speed run.
//! The gear panel shows the lumped ratio ω_m / v of the engaged gear, so the
//! single-speed (whose one ratio is the three-speed's second) and the
//! multi-speed share an axis instead of both reading "gear 1".

use super::super::plot::{pe, render, BLUE, ORANGE};
use super::super::ReportData;
use super::select::{compared, gears, run_label, Series};
use super::Figure;
use crate::runner::Paths;
use plotters::prelude::*;
use std::path::Path;

/// The paper's upper spacing bound d_max [m] (drawn only: the loop does not enforce it).
const D_MAX_M: f64 = 40.0;

const PANELS: [(&str, &str); 4] = [
    ("speed [m/s]", "speed_m_s"),
    ("spacing [m]", "gap_m"),
    ("ratio ω/v [rad/m]", "gear"),
    ("motor torque [Nm]", "motor_torque_nm"),
];

pub fn draw(paths: &Paths, data: &ReportData, dir: &Path) -> Figure {
    let Some(cmp) = compared(paths, data)? else {
        return Ok(None);
    };
    let ((ra, a), (rb, b)) = (&cmp.multi, &cmp.single);
    let name = |r: &crate::runner::RunRow| {
        let g = gears(data, &r.vehicle).unwrap_or(0);
        format!("{} ({g} gear{})", r.vehicle, if g == 1 { "" } else { "s" })
    };
    let (na, nb) = (name(ra), name(rb));
    let title = format!(
        "{}: {} (blue) vs {} (orange)",
        cmp.scenario,
        run_label(data, ra),
        run_label(data, rb)
    );
    let lim = data.spacing();
    Ok(Some(render!(
        dir,
        "states_comparison",
        (1100, 1100),
        |root| {
            let root = root.titled(&title, ("sans-serif", 20)).map_err(pe)?;
            let t0 = a.t[0];
            let t1 = *a.t.last().unwrap_or(&t0);
            for (area, (ylabel, col)) in root.split_evenly((4, 1)).iter().zip(PANELS) {
                let values = |s: &Series| {
                    if col == "gear" {
                        engaged_ratio(s)
                    } else {
                        s.cols[col].clone()
                    }
                };
                let (va, vb) = (values(a), values(b));
                let all = va.iter().chain(&vb).filter(|v| v.is_finite());
                let (mut lo, mut hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(*v), h.max(*v))
                });
                if col == "gap_m" {
                    (lo, hi) = (lo.min(0.0), hi.max(D_MAX_M + 5.0));
                }
                let pad = (hi - lo).max(1.0) * 0.05;
                let mut c = ChartBuilder::on(area)
                    .margin(6)
                    .x_label_area_size(30)
                    .y_label_area_size(60)
                    .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
                    .map_err(pe)?;
                c.configure_mesh()
                    .x_desc("time [s]")
                    .y_desc(ylabel)
                    .y_labels(10)
                    .y_label_formatter(&|y| {
                        if col == "gear" {
                            format!("{y:.1}")
                        } else {
                            format!("{y:.0}")
                        }
                    })
                    .draw()
                    .map_err(pe)?;
                if col == "speed_m_s" {
                    let lead = a.t.iter().zip(&a.cols["lead_speed_m_s"]);
                    c.draw_series(LineSeries::new(
                        lead.map(|(t, v)| (*t, *v)),
                        BLACK.mix(0.5).stroke_width(1),
                    ))
                    .map_err(pe)?
                    .label("lead")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
                }
                if col == "gap_m" {
                    // The paper's spacing band: d_min + h_min v below, d_max above.
                    for (s, colr) in [(a, RED), (b, BLACK)] {
                        let pts = s.t.iter().zip(&s.cols["speed_m_s"]);
                        let pts = pts.map(|(t, v)| (*t, lim.d_min_m + lim.h_min_s * v));
                        c.draw_series(DashedLineSeries::new(pts, 4, 4, colr.stroke_width(1)))
                            .map_err(pe)?;
                    }
                    let top = vec![(t0, D_MAX_M), (t1, D_MAX_M)];
                    c.draw_series(DashedLineSeries::new(top, 4, 4, BLACK.stroke_width(1)))
                        .map_err(pe)?;
                }
                for (s, v, colr, name) in [(a, &va, BLUE, &na), (b, &vb, ORANGE, &nb)] {
                    let pts = s.t.iter().zip(v).filter(|(_, v)| v.is_finite());
                    let pts = pts.map(|(t, v)| (*t, *v));
                    c.draw_series(LineSeries::new(pts, colr.stroke_width(2)))
                        .map_err(pe)?
                        .label(name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colr.stroke_width(2))
                        });
                }
                if col == "speed_m_s" {
                    c.configure_series_labels()
                        .background_style(WHITE.mix(0.8))
                        .border_style(BLACK)
                        .position(SeriesLabelPosition::UpperRight)
                        .draw()
                        .map_err(pe)?;
                }
            }
            Ok(())
        }
    )?))
}

/// Below this speed ω_m / v says nothing about the ratio (m/s).
const RATIO_MIN_SPEED: f64 = 1.0;

/// The lumped ratio ω_m / v of each step's engaged gear: per gear, the median
/// of ω_m / v over that gear's steps above [`RATIO_MIN_SPEED`] (a constant per
/// gear), so steps at standstill show the ratio of the gear engaged there. NaN
/// for a gear never driven above that speed.
fn engaged_ratio(s: &Series) -> Vec<f64> {
    let (gear, w, v) = (
        &s.cols["gear"],
        &s.cols["motor_speed_rad_s"],
        &s.cols["speed_m_s"],
    );
    let mut per_gear: std::collections::BTreeMap<i64, Vec<f64>> = Default::default();
    for ((g, w), v) in gear.iter().zip(w).zip(v) {
        if *v > RATIO_MIN_SPEED {
            per_gear.entry(g.round() as i64).or_default().push(w / v);
        }
    }
    let ratio: std::collections::BTreeMap<i64, f64> = per_gear
        .into_iter()
        .map(|(g, mut r)| {
            r.sort_by(f64::total_cmp);
            (g, r[r.len() / 2])
        })
        .collect();
    gear.iter()
        .map(|g| ratio.get(&(g.round() as i64)).copied().unwrap_or(f64::NAN))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_engaged_ratio_is_per_gear_and_holds_at_standstill() {
        // Gear 0 at 10 rad/m, gear 1 at 5 rad/m; a stop in gear 0; gear 2 only at rest.
        let gear = vec![0.0, 0.0, 1.0, 1.0, 0.0, 2.0];
        let v = vec![10.0, 12.0, 10.0, 20.0, 0.0, 0.0];
        let w = vec![100.0, 120.0, 50.0, 100.0, 0.0, 0.0];
        let s = Series {
            t: (0..6).map(f64::from).collect(),
            cols: [("gear", gear), ("speed_m_s", v), ("motor_speed_rad_s", w)]
                .into_iter()
                .collect(),
        };
        let r = engaged_ratio(&s);
        assert_eq!(&r[..5], &[10.0, 10.0, 5.0, 5.0, 10.0]);
        assert!(r[5].is_nan());
    }
}
