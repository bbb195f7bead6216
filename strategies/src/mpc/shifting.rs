//! Shift-aware MPC (issue 15 §3): a cost per gear change and a minimum dwell
//! time between changes, for the MIQP (`miqp`) and its gear enumeration (`enum`).
//! The paper has neither; both default to 0, which adds nothing to the problem.
//!
//! Per transition k = 0..N−1 (from step k−1 to step k, with step −1 the gear the
//! plant is in or is shifting into, see [`ShiftMemory`]) a shift indicator
//! s_k ∈ [0, 1] with s_k ≥ g_{k,i} − g_{k−1,i} for every gear i. Because exactly
//! one gear is engaged per step, a change makes one of these differences 1, so at
//! integer gears s_k ≥ 1 exactly when the gear changes, and the cost (or the dwell
//! rows) push s_k down onto that indicator. The penalty enters the objective as
//! `w1 · penalty_j · s_k`: the objective prices battery energy at w1 per J, so a
//! penalty in J is commensurate with it. The dwell of D steps (D = ⌈min_dwell_s /
//! dt⌉) is "at most one change in any D consecutive transitions":
//! Σ_{j=k}^{k+D−1} s_j ≤ 1; a change already made t_c seconds before the cycle
//! fixes s_k = 0 while k·dt + t_c < D·dt.

use super::builder::{build, MpcProblem};
use super::settings::MpcOn;
use crate::error::Error;
use crate::milp::VarKind;
use ecoshift_models::strategy::PlanInput;
use serde::{Deserialize, Serialize};

/// The two shift settings of the MPC (inside `MpcSettings::gear_change`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShiftSettings {
    /// Cost of one gear change [J], priced like battery energy; 0 = free (paper).
    /// Tens of kJ already dominate any gear choice over a 10 s horizon; far larger
    /// values hurt the relaxations' conditioning (at 1e6 J, 1000 cost units against
    /// an objective near 100, Clarabel failed 6 relaxations on a recorded cycle).
    pub penalty_j: f64,
    /// Least time between two gear changes [s], rounded up to whole MPC steps;
    /// 0 = none (paper). At most one step (one dt) is no restriction at all.
    pub min_dwell_s: f64,
}

impl ShiftSettings {
    /// Whether the problem needs shift indicators at all (the default does not).
    pub fn active(&self) -> bool {
        self.penalty_j > 0.0 || self.min_dwell_s > 0.0
    }
    /// The dwell in MPC steps of `dt_s` (0 or 1 = no restriction).
    pub fn dwell_steps(&self, dt_s: f64) -> usize {
        (self.min_dwell_s / dt_s - 1e-9).ceil().max(0.0) as usize
    }
    /// Check both values; the error names the field.
    pub fn validate(&self) -> Result<(), crate::error::Error> {
        use crate::settings::non_negative;
        non_negative("gear_change.penalty_j", self.penalty_j)?;
        non_negative("gear_change.min_dwell_s", self.min_dwell_s)
    }
}

/// Where the cycle starts from, as far as shifting goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShiftContext {
    /// The gear of step −1 (0-based).
    pub from_gear: usize,
    /// Seconds since the last gear change the controller knows of (None: none).
    pub since_change_s: Option<f64>,
}

/// The builder's problem plus the shift rows of `s.gear_change` from `ctx`: what
/// `miqp` and `enum` solve (identical to [`build`] with the default settings).
pub fn build_shift_aware(
    input: &PlanInput<'_>,
    s: MpcOn<'_>,
    ctx: ShiftContext,
) -> Result<MpcProblem, Error> {
    let mut mp = build(input, s)?;
    add_shift_rows(&mut mp, &s.gear_change, s.w1, s.grid().dt_s(), ctx);
    Ok(mp)
}

/// Adds the indicators, their cost and the dwell rows to a built problem
/// (nothing when `s` is inactive). Returns the indicator variables s_0..s_{N−1}.
pub fn add_shift_rows(
    mp: &mut MpcProblem,
    s: &ShiftSettings,
    w1: f64,
    dt_s: f64,
    ctx: ShiftContext,
) -> Vec<usize> {
    if !s.active() || mp.layout.n_gears < 2 {
        return vec![];
    }
    let (p, l) = (&mut mp.problem, &mp.layout);
    let d = s.dwell_steps(dt_s);
    // Transitions k with k·dt + since < D·dt come too soon after the last change.
    let blocked = match ctx.since_change_s {
        Some(t) if d > 1 => (d as f64 - t / dt_s - 1e-9).ceil().max(0.0) as usize,
        _ => 0,
    };
    let from = ctx.from_gear.min(l.n_gears - 1);
    let mut ind = Vec::with_capacity(l.n);
    for k in 0..l.n {
        let ub = if k < blocked { 0.0 } else { 1.0 };
        let sk = p.add_var(format!("shift_{k}"), 0.0, ub, VarKind::Continuous);
        for i in 0..l.n_gears {
            // s_k − g_{k,i} + g_{k−1,i} ≥ 0, with g_{−1,i} = [i == from] moved right.
            let mut row = vec![(sk, 1.0), (l.g[k][i], -1.0)];
            let mut lo = 0.0;
            if k == 0 {
                lo = if i == from { -1.0 } else { 0.0 };
            } else {
                row.push((l.g[k - 1][i], 1.0));
            }
            p.add_row(format!("shift_{k}_{i}"), row, lo, f64::INFINITY);
        }
        p.c[sk] += w1 * s.penalty_j;
        ind.push(sk);
    }
    if d > 1 {
        for k in 0..l.n.saturating_sub(1) {
            let end = (k + d).min(l.n);
            let row: Vec<(usize, f64)> = ind[k..end].iter().map(|&v| (v, 1.0)).collect();
            p.add_row(format!("dwell_{k}"), row, f64::NEG_INFINITY, 1.0);
            if end == l.n {
                break;
            }
        }
    }
    ind
}

/// Whether a gear schedule keeps the dwell from `ctx` (schedules that do not
/// are infeasible under [`add_shift_rows`]; `enum` skips them unsolved).
pub fn schedule_keeps_dwell(
    sched: &[usize],
    s: &ShiftSettings,
    dt_s: f64,
    ctx: ShiftContext,
) -> bool {
    let d = s.dwell_steps(dt_s) as f64;
    let mut last = ctx.since_change_s.map(|t| -t / dt_s);
    let mut g = ctx.from_gear;
    for (k, &gk) in sched.iter().enumerate() {
        if gk != g {
            if last.is_some_and(|l| k as f64 - l < d - 1e-9) {
                return false;
            }
            last = Some(k as f64);
            g = gk;
        }
    }
    true
}

/// Number of gear changes in a schedule starting from `from`.
pub fn count_shifts(from: usize, sched: &[usize]) -> usize {
    let mut g = from;
    sched
        .iter()
        .filter(|&&x| {
            let c = x != g;
            g = x;
            c
        })
        .count()
}

pub use super::shift_memory::ShiftMemory;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dwell_of_a_schedule_counts_from_the_last_change() {
        let s = ShiftSettings {
            penalty_j: 0.0,
            min_dwell_s: 1.0, // 5 steps of 0.2 s
        };
        let ctx = |since| ShiftContext {
            from_gear: 1,
            since_change_s: since,
        };
        let late = [1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 0];
        let early = [1, 1, 2, 2, 2, 2, 2, 2, 2, 1];
        assert!(schedule_keeps_dwell(&late, &s, 0.2, ctx(None)));
        assert!(schedule_keeps_dwell(&late, &s, 0.2, ctx(Some(0.0))));
        // Changes at steps 5 and 10: 5 apart, kept; 2 and 9: 7 apart, kept.
        assert!(schedule_keeps_dwell(&early, &s, 0.2, ctx(None)));
        // A change 0.4 s ago forbids one at step 2 (0.8 s < 1 s), allows step 3.
        assert!(!schedule_keeps_dwell(&early, &s, 0.2, ctx(Some(0.4))));
        assert!(schedule_keeps_dwell(&early, &s, 0.2, ctx(Some(0.6))));
        assert!(!schedule_keeps_dwell(&[2, 1], &s, 0.2, ctx(None)));
        assert_eq!(count_shifts(1, &early), 2);
        assert_eq!(count_shifts(0, &late), 3);
        assert_eq!(s.dwell_steps(0.2), 5);
        assert_eq!(ShiftSettings::default().dwell_steps(0.2), 0);
        assert!(!ShiftSettings::default().active());
    }
}
