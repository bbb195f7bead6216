//! Plot plumbing: the shipped font, PNG + SVG from one drawing function, colours.
//!
//! Text uses DejaVu Sans from `data/fonts/` through plotters' pure-Rust `ab_glyph`
//! feature, so figures render on a fresh machine without fontconfig or freetype.

use plotters::style::RGBColor;

static FONT: &[u8] = include_bytes!("../../../data/fonts/DejaVuSans.ttf");

pub fn init_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is compiled in, so failure here is a build defect, not input.
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT);
    });
}

/// Renders a drawing function to `<dir>/<name>.png` and `.svg`.
/// The body is expanded once per backend, so it is type-checked for each; it sees
/// the drawing area as `$root` and returns `anyhow::Result<()>`.
macro_rules! render {
    ($dir:expr, $name:expr, ($w:expr, $h:expr), |$root:ident| $body:block) => {{
        $crate::report::plot::init_font();
        let png = $dir.join(format!("{}.png", $name));
        let svg = $dir.join(format!("{}.svg", $name));
        {
            let root = plotters::prelude::BitMapBackend::new(&png, ($w, $h)).into_drawing_area();
            root.fill(&plotters::prelude::WHITE)
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            let draw = |$root: &plotters::prelude::DrawingArea<
                plotters::prelude::BitMapBackend,
                plotters::coord::Shift,
            >|
             -> anyhow::Result<()> { $body };
            draw(&root)?;
            root.present()
                .map_err(|e| anyhow::anyhow!("{}: {e:?}", png.display()))?;
        }
        {
            let root = plotters::prelude::SVGBackend::new(&svg, ($w, $h)).into_drawing_area();
            root.fill(&plotters::prelude::WHITE)
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            let draw = |$root: &plotters::prelude::DrawingArea<
                plotters::prelude::SVGBackend,
                plotters::coord::Shift,
            >|
             -> anyhow::Result<()> { $body };
            draw(&root)?;
            root.present()
                .map_err(|e| anyhow::anyhow!("{}: {e:?}", svg.display()))?;
        }
        Ok::<String, anyhow::Error>(format!(
            "![{}](figures/{}.png) ([svg](figures/{}.svg))\n\n",
            $name, $name, $name
        ))
    }};
}
pub(crate) use render;

/// The colour of a figure's one data line (the lead signal figure): series of
/// strategies take their fixed colours from `figures::palette` instead.
pub const BLUE: RGBColor = RGBColor(31, 119, 180);
/// tab10 plus two, for series that are not strategies (the prediction figure's predictors).
pub const PALETTE: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(0, 0, 128),
];

/// Maps x in [0, 1] to a perceptually ordered colour (viridis-like ramp).
pub fn ramp(x: f64) -> RGBColor {
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = x.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f64;
    let c = |a: f64, b: f64| (a + f * (b - a)) as u8;
    RGBColor(
        c(stops[i].0, stops[i + 1].0),
        c(stops[i].1, stops[i + 1].1),
        c(stops[i].2, stops[i + 1].2),
    )
}

/// Maps x in [-1, 1] to a diverging blue - white - red colour (signed values
/// around zero, e.g. residuals: white is zero whatever the range).
pub fn diverging(x: f64) -> RGBColor {
    let (blue, white, red) = (
        (33.0, 102.0, 172.0),
        (247.0, 247.0, 247.0),
        (178.0, 24.0, 43.0),
    );
    let x = x.clamp(-1.0, 1.0);
    let (a, b, f) = if x < 0.0 {
        (white, blue, -x)
    } else {
        (white, red, x)
    };
    let c = |p: f64, q: f64| (p + f * (q - p)) as u8;
    RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// Error conversion for plotters' backend-generic errors.
pub fn pe<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("plot: {e:?}")
}
