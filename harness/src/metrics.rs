//! Per-run metrics computed from the plant's steps and the solver's cycles.
//!
//! Energy is battery terminal energy (sum of the plant's per-step energy); safety
//! is measured against the *true* lead; solve-time statistics use solve time only.

use crate::sim::{CycleRecord, RunTrace};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use ecoshift_models::grid::SpacingLimits;

#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct RunMetrics {
    #[serde(deserialize_with = "nan_if_null")]
    pub energy_wh: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub distance_m: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub wh_per_km: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub delta_soc: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub duration_s: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub min_gap_m: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub min_headway_s: f64,
    /// Time with spacing below d_min + h_min v (true lead) [s].
    #[serde(deserialize_with = "nan_if_null")]
    pub violation_s: f64,
    /// Times the spacing reached zero.
    pub collisions: u32,
    #[serde(deserialize_with = "nan_if_null")]
    pub rms_accel_m_s2: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rms_jerk_m_s3: f64,
    pub gear_shifts: u32,
    #[serde(deserialize_with = "nan_if_null")]
    pub final_gap_m: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub friction_energy_wh: f64,
    pub n_cycles: u32,
    #[serde(deserialize_with = "nan_if_null")]
    pub solve_mean_ms: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub solve_p50_ms: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub solve_p95_ms: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub solve_p99_ms: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub solve_max_ms: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub build_mean_ms: f64,
    pub over_budget: u32,
    pub fallbacks: u32,
    /// Cycles per solve status (`optimal=12;time-limit=1`).
    pub statuses: String,
    pub mccormick_gap_p50_w: Option<f64>,
    pub mccormick_gap_max_w: Option<f64>,
    pub nodes_total: u64,
    pub iterations_total: u64,
    /// Time with spacing to the true lead below d_min [s].
    #[serde(default, deserialize_with = "nan_if_null")]
    pub below_d_min_s: f64,
    /// Time with spacing to the true lead below d_min / 2 [s].
    #[serde(default, deserialize_with = "nan_if_null")]
    pub below_half_d_min_s: f64,
    /// Plant steps whose command the loop's safety filter replaced (0 when off).
    #[serde(default)]
    pub safety_interventions: u32,
    /// Control cycles with at least one safety-filter intervention.
    #[serde(default)]
    pub safety_cycles: u32,
    /// Stop lines the ego's front crossed on red (true signal states).
    #[serde(default)]
    pub red_crossings: u32,
}

/// JSON has no NaN or infinity (serde writes `null`): read `null` back as NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let idx = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[idx]
}

pub use ecoshift_models::strategy::{over_budget, OVER_BUDGET_TOLERANCE_S};

/// The rule in words, for table headers: `> 1 s + 20 ms`.
pub fn over_budget_rule(budget_s: f64) -> String {
    format!(
        "> {} + {}",
        format_duration(budget_s),
        format_duration(OVER_BUDGET_TOLERANCE_S)
    )
}

/// `1 s`, `2.5 s`, `250 ms`, `20 ms`.
pub fn format_duration(s: f64) -> String {
    if s >= 1.0 {
        format!("{} s", fmt_num(s))
    } else {
        format!("{} ms", fmt_num(s * 1e3))
    }
}

/// `1`, `0.25`, `20`: no trailing zeros.
fn fmt_num(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

pub fn compute(trace: &RunTrace, limits: SpacingLimits, budget_s: f64, dt: f64) -> RunMetrics {
    let s = &trace.steps;
    let mut m = RunMetrics::default();
    let last = match s.last() {
        Some(l) => l,
        None => return m,
    };
    m.energy_wh = s.iter().map(|r| r.step.energy_j).sum::<f64>() / 3600.0;
    m.distance_m = last.step.pos_m - trace.start.pos_m;
    m.wh_per_km = if m.distance_m > 1.0 {
        m.energy_wh / (m.distance_m / 1000.0)
    } else {
        f64::NAN
    };
    m.delta_soc = last.step.soc - trace.start.soc;
    m.duration_s = last.step.time_s - trace.start.time_s;
    m.min_gap_m = s.iter().map(|r| r.gap_m).fold(f64::INFINITY, f64::min);
    m.min_headway_s = s
        .iter()
        .filter(|r| r.step.speed_m_s > 1.0)
        .map(|r| r.headway_s)
        .fold(f64::INFINITY, f64::min);
    m.violation_s = s
        .iter()
        .filter(|r| r.gap_m < limits.d_min_m + limits.h_min_s * r.step.speed_m_s - 1e-6)
        .count() as f64
        * dt;
    let below = |d: f64| s.iter().filter(|r| r.gap_m < d - 1e-6).count() as f64 * dt;
    m.below_d_min_s = below(limits.d_min_m);
    m.below_half_d_min_s = below(0.5 * limits.d_min_m);
    m.safety_interventions = s.iter().filter(|r| r.safety_override).count() as u32;
    m.red_crossings = s.iter().filter(|r| r.ran_red).count() as u32;
    let mut in_collision = false;
    for r in s {
        if r.gap_m <= 0.0 && !in_collision {
            m.collisions += 1;
        }
        in_collision = r.gap_m <= 0.0;
    }
    let n = s.len() as f64;
    m.rms_accel_m_s2 = (s.iter().map(|r| r.step.accel_m_s2.powi(2)).sum::<f64>() / n).sqrt();
    m.rms_jerk_m_s3 = (s.iter().map(|r| r.step.jerk_m_s3.powi(2)).sum::<f64>() / n).sqrt();
    m.gear_shifts = s
        .windows(2)
        .filter(|w| w[0].step.gear != w[1].step.gear)
        .count() as u32
        + u32::from(s[0].step.gear != trace.start.gear);
    m.final_gap_m = last.gap_m;
    m.friction_energy_wh = s.iter().map(|r| r.step.friction_power_w * dt).sum::<f64>() / 3600.0;

    let c = &trace.cycles;
    m.n_cycles = c.len() as u32;
    let mut solve: Vec<f64> = c.iter().map(|r| r.solve_s * 1e3).collect();
    solve.sort_by(f64::total_cmp);
    if !solve.is_empty() {
        m.solve_mean_ms = solve.iter().sum::<f64>() / solve.len() as f64;
        m.solve_p50_ms = percentile(&solve, 0.5);
        m.solve_p95_ms = percentile(&solve, 0.95);
        m.solve_p99_ms = percentile(&solve, 0.99);
        m.solve_max_ms = *solve.last().unwrap_or(&f64::NAN);
        m.build_mean_ms = c.iter().map(|r| r.build_s * 1e3).sum::<f64>() / c.len() as f64;
    }
    m.over_budget = c
        .iter()
        .filter(|r| over_budget(r.build_s + r.solve_s, budget_s))
        .count() as u32;
    m.fallbacks = c
        .iter()
        .filter(|r| r.harness_fallback || !r.status.is_success())
        .count() as u32;
    let mut counts: BTreeMap<&str, u32> = BTreeMap::new();
    for r in c {
        *counts.entry(r.status.as_str()).or_default() += 1;
    }
    m.statuses = counts
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";");
    let mut mg: Vec<f64> = c.iter().filter_map(|r| r.mccormick_gap_max_w).collect();
    mg.sort_by(f64::total_cmp);
    if !mg.is_empty() {
        m.mccormick_gap_p50_w = Some(percentile(&mg, 0.5));
        m.mccormick_gap_max_w = mg.last().copied();
    }
    m.safety_cycles = c.iter().filter(|r| r.safety_interventions > 0).count() as u32;
    m.nodes_total = c.iter().map(|r| r.nodes).sum();
    m.iterations_total = c.iter().map(|r| r.iterations).sum();
    m
}

/// Certified relative gaps, (objective − bound) / max(|objective|, 1), over the
/// cycles that report a finite one (branch-and-bound strategies): p50, p90,
/// max and how many are at most 1 %. Computed from the cycle table, so the run
/// row's schema (and the digests of results benched before) stay as they are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapStats {
    pub p50: f64,
    pub p90: f64,
    pub max: f64,
    pub within_1pct: usize,
    pub cycles: usize,
}

impl GapStats {
    /// `None` when no cycle reported a finite gap.
    pub fn of(gaps: impl IntoIterator<Item = f64>) -> Option<GapStats> {
        let mut g: Vec<f64> = gaps.into_iter().filter(|g| g.is_finite()).collect();
        g.sort_by(f64::total_cmp);
        let max = *g.last()?;
        Some(GapStats {
            p50: percentile(&g, 0.5),
            p90: percentile(&g, 0.9),
            max,
            within_1pct: g.iter().filter(|&&x| x <= 0.01).count(),
            cycles: g.len(),
        })
    }

    pub fn of_cycles(c: &[CycleRecord]) -> Option<GapStats> {
        Self::of(c.iter().filter_map(|r| r.mip_gap))
    }
}

impl std::fmt::Display for GapStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "gap p50 {:.2} %, p90 {:.2} %, max {:.2} % ({} of {} cycles <= 1 %)",
            100.0 * self.p50,
            100.0 * self.p90,
            100.0 * self.max,
            self.within_1pct,
            self.cycles
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_stopped_at_its_time_limit_is_not_over_budget() {
        // miqp on a 1 s budget: stopped at the limit, 7 ms late (issue 27).
        assert!(!over_budget(1.007, 1.0));
        assert!(!over_budget(1.0 + OVER_BUDGET_TOLERANCE_S, 1.0));
        assert!(over_budget(1.0 + OVER_BUDGET_TOLERANCE_S + 1e-3, 1.0));
        assert!(over_budget(0.5, 0.25));
        assert_eq!(over_budget_rule(1.0), "> 1 s + 20 ms");
        assert_eq!(over_budget_rule(0.25), "> 250 ms + 20 ms");
        assert_eq!(over_budget_rule(2.5), "> 2.5 s + 20 ms");
    }

    #[test]
    fn gap_stats_skip_cycles_without_a_finite_gap() {
        let g = GapStats::of([0.002, f64::NAN, 0.5, f64::INFINITY, 0.01]).expect("three gaps");
        assert_eq!((g.p50, g.p90, g.max), (0.01, 0.5, 0.5));
        assert_eq!((g.within_1pct, g.cycles), (2, 3));
        let line = g.to_string();
        assert!(
            line.contains("p50 1.00 %") && line.contains("(2 of 3 cycles <= 1 %)"),
            "{line}"
        );
        assert_eq!(GapStats::of([f64::NAN]), None);
    }
}
