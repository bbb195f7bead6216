//! SQP vs IPOPT on one recorded control cycle (feature `ipopt`): both solve the
//! same fixed-ratio NLP from the same start, for the agreement check
//! (`examples/nmpc_ipopt_compare.rs`, CI gate `.ci/checks/ipopt.sh`) and its test.
//!
//! Same NLP: the regeneration-cutoff set is fixed at the start point for both
//! (`cutoff_freeze_iter = 0`; IPOPT cannot follow an iterate-dependent set), and
//! the start is the NLP's cold guess (a recorded cycle has no previous plan).
//! IPOPT gets a generous time limit (60 s) so the comparison is about optima,
//! not budgets; solve times are measured around each solver call alone.

use super::ipopt::{self, IpoptResult};
use super::sqp::{self, SqpResult};
use super::{fixed_nlp, NmpcSettings};
use crate::mpc::build;
use ecoshift_models::recorded::RecordedCycle;
use ecoshift_models::Vehicle;
use std::time::Instant;

pub struct Comparison {
    pub sqp: SqpResult,
    pub ipopt: IpoptResult,
    pub sqp_s: f64,
    pub ipopt_s: f64,
    /// Steps under the regeneration cutoff (the fixed set both solved with).
    pub cutoff_steps: usize,
    /// Both ended with the same cutoff set (they must: it is fixed at the start).
    pub same_cutoff: bool,
}

impl Comparison {
    /// |f_sqp − f_ipopt| / max(1, |f_sqp|, |f_ipopt|) (NaN unless both are finite).
    pub fn rel_diff(&self) -> f64 {
        let (a, b) = (self.sqp.objective, self.ipopt.objective);
        (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
    }
    pub fn both_converged(&self) -> bool {
        self.same_cutoff
            && self.sqp.status == sqp::SqpStatus::Converged
            && self.ipopt.status == ipopt::IpoptStatus::Converged
    }
}

/// The comparison settings: defaults with the cutoff set frozen at the start.
pub fn settings(gear: usize) -> NmpcSettings {
    NmpcSettings {
        gear,
        cutoff_freeze_iter: 0,
        ..Default::default()
    }
}

/// Solve `rec` with `veh` in fixed gear `gear` (clamped) by both solvers.
/// `Err` only for a cycle the MPC builder rejects (bad input).
pub fn compare(
    rec: &RecordedCycle,
    veh: &Vehicle,
    gear: usize,
) -> Result<Comparison, crate::error::Error> {
    use crate::settings::StrategySettings;
    let s = settings(gear).on_paper_loop()?;
    let input = rec.plan_input(veh);
    let mp = build(&input, s.part(|s| &s.mpc))
        .map_err(|e| crate::error::Error::BadInput(format!("cycle {}: {e}", rec.id)))?;
    let r = veh.ratio(gear.min(veh.n_gears() - 1));
    let (nlp, x0, _) = fixed_nlp(&mp, &input, s.as_ref(), &vec![r; s.grid().steps()], None);
    let (mut a, mut b) = (nlp.clone(), nlp);
    let t = Instant::now();
    let sqp = sqp::solve(&mut a, &x0, &s.sqp);
    let sqp_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let ipopt = ipopt::solve(&mut b, &x0, &s.ipopt, 60.0);
    let ipopt_s = t.elapsed().as_secs_f64();
    Ok(Comparison {
        sqp,
        ipopt,
        sqp_s,
        ipopt_s,
        cutoff_steps: b.cutoff_active.iter().filter(|&&c| c).count(),
        same_cutoff: a.cutoff_active == b.cutoff_active,
    })
}
