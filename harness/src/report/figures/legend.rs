//! Legends in their own drawing area beside the data (never over it): a
//! sample of each series' look and its name per row.

use super::super::plot::pe;
use super::bars::swatch;
use super::style::{Dash, Look, Marker};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

/// What a legend row shows beside its text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sample {
    Line(Look),
    Point(Look),
    Bar(Look),
    /// A heading row: text only.
    Heading,
}

/// Pixels a legend of `rows` rows needs in height.
pub fn legend_height(rows: usize) -> u32 {
    40 + 20 * rows as u32
}

/// Pixels a legend needs in width: its longest name at ~7 px a character plus
/// `pad` for the sample and the margins.
pub fn legend_width(rows: &[(String, Sample)], pad: u32) -> u32 {
    7 * rows
        .iter()
        .map(|r| r.0.chars().count() as u32)
        .max()
        .unwrap_or(1)
        + pad
}

/// A legend in its own area (beside the chart): a sample and a name per row.
pub fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: &[(String, Sample)],
) -> Result<()> {
    let (x0, mut y) = (8, 40);
    for (name, sample) in rows {
        match *sample {
            Sample::Line(look) => legend_line(area, x0, y, look)?,
            Sample::Point(look) => {
                marker_px(area, (x0 + 15, y), look.style.point(), 5, look.colour)?
            }
            Sample::Bar(look) => swatch(area, (x0 + 2, y - 7), (x0 + 28, y + 7), look)?,
            Sample::Heading => {}
        }
        let x = if *sample == Sample::Heading {
            x0
        } else {
            x0 + 38
        };
        area.draw(&Text::new(name.clone(), (x, y - 7), ("sans-serif", 14)))
            .map_err(pe)?;
        y += 20;
    }
    Ok(())
}

fn legend_line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x0: i32,
    y: i32,
    look: Look,
) -> Result<()> {
    let style = look.colour.stroke_width(2);
    let (on, off) = match look.style.dash() {
        Dash::Solid => (30, 0),
        Dash::Dashed => (9, 5),
        Dash::Dotted => (2, 4),
    };
    let mut x = x0;
    while x < x0 + 30 {
        let x1 = (x + on).min(x0 + 30);
        area.draw(&PathElement::new(vec![(x, y), (x1, y)], style))
            .map_err(pe)?;
        x = x1 + off;
    }
    if let Some(m) = look.style.line_marker() {
        marker_px(area, (x0 + 15, y), m, 4, look.colour)?;
    }
    Ok(())
}

/// One marker in a drawing area at pixel `p` (legends).
fn marker_px<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: (i32, i32),
    m: Marker,
    size: i32,
    colour: RGBColor,
) -> Result<()> {
    let (fill, edge) = (colour.filled(), BLACK.stroke_width(1));
    let r = [(p.0 - size, p.1 - size), (p.0 + size, p.1 + size)];
    match m {
        Marker::Circle => area
            .draw(&Circle::new(p, size, fill))
            .and_then(|_| area.draw(&Circle::new(p, size, edge))),
        Marker::Triangle => area.draw(&TriangleMarker::new(p, size + 2, fill)),
        Marker::Square => area
            .draw(&Rectangle::new(r, fill))
            .and_then(|_| area.draw(&Rectangle::new(r, edge))),
        Marker::Cross => area.draw(&Cross::new(p, size + 1, colour.stroke_width(2))),
    }
    .map_err(pe)
}
