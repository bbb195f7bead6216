use super::*;
use crate::report::figures::style::{Dash, Fill};

fn keys(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(a, b)| ((*a).to_owned(), (*b).to_owned()))
        .collect()
}

/// The old looks numbered a figure's strategies in name order, so `miqp` was
/// blue in one figure and red in the next.
#[test]
fn a_series_looks_the_same_in_every_figure() {
    let one = keys(&[("miqp", "three-speed"), ("nmpc", "single-speed")]);
    let two = keys(&[
        ("dp-mpc", "three-speed"),
        ("enum", "single-speed"),
        ("miqp", "three-speed"),
        ("relaxed-nmpc", "three-speed@eta=0.93"),
    ]);
    let (a, b) = (looks(&one), looks(&two));
    assert_eq!(a[0], b[2]);
    assert_eq!(a[0].colour, colour("miqp"));
    // The paper's vehicles keep their line styles whichever of them a figure shows.
    assert_eq!(a[1].style.dash(), Dash::Solid);
    assert_eq!(a[0].style.dash(), Dash::Dashed);
    assert_eq!(b[3].style.dash(), Dash::Dotted);
    let only = looks(&keys(&[
        ("nmpc", "three-speed"),
        ("nmpc", "three-speed@eta=0.93"),
    ]));
    assert_eq!(only[0].style.dash(), Dash::Dashed);
    assert_eq!(only[1].style.dash(), Dash::Dotted);
}

/// The reviewer's "colours repeat" (16-36 CDF series): no two series of one
/// figure share colour and style, up to a sensitivity sweep's 24 variants of
/// three strategies.
#[test]
fn no_two_series_of_a_figure_share_colour_and_style() {
    let mut sweep = Vec::new();
    for s in ["dp", "miqp", "nmpc"] {
        for m in ["id3", "pm100", "ac83"] {
            sweep.push((s.to_owned(), format!("single-speed@motor={m}")));
            for eta in [0.83, 0.86, 0.89, 0.91, 0.93, 0.95, 0.97] {
                sweep.push((s.to_owned(), format!("three-speed@motor={m},eta={eta}")));
            }
        }
    }
    let paper: Vec<(String, String)> = [
        "dp-mpc",
        "dp-mpc-paper-fit",
        "enum",
        "miqp",
        "miqp-mc-piecewise",
        "miqp-paper-structure",
        "nmpc",
        "relaxed-nmpc",
    ]
    .iter()
    .flat_map(|s| {
        ["single-speed", "three-speed", "three-speed@eta=0.93"]
            .map(|v| ((*s).to_owned(), v.to_owned()))
    })
    .collect();
    let shift: Vec<(String, String)> = ["enum", "enum-shift-aware", "miqp", "miqp-shift-aware"]
        .iter()
        .flat_map(|s| {
            ["three-speed@shift=0s", "three-speed@shift=0.5s"]
                .map(|v| ((*s).to_owned(), v.to_owned()))
        })
        .collect();
    for figure in [sweep, paper, shift] {
        let l = looks(&figure);
        assert_eq!(
            clashes(&figure, &l),
            Vec::<String>::new(),
            "{} series",
            figure.len()
        );
    }
}

/// A new preset whose hashed shade is a known preset's: the figure that shows
/// both substitutes the new one's colour rather than draw two alike lines.
#[test]
fn an_unknown_preset_on_a_known_shade_is_substituted_not_repeated() {
    let known = colour("miqp-mc-piecewise");
    let twin = (0..500)
        .map(|i| format!("miqp-p{i}"))
        .find(|l| colour(l) == known)
        .expect("some preset name hashes onto shade 1");
    let k = keys(&[
        ("miqp-mc-piecewise", "three-speed"),
        (twin.as_str(), "three-speed"),
    ]);
    let l = looks(&k);
    assert_eq!(l[0].colour, known);
    assert_ne!(l[1].colour, known);
    assert!(clashes(&k, &l).is_empty());
}

#[test]
fn slots_give_bars_distinct_fills_and_points_distinct_markers() {
    let s = slots(["single-speed", "three-speed", "three-speed@eta=0.93", "x"]);
    let fills: Vec<Fill> = s.values().map(|s| s.fill()).collect();
    for (i, f) in fills.iter().enumerate() {
        assert!(!fills[i + 1..].contains(f), "{fills:?}");
    }
    assert_ne!(s["single-speed"].point(), s["three-speed"].point());
}
