//! `gate work`: replay every recorded instance with every configuration of
//! `benches/gates.toml`, record the solver's own counters (`Plan.stats`: nodes,
//! relaxations, iterations, objective) and status, and compare with the
//! committed baseline (`benches/baseline/work_counts.csv`).
//!
//! Fails when a configuration's total of a counter grows by more than
//! `work.max_total_growth`, an instance's objective is worse by more than
//! `work.objective_rel_tol` (relative to max(|baseline|, 1)), a status goes from
//! success to failure, or a (instance, config) pair is missing on either side.
//! `gate work --update` rewrites the baseline.

use super::{replay, GateFile};
use crate::results::Paths;
use anyhow::{anyhow, Context, Result};
use ecoshift_models::recorded::RecordedCycle;
use ecoshift_models::strategy::SolveStatus;
use ecoshift_models::Vehicle;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkRow {
    pub instance: String,
    pub config: String,
    pub status: String,
    pub nodes: u64,
    pub relaxations: u64,
    pub iterations: u64,
    /// Empty when the solve returned no objective.
    pub objective: Option<f64>,
}

pub const COUNTERS: [&str; 3] = ["nodes", "relaxations", "iterations"];

impl WorkRow {
    pub fn counter(&self, name: &str) -> u64 {
        match name {
            "nodes" => self.nodes,
            "relaxations" => self.relaxations,
            _ => self.iterations,
        }
    }
    fn success(&self) -> bool {
        status_success(&self.status)
    }
}

fn status_success(s: &str) -> bool {
    use SolveStatus::*;
    [Optimal, GapReached, TimeLimit, Rule]
        .iter()
        .any(|st| st.as_str() == s)
}

/// Replays the whole set; rows in (config order, instance id) order. Returns the
/// rows and the summed solve time per configuration (for people; not compared).
/// All (config, instance) pairs share one parallel queue; each solve is
/// single-threaded and independent, so the counts do not depend on the schedule.
pub fn run(
    paths: &Paths,
    gates: &GateFile,
    set: &[RecordedCycle],
) -> Result<(Vec<WorkRow>, Vec<f64>)> {
    let vehicles: Vec<Vehicle> = gates
        .configs
        .iter()
        .map(|c| Vehicle::load(&paths.vehicle(&c.vehicle)))
        .collect::<Result<_, _>>()?;
    let jobs: Vec<(usize, &RecordedCycle)> = (0..gates.configs.len())
        .flat_map(|ci| set.iter().map(move |r| (ci, r)))
        .collect();
    let done: Vec<(usize, WorkRow, f64)> = jobs
        .par_iter()
        .map(|&(ci, rec)| {
            let c = &gates.configs[ci];
            let mut st = c
                .build(false)
                .map_err(|e| anyhow!("config `{}`: {e}", c.name))?;
            let t0 = std::time::Instant::now();
            let plan = replay(st.as_mut(), rec, &vehicles[ci], gates.work.time_limit_s);
            let secs = t0.elapsed().as_secs_f64();
            let row = WorkRow {
                instance: rec.id.clone(),
                config: c.name.clone(),
                status: plan.status.as_str().to_owned(),
                nodes: plan.stats.nodes,
                relaxations: plan.stats.relaxations,
                iterations: plan.stats.iterations,
                objective: plan.stats.objective,
            };
            Ok((ci, row, secs))
        })
        .collect::<Result<_>>()?;
    let mut secs = vec![0.0; gates.configs.len()];
    let mut rows = Vec::with_capacity(done.len());
    for (ci, row, s) in done {
        secs[ci] += s;
        rows.push(row);
    }
    Ok((rows, secs))
}

pub fn write_csv(path: &Path, rows: &[WorkRow]) -> Result<()> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.serialize(r)?;
    }
    let body = w.into_inner().map_err(|e| anyhow!("{e}"))?;
    let mut text = format!(
        "# Work counts of `ecoshift gate work` (benches/gates.toml); regenerate with `cargo run --release -- gate work --update`.\n# built with {}\n",
        super::instructions::RUSTC
    );
    text.push_str(&String::from_utf8_lossy(&body));
    crate::table::write_atomic(path, text.as_bytes())
}

pub fn read_csv(path: &Path) -> Result<Vec<WorkRow>> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .with_context(|| {
            format!(
                "reading {} (create it with `gate work --update`)",
                path.display()
            )
        })?;
    r.deserialize()
        .enumerate()
        .map(|(i, row)| row.with_context(|| format!("{}: data row {}", path.display(), i + 1)))
        .collect()
}

/// The comparison: printable report and whether the gate passes.
pub struct Verdict {
    pub text: String,
    pub pass: bool,
}

fn pct(base: f64, now: f64) -> String {
    if base == now {
        "0.0%".into()
    } else if base == 0.0 {
        "new".into()
    } else {
        format!("{:+.1}%", 100.0 * (now - base) / base)
    }
}

pub fn compare(gates: &GateFile, base: &[WorkRow], now: &[WorkRow]) -> Verdict {
    let w = &gates.work;
    let key = |r: &WorkRow| (r.config.clone(), r.instance.clone());
    let b: BTreeMap<_, _> = base.iter().map(|r| (key(r), r)).collect();
    let n: BTreeMap<_, _> = now.iter().map(|r| (key(r), r)).collect();
    let mut failures: Vec<String> = vec![];
    let mut text = format!(
        "{:<24} {:>5} {:>22} {:>24} {:>24}  {}\n",
        "config",
        "inst",
        "nodes base->now",
        "relaxations base->now",
        "iterations base->now",
        "succeeded"
    );
    let configs: Vec<&str> = gates.configs.iter().map(|c| c.name.as_str()).collect();
    for cfg in &configs {
        let pairs: Vec<(&WorkRow, &WorkRow)> = n
            .iter()
            .filter(|((c, _), _)| c == cfg)
            .filter_map(|(k, nr)| b.get(k).map(|br| (*br, *nr)))
            .collect();
        let missing = b
            .keys()
            .filter(|(c, _)| c == cfg)
            .filter(|k| !n.contains_key(*k))
            .count();
        let added = n
            .keys()
            .filter(|(c, _)| c == cfg)
            .filter(|k| !b.contains_key(*k))
            .count();
        if missing + added > 0 {
            failures.push(format!(
                "{cfg}: {added} instance(s) without baseline, {missing} baseline instance(s) not replayed (instance set or config changed: `gate work --update`)"
            ));
        }
        let mut cells = vec![];
        let mut grown = false;
        for c in COUNTERS {
            let tb: u64 = pairs.iter().map(|(x, _)| x.counter(c)).sum();
            let tn: u64 = pairs.iter().map(|(_, y)| y.counter(c)).sum();
            if (tn as f64) > (tb as f64) * (1.0 + w.max_total_growth) {
                grown = true;
                failures.push(format!(
                    "{cfg}: total {c} {tb} -> {tn} ({}), over the +{:.0}% threshold",
                    pct(tb as f64, tn as f64),
                    100.0 * w.max_total_growth
                ));
            }
            cells.push(format!("{tb}->{tn} ({})", pct(tb as f64, tn as f64)));
        }
        let mut broke = vec![];
        for (x, y) in &pairs {
            if x.success() && !y.success() {
                broke.push(format!(
                    "{}: status {} -> {}",
                    x.instance, x.status, y.status
                ));
            }
            match (x.objective, y.objective) {
                (Some(ob), Some(on)) if (on - ob) / ob.abs().max(1.0) > w.objective_rel_tol => {
                    broke.push(format!(
                        "{}: objective {ob:.9} -> {on:.9} (worse by {:.3e} relative, tolerance {:.0e})",
                        x.instance,
                        (on - ob) / ob.abs().max(1.0),
                        w.objective_rel_tol
                    ))
                }
                (Some(ob), None) => broke.push(format!("{}: objective {ob:.9} -> none", x.instance)),
                _ => {}
            }
        }
        let ok = pairs.iter().filter(|(_, y)| y.success()).count();
        text += &format!(
            "{:<24} {:>5} {:>22} {:>24} {:>24}  {ok}/{}\n",
            cfg,
            pairs.len(),
            cells[0],
            cells[1],
            cells[2],
            pairs.len()
        );
        failures.extend(broke.iter().map(|m| format!("{cfg}: {m}")));
        if grown {
            text += &per_instance_diff(cfg, &pairs);
        }
    }
    let pass = failures.is_empty();
    if !pass {
        text += &format!("\nFAIL: {} problem(s)\n", failures.len());
        const LISTED: usize = 40;
        for f in failures.iter().take(LISTED) {
            text += &format!("  {f}\n");
        }
        if failures.len() > LISTED {
            text += &format!("  ... and {} more\n", failures.len() - LISTED);
        }
        text += "If the change is intended, update the baseline: cargo run --release -- gate work --update\n";
    } else {
        text += &format!(
            "\nPASS: totals within +{:.0}%, objectives within {:.0e} relative, no status lost\n",
            100.0 * w.max_total_growth,
            w.objective_rel_tol
        );
    }
    Verdict { text, pass }
}

/// Per counter, the instances whose count changed most (for a configuration
/// over threshold): instance, config, counter, baseline, now, change.
fn per_instance_diff(cfg: &str, pairs: &[(&WorkRow, &WorkRow)]) -> String {
    const SHOWN: usize = 8;
    let mut s = format!(
        "    {:<28} {:<24} {:<12} {:>10} {:>10} {:>9}\n",
        "instance", "config", "counter", "baseline", "now", "change"
    );
    for c in COUNTERS {
        let mut changed: Vec<(&WorkRow, &WorkRow)> = pairs
            .iter()
            .filter(|(x, y)| x.counter(c) != y.counter(c))
            .copied()
            .collect();
        changed.sort_by(|a, b| {
            let d = |(x, y): &(&WorkRow, &WorkRow)| y.counter(c) as i64 - x.counter(c) as i64;
            d(b).cmp(&d(a)).then(a.0.instance.cmp(&b.0.instance))
        });
        for (x, y) in changed.iter().take(SHOWN) {
            let (a, b) = (x.counter(c), y.counter(c));
            s += &format!(
                "    {:<28} {:<24} {:<12} {:>10} {:>10} {:>9}\n",
                x.instance,
                cfg,
                c,
                a,
                b,
                pct(a as f64, b as f64)
            );
        }
        if changed.len() > SHOWN {
            s += &format!(
                "    ... {} more instances with changed {c}\n",
                changed.len() - SHOWN
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gates() -> GateFile {
        toml::from_str(
            r#"
            [work]
            instances = "i"
            baseline = "b.csv"
            max_total_growth = 0.10
            objective_rel_tol = 1e-6
            time_limit_s = 1e9
            [instructions]
            baseline = "x.csv"
            max_growth = 0.05
            instances = []
            [[config]]
            name = "m"
            strategy = "miqp"
            vehicle = "three-speed"
            "#,
        )
        .unwrap()
    }
    fn row(inst: &str, nodes: u64, status: &str, obj: Option<f64>) -> WorkRow {
        WorkRow {
            instance: inst.into(),
            config: "m".into(),
            status: status.into(),
            nodes,
            relaxations: nodes + 1,
            iterations: 10 * nodes,
            objective: obj,
        }
    }

    #[test]
    fn passes_within_thresholds_and_fails_beyond_each() {
        let g = gates();
        let base = vec![
            row("a", 10, "optimal", Some(5.0)),
            row("b", 10, "optimal", Some(-3.0)),
        ];
        // +10 % total nodes (20 -> 22) and a better objective pass.
        let ok = vec![
            row("a", 12, "optimal", Some(4.0)),
            row("b", 10, "optimal", Some(-3.0)),
        ];
        assert!(compare(&g, &base, &ok).pass);
        // +15 %: fails and shows the instance that grew.
        let grown = vec![
            row("a", 13, "optimal", Some(5.0)),
            row("b", 10, "optimal", Some(-3.0)),
        ];
        let v = compare(&g, &base, &grown);
        assert!(!v.pass);
        assert!(v.text.contains("total nodes 20 -> 23"), "{}", v.text);
        assert!(
            v.text.contains("a ") && v.text.contains("+30.0%"),
            "{}",
            v.text
        );
        // A worse objective beyond 1e-6 relative fails.
        let worse = vec![
            row("a", 10, "optimal", Some(5.0 + 1e-4)),
            row("b", 10, "optimal", Some(-3.0)),
        ];
        assert!(!compare(&g, &base, &worse).pass);
        // Success -> failure fails; a missing instance fails.
        let lost = vec![
            row("a", 10, "numerical-failure", Some(5.0)),
            row("b", 10, "optimal", Some(-3.0)),
        ];
        assert!(compare(&g, &base, &lost)
            .text
            .contains("status optimal -> numerical-failure"));
        assert!(!compare(&g, &base, &base[..1]).pass);
    }

    #[test]
    fn csv_round_trips() {
        let p = std::env::temp_dir().join(format!("ecoshift-work-{}.csv", std::process::id()));
        let rows = vec![
            row("a", 3, "time-limit", None),
            row("b", 1, "optimal", Some(-0.1)),
        ];
        write_csv(&p, &rows).unwrap();
        assert_eq!(read_csv(&p).unwrap(), rows);
        std::fs::remove_file(&p).unwrap();
    }
}
