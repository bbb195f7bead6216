//! Maps over the motor's (speed, torque) plane: the axes, and the colour bar
//! every map carries so its colours read as numbers.

use super::super::plot::pe;
use anyhow::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Width [px] of the area a colour bar takes beside a map.
pub const BAR_AREA: u32 = 125;

/// What a colour bar shows: the value range, its name and how values map to colours.
pub struct ColourBar<'a> {
    pub lo: f64,
    pub hi: f64,
    pub label: &'a str,
    pub colour: &'a dyn Fn(f64) -> RGBColor,
}

/// Draws the bar in `area` (a vertical gradient with labelled ticks).
pub fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bar: &ColourBar,
) -> Result<()> {
    let mut c = ChartBuilder::on(area)
        .margin_top(50)
        .margin_bottom(60)
        .margin_left(10)
        .margin_right(4)
        .y_label_area_size(0)
        .right_y_label_area_size(75)
        .build_cartesian_2d(0.0..1.0, bar.lo..bar.hi)
        .map_err(pe)?;
    c.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .y_desc(bar.label)
        .y_label_formatter(&|y| format!("{y:.2}"))
        .draw()
        .map_err(pe)?;
    let n = 120;
    let step = (bar.hi - bar.lo) / n as f64;
    c.draw_series((0..n).map(|k| {
        let y0 = bar.lo + step * k as f64;
        let col = (bar.colour)(y0 + step / 2.0);
        Rectangle::new([(0.0, y0), (1.0, y0 + step)], col.filled())
    }))
    .map_err(pe)?;
    c.draw_series([Rectangle::new(
        [(0.0, bar.lo), (1.0, bar.hi)],
        BLACK.stroke_width(1),
    )])
    .map_err(pe)?;
    Ok(())
}

/// Axes over the motor's (speed, torque) plane, as the map figures draw them.
pub fn motor_map_axes<'a, DB: DrawingBackend + 'a>(
    root: &'a DrawingArea<DB, Shift>,
    caption: &str,
    speed: std::ops::Range<f64>,
    torque: std::ops::Range<f64>,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut c = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 17))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(speed, torque)
        .map_err(pe)?;
    c.configure_mesh()
        .x_desc("motor speed [rad/s]")
        .y_desc("motor torque [Nm]")
        .draw()
        .map_err(pe)?;
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bar is drawn with its name and tick values (an SVG in memory).
    #[test]
    fn a_colour_bar_names_its_quantity_and_values() {
        crate::report::plot::init_font();
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (BAR_AREA, 500)).into_drawing_area();
            let ramp = |x: f64| crate::report::plot::ramp((x - 0.6) / 0.37);
            let bar = ColourBar {
                lo: 0.6,
                hi: 0.97,
                label: "motor efficiency",
                colour: &ramp,
            };
            colour_bar(&root, &bar).unwrap();
            root.present().unwrap();
        }
        assert!(svg.contains("motor efficiency"), "{svg}");
        assert!(svg.contains("0.60") && svg.contains("0.90"), "{svg}");
        assert!(svg.matches("<rect").count() > 100);
    }
}
