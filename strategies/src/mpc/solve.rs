//! One control cycle's solve: set up the relaxation backend once, dive from the
//! warm starts (the previous plan's gears shifted to this cycle, then every
//! constant gear), run branch-and-bound, and turn the outcome into a plan.

use super::builder::MpcProblem;
use super::settings::{MpcOn, MpcSettings};
use super::solution::{diagnostics, plan_from, Diagnostics};
use crate::bnb::{self, BnbOutcome, BnbStatus, ClarabelBackend, Restriction};
use crate::qp::QpBackendKind;
use ecoshift_models::strategy::Plan;
use ecoshift_models::Vehicle;

/// The previous cycle's plan, for the warm start.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviousPlan {
    pub t0_s: f64,
    pub dt_s: f64,
    pub gear: Vec<usize>,
}

impl PreviousPlan {
    /// Its gear schedule seen from time `t0_s`, the last gear held.
    pub fn shifted(&self, t0_s: f64) -> Vec<usize> {
        let shift = ((t0_s - self.t0_s) / self.dt_s).round().max(0.0) as usize;
        let n = self.gear.len();
        (0..n).map(|k| self.gear[(k + shift).min(n - 1)]).collect()
    }
}

#[derive(Debug, Clone)]
pub struct CycleSolution {
    pub outcome: BnbOutcome,
    /// The plan, if branch-and-bound produced an incumbent.
    pub plan: Option<Plan>,
    pub diagnostics: Option<Diagnostics>,
    /// Set if the relaxation backend could not be built.
    pub setup_error: Option<String>,
}

/// The warm-start restrictions in the order they are tried.
pub fn warm_starts(mp: &MpcProblem, s: MpcOn<'_>, prev: Option<&PreviousPlan>) -> Vec<Restriction> {
    warm_starts_seeded(mp, s, prev, &[]).0
}

/// [`warm_starts`] with gear schedules from heuristics ([`super::seeds`])
/// after the previous plan (usually the better start) and before the constant
/// gears; also the position of the first seed in the list.
pub fn warm_starts_seeded(
    mp: &MpcProblem,
    s: MpcOn<'_>,
    prev: Option<&PreviousPlan>,
    seeds: &[Vec<usize>],
) -> (Vec<Restriction>, usize) {
    let l = &mp.layout;
    let mut starts = vec![];
    if l.n_gears <= 1 {
        return (starts, 0);
    }
    let mut warm = false;
    if s.warm_start {
        if let Some(p) = prev {
            starts.push(l.gear_restriction(&p.shifted(mp.data.t0_s)));
            warm = true;
        }
    }
    let first_seed = starts.len();
    starts.extend(seeds.iter().map(|g| l.gear_restriction(g)));
    if s.fixed_gear_starts {
        // The engaged gear first: the cheapest plan often keeps it.
        let cur = mp.data.gear.min(l.n_gears - 1);
        let others = (0..l.n_gears).filter(|&g| g != cur);
        let all = !warm || s.fixed_gear_starts_when_warm;
        let order = std::iter::once(cur).chain(others.filter(|_| all));
        for g in order {
            if l.admissible.iter().all(|a| a[g]) {
                starts.push(l.gear_restriction(&vec![g; l.n]));
            }
        }
    }
    (starts, first_seed)
}

/// Build `input`'s problem and solve it from its cold starts (no previous
/// plan): a cycle on its own (an exported instance, a probe, a test).
pub fn solve_once(
    input: &ecoshift_models::strategy::PlanInput<'_>,
    s: MpcOn<'_>,
    time_limit_s: f64,
) -> Result<(MpcProblem, CycleSolution), crate::error::Error> {
    let mp = super::build(input, s)?;
    let sol = solve_cycle(
        &mp,
        input.vehicle,
        s,
        time_limit_s,
        &warm_starts(&mp, s, None),
    );
    Ok((mp, sol))
}

pub fn solve_cycle(
    mp: &MpcProblem,
    veh: &Vehicle,
    s: MpcOn<'_>,
    time_limit_s: f64,
    starts: &[Restriction],
) -> CycleSolution {
    let mut bs = s.bnb.clone();
    bs.time_limit_s = time_limit_s;
    let empty = |status, err: Option<String>| CycleSolution {
        outcome: BnbOutcome {
            status,
            x: None,
            objective: None,
            bound: f64::NEG_INFINITY,
            gap: None,
            nodes: 0,
            relaxations: 0,
            iterations: 0,
            failed_relaxations: 0,
            incumbent_source: None,
        },
        plan: None,
        diagnostics: None,
        setup_error: err,
    };
    // Written so that NaN also counts as no time at all.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(time_limit_s > 0.0) {
        return empty(BnbStatus::TimeLimit, None);
    }
    let mut backend = match relaxation_backend(&mp.problem, &s) {
        Ok(b) => b,
        Err(e) => return empty(BnbStatus::NumericalFailure, Some(e.to_string())),
    };
    let mut rounds = 0;
    let mut polisher = |x: &[f64]| {
        if rounds >= s.seeds.polish_rounds {
            return None;
        }
        rounds += 1;
        super::seeds::polish(mp, veh, x).map(|g| mp.layout.gear_restriction(&g))
    };
    let polish: Option<bnb::Polisher<'_>> =
        (mp.layout.n_gears > 1 && s.seeds.polish_rounds > 0).then_some(&mut polisher);
    let out = bnb::solve_with(&mp.problem, backend.as_mut(), &bs, starts, polish);
    let cfg = &veh.config;
    let pf = veh.power_fit;
    let (plan, diag) = match &out.x {
        Some(x) => {
            let d = diagnostics(
                mp,
                x,
                s.grid().dt_s(),
                veh.efficiency(),
                s.formulation.eta,
                cfg.auxiliary.power_w,
                [pf.p00, pf.p10, pf.p01, pf.p11],
            );
            let mut p = plan_from(mp, x, &out, &d, s.grid().dt_s());
            if let Some(src) = &out.incumbent_source {
                let code = match src.as_str() {
                    "root-dive" => -1.0,
                    "tree" => -2.0,
                    "polish" => -4.0,
                    other => other.trim_start_matches("start-").parse().unwrap_or(-3.0),
                };
                p.stats.extra.insert("incumbent_source".into(), code);
            }
            (Some(p), Some(d))
        }
        None => (None, None),
    };
    CycleSolution {
        outcome: out,
        plan,
        diagnostics: diag,
        setup_error: None,
    }
}

/// The relaxation backend the settings name, set up for `p`.
pub fn relaxation_backend(
    p: &crate::milp::Problem,
    s: &MpcSettings,
) -> Result<Box<dyn bnb::RelaxationBackend>, crate::error::Error> {
    Ok(match s.relaxation_backend {
        QpBackendKind::Clarabel => Box::new(ClarabelBackend::new(p, s.clarabel)?),
        kind => Box::new(bnb::QpRelaxation::new(p, kind, &s.qp)?),
    })
}
