//! Which runs a performance profile compares. Dolan–Moré profiles need every
//! solver on the same problems; here a problem is one closed-loop drive
//! (scenario, vehicle, seed), and only optimizing strategies take part (the
//! follower plans in ~0 ms, so every other ratio to it would be huge; oracle
//! runs are offline bounds).

use super::select::optimizing;
use crate::results::label;
use crate::results::RunRow;
use std::collections::{BTreeMap, BTreeSet};

/// (scenario, vehicle, seed).
pub type Problem = (String, String, u64);

#[derive(Debug)]
pub struct Selection {
    pub strategies: Vec<String>,
    pub problems: Vec<Problem>,
    /// Optimizing strategies left out because they share too few problems.
    pub dropped: Vec<String>,
    /// How many of `problems` each of `dropped` ran.
    pub dropped_ran: Vec<usize>,
    /// Per strategy, (mean solve ms, Wh/km) on each of `problems`; infinite = failed.
    pub values: BTreeMap<String, Vec<(f64, f64)>>,
}

/// At least this many common problems make a profile worth its strategies:
/// fewer and a curve is a handful of steps.
pub const MIN_PROBLEMS: usize = 5;

/// The profiled strategies and their common problems. Strategies ran on
/// different subsets, so they are dropped one at a time, each time the one whose
/// removal leaves the most common problems (ties: the one with fewest runs).
/// Of the sets met on the way (at least two strategies) the one with the most
/// strategies on at least [`MIN_PROBLEMS`] problems is kept (ties: more
/// problems); when none reaches that, the one covering most (strategy, problem)
/// pairs.
pub fn select(rows: &[RunRow]) -> Selection {
    let mut runs: BTreeMap<String, BTreeMap<Problem, (f64, f64)>> = BTreeMap::new();
    for r in rows.iter().filter(|r| optimizing(r)) {
        let v = if r.ok {
            (r.metrics.solve_mean_ms.max(1e-3), r.metrics.wh_per_km)
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        let p = (r.scenario.clone(), r.vehicle.clone(), r.seed);
        runs.entry(label(r)).or_default().insert(p, v);
    }
    let common = |set: &[&String]| -> BTreeSet<Problem> {
        let mut it = set
            .iter()
            .map(|s| runs[*s].keys().cloned().collect::<BTreeSet<_>>());
        let first = it.next().unwrap_or_default();
        it.fold(first, |a, b| &a & &b)
    };
    let mut set: Vec<&String> = runs.keys().collect();
    let mut chain: Vec<(Vec<&String>, BTreeSet<Problem>)> = Vec::new();
    while set.len() >= 2 {
        chain.push((set.clone(), common(&set)));
        let without = |i: usize| {
            let mut s = set.clone();
            s.remove(i);
            s
        };
        let drop = (0..set.len()).max_by_key(|&i| {
            let left = if set.len() > 2 {
                common(&without(i)).len()
            } else {
                0
            };
            (
                left,
                std::cmp::Reverse(runs[set[i]].len()),
                std::cmp::Reverse(i),
            )
        });
        set.remove(drop.unwrap_or(0));
    }
    let enough = chain.iter().filter(|c| c.1.len() >= MIN_PROBLEMS);
    let best = enough.max_by_key(|c| (c.0.len(), c.1.len())).or_else(|| {
        chain
            .iter()
            .max_by_key(|c| (c.0.len() * c.1.len(), c.0.len()))
    });
    let (kept, problems) = best.cloned().unwrap_or_default();
    let problems: Vec<Problem> = problems.into_iter().collect();
    let values = kept
        .iter()
        .map(|s| ((*s).clone(), problems.iter().map(|p| runs[*s][p]).collect()))
        .collect();
    let dropped: Vec<&String> = runs.keys().filter(|s| !kept.contains(s)).collect();
    Selection {
        strategies: kept.iter().map(|s| (*s).clone()).collect(),
        dropped_ran: dropped
            .iter()
            .map(|s| {
                problems
                    .iter()
                    .filter(|p| runs[*s].contains_key(*p))
                    .count()
            })
            .collect(),
        dropped: dropped.into_iter().cloned().collect(),
        problems,
        values,
    }
}

/// Each strategy's performance ratio to the best on every problem.
pub fn ratios(sel: &Selection, pick: fn(&(f64, f64)) -> f64) -> Vec<Vec<f64>> {
    let best: Vec<f64> = (0..sel.problems.len())
        .map(|p| {
            sel.values
                .values()
                .map(|v| pick(&v[p]))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    sel.strategies
        .iter()
        .map(|s| {
            let v = &sel.values[s];
            (0..best.len())
                .map(|p| pick(&v[p]) / best[p])
                .map(|r| if r.is_nan() { f64::INFINITY } else { r })
                .collect()
        })
        .collect()
}

#[cfg(test)]
#[path = "problems_tests.rs"]
mod tests;
