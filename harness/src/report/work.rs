//! The solver-work table: what each strategy's solver did per cycle (B&B nodes,
//! relaxations, QP/SQP iterations, MIP gap) and how far its McCormick envelope
//! let the plan's P_m drift from w_m·T_m (a minimizer books energy the
//! plant never gives back wherever that envelope is loose) — read from the cycles table.

use super::ReportData;
use crate::metrics::percentile;
use crate::results::label;
use crate::results::RunRow;
use crate::table::{f64_col, str_col};
use std::collections::BTreeMap;
use std::fmt::Write;

#[derive(Default)]
struct Acc {
    nodes: Vec<f64>,
    relax: Vec<f64>,
    iters: Vec<f64>,
    gap: Vec<f64>,
    mc_max: Vec<f64>,
    mc_med: Vec<f64>,
}

fn finite(mut v: Vec<f64>) -> Vec<f64> {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    v
}

fn q(v: &[f64], p: f64, digits: usize) -> String {
    if v.is_empty() {
        "-".into()
    } else {
        format!("{:.*}", digits, percentile(v, p))
    }
}

pub fn solver_work(data: &ReportData) -> String {
    let mut md = String::from(
        "## Solver work and McCormick gap\n\nPer control cycle: branch-and-bound nodes and QP relaxations, solver iterations (interior-point, ADMM or SQP iterations, summed over the cycle's QPs), the final relative MIP gap, and the McCormick gap |w_m T_m − P_m| of the applied plan (per-cycle median and max over the horizon, in kW; `-` where the formulation has no McCormick envelope).\n\n| strategy | vehicle | cycles | nodes p50 | nodes p95 | nodes max | relaxations mean | iterations mean | MIP gap p50 | McCormick gap p50 kW | McCormick gap max kW |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let Some(c) = &data.cycles else { return md };
    let cols = (
        str_col(c, "key"),
        f64_col(c, "nodes"),
        f64_col(c, "relaxations"),
        f64_col(c, "iterations"),
        f64_col(c, "mip_gap"),
        f64_col(c, "mccormick_gap_max_w"),
        f64_col(c, "mccormick_gap_median_w"),
    );
    let (Ok(keys), Ok(nodes), Ok(relax), Ok(iters), Ok(gap), Ok(mc_max), Ok(mc_med)) = cols else {
        return md;
    };
    let by_key: BTreeMap<&str, &RunRow> = data.rows.iter().map(|r| (r.key.as_str(), r)).collect();
    let mut g: BTreeMap<(String, String), Acc> = BTreeMap::new();
    for i in 0..keys.len() {
        let Some(r) = by_key.get(keys[i].as_str()) else {
            continue;
        };
        if r.strategy == "follower" || r.strategy == "dp" {
            continue;
        }
        let a = g.entry((label(r), r.vehicle.clone())).or_default();
        a.nodes.push(nodes[i]);
        a.relax.push(relax[i]);
        a.iters.push(iters[i]);
        a.gap.push(gap[i]);
        a.mc_max.push(mc_max[i] / 1e3);
        a.mc_med.push(mc_med[i] / 1e3);
    }
    for ((s, v), a) in g {
        let n = a.nodes.len();
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len().max(1) as f64;
        let (nodes, gap, mc_med, mc_max) = (
            finite(a.nodes),
            finite(a.gap),
            finite(a.mc_med),
            finite(a.mc_max),
        );
        let _ = writeln!(
            md,
            "| {s} | {v} | {n} | {} | {} | {} | {:.1} | {:.1} | {} | {} | {} |",
            q(&nodes, 0.5, 0),
            q(&nodes, 0.95, 0),
            q(&nodes, 1.0, 0),
            mean(&a.relax),
            mean(&a.iters),
            if gap.is_empty() {
                "-".into()
            } else {
                format!("{:.2e}", percentile(&gap, 0.5))
            },
            q(&mc_med, 0.5, 2),
            q(&mc_max, 1.0, 1),
        );
    }
    md.push('\n');
    md
}
