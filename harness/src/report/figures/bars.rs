//! Bars in a look's colour and fill: solid, lightened, hatched or outlined, so
//! the vehicles of one strategy differ while its colour stays its own.

use super::super::plot::pe;
use super::style::{Fill, Look};
use anyhow::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The y label of a horizontal bar chart whose rows, bottom to top, are
/// `names`: the name at a row's centre, nothing between rows.
pub fn row_name(names: &[String], y: f64) -> String {
    let on_row = (y - y.round()).abs() < 1e-6;
    names
        .get(y.round() as usize)
        .filter(|_| on_row)
        .cloned()
        .unwrap_or_default()
}

/// The mesh of a horizontal bar chart: a y label per row (`names`, bottom to
/// top), no y grid, the x axis described as `x_desc`; and the font of the
/// values written beside the bars.
pub fn row_mesh<DB: DrawingBackend>(
    c: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    names: &[String],
    x_desc: &str,
) -> Result<TextStyle<'static>> {
    c.configure_mesh()
        .disable_y_mesh()
        .y_labels(names.len())
        .y_label_style(("sans-serif", 12))
        .y_label_formatter(&|y| row_name(names, *y))
        .x_desc(x_desc)
        .draw()
        .map_err(pe)?;
    Ok(("sans-serif", 12)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center)))
}

/// The filled part and the outline of a bar in `look`.
fn styles(look: Look) -> (ShapeStyle, ShapeStyle) {
    let c = look.colour;
    let fill = match look.style.fill() {
        Fill::Solid => c.filled(),
        Fill::Light => c.mix(0.35).filled(),
        Fill::Hatched | Fill::Outline => WHITE.filled(),
    };
    (fill, c.stroke_width(2))
}

/// A horizontal bar from x = 0 to `v`, centred on row `y`, in a chart whose
/// x axis spans `xmax` (the hatch spacing).
pub fn bar<DB: DrawingBackend>(
    c: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    v: f64,
    y: f64,
    xmax: f64,
    look: Look,
) -> Result<()> {
    let (lo, hi) = (y - 0.38, y + 0.38);
    let (fill, edge) = styles(look);
    c.draw_series([Rectangle::new([(0.0, lo), (v, hi)], fill)])
        .map_err(pe)?;
    if look.style.fill() == Fill::Hatched {
        let step = xmax / 80.0;
        let lean = step * 1.5;
        let n = ((v + lean) / step).ceil() as usize;
        let strokes = (0..n).filter_map(|k| {
            // A stroke from (x, lo) to (x + lean, hi), clipped to [0, v].
            let x = k as f64 * step - lean;
            let (a, b) = (x.max(0.0), (x + lean).min(v));
            (a < b).then(|| {
                let at = |px: f64| lo + (hi - lo) * (px - x) / lean;
                PathElement::new(vec![(a, at(a)), (b, at(b))], look.colour.stroke_width(1))
            })
        });
        c.draw_series(strokes).map_err(pe)?;
    }
    c.draw_series([Rectangle::new([(0.0, lo), (v, hi)], edge)])
        .map_err(pe)?;
    Ok(())
}

/// The same fill as a legend swatch, in pixels.
pub fn swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    look: Look,
) -> Result<()> {
    let (fill, edge) = styles(look);
    area.draw(&Rectangle::new([a, b], fill)).map_err(pe)?;
    if look.style.fill() == Fill::Hatched {
        for x in (a.0 - (b.1 - a.1)..b.0).step_by(5) {
            let (x0, x1) = (x.max(a.0), (x + b.1 - a.1).min(b.0));
            let y = |px: i32| b.1 - (px - x);
            area.draw(&PathElement::new(
                vec![(x0, y(x0)), (x1, y(x1))],
                look.colour.stroke_width(1),
            ))
            .map_err(pe)?;
        }
    }
    area.draw(&Rectangle::new([a, b], edge)).map_err(pe)?;
    Ok(())
}
