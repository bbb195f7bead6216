use super::*;
use crate::report::test_rows::{data, row};

fn with_preset(mut r: RunRow, preset: &str) -> RunRow {
    r.preset = preset.into();
    r.key = format!("{}-{preset}", r.key);
    r
}

/// The reviewer's bars: three-speed and three-speed@eta=0.93 in one colour, every
/// strategy on a vehicle in the same colour, time-limited runs unmarked.
#[test]
fn every_bar_of_a_suite_looks_different_and_says_what_stands_behind_it() {
    let mut miqp = row("miqp", "s/1", "three-speed", 1000.0, 190.0);
    miqp.metrics.statuses = "optimal=5;time-limit=95".into();
    let rows = vec![
        miqp,
        row("nmpc", "s/1", "single-speed", 5.0, 150.0),
        row("nmpc", "s/2", "single-speed", 5.0, 152.0),
        row("nmpc", "s/1", "three-speed", 5.0, 200.0),
        row("nmpc", "s/1", "three-speed@eta=0.93", 5.0, 160.0),
        row("follower", "s/1", "three-speed", 0.0, 205.0),
        row("dp-mpc", "s/1", "three-speed", 7.0, 195.0),
        with_preset(row("dp-mpc", "s/1", "three-speed", 7.0, 199.0), "paper-fit"),
    ];
    let (suites, legend) = bars(&data(rows));
    assert_eq!(suites.len(), 1);
    let b = &suites[0].1;
    assert_eq!(b.len(), 7);
    for (i, x) in b.iter().enumerate() {
        for y in &b[i + 1..] {
            let same = x.look.colour == y.look.colour && x.look.style.fill() == y.look.style.fill();
            assert!(!same, "{} and {} look alike", x.name, y.name);
        }
    }
    let by = |name: &str| b.iter().find(|x| x.name == name).unwrap();
    // One colour per strategy, whatever the vehicle; the fill tells vehicles apart.
    let (one, three, eta93) = (
        by("nmpc/single-speed"),
        by("nmpc/three-speed"),
        by("nmpc/three-speed@eta=0.93"),
    );
    assert_eq!(one.look.colour, three.look.colour);
    assert_eq!(three.look.colour, eta93.look.colour);
    assert_ne!(three.look.style.fill(), eta93.look.style.fill());
    assert_ne!(
        by("dp-mpc/three-speed").look.colour,
        by("dp-mpc-paper-fit/three-speed").look.colour
    );
    assert_eq!(one.note, "2 runs");
    assert_eq!(
        by("miqp/three-speed").note,
        "1 run, 95 % of cycles time-limited"
    );
    // The legend names every strategy and every vehicle.
    for name in [
        "miqp",
        "dp-mpc-paper-fit",
        "follower",
        "three-speed@eta=0.93",
        "single-speed",
    ] {
        assert!(
            legend.iter().any(|r| r.0 == name),
            "{name} not in the legend"
        );
    }
}

/// A sweep's variants of one base vehicle share the base's fill (the bar's
/// name says which variant); the strategy keeps its one colour.
#[test]
fn sweep_variants_share_their_base_vehicles_fill() {
    let mut rows = Vec::new();
    for eta in ["0.83", "0.91", "0.97"] {
        let mut r = row("dp", "s/1", &format!("three-speed@eta={eta}"), 1.0, 150.0);
        r.vehicle_base = "three-speed".into();
        rows.push(r);
    }
    for m in ["id3", "pm100"] {
        let mut r = row("dp", "s/1", &format!("single-speed@motor={m}"), 1.0, 140.0);
        r.vehicle_base = "single-speed".into();
        rows.push(r);
    }
    let (suites, _) = bars(&data(rows));
    let b = &suites[0].1;
    assert!(b.iter().all(|x| x.look.colour == b[0].look.colour));
    let fill = |n: &str| {
        b.iter()
            .find(|x| x.name.contains(n))
            .unwrap()
            .look
            .style
            .fill()
    };
    assert_eq!(fill("eta=0.83"), fill("eta=0.97"));
    assert_ne!(fill("eta=0.83"), fill("motor=id3"));
}
