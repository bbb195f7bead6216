//! Cross-table tests (issue 26 item 2): the same comparison, rendered by two
//! tables from the same rows, must print the same number with the same sign,
//! and the paper table's solve time must be the solve-time table's.

use super::paper_table::paper_vs_ecoshift;
use super::solve_time::solve_time;
use super::tables::energy;
use super::test_rows::{data, row};
use super::ReportData;
use polars::prelude::*;

/// The cells of the first table line starting with `prefix`.
fn cells(md: &str, prefix: &str) -> Vec<String> {
    let line = md
        .lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line `{prefix}` in\n{md}"));
    line.split('|').map(|c| c.trim().to_owned()).collect()
}

/// A column of the energy table by its header.
fn energy_cell(md: &str, row: &str, column: &str) -> String {
    let header = cells(md, "| suite | strategy |");
    let i = header.iter().position(|h| h == column).unwrap();
    cells(md, row)[i].clone()
}

/// The paper table's `ecoshift` cell of a quantity.
fn paper_cell(md: &str, quantity: &str) -> String {
    cells(md, &format!("| {quantity} |"))[3].clone()
}

/// Two SUMO runs: the eco MPC saves on one, the oracle and the follower lose.
fn experiment() -> ReportData {
    let mut rows = vec![];
    for (run, f) in [("paper-sumo/run-01", 1.0), ("paper-sumo/run-02", 1.1)] {
        rows.push(row("nmpc", run, "single-speed", 5.0, 200.0 * f));
        rows.push(row("dp", run, "single-speed", 5.0, 150.0 * f));
        rows.push(row("dp", run, "three-speed", 5.0, 170.0 * f));
        rows.push(row("dp", run, "three-speed@eta=0.93", 5.0, 148.0 * f));
        rows.push(row("follower", run, "single-speed", 0.0, 210.0 * f));
        rows.push(row("follower", run, "three-speed", 0.0, 240.0 * f));
    }
    // Per-run mean solve times that are not the pooled cycles' mean.
    rows.push(row(
        "miqp",
        "paper-sumo/run-01",
        "three-speed",
        900.0,
        180.0,
    ));
    let mut d = data(rows);
    let m = "paper-sumo/run-01__miqp__three-speed";
    d.cycles = Some(
        df!(
            "key" => [m, m, m],
            "solve_s" => [1.0071, 1.0082, 1.0076],
            "build_s" => [0.001, 0.001, 0.001],
            "status" => ["time-limit", "time-limit", "optimal"],
        )
        .unwrap(),
    );
    d
}

#[test]
fn the_paper_table_and_the_energy_table_agree_in_sign() {
    let d = experiment();
    let (e, p) = (energy(&d), paper_vs_ecoshift(&d).unwrap());
    let nmpc = "vs single-speed nmpc";
    let same = "3-speed vs 1-speed (same strategy)";
    // The paper's comparison: 3-speed eco MPC vs single-speed nmpc.
    let ours = energy_cell(&e, "| paper-sumo | miqp | three-speed |", nmpc);
    assert_eq!(ours, "-10.00 %");
    let paper = paper_cell(&p, "SUMO: 3-speed vs 1-speed energy");
    assert!(
        paper.starts_with(&format!("{ours} (`miqp`")),
        "{paper} vs {ours}"
    );
    // The context rows against the energy table's same-strategy column.
    for (strategy, vehicle, quantity) in [
        (
            "dp",
            "three-speed",
            "SUMO context: oracle `dp`, 3-speed vs 1-speed",
        ),
        (
            "dp",
            "three-speed@eta=0.93",
            "SUMO context: oracle `dp`, `three-speed@eta=0.93` (equal efficiency) vs 1-speed",
        ),
        (
            "follower",
            "three-speed",
            "SUMO context: `follower` 3-speed vs 1-speed",
        ),
    ] {
        let ours = energy_cell(
            &e,
            &format!("| paper-sumo | {strategy} | {vehicle} |"),
            same,
        );
        let paper = paper_cell(&p, quantity);
        assert!(
            paper.starts_with(&format!("{ours} (")),
            "{quantity}: paper table {paper}, energy table {ours}"
        );
    }
}

#[test]
fn the_paper_tables_solve_time_is_the_solve_time_tables_row() {
    let d = experiment();
    let (s, p) = (solve_time(&d), paper_vs_ecoshift(&d).unwrap());
    let row = cells(&s, "| miqp | three-speed |");
    let mean = &row[4];
    assert_eq!(mean, "1007.63");
    let paper = paper_cell(&p, "mean solve time per MPC cycle");
    assert!(
        paper.starts_with(&format!("{mean} ms")),
        "{paper} vs {mean}"
    );
    assert!(paper.contains("3 cycles"), "{paper}");
    let why = cells(&p, "| mean solve time per MPC cycle |")[4].clone();
    assert!(
        why.contains("2 of these 3 cycles ended at the 1 s time limit"),
        "{why}"
    );
}
