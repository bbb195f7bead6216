//! The `relaxed-nmpc` strategy: the gear ratio as a continuous variable
//! r_k ∈ [r_min, r_max] per step in the NLP (w = r v and T r = F_r stay exact
//! bilinear terms) — the relaxation the paper contrasts itself with.
//!
//! The applied gear is chosen among the two discrete ratios neighbouring the
//! relaxed r_0: for each neighbour, the schedule (that gear at step 0, the
//! nearest discrete ratio at every later step) is re-solved as a fixed-ratio NLP
//! warm-started from the relaxed solution, and the cheaper of the two (by the
//! MPC objective) is applied — except that the engaged gear, when it is one of
//! the two, is kept unless the other is cheaper by more than
//! `shift_hysteresis` (relative): two schedules whose objectives differ in the
//! fourth digit are a tie, and without the margin the applied gear flips
//! between them every cycle. So a cycle costs one relaxed and up to two
//! fixed-ratio SQP solves; on a single-speed vehicle it is one solve.
//!
//! `shift_penalty_j` prices each gear change of a candidate's schedule (from
//! the engaged gear) at `w1` per J, like battery energy, before the two are
//! compared; the relaxed NLP itself has a continuous ratio and no shifts to price.

use super::{
    outcome, plan_of, solve_fixed, sqp, sqp_stats, take_prepared, NmpcNlp, NmpcSettings, Warm,
};
use crate::error::Error;
use crate::mpc::shifting::count_shifts;
use crate::mpc::solution::fallback_plan;
use crate::mpc::{build, MpcProblem};
use crate::qp::QpBackend;
use crate::settings::{PlanGrid, Resolved, StrategySettings};
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::strategy::{Plan, PlanInput, Strategy};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RelaxedNmpcSettings {
    /// MPC, SQP and cutoff settings (its `gear` is unused).
    pub nmpc: NmpcSettings,
    /// Keep the engaged gear unless the other candidate's MPC objective is
    /// lower by more than this fraction of max(1, |objective|); 0 always takes
    /// the cheaper one (the behaviour before this setting existed).
    pub shift_hysteresis: f64,
    /// Cost of one gear change [J] in the candidates' comparison; 0 = free (paper).
    pub shift_penalty_j: f64,
}

impl Default for RelaxedNmpcSettings {
    fn default() -> Self {
        RelaxedNmpcSettings {
            nmpc: NmpcSettings::default(),
            shift_hysteresis: 0.01,
            shift_penalty_j: 0.0,
        }
    }
}

pub struct RelaxedNmpc {
    settings: Resolved<RelaxedNmpcSettings>,
    prepared: Option<(f64, Result<MpcProblem, crate::error::Error>)>,
    warm: Option<Warm>,
    /// Step-QP backends kept from cycle to cycle: the relaxed NLP's, and the
    /// fixed-gear candidates' (one structure for both candidates).
    relaxed_qp: Option<Box<dyn QpBackend>>,
    fixed_qp: Option<Box<dyn QpBackend>>,
}

impl StrategySettings for RelaxedNmpcSettings {
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        self.nmpc.mpc.plan_grid_in(g, "nmpc.mpc")
    }
    fn validate_on(&self, _: &PlanGrid) -> Result<(), Error> {
        self.validate()
    }
}

impl RelaxedNmpcSettings {
    /// `relaxed-nmpc` runs on our SQP only (its `nmpc.solver` must stay "sqp").
    pub fn validate(&self) -> Result<(), Error> {
        if self.nmpc.solver != super::NlpSolver::Sqp {
            return Err(Error::setting(
                "nmpc.solver",
                "relaxed-nmpc supports only \"sqp\"",
            ));
        }
        crate::settings::non_negative("shift_hysteresis", self.shift_hysteresis)?;
        crate::settings::non_negative("shift_penalty_j", self.shift_penalty_j)?;
        self.nmpc.validate().map_err(|e| e.in_table("nmpc"))
    }
}

impl RelaxedNmpc {
    pub fn new(settings: Resolved<RelaxedNmpcSettings>) -> Self {
        RelaxedNmpc {
            settings,
            prepared: None,
            warm: None,
            relaxed_qp: None,
            fixed_qp: None,
        }
    }
}

/// The discrete gears neighbouring ratio `r` (one or two indices).
pub fn neighbours(veh: &ecoshift_models::Vehicle, r: f64) -> Vec<usize> {
    let ng = veh.n_gears();
    let below = (0..ng)
        .filter(|&g| veh.ratio(g) <= r + 1e-9)
        .min_by(|&a, &b| (r - veh.ratio(a)).total_cmp(&(r - veh.ratio(b))));
    let above = (0..ng)
        .filter(|&g| veh.ratio(g) >= r - 1e-9)
        .min_by(|&a, &b| (veh.ratio(a) - r).total_cmp(&(veh.ratio(b) - r)));
    let mut v: Vec<usize> = below.into_iter().chain(above).collect();
    v.sort();
    v.dedup();
    v
}

impl Strategy for RelaxedNmpc {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        let mpc = self.settings.part(|s| &s.nmpc.mpc);
        self.prepared = Some((input.ego.time_s, build(input, mpc)));
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let settings = self.settings.clone();
        let s = settings.part(|s| &s.nmpc);
        let veh = input.vehicle;
        let grid = *s.grid();
        let (n, dt) = (grid.steps(), grid.dt_s());
        let mp = match take_prepared(&mut self.prepared, input, s, &mut self.warm) {
            Ok(mp) => mp,
            Err(fallback) => return fallback,
        };
        let rs: Vec<f64> = (0..veh.n_gears()).map(|g| veh.ratio(g)).collect();
        let (rmin, rmax) = (
            rs.iter().copied().fold(f64::INFINITY, f64::min),
            rs.iter().copied().fold(0.0, f64::max),
        );
        let mut nlp = NmpcNlp::new(
            &mp.data,
            veh,
            s.part(|s| &s.mpc),
            &vec![(rmin, rmax); n],
            s.cutoff_freeze_iter,
        );
        let x0 = match &self.warm {
            Some(w) => {
                let (a, fb, r) = w.shifted(input.ego.time_s, dt);
                nlp.guess(&a, &fb, &r)
            }
            None => nlp.guess(&[], &[], &vec![veh.ratio(mp.data.gear); n]),
        };
        let y0 = Warm::start_multipliers(self.warm.as_ref(), &nlp, s, input.ego.time_s);
        let res = sqp::solve_reusing(&mut nlp, &x0, y0.as_deref(), &s.sqp, &mut self.relaxed_qp);
        let (status, sol) = outcome(&res);
        let Some((xr, obj_relaxed)) = sol else {
            self.warm = None;
            let mut st = sqp_stats(&res, None);
            st.extra.insert("fallback".into(), 1.0);
            return fallback_plan(input, &grid, status, st);
        };
        let relaxed_warm = Warm::from_solution(&nlp, &xr, &res.multipliers, input.ego.time_s);
        let r0 = xr[nlp.r(0)];
        let nearest = |r: f64| {
            (0..rs.len())
                .min_by(|&a, &b| (rs[a] - r).abs().total_cmp(&(rs[b] - r).abs()))
                .unwrap_or(0)
        };
        let cands = neighbours(veh, r0);
        let hold_steps = ((grid.period_s() / dt).round() as usize).clamp(1, n);
        let mut solved: Vec<(usize, Plan, Warm, f64)> = vec![];
        let mut total_iters = res.iterations;
        if rmax - rmin > 1e-9 {
            for &g0 in &cands {
                // The candidate gear holds for the first control period (the
                // part of the plan the plant runs), so a plan never shifts
                // inside it; later steps take the ratio nearest the relaxed one.
                let sched: Vec<f64> = (0..n)
                    .map(|k| {
                        if k < hold_steps {
                            rs[g0]
                        } else {
                            rs[nearest(xr[nlp.r(k)])]
                        }
                    })
                    .collect();
                let (fnlp, fres) = solve_fixed(
                    &mp,
                    input,
                    s,
                    &sched,
                    Some(&relaxed_warm),
                    &mut self.fixed_qp,
                );
                total_iters += fres.iterations;
                let (fst, fsol) = outcome(&fres);
                if let Some((x, obj)) = fsol {
                    let p = plan_of(&fnlp, &x, veh, dt, fst, sqp_stats(&fres, Some(obj)));
                    let w = Warm::from_solution(&fnlp, &x, &fres.multipliers, input.ego.time_s);
                    solved.push((g0, p, w, obj));
                }
            }
        }
        let per_shift = s.mpc.w1 * self.settings.shift_penalty_j;
        for c in &mut solved {
            c.3 += per_shift * count_shifts(input.ego.gear, &c.1.gear) as f64;
        }
        let best = choose_gear(solved, input.ego.gear, self.settings.shift_hysteresis);
        let mut plan = match best {
            Some((p, w)) => {
                // Warm-start the next relaxed solve from the relaxed ratios.
                self.warm = Some(Warm {
                    ratio: relaxed_warm.ratio.clone(),
                    multipliers: relaxed_warm.multipliers.clone(),
                    ..w
                });
                p
            }
            None => {
                self.warm = Some(relaxed_warm);
                plan_of(
                    &nlp,
                    &xr,
                    veh,
                    dt,
                    status,
                    sqp_stats(&res, Some(obj_relaxed)),
                )
            }
        };
        plan.stats.iterations = total_iters;
        plan.stats
            .extra
            .insert("relaxed_objective".into(), obj_relaxed);
        plan.stats.extra.insert("relaxed_r0".into(), r0);
        plan.stats
            .extra
            .insert("relaxed_iterations".into(), res.iterations as f64);
        plan
    }
}

/// The candidate to apply: the cheapest, unless the engaged gear is among the
/// candidates and the cheapest beats it by no more than `hysteresis` relative.
fn choose_gear(
    mut solved: Vec<(usize, Plan, Warm, f64)>,
    engaged: usize,
    hysteresis: f64,
) -> Option<(Plan, Warm)> {
    solved.sort_by(|a, b| a.3.total_cmp(&b.3));
    let cheapest = solved.first()?.3;
    let keep = solved
        .iter()
        .position(|c| c.0 == engaged && c.3 - cheapest <= hysteresis * c.3.abs().max(1.0));
    let (_, plan, warm, _) = solved.swap_remove(keep.unwrap_or(0));
    Some((plan, warm))
}
