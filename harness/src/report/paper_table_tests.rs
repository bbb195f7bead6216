//! Tests of the paper table: rows filled only from what ran, every eco MPC on
//! its own runs, the measured causes in the why column and words that follow
//! the numbers' signs.

use super::paper_vs_ecoshift;
use crate::report::test_rows::{data, row};

#[test]
fn no_paper_table_without_the_paper_suites() {
    let rows = ["single-speed", "three-speed"]
        .iter()
        .map(|v| row("follower", "cycles/udds", v, 0.01, 150.0))
        .collect();
    assert_eq!(paper_vs_ecoshift(&data(rows)), None);
}

#[test]
fn the_paper_table_lists_only_rows_it_can_fill() {
    let rows = vec![row("nmpc", "paper-sumo/run-01", "single-speed", 5.0, 200.0)];
    let md = paper_vs_ecoshift(&data(rows)).expect("paper-sumo ran");
    assert!(
        md.contains("| SUMO: 1-speed `nmpc` Wh/km | 203.6 | 200.0 (1 runs) |"),
        "{md}"
    );
    assert!(!md.contains("| not run |"), "{md}");
    assert!(
        md.contains("Not run in this experiment: SUMO: 3-speed vs 1-speed energy;"),
        "{md}"
    );
}

#[test]
fn every_eco_mpc_that_ran_gets_its_own_saving_on_its_own_runs() {
    let mut rows = vec![];
    for run in ["paper-sumo/run-01", "paper-sumo/run-02"] {
        rows.push(row("nmpc", run, "single-speed", 5.0, 200.0));
        rows.push(row("relaxed-nmpc", run, "three-speed", 9.0, 190.0));
    }
    rows.push(row(
        "miqp",
        "paper-sumo/run-01",
        "three-speed",
        1000.0,
        180.0,
    ));
    let md = paper_vs_ecoshift(&data(rows)).expect("paper-sumo ran");
    assert!(
        md.contains(
            "| SUMO: 3-speed vs 1-speed energy | -12.01 % (a 12.01 % saving) | \
             -10.00 % (`miqp`, 1 runs); -5.00 % (`relaxed-nmpc`, 2 runs) |"
        ),
        "{md}"
    );
    assert!(
        md.contains("| 180.0 (miqp, 1 runs); 190.0 (relaxed-nmpc, 2 runs) |"),
        "{md}"
    );
    assert!(
        md.contains("| SUMO: 1-speed `nmpc` Wh/km | 203.6 | 200.0 (2 runs) |"),
        "{md}"
    );
}

/// The oracle rows of a suite where dp loses on the three-speed and gains at
/// equal efficiency, the follower loses more, and miqp stopped at the limit.
fn gearbox_rows() -> Vec<crate::results::RunRow> {
    let mut rows = vec![
        row("dp", "paper-sumo/run-01", "single-speed", 5.0, 100.0),
        row("dp", "paper-sumo/run-01", "three-speed", 5.0, 126.5),
        row(
            "dp",
            "paper-sumo/run-01",
            "three-speed@eta=0.93",
            5.0,
            99.26,
        ),
        row("follower", "paper-sumo/run-01", "single-speed", 0.0, 110.0),
        row("follower", "paper-sumo/run-01", "three-speed", 0.0, 143.0),
        row("nmpc", "paper-sumo/run-01", "single-speed", 5.0, 105.0),
        row("miqp", "paper-sumo/run-01", "three-speed", 1000.0, 135.0),
    ];
    rows[6].metrics.statuses = "optimal=2;time-limit=134".into();
    rows
}

#[test]
fn the_why_column_gives_the_measured_causes() {
    let md = paper_vs_ecoshift(&data(gearbox_rows())).unwrap();
    let saving = md
        .lines()
        .find(|l| l.starts_with("| SUMO: 3-speed vs 1-speed energy |"))
        .unwrap();
    assert!(
        saving.contains("itself uses +26.50 % on `three-speed`")
            && saving.contains("-0.74 % on `three-speed@eta=0.93`"),
        "{saving}"
    );
    assert!(
        saving.contains(
            "`miqp`: 134 of 136 cycles ended at the 1 s time limit without a certificate"
        ),
        "{saving}"
    );
    // No efficiency sweep here: the break-even is pointed at, not made up.
    assert!(
        saving.contains("see `reports/sensitivity/report.md`"),
        "{saving}"
    );
    let be = md
        .lines()
        .find(|l| l.contains("break-even 3-speed gearbox efficiency"))
        .unwrap();
    assert!(
        be.contains("| - | - |") && be.contains("reports/sensitivity"),
        "{be}"
    );
}

#[test]
fn the_context_rows_follow_the_oracles_sign() {
    let md = paper_vs_ecoshift(&data(gearbox_rows())).unwrap();
    let line = |q: &str| md.lines().find(|l| l.contains(q)).unwrap().to_owned();
    let own = line("context: oracle `dp`, 3-speed vs 1-speed");
    assert!(
        own.contains("| +26.50 % (1 runs) |") && own.contains("cannot make up"),
        "{own}"
    );
    let eq = line("(equal efficiency) vs 1-speed");
    assert!(
        eq.contains("| -0.74 % (1 runs) |") && eq.contains("save 0.74 %"),
        "{eq}"
    );
    let fol = line("context: `follower` 3-speed vs 1-speed");
    assert!(fol.contains("| +30.00 % (1 runs) |"), "{fol}");
    assert!(
        fol.contains("does not make up for the gearbox") && fol.contains("+26.50 %"),
        "{fol}"
    );
    // Where the oracle's three-speed wins, the words turn round.
    let mut rows = gearbox_rows();
    rows[1].metrics.energy_wh = 95.0;
    let md = paper_vs_ecoshift(&data(rows)).unwrap();
    let own = md
        .lines()
        .find(|l| l.contains("context: oracle `dp`, 3-speed"))
        .unwrap();
    assert!(
        own.contains("does pay here") && !own.contains("cannot"),
        "{own}"
    );
}

#[test]
fn the_break_even_comes_from_an_efficiency_sweep_when_the_experiment_ran_one() {
    let variant = |vehicle: &str, base: &str, eta: Option<f64>, wh: f64| {
        let mut r = row("dp", "paper-sumo/run-01", vehicle, 5.0, wh);
        r.vehicle_base = base.into();
        if let Some(e) = eta {
            r.overrides = format!("{{\"transmission.efficiency\": {e}}}");
        }
        r
    };
    let rows = vec![
        variant("single-speed@motor=id3", "single-speed", None, 100.0),
        variant(
            "three-speed@motor=id3,eta=0.91",
            "three-speed",
            Some(0.91),
            104.42,
        ),
        variant(
            "three-speed@motor=id3,eta=0.93",
            "three-speed",
            Some(0.93),
            99.26,
        ),
    ];
    let md = paper_vs_ecoshift(&data(rows)).unwrap();
    let be = md
        .lines()
        .find(|l| l.contains("break-even 3-speed gearbox efficiency"))
        .unwrap();
    // 0.91 + 0.02 * 4.42 / (4.42 + 0.74)
    assert!(be.contains("| - | 0.927 |"), "{be}");
    assert!(!be.contains("reports/sensitivity"), "{be}");
}
