//! How a series is drawn: its colour (the strategy's, [`super::palette`]) and a
//! style slot that tells the vehicles (or other variants) of one strategy apart:
//! a dash pattern, then markers on the line, in scatter plots a marker shape and
//! in bar charts a fill.

use super::super::plot::pe;
use anyhow::Result;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    Solid,
    Dashed,
    Dotted,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Triangle,
    Square,
    Cross,
}

/// Bar fills: the colour in full, lightened, hatched or as an outline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fill {
    Solid,
    Light,
    Hatched,
    Outline,
}

const DASHES: [Dash; 3] = [Dash::Solid, Dash::Dashed, Dash::Dotted];
const MARKERS: [Marker; 4] = [
    Marker::Circle,
    Marker::Triangle,
    Marker::Square,
    Marker::Cross,
];
const FILLS: [Fill; 4] = [Fill::Solid, Fill::Light, Fill::Hatched, Fill::Outline];

/// Distinct line styles: three dashes alone, then each with each marker.
pub const STYLES: usize = DASHES.len() * (1 + MARKERS.len());

/// A style slot (`0..STYLES` for lines; scatter and bars repeat after four).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Style(pub usize);

impl Style {
    pub fn dash(self) -> Dash {
        DASHES[self.0 % DASHES.len()]
    }
    /// The marker on a line: none for the first three slots.
    pub fn line_marker(self) -> Option<Marker> {
        let k = (self.0 % STYLES) / DASHES.len();
        (k > 0).then(|| MARKERS[k - 1])
    }
    pub fn point(self) -> Marker {
        MARKERS[self.0 % MARKERS.len()]
    }
    pub fn fill(self) -> Fill {
        FILLS[self.0 % FILLS.len()]
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    pub colour: RGBColor,
    pub style: Style,
}

/// Markers in a chart at data points, outlined so they read on any background.
pub fn markers<DB, X, Y>(
    c: &mut ChartContext<DB, Cartesian2d<X, Y>>,
    pts: impl IntoIterator<Item = (f64, f64)>,
    m: Marker,
    size: i32,
    colour: RGBColor,
) -> Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let (fill, edge) = (colour.filled(), BLACK.stroke_width(1));
    let pts: Vec<(f64, f64)> = pts.into_iter().collect();
    let at = pts.iter().copied();
    match m {
        Marker::Circle => c
            .draw_series(at.map(|p| {
                EmptyElement::at(p)
                    + Circle::new((0, 0), size, fill)
                    + Circle::new((0, 0), size, edge)
            }))
            .map(|_| ()),
        Marker::Triangle => c
            .draw_series(at.map(|p| TriangleMarker::new(p, size + 2, fill)))
            .map(|_| ()),
        Marker::Square => c
            .draw_series(at.map(|p| {
                let r = [(-size, -size), (size, size)];
                EmptyElement::at(p) + Rectangle::new(r, fill) + Rectangle::new(r, edge)
            }))
            .map(|_| ()),
        Marker::Cross => c
            .draw_series(at.map(|p| Cross::new(p, size + 1, colour.stroke_width(2))))
            .map(|_| ()),
    }
    .map_err(pe)
}

pub fn line<DB, X, Y>(
    c: &mut ChartContext<DB, Cartesian2d<X, Y>>,
    pts: Vec<(f64, f64)>,
    look: Look,
) -> Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let style = look.colour.stroke_width(2);
    match look.style.dash() {
        Dash::Solid => c
            .draw_series(LineSeries::new(pts.clone(), style))
            .map(|_| ()),
        Dash::Dashed => c
            .draw_series(DashedLineSeries::new(pts.clone(), 9, 5, style))
            .map(|_| ()),
        Dash::Dotted => c
            .draw_series(DashedLineSeries::new(pts.clone(), 2, 4, style))
            .map(|_| ()),
    }
    .map_err(pe)?;
    if let Some(m) = look.style.line_marker() {
        // About a dozen markers per line, offset by slot so equal lines' markers alternate.
        let every = (pts.len() / 12).max(1);
        let at = pts
            .iter()
            .skip(look.style.0 % every)
            .step_by(every)
            .copied();
        markers(c, at, m, 4, look.colour)?;
    }
    Ok(())
}
