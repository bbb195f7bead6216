//! The optional HiGHS comparator (cargo feature `highs`): the MIQP solved as a
//! MILP by HiGHS, independently of our branch-and-bound, with a certified
//! accuracy.
//!
//! The MILP is [`crate::milp::outer::outer_model`] (tangent cuts on epigraph
//! variables, SOS sets with binaries). HiGHS solves it; at its solution `x*` the
//! true objective `U = f(x*)` and the outer-approximation value `O(x*)` differ
//! by the under-estimation `Δ = U − O(x*) ≥ 0`. While
//! `Δ > tol · max(|U|, 1)`, every epigraph that under-estimates by more than its
//! share gets tangents at `x*` and around it and HiGHS solves again (Kelley's
//! cutting-plane loop). At the end:
//!
//! * `lower_bound` = HiGHS's MILP dual bound ≤ OA optimum ≤ MIQP optimum
//!   (tangents under-estimate a convex objective);
//! * `true_objective` = `U`, the MIQP objective at a MILP-feasible point, so
//!   ≥ the MIQP optimum (up to HiGHS's feasibility tolerances, reported as
//!   `max_violation`);
//! * `U − lower_bound ≤ tol · max(|U|, 1) + HiGHS's own MIP gap` (asked for
//!   1e-9; the reported `mip_gap` is in the outcome): the MIQP optimum is
//!   pinned to that interval.
//!
//! HiGHS's feasibility tolerances are tightened to 1e-9 (`feas_tol`): with its
//! defaults a MIP solution may violate a new cut by up to 1e-6, the same point
//! comes back and the loop stalls above `tol`.

use crate::milp::outer::{outer_model, OuterModel};
use crate::milp::{Problem, VarKind};
use highs::{Col, HighsModelStatus, Model, RowProblem, Sense};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Settings of the comparator (all defaults documented on the fields).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OaSettings {
    /// Stop when `(U − O(x*)) / max(|U|, 1) ≤ tol`. Default 1e-6 (the relative
    /// gap the cross-check instances are solved to; much smaller values stall,
    /// since HiGHS meets each cut only within `primal_feasibility_tolerance`).
    pub tol: f64,
    /// A priori under-estimation bound per one-variable block with finite
    /// bounds (initial tangent grid). Default 1e-6.
    pub init_eps: f64,
    /// Cap on the initial tangents per block. Default 200.
    pub max_initial_cuts: usize,
    /// Cut rounds (HiGHS solves) at most. Default 100.
    pub max_rounds: u32,
    /// HiGHS `mip_rel_gap`. Default 1e-9.
    pub mip_rel_gap: f64,
    /// HiGHS `primal_feasibility_tolerance` and `mip_feasibility_tolerance`
    /// (rows including the cuts, and integrality). Default 1e-9: with HiGHS's
    /// defaults (1e-7, 1e-6) a MIP solution may violate each new cut by up to
    /// 1e-6, so the same point comes back and the loop stalls above `tol`.
    pub feas_tol: f64,
    /// Wall-clock limit over all rounds [s]. Default 60.
    pub time_limit_s: f64,
    /// HiGHS threads. Default 1 (deterministic, one core like our solver).
    pub threads: u32,
}

impl Default for OaSettings {
    fn default() -> Self {
        OaSettings {
            tol: 1e-6,
            init_eps: 1e-6,
            max_initial_cuts: 200,
            max_rounds: 100,
            mip_rel_gap: 1e-9,
            feas_tol: 1e-9,
            time_limit_s: 60.0,
            threads: 1,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OaStatus {
    /// Δ within `tol` and HiGHS optimal: the bounds bracket the MIQP optimum.
    Converged,
    RoundLimit,
    TimeLimit,
    Infeasible,
    /// Any other HiGHS outcome (its status is in `highs_status`).
    Failed,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct OaOutcome {
    pub status: OaStatus,
    /// HiGHS's model status of the last solve.
    pub highs_status: String,
    /// The point (MIQP variables only).
    pub x: Option<Vec<f64>>,
    /// HiGHS's dual bound on the last MILP (≤ the MIQP optimum).
    pub lower_bound: Option<f64>,
    /// HiGHS's relative MIP gap on the last MILP.
    pub mip_gap: Option<f64>,
    /// The MILP objective at `x` (the outer approximation there).
    pub oa_objective: Option<f64>,
    /// The MIQP objective at `x`.
    pub true_objective: Option<f64>,
    /// Largest row or bound violation of `x` in the MIQP.
    pub max_violation: Option<f64>,
    pub rounds: u32,
    pub initial_cuts: usize,
    pub added_cuts: usize,
    pub time_s: f64,
}

/// Solve `p` with HiGHS. `Err` only for input the translation rejects
/// (non-convex objective, SOS member with an infinite bound, bad structure).
pub fn solve(p: &Problem, s: &OaSettings) -> Result<OaOutcome, crate::error::Error> {
    let start = Instant::now();
    let om = outer_model(p, s.init_eps, s.max_initial_cuts)?;
    let (mut model, cols) = to_highs(&om, s);
    let mut out = OaOutcome {
        status: OaStatus::Failed,
        highs_status: String::new(),
        x: None,
        lower_bound: None,
        mip_gap: None,
        oa_objective: None,
        true_objective: None,
        max_violation: None,
        rounds: 0,
        initial_cuts: om.initial_cuts,
        added_cuts: 0,
        time_s: 0.0,
    };
    loop {
        let left = s.time_limit_s - start.elapsed().as_secs_f64();
        if left <= 0.0 {
            out.status = OaStatus::TimeLimit;
            break;
        }
        model.set_option("time_limit", left);
        out.rounds += 1;
        let solved = match model.try_solve() {
            Ok(m) => m,
            Err(e) => {
                out.highs_status = format!("run error {e:?}");
                break;
            }
        };
        let st = solved.status();
        out.highs_status = format!("{st:?}");
        match st {
            HighsModelStatus::Optimal => {}
            HighsModelStatus::Infeasible => {
                out.status = OaStatus::Infeasible;
                break;
            }
            HighsModelStatus::ReachedTimeLimit => {
                out.status = OaStatus::TimeLimit;
                break;
            }
            _ => break,
        }
        let sol = solved.get_solution();
        let col = sol.columns();
        let x: Vec<f64> = col[..om.n].to_vec();
        let u = p.objective(&x);
        let oa = solved.objective_value() + om.milp.c0;
        let scale = u.abs().max(1.0);
        out.lower_bound = solved
            .double_info_value(c"mip_dual_bound")
            .ok()
            .map(|b| b + om.milp.c0);
        out.mip_gap = solved.double_info_value(c"mip_gap").ok();
        out.oa_objective = Some(oa);
        out.true_objective = Some(u);
        out.max_violation = Some(p.max_violation(&x));
        if u - oa <= s.tol * scale {
            out.x = Some(x);
            out.status = OaStatus::Converged;
            break;
        }
        out.x = Some(x.clone());
        if out.rounds >= s.max_rounds {
            out.status = OaStatus::RoundLimit;
            break;
        }
        // Every epigraph above its share of the tolerance gets a tangent at x*
        // (if none were, Δ would already be within tol), and two more at
        // x* ± h, h = 2√(share/a): then the error is ≤ share on [x* − h, x* + h],
        // so a next point near this one needs no further round for it.
        let share = s.tol * scale / om.epigraphs.len().max(1) as f64;
        model = Model::from(solved);
        let mut pt = col.to_vec();
        for e in &om.epigraphs {
            if e.value(col) - col[e.t] <= share {
                continue;
            }
            let j = e.vars[0];
            let a = 0.5 * e.q.iter().map(|t| t.2).sum::<f64>();
            let h = 2.0 * (share / a).sqrt();
            let (lb, ub) = (om.milp.vars[j].lb, om.milp.vars[j].ub);
            for y in [col[j], col[j] - h, col[j] + h] {
                if y < lb || y > ub {
                    continue;
                }
                pt[j] = y;
                let r = e.cut_at(&pt, String::new());
                model.add_row(r.lo.., r.coefs.iter().map(|&(j, a)| (cols[j], a)));
                out.added_cuts += 1;
            }
            pt[j] = col[j];
        }
    }
    out.time_s = start.elapsed().as_secs_f64();
    Ok(out)
}

/// The MILP as a HiGHS model (columns in MILP order), quiet, with the settings.
fn to_highs(om: &OuterModel, s: &OaSettings) -> (Model, Vec<Col>) {
    let m = &om.milp;
    let mut hp = RowProblem::default();
    let cols: Vec<Col> = m
        .vars
        .iter()
        .zip(&m.c)
        .map(|(v, &c)| hp.add_column_with_integrality(c, v.lb..=v.ub, v.kind == VarKind::Integer))
        .collect();
    for r in &m.rows {
        hp.add_row(r.lo..=r.hi, r.coefs.iter().map(|&(j, a)| (cols[j], a)));
    }
    let mut model = hp.optimise(Sense::Minimise);
    model.make_quiet();
    model.set_option("threads", s.threads.max(1) as i32);
    model.set_option("mip_rel_gap", s.mip_rel_gap);
    model.set_option("mip_abs_gap", 0.0);
    model.set_option("primal_feasibility_tolerance", s.feas_tol);
    model.set_option("mip_feasibility_tolerance", s.feas_tol);
    (model, cols)
}
