//! The `nmpc` strategy (the paper's single-speed baseline, which the paper solves
//! with IPOPT): the nonlinear MPC with a fixed ratio, solved by our SQP.
//!
//! * [`sqp`]: the SQP method over warm-started `qp` backends (generic NLP trait).
//! * [`problem`]: the MPC as an NLP on the MIQP builder's cycle data.
//! * [`relaxed`]: `relaxed-nmpc`, the ratio as a continuous variable.
//! * [`ipopt`]: IPOPT as the second NLP solver (`solver = "ipopt"`, cargo
//!   feature `ipopt`; `ffi` and `ipopt_run` hold the C side).
//!
//! Each cycle: the MIQP builder's data preparation ([`crate::mpc::build`]: input
//! checks, lead resampled on the MPC grid, reachable speeds, battery limits, jerk
//! link) runs in `prepare`; `plan` builds the NLP with the fixed gear's ratio,
//! warm-starts from the previous plan shifted by the elapsed time, and runs SQP.
//! On a multi-gear vehicle the gear is `NmpcSettings::gear` (default: index 1,
//! which on `three-speed` is 23.6 rad/m, the single-speed ratio; clamped to the
//! vehicle's gears, so index 0 on a single-speed vehicle).

#[cfg(feature = "ipopt")]
pub mod compare;
#[cfg(feature = "ipopt")]
mod ffi;
pub mod ipopt;
#[cfg(feature = "ipopt")]
mod ipopt_run;
pub mod problem;
pub mod psd;
pub mod relaxed;
pub mod sqp;

pub use ipopt::{IpoptResult, IpoptSettings, IpoptStatus};
pub use problem::NmpcNlp;
pub use relaxed::{RelaxedNmpc, RelaxedNmpcSettings};
pub use sqp::{SqpResult, SqpSettings, SqpStatus};

use crate::error::Error;
use crate::mpc::layout::KW;
use crate::mpc::solution::fallback_plan;
use crate::mpc::{build, MpcOn, MpcProblem, MpcSettings};
use crate::settings::{PlanGrid, Resolved, StrategySettings};
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::strategy::{Plan, PlanInput, SolveStats, SolveStatus, Strategy};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NmpcSettings {
    pub mpc: MpcSettings,
    pub sqp: SqpSettings,
    /// Fixed gear (0-based) on multi-gear vehicles; clamped to the vehicle.
    pub gear: usize,
    /// Iterations during which the cutoff set follows the iterate (then frozen).
    /// IPOPT fixes the set at its start point (as `cutoff_freeze_iter = 0`).
    pub cutoff_freeze_iter: usize,
    /// The NLP solver: `"sqp"` (ours, default) or `"ipopt"` (cargo feature `ipopt`).
    pub solver: NlpSolver,
    /// IPOPT's options (used when `solver = "ipopt"`).
    pub ipopt: IpoptSettings,
    /// Start each SQP solve from the previous cycle's multipliers shifted in
    /// time, as well as its primal (default); `false` starts them at 0.
    pub warm_multipliers: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NlpSolver {
    #[default]
    Sqp,
    Ipopt,
}

/// `nmpc` settings resolved on a loop (or `relaxed-nmpc`'s `nmpc` part).
pub type NmpcOn<'a> = Resolved<&'a NmpcSettings>;

impl StrategySettings for NmpcSettings {
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        self.mpc.plan_grid_in(g, "mpc")
    }
    fn validate_on(&self, _: &PlanGrid) -> Result<(), Error> {
        self.validate()
    }
}

impl NmpcSettings {
    /// Rejects a solver this build cannot run and bad IPOPT options.
    pub fn validate(&self) -> Result<(), Error> {
        self.mpc.validate().map_err(|e| e.in_table("mpc"))?;
        self.sqp.validate().map_err(|e| e.in_table("sqp"))?;
        // The NLPs hold one gear (or relax the ratio): nothing the MIQP's shift
        // rows could price. relaxed-nmpc has its own `shift_penalty_j`.
        if self.mpc.gear_change.active() {
            return Err(Error::setting(
                "mpc.gear_change",
                "not used by nmpc or relaxed-nmpc (one gear, or a continuous ratio); \
                 relaxed-nmpc prices shifts with `shift_penalty_j`",
            ));
        }
        if self.solver == NlpSolver::Ipopt {
            if !ipopt::AVAILABLE {
                return Err(Error::setting(
                    "solver",
                    "\"ipopt\" needs a build with the cargo feature `ipopt` \
                     (apt-get install -y coinor-libipopt-dev pkg-config; \
                     cargo build --release --features ipopt)",
                ));
            }
            self.ipopt.validate().map_err(|e| e.in_table("ipopt"))?;
        }
        Ok(())
    }
}

impl Default for NmpcSettings {
    fn default() -> Self {
        NmpcSettings {
            mpc: MpcSettings::default(),
            sqp: SqpSettings::default(),
            gear: 1,
            cutoff_freeze_iter: 3,
            solver: NlpSolver::Sqp,
            ipopt: IpoptSettings::default(),
            warm_multipliers: true,
        }
    }
}

/// The previous cycle's solution, for warm starts (per control step).
#[derive(Debug, Clone, Default)]
pub struct Warm {
    pub t0_s: f64,
    pub accel: Vec<f64>,
    pub fb_kn: Vec<f64>,
    pub ratio: Vec<f64>,
    /// The SQP's constraint multipliers at that solution (empty if unknown).
    pub multipliers: Vec<f64>,
}

impl Warm {
    /// Control steps elapsed between this solution and `t0_s`.
    pub fn steps_since(&self, t0_s: f64, dt: f64) -> usize {
        ((t0_s - self.t0_s) / dt).round().max(0.0) as usize
    }
    /// The sequences seen from `t0_s` (shifted, last value held).
    pub fn shifted(&self, t0_s: f64, dt: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let sh = self.steps_since(t0_s, dt);
        let f = |v: &[f64]| -> Vec<f64> {
            (0..v.len()).map(|k| v[(k + sh).min(v.len() - 1)]).collect()
        };
        (f(&self.accel), f(&self.fb_kn), f(&self.ratio))
    }
    /// The multipliers seen from `t0_s` on `nlp`'s rows, when they fit.
    pub fn shifted_multipliers(&self, nlp: &NmpcNlp, t0_s: f64, dt: f64) -> Option<Vec<f64>> {
        nlp.shift_multipliers(&self.multipliers, self.steps_since(t0_s, dt))
    }
    /// The SQP's starting multipliers on `nlp` at `t0_s`: the warm start's,
    /// shifted, unless `warm_multipliers` is off.
    pub fn start_multipliers(
        warm: Option<&Warm>,
        nlp: &NmpcNlp,
        s: NmpcOn<'_>,
        t0_s: f64,
    ) -> Option<Vec<f64>> {
        warm.filter(|_| s.warm_multipliers)
            .and_then(|w| w.shifted_multipliers(nlp, t0_s, s.grid().dt_s()))
    }
    pub fn from_solution(nlp: &NmpcNlp, x: &[f64], multipliers: &[f64], t0_s: f64) -> Self {
        let n = nlp.n_steps;
        Warm {
            t0_s,
            accel: (0..n).map(|k| x[nlp.a(k)]).collect(),
            fb_kn: (0..n).map(|k| x[nlp.fb(k)]).collect(),
            ratio: (0..n).map(|k| x[nlp.r(k)]).collect(),
            multipliers: multipliers.to_vec(),
        }
    }
}

/// The outcome of one SQP solve turned into a status, a solution and stats.
pub(crate) fn outcome(res: &SqpResult) -> (SolveStatus, Option<(Vec<f64>, f64)>) {
    let point = match res.status {
        SqpStatus::Converged => Some((res.x.clone(), res.objective)),
        _ => res.best_feasible.clone(),
    };
    (res.status.into(), point)
}

pub(crate) fn sqp_stats(res: &SqpResult, objective: Option<f64>) -> SolveStats {
    let mut st = SolveStats {
        objective,
        iterations: res.iterations,
        relaxations: res.iterations,
        ..Default::default()
    };
    let e = &mut st.extra;
    e.insert("qp_iterations".into(), res.qp_iterations as f64);
    e.insert("qp_fallbacks".into(), res.qp_fallbacks as f64);
    e.insert("sqp_step_norm".into(), res.step_norm);
    e.insert("sqp_kkt_residual".into(), res.kkt_residual);
    e.insert("sqp_violation".into(), res.violation);
    e.insert(
        "sqp_status".into(),
        match res.status {
            SqpStatus::Converged => 0.0,
            SqpStatus::MaxIter => 1.0,
            SqpStatus::LineSearchFailed => 2.0,
            SqpStatus::QpInfeasible => 3.0,
            SqpStatus::QpFailed => 4.0,
        },
    );
    st
}

/// The plan of an NLP solution; the gear per step is the discrete ratio nearest r_k.
pub(crate) fn plan_of(
    nlp: &NmpcNlp,
    x: &[f64],
    veh: &ecoshift_models::Vehicle,
    dt: f64,
    status: SolveStatus,
    mut stats: SolveStats,
) -> Plan {
    let n = nlp.n_steps;
    let gear = (0..n)
        .map(|k| {
            let r = x[nlp.r(k)];
            (0..veh.n_gears())
                .min_by(|&a, &b| {
                    (veh.ratio(a) - r)
                        .abs()
                        .total_cmp(&(veh.ratio(b) - r).abs())
                })
                .unwrap_or(0)
        })
        .collect();
    let energy: f64 = (0..n).map(|k| x[nlp.pb(k)] * KW * dt).sum();
    let smin = (1..=n).map(|k| x[nlp.smin(k)]).fold(0.0, f64::max);
    let smax = (1..=n).map(|k| x[nlp.smax(k)]).fold(0.0, f64::max);
    let active = (1..=n)
        .filter(|&k| x[nlp.smin(k)] > 1e-3 || x[nlp.smax(k)] > 1e-3)
        .count() as u32;
    stats.slack_active_steps = Some(active);
    let cutoff = nlp.cutoff_violations(x) as f64;
    stats.extra.insert("cutoff_violation_steps".into(), cutoff);
    stats.extra.insert("model_energy_j".into(), energy);
    stats.extra.insert("slack_min_m".into(), smin);
    stats.extra.insert("slack_max_m".into(), smax);
    Plan {
        dt_s: dt,
        accel_m_s2: (0..n).map(|k| x[nlp.a(k)]).collect(),
        gear,
        friction_brake_n: (0..n).map(|k| (x[nlp.fb(k)] * KW).max(0.0)).collect(),
        status,
        stats,
    }
}

pub(crate) fn bad_input_plan(input: &PlanInput<'_>, s: MpcOn<'_>) -> Plan {
    let mut stats = SolveStats::default();
    stats.extra.insert("bad_input".into(), 1.0);
    fallback_plan(input, s.grid(), SolveStatus::Fallback, stats)
}

pub struct Nmpc {
    settings: Resolved<NmpcSettings>,
    prepared: Option<(f64, Result<MpcProblem, crate::error::Error>)>,
    warm: Option<Warm>,
    /// The SQP's step-QP backend, kept from cycle to cycle (`sqp::solve_reusing`).
    qp: Option<Box<dyn crate::qp::QpBackend>>,
}

impl Nmpc {
    pub fn new(settings: Resolved<NmpcSettings>) -> Self {
        Nmpc {
            settings,
            prepared: None,
            warm: None,
            qp: None,
        }
    }
    pub fn settings(&self) -> &Resolved<NmpcSettings> {
        &self.settings
    }
    pub fn reset(&mut self) {
        self.prepared = None;
        self.warm = None;
    }
}

impl Default for Nmpc {
    fn default() -> Self {
        Self::new(crate::settings::paper_defaults())
    }
}

/// This cycle's problem: the one `prepare` built for this input, else built
/// now. Bad input gives the fallback plan instead, and drops the warm start
/// (it belongs to a problem this cycle does not have).
pub(crate) fn take_prepared<W>(
    prepared: &mut Option<(f64, Result<MpcProblem, crate::error::Error>)>,
    input: &PlanInput<'_>,
    s: NmpcOn<'_>,
    warm: &mut Option<W>,
) -> Result<MpcProblem, Plan> {
    let s = s.part(|s| &s.mpc);
    let built = match prepared.take() {
        Some((t, b)) if t == input.ego.time_s => b,
        _ => build(input, s),
    };
    built.map_err(|_| {
        *warm = None;
        bad_input_plan(input, s)
    })
}

/// The fixed-schedule NLP (ratio per step) and its start: the warm start
/// shifted by the elapsed time (primal and multipliers), or the cold guess.
pub fn fixed_nlp(
    mp: &MpcProblem,
    input: &PlanInput<'_>,
    s: NmpcOn<'_>,
    ratios: &[f64],
    warm: Option<&Warm>,
) -> (NmpcNlp, Vec<f64>, Option<Vec<f64>>) {
    let bounds: Vec<(f64, f64)> = ratios.iter().map(|&r| (r, r)).collect();
    let nlp = NmpcNlp::new(
        &mp.data,
        input.vehicle,
        s.part(|s| &s.mpc),
        &bounds,
        s.cutoff_freeze_iter,
    );
    let x0 = match warm {
        Some(w) => {
            let (a, fb, _) = w.shifted(input.ego.time_s, s.grid().dt_s());
            nlp.guess(&a, &fb, ratios)
        }
        None => nlp.guess(&[], &[], ratios),
    };
    let y0 = Warm::start_multipliers(warm, &nlp, s, input.ego.time_s);
    (nlp, x0, y0)
}

/// Solve the fixed-schedule NLP (ratio per step) from a warm start by SQP, on
/// a step-QP backend kept by the caller.
pub(crate) fn solve_fixed(
    mp: &MpcProblem,
    input: &PlanInput<'_>,
    s: NmpcOn<'_>,
    ratios: &[f64],
    warm: Option<&Warm>,
    qp: &mut Option<Box<dyn crate::qp::QpBackend>>,
) -> (NmpcNlp, SqpResult) {
    let (mut nlp, x0, y0) = fixed_nlp(mp, input, s, ratios, warm);
    let res = sqp::solve_reusing(&mut nlp, &x0, y0.as_deref(), &s.sqp, qp);
    (nlp, res)
}

/// An IPOPT outcome as a status, the plan-worthy point and stats.
pub(crate) fn ipopt_outcome(
    res: &IpoptResult,
    s: &IpoptSettings,
) -> (SolveStatus, Option<(Vec<f64>, f64)>, SolveStats) {
    let status = res.status.into();
    let sol = res.usable(s);
    let mut st = SolveStats {
        objective: sol.as_ref().map(|s| s.1),
        iterations: res.iterations,
        ..Default::default()
    };
    let e = &mut st.extra;
    e.insert("ipopt_status".into(), res.status as u8 as f64);
    e.insert(
        "ipopt_return_code".into(),
        res.return_code.map_or(f64::NAN, f64::from),
    );
    e.insert("nlp_violation".into(), res.violation);
    (status, sol, st)
}

impl Strategy for Nmpc {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        self.prepared = Some((
            input.ego.time_s,
            build(input, self.settings.part(|s| &s.mpc)),
        ));
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let settings = self.settings.clone();
        let s = settings.as_ref();
        let mp = match take_prepared(&mut self.prepared, input, s, &mut self.warm) {
            Ok(mp) => mp,
            Err(fallback) => return fallback,
        };
        let grid = *s.grid();
        let (n, dt) = (grid.steps(), grid.dt_s());
        let veh = input.vehicle;
        let r = veh.ratio(s.gear.min(veh.n_gears() - 1));
        let (mut nlp, x0, y0) = fixed_nlp(&mp, input, s, &vec![r; n], self.warm.as_ref());
        let (status, sol, mut stats, y) = match s.solver {
            NlpSolver::Sqp => {
                let res = sqp::solve_reusing(&mut nlp, &x0, y0.as_deref(), &s.sqp, &mut self.qp);
                let (status, sol) = outcome(&res);
                let st = sqp_stats(&res, sol.as_ref().map(|s| s.1));
                (status, sol, st, res.multipliers)
            }
            NlpSolver::Ipopt => {
                let res = ipopt::solve(&mut nlp, &x0, &s.ipopt, input.time_limit_s);
                let (status, sol, st) = ipopt_outcome(&res, &s.ipopt);
                (status, sol, st, vec![])
            }
        };
        match sol {
            Some((x, _)) => {
                self.warm = Some(Warm::from_solution(&nlp, &x, &y, input.ego.time_s));
                plan_of(&nlp, &x, veh, dt, status, stats)
            }
            None => {
                self.warm = None;
                stats.objective = None;
                let mut st = stats;
                st.extra.insert("fallback".into(), 1.0);
                let status = if status == SolveStatus::NotConverged {
                    SolveStatus::NotConverged
                } else {
                    status
                };
                fallback_plan(input, &grid, status, st)
            }
        }
    }
}
