//! Motor operating points of the compared pair over the multi-speed vehicle's
//! efficiency map and torque envelope, both as recorded in `figure_inputs.json`;
//! the map's colour bar and the legend beside it, outside the data. Points take
//! the strategy's colour and the vehicle's marker, outlined so they read on any
//! map colour.

use super::super::plot::{pe, ramp, render};
use super::super::ReportData;
use super::legend::{legend, Sample};
use super::looks::looks;
use super::maps::{colour_bar, motor_map_axes, ColourBar, BAR_AREA};
use super::select::{compared, run_label, vehicle};
use super::style::markers;
use super::Figure;
use crate::results::label;
use crate::results::Paths;
use plotters::prelude::*;
use std::path::Path;

/// The efficiency range the map's colours span.
const ETA_LO: f64 = 0.60;
const ETA_HI: f64 = 0.97;

pub fn draw(paths: &Paths, data: &ReportData, dir: &Path) -> Figure {
    let Some(cmp) = compared(paths, data)? else {
        return Ok(None);
    };
    let ((ra, a), (rb, b)) = (&cmp.multi, &cmp.single);
    let veh = vehicle(data, &ra.vehicle)?;
    let map = &veh.efficiency;
    // Up to the fastest point drawn, on the map's own speed range.
    let fastest = [a, b]
        .iter()
        .flat_map(|s| s.cols["motor_speed_rad_s"].iter())
        .fold(0.0, |m: f64, w| m.max(*w));
    let wmax = ((fastest * 1.1 / 100.0).ceil() * 100.0).clamp(100.0, map.speed_max_rad_s);
    let tpk = map.torque_hi_nm * 1.05;
    let env = &veh.envelope;
    let upper: Vec<(f64, f64)> = env
        .speed_rad_s
        .iter()
        .zip(&env.torque_max_nm)
        .map(|(w, t)| (*w, *t))
        .filter(|p| p.0 <= wmax)
        .collect();
    let lower: Vec<(f64, f64)> = env
        .speed_rad_s
        .iter()
        .zip(&env.torque_min_nm)
        .map(|(w, t)| (*w, *t))
        .filter(|p| p.0 <= wmax)
        .collect();
    let caption = format!(
        "{}: motor operating points on {}'s efficiency map",
        cmp.scenario, ra.vehicle
    );
    let keys = [
        (label(ra), ra.vehicle.clone()),
        (label(rb), rb.vehicle.clone()),
    ];
    let lk = looks(&keys);
    let rows: Vec<(String, Sample)> = [ra, rb]
        .iter()
        .zip(&lk)
        .map(|(r, l)| (run_label(data, r), Sample::Point(*l)))
        .chain([("every 5th step".to_owned(), Sample::Heading)])
        .collect();
    // The map is drawn at 55 % strength under the points; the bar shows it so.
    let shade = |eta: f64| {
        let c = ramp((eta - ETA_LO) / (ETA_HI - ETA_LO));
        let f = |x: u8| (0.55 * x as f64 + 0.45 * 255.0) as u8;
        RGBColor(f(c.0), f(c.1), f(c.2))
    };
    let bar = ColourBar {
        lo: ETA_LO,
        hi: ETA_HI,
        label: "motor efficiency",
        colour: &shade,
    };
    let md = render!(
        dir,
        "operating_points",
        (1000 + BAR_AREA + 260, 700),
        |root| {
            let (map_area, right) = root.split_horizontally(1000);
            let (bar_area, side) = right.split_horizontally(BAR_AREA);
            let mut c = motor_map_axes(&map_area, &caption, 0.0..wmax, -tpk..tpk)?;
            let cells = map.cells().filter(|((w0, _), _, _)| *w0 < wmax);
            c.draw_series(cells.map(|((w0, w1), (t0, t1), eta)| {
                Rectangle::new([(w0, t0), (w1.min(wmax), t1)], shade(eta).filled())
            }))
            .map_err(pe)?;
            for edge in [&upper, &lower] {
                c.draw_series(LineSeries::new(edge.clone(), BLACK.stroke_width(2)))
                    .map_err(pe)?;
            }
            for (s, l) in [(a, lk[0]), (b, lk[1])] {
                let pts: Vec<(f64, f64)> = s.cols["motor_speed_rad_s"]
                    .iter()
                    .zip(&s.cols["motor_torque_nm"])
                    .step_by(5)
                    .map(|(w, t)| (*w, *t))
                    .collect();
                let m = l.style.point();
                markers(&mut c, pts, m, 3, l.colour)?;
            }
            colour_bar(&bar_area, &bar)?;
            legend(&side, &rows)
        }
    )?;
    Ok(Some(format!(
        "{md}Every 5th plant step of each run. Colour = strategy and preset, marker = vehicle; the map's efficiency is read off the colour bar; black lines: the torque envelope.\n\n"
    )))
}
