//! The paper's state comparison: speed, spacing, gear and torque over time for
//! an eco strategy on the multi-speed vehicle against the single-speed run.
//! The gear panel shows the lumped ratio ω_m / v of the engaged gear, so the
//! single-speed (whose one ratio is the three-speed's second) and the
//! multi-speed share an axis instead of both reading "gear 1".

use super::super::plot::{pe, render};
use super::super::ReportData;
use super::legend::{legend, legend_width, Sample};
use super::looks::looks;
use super::ratio::engaged_ratio;
use super::select::{compared, gears, run_label, Series};
use super::style::{line, Look, Style};
use super::Figure;
use crate::results::label;
use crate::results::Paths;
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
    let name = |r: &crate::results::RunRow| {
        let g = gears(data, &r.vehicle).unwrap_or(0);
        let v = super::super::sensitivity::without_as_file(&r.vehicle);
        format!("{v} ({g} gear{})", if g == 1 { "" } else { "s" })
    };
    let keys = [
        (label(ra), ra.vehicle.clone()),
        (label(rb), rb.vehicle.clone()),
    ];
    let lk = looks(&keys);
    let (la, lb) = (lk[0], lk[1]);
    let title = format!(
        "{}: {} vs {}",
        cmp.scenario,
        run_label(data, ra),
        run_label(data, rb)
    );
    let lim = data.spacing();
    // Thin, light and finely dashed: the bounds belong to a run but are not its data.
    let bound = |l: Look| {
        let c = l.colour;
        let light = |x: u8| ((x as u16 + 2 * 230) / 3) as u8;
        RGBColor(light(c.0), light(c.1), light(c.2))
    };
    let rows = vec![
        (format!("{} / {}", label(ra), name(ra)), Sample::Line(la)),
        (format!("{} / {}", label(rb), name(rb)), Sample::Line(lb)),
        (
            "lead (true)".to_owned(),
            Sample::Line(Look {
                colour: RGBColor(120, 120, 120),
                style: Style(0),
            }),
        ),
        ("spacing bound d_min + h_min v,".to_owned(), Sample::Heading),
        (
            format!("  of {}", run_label(data, ra)),
            Sample::Line(Look {
                colour: bound(la),
                style: Style(1),
            }),
        ),
        (
            format!("  of {}", run_label(data, rb)),
            Sample::Line(Look {
                colour: bound(lb),
                style: Style(1),
            }),
        ),
        (
            format!("d_max = {D_MAX_M} m (not enforced)"),
            Sample::Line(Look {
                colour: BLACK,
                style: Style(1),
            }),
        ),
    ];
    // The plots keep 1080 px; the legend beside them widens for long variant names.
    let legend_w = legend_width(&rows, 60).max(320);
    let md = render!(dir, "states_comparison", (1080 + legend_w, 1100), |root| {
        let root = root.titled(&title, ("sans-serif", 20)).map_err(pe)?;
        let (plots, side) = root.split_horizontally(1080);
        let t0 = a.t[0];
        let t1 = *a.t.last().unwrap_or(&t0);
        for (area, (ylabel, col)) in plots.split_evenly((4, 1)).iter().zip(PANELS) {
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
                    RGBColor(120, 120, 120).stroke_width(1),
                ))
                .map_err(pe)?;
            }
            if col == "gap_m" {
                // The paper's spacing band: d_min + h_min v below, d_max above.
                for (s, l) in [(a, la), (b, lb)] {
                    let pts = s.t.iter().zip(&s.cols["speed_m_s"]);
                    let pts = pts.map(|(t, v)| (*t, lim.d_min_m + lim.h_min_s * v));
                    c.draw_series(DashedLineSeries::new(pts, 4, 4, bound(l).stroke_width(1)))
                        .map_err(pe)?;
                }
                let top = vec![(t0, D_MAX_M), (t1, D_MAX_M)];
                c.draw_series(DashedLineSeries::new(top, 4, 4, BLACK.stroke_width(1)))
                    .map_err(pe)?;
            }
            for (s, v, l) in [(a, &va, la), (b, &vb, lb)] {
                let pts = s.t.iter().zip(v).filter(|(_, v)| v.is_finite());
                line(&mut c, pts.map(|(t, v)| (*t, *v)).collect(), l)?;
            }
        }
        legend(&side, &rows)
    })?;
    Ok(Some(format!(
        "{md}Colour = strategy and preset (the same in every figure), line style = vehicle (single-speed solid, three-speed dashed, three-speed@eta=0.93 dotted). The third panel is the lumped ratio ω_m / v of the engaged gear, so both vehicles share its axis; the light dashed lines in the spacing panel are each run's lower bound d_min + h_min v.\n\n"
    )))
}
