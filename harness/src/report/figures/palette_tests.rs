use super::*;
use std::path::Path;

/// CIE76 colour difference (sRGB -> Lab, D65): above ~20 two colours read as
/// different at a glance, next to each other in a legend or on a line plot.
fn delta_e(a: RGBColor, b: RGBColor) -> f64 {
    fn lab(c: RGBColor) -> [f64; 3] {
        let lin = |u: u8| {
            let u = f64::from(u) / 255.0;
            if u <= 0.04045 {
                u / 12.92
            } else {
                ((u + 0.055) / 1.055).powf(2.4)
            }
        };
        let (r, g, b) = (lin(c.0), lin(c.1), lin(c.2));
        let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
        let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
        let f = |t: f64| {
            if t > 216.0 / 24389.0 {
                t.cbrt()
            } else {
                (24389.0 / 27.0 * t + 16.0) / 116.0
            }
        };
        [
            116.0 * f(y) - 16.0,
            500.0 * (f(x) - f(y)),
            200.0 * (f(y) - f(z)),
        ]
    }
    let (p, q) = (lab(a), lab(b));
    (0..3).map(|i| (p[i] - q[i]).powi(2)).sum::<f64>().sqrt()
}

/// The (kind, preset) labels of an experiment file's strategies.
fn labels_of(file: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(file).unwrap();
    let doc: toml::Value = toml::from_str(&text).unwrap();
    let strategies = doc
        .get("strategies")
        .and_then(|s| s.as_array())
        .cloned()
        .unwrap_or_default();
    let mut out: Vec<String> = strategies
        .iter()
        // The levels of a degraded oracle (`prediction_error`) are points of one
        // curve per strategy in the value-of-prediction figure, not series of
        // their own; elsewhere `looks` keeps one figure's colours apart.
        .filter(|s| s.get("prediction_error").is_none())
        .map(|s| {
            let kind = s["kind"].as_str().unwrap();
            match s
                .get("preset")
                .and_then(|p| p.as_str())
                .unwrap_or("default")
            {
                "default" => kind.to_owned(),
                p => format!("{kind}-{p}"),
            }
        })
        .collect();
    out.sort();
    out.dedup();
    out
}

#[test]
fn labels_split_into_kind_and_preset() {
    use StrategyKind as K;
    assert_eq!(split_label("dp"), (Some(K::Dp), "default"));
    assert_eq!(split_label("dp-mpc"), (Some(K::DpMpc), "default"));
    assert_eq!(
        split_label("dp-mpc-paper-fit"),
        (Some(K::DpMpc), "paper-fit")
    );
    assert_eq!(
        split_label("dp-shift-penalty"),
        (Some(K::Dp), "shift-penalty")
    );
    assert_eq!(
        split_label("relaxed-nmpc-shift-aware"),
        (Some(K::RelaxedNmpc), "shift-aware")
    );
    assert_eq!(split_label("nmpcx"), (None, "nmpcx"));
}

/// A colour is the label's alone: the same whatever else a figure holds, and a
/// preset differs from its strategy's default.
#[test]
fn every_label_has_one_fixed_colour() {
    assert_eq!(colour("miqp"), family(Some(StrategyKind::Miqp))[0]);
    assert_ne!(colour("dp-mpc-paper-fit"), colour("dp-mpc"));
    // A label naming no strategy kind (a hand-made row): still a fixed colour.
    assert!(family(None).contains(&colour("custom")));
    // An unknown preset: stable, within its family, never the default's shade.
    let c = colour("miqp-some-new-preset");
    assert_eq!(c, colour("miqp-some-new-preset"));
    assert!(family(Some(StrategyKind::Miqp)).contains(&c));
    assert_ne!(c, colour("miqp"));
}

/// Every experiment's strategies get clearly different colours: the reviewer's
/// "three-speed and three-speed@eta=0.93 shared one colour" and "dp-mpc and its
/// paper-fit preset overlapped" cannot recur for any committed experiment.
#[test]
fn the_strategies_of_every_experiment_differ_clearly_in_colour() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    assert!(files.len() >= 10, "{}", dir.display());
    for f in files {
        let labels = labels_of(&f);
        for (i, a) in labels.iter().enumerate() {
            for b in &labels[i + 1..] {
                let d = delta_e(colour(a), colour(b));
                assert!(d >= 20.0, "{}: {a} and {b} are {d:.1} apart", f.display());
            }
        }
    }
}
