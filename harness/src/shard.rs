//! Sharding an experiment's runs over independent processes (Slurm array tasks).
//!
//! `--shard K/N` is **1-based**: K = 1..=N, so `--array=1-N` maps
//! `SLURM_ARRAY_TASK_ID` to K unchanged. The partition is a pure function of the
//! experiment's run keys and their estimated costs (which depend only on the
//! scenario named in the key and the strategy): runs are sorted by estimated cost
//! (descending), ties by a SHA-256 hash of the key, then assigned greedily to the
//! least-loaded shard (longest processing time first, ties to the lowest shard).
//! It does not depend on the order runs were discovered in, on the machine or on
//! the thread count, so every array task computes the same partition alone.
//!
//! Each shard writes `shards/<K>-of-<N>.json` ([`ShardRecord`]): its keys, host,
//! job and, once finished, its counts; the gather names unfinished shards from them.
//!
//! Greedy LPT guarantees max shard load <= mean load + the largest single run
//! (and <= 4/3 of the optimum); the tests check that bound.

use crate::registry::StrategyKind;
use crate::results::{ResultsDir, RunSpec};
use anyhow::{bail, Result};
use ecoshift_models::scenario::manifest;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;
use std::str::FromStr;

/// Shard `index` of `count`, 1-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        let Some((k, n)) = s.split_once('/') else {
            bail!("--shard `{s}`: expected K/N, e.g. 1/4 (K is 1-based: 1..=N)");
        };
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--shard `{s}`: N = `{n}` is not a positive integer"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--shard `{s}`: K = `{k}` is not a positive integer"))?;
        if n == 0 {
            bail!("--shard `{s}`: N must be at least 1");
        }
        if k == 0 || k > n {
            bail!("--shard `{s}`: K must be in 1..={n} (shards are 1-based, as SLURM_ARRAY_TASK_ID with --array=1-{n})");
        }
        Ok(Shard { index: k, count: n })
    }
}

/// Parser for clap (`value_parser = parse_shard`).
pub fn parse_shard(s: &str) -> std::result::Result<Shard, String> {
    s.parse().map_err(|e: anyhow::Error| e.to_string())
}

/// Estimated CPU seconds per simulated second for a strategy named `kind`
/// ([`StrategyKind::cost_per_simulated_s`]); an unknown name is charged the 1 s
/// budget (a safe overestimate).
pub fn strategy_weight(kind: &str) -> f64 {
    StrategyKind::from_name(kind).map_or(1.0, StrategyKind::cost_per_simulated_s)
}

/// A run's estimated cost [s]: scenario duration x strategy weight.
pub fn estimate_cost(kind: &str, duration_s: f64) -> f64 {
    let d = if duration_s.is_finite() && duration_s > 0.0 {
        duration_s
    } else {
        // Unloadable scenario: the run will fail fast, charge a nominal second.
        1.0
    };
    d * strategy_weight(kind)
}

fn key_hash(key: &str) -> u64 {
    let d = Sha256::digest(key.as_bytes());
    u64::from_be_bytes(d[..8].try_into().expect("8 bytes"))
}

/// Assigns each `(key, cost)` to a shard: the returned vector holds the 1-based
/// shard of each input item, in input order. Pure in the multiset of items.
pub fn partition(items: &[(String, f64)], count: usize) -> Vec<usize> {
    let count = count.max(1);
    let mut order: Vec<usize> = (0..items.len()).collect();
    let hashes: Vec<u64> = items.iter().map(|(k, _)| key_hash(k)).collect();
    order.sort_by(|&a, &b| {
        items[b]
            .1
            .total_cmp(&items[a].1)
            .then(hashes[a].cmp(&hashes[b]))
            .then(items[a].0.cmp(&items[b].0))
    });
    let mut load = vec![0.0f64; count];
    let mut out = vec![0usize; items.len()];
    for i in order {
        let mut best = 0;
        for s in 1..count {
            if load[s] < load[best] {
                best = s;
            }
        }
        load[best] += items[i].1.max(0.0);
        out[i] = best + 1;
    }
    out
}

/// Estimated load of each shard (index 0 = shard 1).
pub fn loads(items: &[(String, f64)], assignment: &[usize], count: usize) -> Vec<f64> {
    let mut load = vec![0.0; count.max(1)];
    for ((_, c), &s) in items.iter().zip(assignment) {
        load[s - 1] += c;
    }
    load
}

/// Estimated cost of each run (scenario duration x strategy weight, see
/// [`strategy_weight`]). Scenarios are loaded once per path.
pub fn estimated_costs(specs: &[RunSpec]) -> Vec<f64> {
    let mut durations: BTreeMap<&Path, f64> = BTreeMap::new();
    specs
        .iter()
        .map(|s| {
            let d = *durations
                .entry(s.scenario_path.as_path())
                .or_insert_with(|| {
                    manifest::load_scenario(&s.scenario_path)
                        .map(|sc| sc.duration_s())
                        .unwrap_or(f64::NAN)
                });
            estimate_cost(s.strategy.kind.name(), d)
        })
        .collect()
}

/// The 1-based shard of each run (aligned with `specs`) for `count` shards.
pub fn shard_of_specs(specs: &[RunSpec], keys: &[String], count: usize) -> Vec<usize> {
    let items: Vec<(String, f64)> = keys.iter().cloned().zip(estimated_costs(specs)).collect();
    partition(&items, count)
}

/// `results/<exp>/shards/<K>-of-<N>.json`: which keys a shard owns, where it ran,
/// and (once finished) its counts. Read by the gather to name incomplete shards.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShardRecord {
    pub shard: String,
    pub keys: Vec<String>,
    pub host: String,
    pub slurm_job: String,
    pub finished: bool,
    pub ran: usize,
    pub resumed: usize,
    pub failed: usize,
    pub wall_s: f64,
    pub provenance: crate::provenance::Provenance,
}

/// What a finished shard did (its part of the bench's summary).
#[derive(Debug, Clone, Copy)]
pub struct ShardDone {
    pub ran: usize,
    pub resumed: usize,
    pub failed: usize,
    pub wall_s: f64,
}

/// Writes the shard's record: at its start (`done` = None) and when it finishes.
pub fn write_shard_record(
    results: &ResultsDir,
    shard: Shard,
    keys: &[String],
    provenance: &crate::provenance::Provenance,
    done: Option<ShardDone>,
) -> Result<()> {
    let job = match (
        std::env::var("SLURM_ARRAY_JOB_ID"),
        std::env::var("SLURM_ARRAY_TASK_ID"),
    ) {
        (Ok(j), Ok(t)) => format!("{j}_{t}"),
        _ => std::env::var("SLURM_JOB_ID").unwrap_or_default(),
    };
    let rec = ShardRecord {
        shard: shard.to_string(),
        keys: keys.to_vec(),
        host: crate::table::hostname(),
        slurm_job: job,
        finished: done.is_some(),
        ran: done.map_or(0, |d| d.ran),
        resumed: done.map_or(0, |d| d.resumed),
        failed: done.map_or(0, |d| d.failed),
        wall_s: done.map_or(0.0, |d| d.wall_s),
        provenance: provenance.clone(),
    };
    let file = results
        .shards()
        .join(format!("{}-of-{}.json", shard.index, shard.count));
    crate::table::write_json(&file, &rec)
}

/// Shard records found under `results/<exp>/shards/`.
pub fn read_shard_records(results: &ResultsDir) -> Vec<ShardRecord> {
    let mut out: Vec<ShardRecord> = std::fs::read_dir(results.shards())
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
        .filter_map(|e| std::fs::read_to_string(e.path()).ok())
        .filter_map(|t| serde_json::from_str(&t).ok())
        .collect();
    out.sort_by(|a, b| a.shard.cmp(&b.shard));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A matrix shaped like `experiments/paper.toml`: many cheap runs, a few
    /// budget-bound ones, durations from 130 s to 1370 s.
    fn items() -> Vec<(String, f64)> {
        let mut v = Vec::new();
        let scen = [
            ("paper-sumo+run-01", 134.0),
            ("paper-sumo+run-02", 135.0),
            ("paper-sumo+run-03", 140.0),
            ("paper-sumo+run-04", 131.0),
            ("th55-like+run-01", 400.0),
            ("th55-like+run-02", 410.0),
            ("cycles+udds", 1370.0),
            ("cycles+hwfet", 765.0),
        ];
        let strat = ["follower", "dp", "nmpc", "relaxed-nmpc", "miqp"];
        for (s, d) in scen {
            for k in strat {
                for veh in ["single-speed", "three-speed", "three-speed@eta=0.93"] {
                    for seed in 0..2 {
                        v.push((
                            format!("{s}__{k}-default__{veh}__ukf-pw__s{seed}__0123456789"),
                            estimate_cost(k, d),
                        ));
                    }
                }
            }
        }
        v
    }

    #[test]
    fn partition_covers_every_run_exactly_once_for_1_to_16_shards() {
        let items = items();
        for n in 1..=16 {
            let a = partition(&items, n);
            assert_eq!(a.len(), items.len());
            assert!(a.iter().all(|&s| (1..=n).contains(&s)), "n = {n}");
            // Each key is in exactly one shard: the shards' key sets are disjoint
            // and their union is the whole set.
            let mut seen = BTreeMap::new();
            for s in 1..=n {
                for (i, _) in a.iter().enumerate().filter(|(_, &x)| x == s) {
                    assert!(seen.insert(items[i].0.clone(), s).is_none());
                }
            }
            assert_eq!(seen.len(), items.len(), "n = {n}");
            if items.len() >= n {
                assert!((1..=n).all(|s| a.contains(&s)), "n = {n}: an empty shard");
            }
        }
    }

    #[test]
    fn partition_is_stable_under_reordering() {
        let items = items();
        let by_key = |it: &[(String, f64)], n| -> BTreeMap<String, usize> {
            it.iter()
                .map(|(k, _)| k.clone())
                .zip(partition(it, n))
                .collect()
        };
        for n in [1, 2, 3, 4, 7, 16] {
            let want = by_key(&items, n);
            let mut rev = items.clone();
            rev.reverse();
            assert_eq!(by_key(&rev, n), want, "reversed, n = {n}");
            // A deterministic shuffle (no rand dependency): sort by a different hash.
            let mut shuf = items.clone();
            shuf.sort_by_key(|(k, _)| key_hash(&format!("shuffle{k}")));
            assert_eq!(by_key(&shuf, n), want, "shuffled, n = {n}");
        }
    }

    #[test]
    fn partition_is_balanced_within_the_greedy_bound() {
        let items = items();
        let total: f64 = items.iter().map(|x| x.1).sum();
        let biggest = items.iter().map(|x| x.1).fold(0.0, f64::max);
        for n in 1..=16 {
            let a = partition(&items, n);
            let l = loads(&items, &a, n);
            let max = l.iter().copied().fold(0.0, f64::max);
            let mean = total / n as f64;
            // Graham's bound for list scheduling, and LPT's 4/3 of the lower bound.
            assert!(
                max <= mean + biggest + 1e-9,
                "n = {n}: {max} > {mean} + {biggest}"
            );
            let lower = mean.max(biggest);
            assert!(max <= 4.0 / 3.0 * lower + 1e-9, "n = {n}: {max} vs {lower}");
        }
    }

    #[test]
    fn bad_shard_values_are_clear_errors() {
        assert_eq!(
            "1/4".parse::<Shard>().unwrap(),
            Shard { index: 1, count: 4 }
        );
        assert_eq!(
            "4/4".parse::<Shard>().unwrap(),
            Shard { index: 4, count: 4 }
        );
        for (bad, says) in [
            ("0/4", "1-based"),
            ("5/4", "1..=4"),
            ("1/0", "at least 1"),
            ("x/4", "not a positive integer"),
            ("1/-2", "not a positive integer"),
            ("3", "expected K/N"),
            ("", "expected K/N"),
        ] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains(says), "`{bad}`: {e}");
        }
    }
}
