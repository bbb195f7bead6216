//! The P_drv polynomial's residual (fit minus map electrical power) over the
//! motoring region of the multi-speed vehicle the report compares (the one the
//! paper fits), from the grid recorded in `figure_inputs.json`: a diverging map
//! (white = exact fit) with its colour bar in kW.

use super::super::plot::{diverging, pe, render};
use super::super::ReportData;
use super::maps::{colour_bar, motor_map_axes, ColourBar, BAR_AREA};
use super::select::{comparison_pair, inputs, preferred_scenario};
use super::Figure;
use plotters::prelude::*;
use std::path::Path;

/// The compared multi-speed vehicle, else the first benched multi-speed one.
fn which(data: &ReportData) -> anyhow::Result<Option<String>> {
    let fi = inputs(data)?;
    let compared = preferred_scenario(data)
        .and_then(|s| comparison_pair(data, &s))
        .map(|(multi, _)| multi.vehicle.clone());
    let benched = || {
        let multi = data.rows.iter().map(|r| &r.vehicle);
        let multi = multi.filter(|v| fi.vehicles.get(*v).is_some_and(|f| f.gears > 1));
        multi.min().cloned()
    };
    Ok(compared.or_else(benched))
}

pub fn draw(data: &ReportData, dir: &Path) -> Figure {
    let Some(name) = which(data)? else {
        return Ok(None);
    };
    let grid = &inputs(data)?.vehicles[&name].fit_residual;
    let amax = grid.cells().fold(1.0, |m: f64, c| m.max(c.2.abs()));
    let (wmax, tmax) = (grid.speed_max_rad_s, grid.torque_hi_nm);
    let caption = format!(
        "{name}: P_drv fit residual (fit - map), motoring; |max| = {:.1} kW",
        amax / 1e3
    );
    let kw = amax / 1e3;
    let colour = |x_kw: f64| diverging(x_kw / kw);
    let bar = ColourBar {
        lo: -kw,
        hi: kw,
        label: "residual fit - map [kW]",
        colour: &colour,
    };
    let md = render!(dir, "power_fit_residual", (1000 + BAR_AREA, 650), |root| {
        let (map_area, bar_area) = root.split_horizontally(1000);
        let mut c = motor_map_axes(&map_area, &caption, 0.0..wmax, 0.0..tmax * 1.02)?;
        c.draw_series(grid.cells().map(|((w0, w1), (t0, t1), r)| {
            Rectangle::new([(w0, t0), (w1, t1)], diverging(r / amax).filled())
        }))
        .map_err(pe)?;
        colour_bar(&bar_area, &bar)
    })?;
    Ok(Some(format!(
        "{md}White = exact fit, red = the fit books more electrical power than the map, blue = less; the colour bar is in kW.\n\n"
    )))
}
