//! The report's Markdown tables: energy, solve time, safety (paper vs ecoshift:
//! `paper_table`).

use super::ReportData;
use super::{SINGLE_SPEED, THREE_SPEED};
use crate::metrics::{
    format_duration, over_budget, over_budget_rule, percentile, GapStats, OVER_BUDGET_TOLERANCE_S,
};
use crate::runner::RunRow;
use crate::table::{f64_col, str_col};
use std::collections::BTreeMap;
use std::fmt::Write;

/// Runs grouped by (suite, strategy-preset, vehicle, predictor).
type GroupKey = (String, String, String, String);

pub(super) fn label(r: &RunRow) -> String {
    if r.preset == "default" {
        r.strategy.clone()
    } else {
        format!("{}-{}", r.strategy, r.preset)
    }
}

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

fn pct(x: f64, reference: f64) -> String {
    format!("{:+.2} %", 100.0 * (x - reference) / reference)
}

pub fn energy(data: &ReportData) -> String {
    let mut md = String::from("## Energy\n\nBattery terminal energy measured on the plant, distance-weighted over a suite's runs. Savings are relative differences in Wh/km (negative = less energy), always over the same scenarios as the row (a `-` means the reference did not run on all of them). The paper's comparison is the 3-speed eco-driving MPC against the single-speed `nmpc`. *Gap to dp*: energy above the offline DP optimum (an oracle with the true lead) on the same scenarios and vehicle.\n\n");
    md.push_str("| suite | strategy | vehicle | predictor | runs | Wh/km | shifts/km | mean dSOC % | vs single-speed nmpc | vs follower (same vehicle) | 3-speed vs 1-speed (same strategy) | gap to dp |\n|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for ((suite, strat, veh, pred), rs) in groups(&data.rows) {
        let w = wh_per_km(&rs);
        let shifts = shifts_per_km(&rs);
        let dsoc = rs.iter().map(|r| r.metrics.delta_soc).sum::<f64>() / rs.len() as f64;
        let scen: Vec<&str> = rs.iter().map(|r| r.scenario.as_str()).collect();
        let vs =
            |s: &str, v: &str| intensity_on(data, &scen, s, v).map_or("-".into(), |x| pct(w, x));
        let vs_nmpc = vs("nmpc", SINGLE_SPEED);
        let vs_fol = vs("follower", &veh);
        let vs_one = if veh.starts_with(THREE_SPEED) {
            vs(&strat, SINGLE_SPEED)
        } else {
            "-".into()
        };
        let dp_gap = gap_to_dp(data, &rs).map_or("-".into(), |g| format!("{:+.2} %", 100.0 * g));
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

/// Shifted geometric mean with shift `s` (same unit as the data).
pub fn shifted_geomean(xs: &[f64], s: f64) -> f64 {
    (xs.iter().map(|x| (x + s).ln()).sum::<f64>() / xs.len() as f64).exp() - s
}

pub fn solve_time(data: &ReportData) -> String {
    // The loop's budget (the default loop's for results recorded without it).
    let budget_s = data
        .loop_settings
        .as_ref()
        .map_or(crate::sim::LoopSettings::default().budget_s, |l| l.budget_s);
    let rule = over_budget_rule(budget_s);
    let budget = format_duration(budget_s);
    let tol = format_duration(OVER_BUDGET_TOLERANCE_S);
    let mut md = format!("## Solve time\n\nWall time of `Strategy::plan` only (problem building is timed separately), one core per run. Shifted geometric mean with a 10 ms shift. Budget: {budget} per cycle. *Over budget*: cycles whose build + solve time exceeds the budget by more than {tol} ({rule}); a strategy stopped at its time limit ends one node or iteration after it, which the tolerance allows.\n\nCertified gap: the plan's relative gap to its proven bound, (objective − bound) / max(|objective|, 1), for branch-and-bound strategies (p50 / p90 / max over cycles).\n\n| strategy | vehicle | cycles | mean ms | p50 | p95 | p99 | max | sgm10 | build mean ms | over budget ({rule}) | certified gap p50 / p90 / max | statuses |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n");
    let Some(c) = &data.cycles else { return md };
    // Older results have no gap column; their gaps read as absent.
    let gaps = f64_col(c, "mip_gap").unwrap_or_default();
    let (Ok(keys), Ok(solve), Ok(build), Ok(status)) = (
        str_col(c, "key"),
        f64_col(c, "solve_s"),
        f64_col(c, "build_s"),
        str_col(c, "status"),
    ) else {
        return md;
    };
    let by_key: BTreeMap<&str, &RunRow> = data.rows.iter().map(|r| (r.key.as_str(), r)).collect();
    type Group = (Vec<f64>, Vec<f64>, BTreeMap<String, usize>, Vec<f64>);
    let mut g: BTreeMap<(String, String), Group> = BTreeMap::new();
    for i in 0..keys.len() {
        let Some(r) = by_key.get(keys[i].as_str()) else {
            continue;
        };
        let e = g.entry((label(r), r.vehicle.clone())).or_default();
        e.0.push(solve[i] * 1e3);
        e.1.push(build[i] * 1e3);
        *e.2.entry(status[i].clone()).or_default() += 1;
        if let Some(&gap) = gaps.get(i) {
            e.3.push(gap);
        }
    }
    for ((s, v), (mut t, b, st, gp)) in g {
        let solve_build: Vec<(f64, f64)> = t.iter().copied().zip(b.iter().copied()).collect();
        t.sort_by(f64::total_cmp);
        let gap = GapStats::of(gp).map_or("-".to_owned(), |g| {
            format!(
                "{:.2} / {:.2} / {:.2} %",
                100.0 * g.p50,
                100.0 * g.p90,
                100.0 * g.max
            )
        });
        // Sorted solve times no longer line up with build times: count from the pairs.
        let over = solve_build
            .iter()
            .filter(|(x, y)| over_budget((x + y) / 1e3, budget_s))
            .count();
        let stat = st
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            md,
            "| {s} | {v} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {over} | {gap} | {stat} |",
            t.len(),
            t.iter().sum::<f64>() / t.len() as f64,
            percentile(&t, 0.5),
            percentile(&t, 0.95),
            percentile(&t, 0.99),
            t.last().copied().unwrap_or(f64::NAN),
            shifted_geomean(&t, 10.0),
            b.iter().sum::<f64>() / b.len() as f64
        );
    }
    md.push('\n');
    md
}

pub fn safety_comfort(data: &ReportData) -> String {
    let mut md = String::from("## Safety and comfort\n\nAgainst the true lead. Violation: spacing below d_min + h_min v (5 m + 1.5 s v).\n\n| suite | strategy | vehicle | min gap m | min headway s | violation s | collisions | RMS accel m/s2 | RMS jerk m/s3 | gear shifts | friction Wh |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for ((suite, strat, veh, _), rs) in groups(&data.rows) {
        let m = |f: fn(&RunRow) -> f64| rs.iter().map(|r| f(r)).collect::<Vec<_>>();
        let min = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
        let sum = |v: Vec<f64>| v.into_iter().sum::<f64>();
        let mean = |v: Vec<f64>| v.iter().sum::<f64>() / v.len() as f64;
        let _ = writeln!(
            md,
            "| {suite} | {strat} | {veh} | {:.2} | {:.2} | {:.1} | {} | {:.3} | {:.3} | {} | {:.1} |",
            min(m(|r| r.metrics.min_gap_m)),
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

/// Gap to the DP bound: energy of these runs over DP's energy on the same
/// scenarios and vehicle, minus one (None unless DP ran on all of them).
fn gap_to_dp(data: &ReportData, rs: &[&RunRow]) -> Option<f64> {
    let (mut e, mut e_dp) = (0.0, 0.0);
    for r in rs {
        let dp = data.rows.iter().find(|d| {
            d.ok && d.strategy == "dp"
                && d.preset == "default"
                && d.scenario == r.scenario
                && d.vehicle == r.vehicle
        })?;
        e += r.metrics.energy_wh;
        e_dp += dp.metrics.energy_wh;
    }
    (e_dp > 0.0).then(|| e / e_dp - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_rows::{data, row};
    use polars::prelude::*;

    #[test]
    fn solve_time_gives_the_certified_gap_of_bnb_strategies_only() {
        let mut d = data(vec![
            row("miqp", "s/r", THREE_SPEED, 1000.0, 190.0),
            row("nmpc", "s/r", THREE_SPEED, 5.0, 185.0),
        ]);
        let (m, n) = ("s/r__miqp__three-speed", "s/r__nmpc__three-speed");
        d.cycles = Some(
            df!(
                "key" => [m, m, m, m, n],
                "solve_s" => [1.0, 1.0, 1.0, 1.0, 0.005],
                "build_s" => [0.0, 0.0, 0.0, 0.0, 0.0],
                "status" => ["time-limit", "time-limit", "time-limit", "time-limit", "optimal"],
                "mip_gap" => [Some(0.002), Some(0.004), Some(0.2), None, None],
            )
            .unwrap(),
        );
        let md = solve_time(&d);
        let line = |who: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| {who} ")))
                .unwrap()
                .to_owned()
        };
        assert!(
            line("miqp").contains("| 0.40 / 20.00 / 20.00 % |"),
            "{}",
            line("miqp")
        );
        assert!(line("nmpc").contains("| - |"), "{}", line("nmpc"));
        // Results without the column still report.
        d.cycles = Some(d.cycles.take().unwrap().drop("mip_gap").unwrap());
        assert!(solve_time(&d).contains("| miqp "));
    }

    #[test]
    fn solve_time_counts_over_budget_past_the_stated_tolerance() {
        let mut d = data(vec![row("miqp", "s/r", THREE_SPEED, 1000.0, 190.0)]);
        let m = "s/r__miqp__three-speed";
        // Stopped at the 1 s limit 7 ms and 18 ms late (within the tolerance), once
        // 45 ms late, once early; the largest solve has the smallest build.
        d.cycles = Some(
            df!(
                "key" => [m, m, m, m],
                "solve_s" => [1.007, 1.016, 0.300, 1.045],
                "build_s" => [0.0, 0.002, 0.004, 0.0],
                "status" => ["time-limit", "time-limit", "optimal", "time-limit"],
            )
            .unwrap(),
        );
        let md = solve_time(&d);
        assert!(md.contains("| over budget (> 1 s + 20 ms) |"), "{md}");
        assert!(md.contains("by more than 20 ms"), "{md}");
        let line = md.lines().find(|l| l.starts_with("| miqp ")).unwrap();
        let cols: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!(cols[11], "1", "{line}");
    }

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
