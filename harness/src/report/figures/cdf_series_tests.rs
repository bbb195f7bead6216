use super::*;
use crate::report::test_rows::{data, row};
use polars::prelude::df;

/// The sensitivity report's CDF had 36 entries, the oracle among them: now the
/// oracle (even a `dp` row not flagged as one) and the follower are out and a
/// sweep's variants are pooled per strategy and base vehicle.
#[test]
fn the_oracle_and_follower_never_reach_the_cdf_and_a_sweep_is_pooled() {
    let mut rows = Vec::new();
    let mut variant = |s: &str, base: &str, v: String, ms: f64| {
        let mut r = row(s, "s/1", &v, ms, 150.0);
        r.vehicle_base = base.into();
        r.metrics.statuses = if s == "miqp" {
            "time-limit=2".into()
        } else {
            "optimal=2".into()
        };
        rows.push(r);
    };
    for m in ["id3", "pm100", "ac83"] {
        variant(
            "nmpc",
            "single-speed",
            format!("single-speed@motor={m}"),
            5.0,
        );
        variant(
            "follower",
            "single-speed",
            format!("single-speed@motor={m}"),
            0.001,
        );
        for eta in ["0.83", "0.91", "0.97"] {
            variant(
                "miqp",
                "three-speed",
                format!("three-speed@motor={m},eta={eta}"),
                1000.0,
            );
            variant(
                "dp",
                "three-speed",
                format!("three-speed@motor={m},eta={eta}"),
                2.0,
            );
        }
    }
    rows.iter_mut()
        .filter(|r| r.strategy == "dp")
        .take(1)
        .for_each(|r| r.oracle = false);
    let keys: Vec<String> = rows
        .iter()
        .flat_map(|r| [r.key.clone(), r.key.clone()])
        .collect();
    let solve: Vec<f64> = rows
        .iter()
        .flat_map(|r| [r.metrics.solve_mean_ms / 1e3; 2])
        .collect();
    let mut d = data(rows);
    d.cycles = Some(df!("key" => keys, "solve_s" => solve).unwrap());
    let (st, pooled) = series(&d);
    assert!(pooled);
    let names: Vec<String> = st.iter().map(Series::legend).collect();
    assert_eq!(
        names,
        [
            "miqp/three-speed (9 variants, 9 runs, 100 % of cycles time-limited)",
            "nmpc/single-speed (3 variants, 3 runs)"
        ]
    );
    assert_eq!(st[0].times.len(), 18);
}

fn line(label: &str, times: Vec<f64>) -> Series {
    Series {
        label: label.into(),
        vehicle: "three-speed".into(),
        variant: "three-speed".into(),
        runs: 1,
        variants: 1,
        times,
        time_limited: String::new(),
    }
}

/// "dp-mpc and its paper-fit preset overlapped": a line hidden under another
/// with (nearly) the same data is named, a merely similar one is not.
#[test]
fn lines_that_would_hide_each_other_are_found() {
    let base: Vec<f64> = (1..=200).map(|k| 3.0 + 0.05 * k as f64).collect();
    let st = vec![
        line("dp-mpc", base.clone()),
        line("dp-mpc-paper-fit", base.iter().map(|t| t * 1.01).collect()),
        line("nmpc", base.iter().map(|t| t * 1.5).collect()),
    ];
    assert_eq!(coinciding(&st), [(0, 1)]);
}
