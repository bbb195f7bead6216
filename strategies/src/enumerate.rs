//! The `enum` strategy: gear-schedule enumeration over the MIQP builder's problem.
//!
//! Each cycle the family of schedules is: every constant gear, and one upshift
//! or one downshift from the engaged gear at step k for every k in
//! `EnumSettings::shift_steps` (steps < N). Each schedule fixes the gear binaries
//! by their bounds ([`crate::mpc::Layout::gear_restriction`]; steps where the
//! gear is inadmissible stay free), and the rest — the SOS2 sets of v² and of the
//! regeneration cutoff — is solved **exactly** by the existing branch-and-bound
//! ([`crate::bnb`]) over one relaxation backend built once per cycle (Clarabel
//! by default, `mpc.relaxation_backend`; bound-only updates). That costs a small
//! B&B tree per schedule (typically a dive plus a few nodes, since with the gear
//! fixed the SOS2 relaxation is tight except near the cutoff), instead of one QP
//! per schedule if the sets were relaxed.
//!
//! Pruning: before a schedule's B&B, its root relaxation bound (one QP) is
//! compared with the incumbent; a schedule whose bound is not below it is
//! skipped (`extra["enum_pruned"]`). Schedules are tried in the order: previous
//! cycle's schedule shifted, constant engaged gear, then the rest, so the
//! incumbent is good early. With `threads > 1` the schedules run on a local rayon
//! pool (the harness times `plan` single-threaded, hence the default 1), each
//! worker with its own backend, sharing the incumbent for pruning.
//!
//! With `mpc.gear_change` (shift penalty, minimum dwell; [`crate::mpc::shifting`])
//! each schedule's problem carries the shift rows, so a schedule pays its
//! penalty in its objective, and schedules that break the dwell are dropped
//! before solving (`extra["enum_dwell_dropped"]`).

use crate::bnb::{self, BnbStatus, RelaxStatus, RelaxationBackend};
use crate::error::Error;
use crate::mpc::shifting::{build_shift_aware, schedule_keeps_dwell};
use crate::mpc::solution::{base_stats, diagnostics, fallback_plan, plan_from};
use crate::mpc::solve::relaxation_backend;
use crate::mpc::solve::PreviousPlan;
use crate::mpc::{MpcProblem, MpcSettings, ShiftMemory};
use crate::settings::{PlanGrid, Resolved, StrategySettings};
use ecoshift_models::grid::LoopGrid;
use ecoshift_models::strategy::{Plan, PlanInput, SolveStats, SolveStatus, Strategy};
use serde::{Deserialize, Serialize};
use std::sync::Mutex;
use std::time::Instant;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnumSettings {
    pub mpc: MpcSettings,
    /// Steps k at which the single up- or downshift may happen; none (default)
    /// = [`EnumSettings::DEFAULT_SHIFT_STEPS`] inside the horizon (chosen for
    /// N = 50). Steps set explicitly must lie inside the horizon.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shift_steps: Option<Vec<usize>>,
    /// Worker threads (local rayon pool); 1 = sequential.
    pub threads: usize,
    /// Skip schedules whose root relaxation bound is not below the incumbent.
    pub prune: bool,
    /// Try the previous cycle's schedule (shifted) first.
    pub warm_start: bool,
}

impl Default for EnumSettings {
    fn default() -> Self {
        EnumSettings {
            mpc: MpcSettings::default(),
            shift_steps: None,
            threads: 1,
            prune: true,
            warm_start: true,
        }
    }
}

/// The schedules of one cycle: constant gears, then single shifts at `ks`.
pub fn schedules(n: usize, n_gears: usize, engaged: usize, ks: &[usize]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = (0..n_gears).map(|g| vec![g; n]).collect();
    for &k in ks.iter().filter(|&&k| k < n) {
        for to in [engaged.wrapping_sub(1), engaged + 1] {
            if to < n_gears {
                let s: Vec<usize> = (0..n).map(|i| if i < k { engaged } else { to }).collect();
                if !out.contains(&s) {
                    out.push(s);
                }
            }
        }
    }
    out
}

pub struct Enum {
    settings: Resolved<EnumSettings>,
    pool: Option<rayon::ThreadPool>,
    prepared: Option<(f64, Result<MpcProblem, Error>)>,
    prev: Option<PreviousPlan>,
    /// The gears commanded so far (for `mpc.gear_change`).
    shifts: ShiftMemory,
}

impl EnumSettings {
    pub const DEFAULT_SHIFT_STEPS: &'static [usize] = &[0, 2, 5, 10, 15, 20, 30, 40];

    /// The shift steps (those past the horizon are never used: [`schedules`]).
    pub fn shift_steps(&self) -> &[usize] {
        self.shift_steps
            .as_deref()
            .unwrap_or(Self::DEFAULT_SHIFT_STEPS)
    }
}

impl StrategySettings for EnumSettings {
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        self.mpc.plan_grid_in(g, "mpc")
    }
    fn validate_on(&self, grid: &PlanGrid) -> Result<(), Error> {
        self.mpc.validate().map_err(|e| e.in_table("mpc"))?;
        if self.threads == 0 {
            return Err(Error::setting("threads", "expected at least 1"));
        }
        let n = grid.steps();
        match self.shift_steps.iter().flatten().find(|&&k| k >= n) {
            Some(k) => Err(Error::setting(
                "shift_steps",
                format!(
                    "step {k} is not inside the horizon of N = {n} steps ({} s at {} s)",
                    grid.plan.horizon_s, grid.plan.dt_s
                ),
            )),
            None => Ok(()),
        }
    }
}

impl Enum {
    pub fn new(settings: Resolved<EnumSettings>) -> Self {
        let pool = (settings.threads > 1)
            .then(|| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(settings.threads)
                    .build()
                    .ok()
            })
            .flatten();
        Enum {
            settings,
            pool,
            prepared: None,
            prev: None,
            shifts: ShiftMemory::default(),
        }
    }
    /// This cycle's problem: the MIQP with the shift rows of `mpc.gear_change`.
    fn build(&self, input: &PlanInput<'_>) -> Result<MpcProblem, Error> {
        let ctx = self.shifts.context(input.ego.time_s, input.ego.gear);
        build_shift_aware(input, self.settings.part(|s| &s.mpc), ctx)
    }
}

impl Default for Enum {
    fn default() -> Self {
        Self::new(crate::settings::paper_defaults())
    }
}

/// The outcome of one schedule.
#[derive(Debug, Clone)]
pub struct ScheduleResult {
    pub index: usize,
    pub pruned: bool,
    /// Not started: the cycle's time limit had run out.
    pub out_of_time: bool,
    pub outcome: Option<bnb::BnbOutcome>,
}

/// Solve every schedule of `mp` (sequentially or on `pool`) with pruning.
pub fn solve_schedules(
    mp: &MpcProblem,
    s: &EnumSettings,
    scheds: &[Vec<usize>],
    time_limit_s: f64,
    pool: Option<&rayon::ThreadPool>,
) -> Vec<ScheduleResult> {
    let start = Instant::now();
    let incumbent = Mutex::new(f64::INFINITY);
    let run = |backend: &mut dyn RelaxationBackend, i: usize| -> ScheduleResult {
        let mut p = mp.problem.clone();
        for (j, lb, ub) in mp.layout.gear_restriction(&scheds[i]) {
            p.vars[j].lb = lb;
            p.vars[j].ub = ub;
        }
        let left = time_limit_s - start.elapsed().as_secs_f64();
        if !(left > 0.0) {
            return ScheduleResult {
                index: i,
                pruned: false,
                out_of_time: true,
                outcome: None,
            };
        }
        // Nothing to prune against before the first incumbent: skip the root QP.
        if s.prune && incumbent.lock().unwrap().is_finite() {
            let lb: Vec<f64> = p.vars.iter().map(|v| v.lb).collect();
            let ub: Vec<f64> = p.vars.iter().map(|v| v.ub).collect();
            let root = backend.solve(&lb, &ub, left);
            let inc = *incumbent.lock().unwrap();
            if root.status == RelaxStatus::Infeasible
                || (root.status == RelaxStatus::Solved && root.lower_bound >= inc)
            {
                return ScheduleResult {
                    index: i,
                    pruned: true,
                    out_of_time: false,
                    outcome: None,
                };
            }
        }
        let mut bs = s.mpc.bnb.clone();
        bs.time_limit_s = time_limit_s - start.elapsed().as_secs_f64();
        let out = bnb::solve(&p, backend, &bs, &[]);
        if let Some(obj) = out.objective {
            let mut g = incumbent.lock().unwrap();
            if obj < *g {
                *g = obj;
            }
        }
        ScheduleResult {
            index: i,
            pruned: false,
            out_of_time: false,
            outcome: Some(out),
        }
    };
    let fail = |i: usize| ScheduleResult {
        index: i,
        pruned: false,
        out_of_time: false,
        outcome: None,
    };
    match pool {
        Some(pool) => pool.install(|| {
            use rayon::prelude::*;
            (0..scheds.len())
                .into_par_iter()
                .map_init(
                    || relaxation_backend(&mp.problem, &s.mpc).ok(),
                    |b, i| match b {
                        Some(b) => run(b.as_mut(), i),
                        None => fail(i),
                    },
                )
                .collect()
        }),
        None => match relaxation_backend(&mp.problem, &s.mpc) {
            Ok(mut b) => (0..scheds.len()).map(|i| run(b.as_mut(), i)).collect(),
            Err(_) => (0..scheds.len()).map(fail).collect(),
        },
    }
}

impl Strategy for Enum {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        self.prepared = Some((input.ego.time_s, self.build(input)));
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let s = &self.settings;
        let grid = *s.grid();
        let (n, dt) = (grid.steps(), grid.dt_s());
        let built = match self.prepared.take() {
            Some((t, b)) if t == input.ego.time_s => b,
            _ => self.build(input),
        };
        let mp = match built {
            Ok(mp) => mp,
            Err(e) => {
                self.prev = None;
                self.shifts.reset();
                let mut stats = SolveStats::default();
                stats.extra.insert(e.stat_key().into(), 1.0);
                return fallback_plan(input, &grid, SolveStatus::Fallback, stats);
            }
        };
        let ng = mp.layout.n_gears;
        // Shift-aware, the family starts from the gear the plant is in or is
        // shifting into (see `ShiftMemory`); otherwise from the engaged gear.
        let gc = &s.mpc.gear_change;
        let ctx = self.shifts.context(input.ego.time_s, input.ego.gear);
        let from = if gc.active() {
            ctx.from_gear.min(ng - 1)
        } else {
            mp.data.gear
        };
        let mut scheds = schedules(n, ng, from, s.shift_steps());
        // Order: previous plan shifted, constant engaged gear, the rest.
        let mut first: Vec<Vec<usize>> = vec![];
        if s.warm_start {
            if let Some(p) = &self.prev {
                first.push(p.shifted(mp.data.t0_s));
            }
        }
        first.push(vec![from; n]);
        for f in first.into_iter().rev() {
            scheds.retain(|x| *x != f);
            scheds.insert(0, f);
        }
        let before = scheds.len();
        if gc.dwell_steps(dt) > 1 {
            scheds.retain(|x| schedule_keeps_dwell(x, gc, dt, ctx));
        }
        let dwell_dropped = before - scheds.len();
        let results = solve_schedules(&mp, s, &scheds, input.time_limit_s, self.pool.as_ref());
        let mut best: Option<(usize, &bnb::BnbOutcome, f64)> = None;
        let (mut nodes, mut relax, mut iters, mut pruned, mut failed) = (0, 0, 0, 0, 0);
        for r in &results {
            if r.pruned {
                pruned += 1;
            }
            match &r.outcome {
                Some(o) => {
                    nodes += o.nodes;
                    relax += o.relaxations;
                    iters += o.iterations;
                    if let Some(obj) = o.objective {
                        if best.is_none_or(|b| obj < b.2) {
                            best = Some((r.index, o, obj));
                        }
                    }
                }
                None if !r.pruned && !r.out_of_time => failed += 1,
                None => {}
            }
        }
        let mut plan = match best {
            Some((_i, out, _)) => {
                let x = out.x.as_ref().expect("an objective comes with a solution");
                let cfg = &input.vehicle.config;
                let pf = input.vehicle.power_fit;
                let d = diagnostics(
                    &mp,
                    x,
                    dt,
                    input.vehicle.efficiency(),
                    s.mpc.formulation.eta,
                    cfg.auxiliary.power_w,
                    [pf.p00, pf.p10, pf.p01, pf.p11],
                );
                let mut p = plan_from(&mp, x, out, &d, dt);
                // Optimal within the family when every schedule was solved or pruned.
                let all_done = results.iter().all(|r| {
                    r.pruned
                        || r.outcome.as_ref().is_some_and(|o| {
                            matches!(
                                o.status,
                                BnbStatus::Optimal | BnbStatus::GapReached | BnbStatus::Infeasible
                            )
                        })
                });
                if !all_done && p.status.is_success() {
                    p.status = SolveStatus::TimeLimit;
                }
                self.prev = Some(PreviousPlan {
                    t0_s: input.ego.time_s,
                    dt_s: dt,
                    gear: p.gear.clone(),
                });
                p
            }
            None => {
                self.prev = None;
                let timed_out = results.iter().any(|r| {
                    !r.pruned
                        && (r.out_of_time
                            || r.outcome.as_ref().is_some_and(|o| {
                                matches!(o.status, BnbStatus::TimeLimit | BnbStatus::NodeLimit)
                            }))
                });
                let status = if timed_out {
                    SolveStatus::TimeLimit
                } else if failed > 0 {
                    SolveStatus::NumericalFailure
                } else {
                    SolveStatus::Infeasible
                };
                let mut stats = results
                    .iter()
                    .find_map(|r| r.outcome.as_ref())
                    .map(base_stats)
                    .unwrap_or_default();
                stats.extra.insert("fallback".into(), 1.0);
                fallback_plan(input, &grid, status, stats)
            }
        };
        let st = &mut plan.stats;
        st.nodes = nodes;
        st.relaxations = relax;
        st.iterations = iters;
        st.extra
            .insert("enum_schedules".into(), scheds.len() as f64);
        st.extra.insert("enum_pruned".into(), pruned as f64);
        st.extra.insert("enum_failed".into(), failed as f64);
        if dwell_dropped > 0 {
            st.extra
                .insert("enum_dwell_dropped".into(), dwell_dropped as f64);
        }
        if let Some((i, _, _)) = best {
            st.extra.insert("enum_best_schedule".into(), i as f64);
        }
        self.shifts
            .record(input.ego.time_s, input.ego.gear, plan.dt_s, &plan.gear);
        plan
    }
}
