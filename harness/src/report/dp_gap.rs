//! "Gap to dp" (issue 26 item 3): energy above the offline DP optimum, printed
//! as a gap only where dp *is* a lower bound for the runs compared.
//!
//! dp minimises energy on the true lead subject to its own constraints, the
//! spacing bound d_min + h_min v among them. A run that spends more time below
//! that bound than dp does left dp's feasible set, so it can use less energy
//! than dp (the cycles' `dp-mpc`, −3.07 %, spends 32 s below it); and where dp
//! fell back (its solve infeasible, e.g. on the stress suite) its energy is that
//! of a fallback, not an optimum (+390 % there). Neither is a gap.
//!
//! dp's own violation time is what the scenario's start state forces (it keeps
//! the bound afterwards: the violation table's "later" column is 0 for dp), so a
//! run keeps dp's constraints when its violation time is at most dp's on the same
//! run plus [`VIOLATION_TOLERANCE_S`].

use super::compare::change;
use super::ReportData;
use crate::results::RunRow;

/// Violation time a run may spend beyond dp's on the same run and still count as
/// keeping dp's spacing bound [s]: five 0.1 s plant steps, below which the
/// spacing metric's step counting and dp's grid resolution are not told apart.
pub const VIOLATION_TOLERANCE_S: f64 = 0.5;

/// The rule in words, for the energy table's header.
pub fn rule() -> String {
    format!(
        "*Gap to dp*: energy above the offline DP optimum (an oracle solving the whole trip on the true lead) on the same scenarios and vehicle, same sign convention. It is a bound only under dp's constraints, so it is printed only where every run kept them (its time below d_min + h_min v at most dp's own on that run, which the start state forces, plus {VIOLATION_TOLERANCE_S} s) and dp's runs planned every cycle without a fallback; otherwise the cell says *not a bound here* with the violation time beside it, or that dp fell back (no gap)."
    )
}

/// What the energy table can say about a group of runs against dp.
#[derive(Debug, Clone, PartialEq)]
pub enum DpGap {
    /// dp did not run (successfully) on every scenario of the group.
    NoDp,
    /// dp fell back on some of the group's scenarios: its energy is no optimum there.
    DpFellBack { runs: usize, cycles: u64 },
    /// Some run left dp's spacing bound: (the relative difference [%], the group's
    /// violation time, dp's on the same runs [s]).
    NotABound {
        pct: String,
        violation_s: f64,
        dp_violation_s: f64,
    },
    /// A bound: the relative gap, formatted.
    Gap(String),
}

/// The group's comparison with dp on the same scenarios and vehicle.
pub fn gap_to_dp(data: &ReportData, rs: &[&RunRow]) -> DpGap {
    let (mut e, mut e_dp) = (0.0, 0.0);
    let (mut viol, mut dp_viol) = (0.0, 0.0);
    let (mut fell_runs, mut fell_cycles) = (0usize, 0u64);
    let mut kept = true;
    for r in rs {
        // dp in the same loop: with the safety filter as the row had it (the
        // stress suite runs both), its default preset if that ran so, else
        // the dp entry that did.
        let same_loop = |d: &&RunRow| {
            d.ok && d.strategy == "dp"
                && d.scenario == r.scenario
                && d.vehicle == r.vehicle
                && d.safety_filter == r.safety_filter
        };
        let dp = data
            .rows
            .iter()
            .filter(same_loop)
            .find(|d| d.preset == "default")
            .or_else(|| data.rows.iter().find(same_loop));
        let Some(dp) = dp else {
            return DpGap::NoDp;
        };
        if dp.metrics.fallbacks > 0 {
            fell_runs += 1;
            fell_cycles += u64::from(dp.metrics.fallbacks);
        }
        // NaN (a metric JSON could not hold) never counts as kept.
        let ok = r.metrics.violation_s <= dp.metrics.violation_s + VIOLATION_TOLERANCE_S;
        kept &= ok;
        viol += r.metrics.violation_s;
        dp_viol += dp.metrics.violation_s;
        e += r.metrics.energy_wh;
        e_dp += dp.metrics.energy_wh;
    }
    if rs.is_empty() || e_dp <= 0.0 {
        return DpGap::NoDp;
    }
    if fell_runs > 0 {
        return DpGap::DpFellBack {
            runs: fell_runs,
            cycles: fell_cycles,
        };
    }
    let pct = change(e, e_dp);
    if kept {
        DpGap::Gap(pct)
    } else {
        DpGap::NotABound {
            pct,
            violation_s: viol,
            dp_violation_s: dp_viol,
        }
    }
}

impl DpGap {
    pub fn cell(&self) -> String {
        match self {
            DpGap::NoDp => "-".into(),
            DpGap::DpFellBack { runs, cycles } => format!(
                "no gap: dp fell back ({cycles} cycles in {runs} of the runs), not an optimum"
            ),
            DpGap::NotABound {
                pct,
                violation_s,
                dp_violation_s,
            } => format!(
                "not a bound here: {violation_s:.1} s below d_min + h_min v (dp {dp_violation_s:.1} s); {pct} vs dp"
            ),
            DpGap::Gap(p) => p.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::test_rows::{data, row};

    fn dp_and(mut other: RunRow, dp_viol: f64, dp_fallbacks: u32) -> (ReportData, RunRow) {
        let mut dp = row("dp", "s/a", "single-speed", 5.0, 100.0);
        dp.metrics.violation_s = dp_viol;
        dp.metrics.fallbacks = dp_fallbacks;
        other.metrics.energy_wh = 97.0;
        (data(vec![dp, other.clone()]), other)
    }

    #[test]
    fn a_run_that_left_dps_spacing_bound_is_not_a_bound() {
        let mut r = row("dp-mpc", "s/a", "single-speed", 5.0, 97.0);
        r.metrics.violation_s = 32.2;
        let (d, r) = dp_and(r, 0.0, 0);
        let cell = gap_to_dp(&d, &[&r]).cell();
        assert!(cell.starts_with("not a bound here: 32.2 s"), "{cell}");
        assert!(cell.contains("-3.00 % vs dp"), "{cell}");
    }

    #[test]
    fn an_unfiltered_run_is_compared_with_the_unfiltered_dp() {
        // As on the stress suite: dp with the filter fell back, dp without did not.
        let (mut d, _) = dp_and(row("nmpc", "s/a", "single-speed", 5.0, 97.0), 0.0, 128);
        d.rows[0].safety_filter = true;
        let mut free_dp = row("dp", "s/a", "single-speed", 5.0, 100.0);
        free_dp.preset = "unfiltered".into();
        d.rows.push(free_dp);
        let mut r = d.rows[1].clone();
        r.preset = "unfiltered".into();
        assert_eq!(gap_to_dp(&d, &[&r]), DpGap::Gap("-3.00 %".into()));
        let mut filtered = r.clone();
        filtered.safety_filter = true;
        assert!(gap_to_dp(&d, &[&filtered])
            .cell()
            .contains("dp fell back (128 cycles"));
    }

    #[test]
    fn no_gap_where_dp_fell_back() {
        let r = row("nmpc", "s/a", "single-speed", 5.0, 97.0);
        let (d, r) = dp_and(r, 0.0, 128);
        let cell = gap_to_dp(&d, &[&r]).cell();
        assert!(cell.contains("dp fell back (128 cycles"), "{cell}");
        assert!(!cell.contains('%'), "{cell}");
    }

    #[test]
    fn a_gap_where_the_run_kept_dps_constraints() {
        // dp's start state forces 20 s; the run's 20.3 s is within the tolerance.
        let mut r = row("nmpc", "s/a", "single-speed", 5.0, 103.0);
        r.metrics.violation_s = 20.3;
        let (mut d, _) = dp_and(r.clone(), 20.0, 0);
        d.rows[1].metrics.energy_wh = 103.0;
        r.metrics.energy_wh = 103.0;
        assert_eq!(gap_to_dp(&d, &[&r]), DpGap::Gap("+3.00 %".into()));
        // 0.6 s more than dp is not.
        r.metrics.violation_s = 20.6;
        assert!(matches!(gap_to_dp(&d, &[&r]), DpGap::NotABound { .. }));
        // Without dp on the scenario: no comparison.
        let other = row("nmpc", "s/b", "single-speed", 5.0, 103.0);
        assert_eq!(gap_to_dp(&d, &[&other]), DpGap::NoDp);
    }
}
