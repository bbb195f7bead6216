//! The report's Markdown tables: energy, safety and comfort, failures (solve
//! time: `solve_time`; paper vs ecoshift: `paper_table`). Groups are keyed by
//! strategy *and* preset ([`label`]) in every table, so a row name means the same
//! runs everywhere.

use super::compare::change;
use super::dp_gap::{gap_to_dp, rule};
use super::ReportData;
use super::{SINGLE_SPEED, THREE_SPEED};
use crate::results::{label, RunRow};
use std::collections::BTreeMap;
use std::fmt::Write;

/// Runs grouped by (suite, strategy-preset, vehicle, predictor).
type GroupKey = (String, String, String, String);

fn groups(rows: &[RunRow]) -> BTreeMap<GroupKey, Vec<&RunRow>> {
    let mut g: BTreeMap<GroupKey, Vec<&RunRow>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.ok) {
        let pred = if r.oracle {
            format!("{} (oracle)", r.predictor)
        } else {
            r.predictor.clone()
        };
        g.entry((r.suite.clone(), label(r), r.vehicle.clone(), pred))
            .or_default()
            .push(r);
    }
    g
}

/// Distance-weighted energy intensity of a set of runs [Wh/km].
pub fn wh_per_km(rs: &[&RunRow]) -> f64 {
    let e: f64 = rs.iter().map(|r| r.metrics.energy_wh).sum();
    let d: f64 = rs.iter().map(|r| r.metrics.distance_m).sum();
    e / (d / 1000.0)
}

/// Energy intensity of `strategy` on `vehicle` in `suite`, if it was run.
pub fn suite_intensity(
    data: &ReportData,
    suite: &str,
    strategy: &str,
    vehicle: &str,
) -> Option<(f64, usize)> {
    let rs: Vec<&RunRow> = data
        .rows
        .iter()
        .filter(|r| {
            r.ok && r.suite == suite && label(r) == strategy && r.vehicle == vehicle && !r.oracle
        })
        .collect();
    (!rs.is_empty()).then(|| (wh_per_km(&rs), rs.len()))
}

/// Energy intensity of `strategy` on `vehicle` over exactly `scenarios` (None
/// unless it ran on all of them), so comparisons are always on matched runs.
pub fn intensity_on(
    data: &ReportData,
    scenarios: &[&str],
    strategy: &str,
    vehicle: &str,
) -> Option<f64> {
    let rs: Option<Vec<&RunRow>> = scenarios
        .iter()
        .map(|sc| {
            data.rows
                .iter()
                .find(|r| r.ok && r.scenario == *sc && label(r) == strategy && r.vehicle == vehicle)
        })
        .collect();
    rs.filter(|v| !v.is_empty()).map(|v| wh_per_km(&v))
}

pub fn energy(data: &ReportData) -> String {
    let mut md = format!("## Energy\n\nBattery terminal energy measured on the plant, distance-weighted over a suite's runs. Comparisons follow the report's sign convention (negative = less energy than the reference), always over the same scenarios as the row (a `-` means the reference did not run on all of them). The paper's comparison is the 3-speed eco-driving MPC against the single-speed `nmpc`. {}\n\n", rule());
    md.push_str("| suite | strategy | vehicle | predictor | runs | Wh/km | shifts/km | mean dSOC % | vs single-speed nmpc | vs follower (same vehicle) | 3-speed vs 1-speed (same strategy) | gap to dp |\n|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for ((suite, strat, veh, pred), rs) in groups(&data.rows) {
        let w = wh_per_km(&rs);
        let shifts = shifts_per_km(&rs);
        let dsoc = rs.iter().map(|r| r.metrics.delta_soc).sum::<f64>() / rs.len() as f64;
        let scen: Vec<&str> = rs.iter().map(|r| r.scenario.as_str()).collect();
        let vs =
            |s: &str, v: &str| intensity_on(data, &scen, s, v).map_or("-".into(), |x| change(w, x));
        let vs_nmpc = vs("nmpc", SINGLE_SPEED);
        let vs_fol = vs("follower", &veh);
        let vs_one = if veh.starts_with(THREE_SPEED) {
            vs(&strat, SINGLE_SPEED)
        } else {
            "-".into()
        };
        let dp_gap = gap_to_dp(data, &rs).cell();
        let _ = writeln!(md, "| {suite} | {strat} | {veh} | {pred} | {} | {w:.1} | {shifts:.1} | {:.3} | {vs_nmpc} | {vs_fol} | {vs_one} | {dp_gap} |", rs.len(), 100.0 * dsoc);
    }
    md.push('\n');
    md
}

/// Gear changes per km over the runs (distance-weighted, as Wh/km).
pub fn shifts_per_km(rs: &[&RunRow]) -> f64 {
    let km: f64 = rs.iter().map(|r| r.metrics.distance_m / 1000.0).sum();
    rs.iter().map(|r| r.metrics.gear_shifts as f64).sum::<f64>() / km
}

pub fn safety_comfort(data: &ReportData) -> String {
    let filtered = data.rows.iter().any(|r| r.safety_filter);
    let mut md = format!(
        "## Safety and comfort\n\nAgainst the true lead. Violation: spacing below d_min + h_min v (5 m + 1.5 s v). {}\n\n",
        super::safety::filter_note(data)
    );
    md += "| suite | strategy | vehicle | min gap m | min headway s | violation s | collisions |";
    if filtered {
        md += " filter interventions (steps) | cycles with one |";
    }
    md += " RMS accel m/s2 | RMS jerk m/s3 | gear shifts | friction Wh |\n|---|---|---|---:|---:|---:|---:|";
    if filtered {
        md += "---:|---:|";
    }
    md += "---:|---:|---:|---:|\n";
    for ((suite, strat, veh, _), rs) in groups(&data.rows) {
        let m = |f: fn(&RunRow) -> f64| rs.iter().map(|r| f(r)).collect::<Vec<_>>();
        let min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
        let sum = |v: Vec<f64>| v.into_iter().sum::<f64>();
        let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
        let filter = if filtered {
            format!(
                " {} | {} |",
                sum(m(|r| r.metrics.safety_interventions as f64)),
                sum(m(|r| r.metrics.safety_cycles as f64))
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            md,
            "| {suite} | {strat} | {veh} | {} | {:.2} | {:.1} | {} |{filter} {:.3} | {:.3} | {} | {:.1} |",
            super::safety::min_gap_cell(data, &rs),
            min(m(|r| r.metrics.min_headway_s)),
            sum(m(|r| r.metrics.violation_s)),
            sum(m(|r| r.metrics.collisions as f64)),
            mean(m(|r| r.metrics.rms_accel_m_s2)),
            mean(m(|r| r.metrics.rms_jerk_m_s3)),
            sum(m(|r| r.metrics.gear_shifts as f64)),
            sum(m(|r| r.metrics.friction_energy_wh)),
        );
    }
    md.push('\n');
    md
}

pub fn failures(data: &ReportData) -> String {
    let failed: Vec<&RunRow> = data.rows.iter().filter(|r| !r.ok).collect();
    if failed.is_empty() {
        return String::new();
    }
    let mut md = String::from("## Failed runs\n\nRecorded as rows and charged the time limit.\n\n| run | error |\n|---|---|\n");
    for r in failed {
        let _ = writeln!(
            md,
            "| `{}` | {} |",
            r.key,
            r.error.replace('|', "/").replace('\n', " ")
        );
    }
    md.push('\n');
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_rows::{data, row};

    #[test]
    fn energy_gives_shifts_per_km() {
        let mut a = row("miqp", "s/a", THREE_SPEED, 1000.0, 190.0);
        a.metrics.gear_shifts = 30;
        let mut b = row("miqp", "s/b", THREE_SPEED, 1000.0, 190.0);
        b.metrics.gear_shifts = 10;
        let md = energy(&data(vec![a, b]));
        let line = md.lines().find(|l| l.starts_with("| s | miqp ")).unwrap();
        // 40 shifts over 2 km.
        assert!(line.contains("| 190.0 | 20.0 |"), "{line}");
    }
}
