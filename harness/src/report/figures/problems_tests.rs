use super::*;
use crate::report::test_rows::row;
use crate::results::RunRow;

#[test]
fn profile_uses_only_common_problems_and_leaves_out_follower_and_oracle() {
    let mut rows = Vec::new();
    for sc in ["s/1", "s/2", "s/3"] {
        rows.push(row("follower", sc, "a", 0.001, 200.0));
        rows.push(row("dp", sc, "a", 0.1, 150.0));
        rows.push(row("miqp", sc, "a", 40.0, 160.0));
    }
    // nmpc missed s/3 and ran one problem no one else did.
    rows.push(row("nmpc", "s/1", "a", 10.0, 170.0));
    rows.push(row("nmpc", "s/2", "a", 20.0, 150.0));
    rows.push(row("nmpc", "s/9", "a", 5.0, 170.0));
    // A strategy on one problem only is dropped rather than shrink the set to it.
    rows.push(row("enum", "s/1", "a", 30.0, 165.0));
    let sel = select(&rows);
    assert_eq!(sel.strategies, ["miqp", "nmpc"]);
    assert_eq!(sel.dropped, ["enum"]);
    let scen: Vec<&str> = sel.problems.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(scen, ["s/1", "s/2"]);
    let time = ratios(&sel, |x| x.0);
    assert_eq!(time[0], [4.0, 2.0]);
    assert_eq!(time[1], [1.0, 1.0]);
    let energy = ratios(&sel, |x| x.1);
    assert_eq!(energy[0][0], 1.0);
    assert!((energy[0][1] - 160.0 / 150.0).abs() < 1e-12);
}

#[test]
fn a_failed_run_never_reaches_the_profile() {
    let mut rows = vec![
        row("miqp", "s/1", "a", 40.0, 160.0),
        row("nmpc", "s/1", "a", 10.0, 170.0),
    ];
    rows[1].ok = false;
    let sel = select(&rows);
    assert_eq!(sel.problems.len(), 1);
    let time = ratios(&sel, |x| x.0);
    assert_eq!(time[0], [1.0]);
    assert!(time[1][0].is_infinite());
}

#[test]
fn no_profile_without_two_optimizing_strategies() {
    let rows = vec![
        row("follower", "s/1", "a", 0.001, 200.0),
        row("dp", "s/1", "a", 0.1, 150.0),
        row("nmpc", "s/1", "a", 10.0, 170.0),
    ];
    let sel = select(&rows);
    assert!(sel.strategies.len() < 2);
}

/// The committed paper profile: dp-mpc and its own preset only (they ran the
/// most problems), every other strategy "too few problems". Now as many
/// strategies as share at least MIN_PROBLEMS problems are profiled.
#[test]
fn the_profile_keeps_the_most_strategies_that_share_enough_problems() {
    let mut rows = Vec::new();
    let mut with_preset = |r: RunRow, preset: &str| {
        let mut r = r;
        r.preset = preset.into();
        rows.push(r);
    };
    for k in 1..=10 {
        let sc = format!("s/{k}");
        for v in ["one", "three"] {
            with_preset(row("dp-mpc", &sc, v, 5.0, 150.0), "default");
            with_preset(row("dp-mpc", &sc, v, 5.0, 152.0), "paper-fit");
            if k <= 6 {
                with_preset(row("nmpc", &sc, v, 10.0, 155.0), "default");
            }
        }
        if k <= 6 {
            with_preset(row("relaxed-nmpc", &sc, "three", 20.0, 149.0), "default");
            with_preset(row("relaxed-nmpc", &sc, "eta93", 20.0, 140.0), "default");
        }
        if k <= 2 {
            with_preset(row("miqp", &sc, "three", 1000.0, 148.0), "default");
        }
        // Never profiled: the follower, the oracle, and `dp` even unflagged.
        with_preset(row("follower", &sc, "three", 0.001, 200.0), "default");
        let mut dp = row("dp", &sc, "three", 1.0, 140.0);
        dp.oracle = false;
        with_preset(dp, "default");
    }
    let sel = select(&rows);
    assert_eq!(
        sel.strategies,
        ["dp-mpc", "dp-mpc-paper-fit", "nmpc", "relaxed-nmpc"]
    );
    assert_eq!(sel.problems.len(), 6);
    assert!(sel.problems.iter().all(|p| p.1 == "three"));
    assert_eq!(sel.dropped, ["miqp"]);
    assert_eq!(sel.dropped_ran, [2]);
}
