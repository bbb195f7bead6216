//! The `miqp` strategy: the paper's mixed-integer MPC solved exactly (to the
//! configured gap) by our branch-and-bound over Clarabel relaxations.
//!
//! Each cycle: `prepare` builds the problem (timed by the harness as build time),
//! `plan` solves it within `PlanInput::time_limit_s`: the root relaxation first
//! (every outcome carries a certified bound), then dives from the previous
//! plan's gear schedule shifted to this cycle, the gear schedules `dp-mpc`
//! paper-fit and `relaxed-nmpc` choose on the same input, and the engaged gear
//! held; the best of these is polished gear by gear ([`crate::mpc::seeds`]),
//! then the tree runs until the budget (which the seeds' solves count against)
//! ends. The plan is the best incumbent on the MIQP's own objective, so never
//! worse than any seed that produced a feasible plan. If the input is bad or no
//! incumbent is found, the plan is the safe fallback of
//! [`crate::mpc::solution::fallback_plan`] and its status says why: `Fallback`
//! for bad input (with `extra["bad_input"] = 1`), otherwise the solver's status
//! (`Infeasible`, `NumericalFailure`, `TimeLimit` without incumbent).

use crate::error::Error;
use crate::mpc::seeds::ScheduleSeed;
use crate::mpc::shifting::build_shift_aware;
use crate::mpc::solution::{base_stats, fallback_plan};
use crate::mpc::solve::{solve_cycle, warm_starts_seeded, PreviousPlan};
use crate::mpc::{MpcProblem, MpcSettings, ShiftMemory};
use crate::settings::Resolved;
use ecoshift_models::strategy::{Plan, PlanInput, SolveStatus, Strategy};

pub struct Miqp {
    settings: Resolved<MpcSettings>,
    prepared: Option<(f64, Result<MpcProblem, Error>)>,
    prev: Option<PreviousPlan>,
    /// The gears commanded so far (for `gear_change`'s penalty and dwell).
    shifts: ShiftMemory,
    /// The last problem solved (for export and inspection).
    last: Option<MpcProblem>,
    /// The branch-and-bound outcome of that problem (None when it was not solved).
    last_outcome: Option<crate::bnb::BnbOutcome>,
    /// The schedule seeds `settings.seeds` turns on ([`crate::mpc::seeds`]).
    seeds: Vec<ScheduleSeed>,
    /// Seeds turned on that could not be built for these settings (e.g. a
    /// horizon `dp-mpc` cannot stage); each cycle says so in
    /// `extra["seeds_unavailable"]`.
    seeds_unavailable: usize,
}

impl Miqp {
    pub fn new(settings: Resolved<MpcSettings>) -> Self {
        let (seeds, unavailable) = ScheduleSeed::all(settings.as_ref());
        Miqp {
            seeds,
            seeds_unavailable: unavailable.len(),
            settings,
            prepared: None,
            prev: None,
            shifts: ShiftMemory::default(),
            last: None,
            last_outcome: None,
        }
    }
    /// `miqp/<formulation label>`, for results tables.
    pub fn label(&self) -> String {
        format!("miqp/{}", self.settings.formulation.label())
    }
    pub fn settings(&self) -> &Resolved<MpcSettings> {
        &self.settings
    }
    /// The problem of the most recent `plan` call (None before the first).
    pub fn last_problem(&self) -> Option<&MpcProblem> {
        self.last.as_ref()
    }
    /// The branch-and-bound outcome of the most recent `plan` call's problem, with
    /// its certified bound (None before the first, or when the cycle was not solved).
    pub fn last_outcome(&self) -> Option<&crate::bnb::BnbOutcome> {
        self.last_outcome.as_ref()
    }
    /// Forget the warm start (e.g. between runs).
    pub fn reset(&mut self) {
        self.prev = None;
        self.prepared = None;
        self.shifts.reset();
        self.last = None;
        self.last_outcome = None;
    }
    /// This cycle's problem: the MIQP with the shift rows of `gear_change`.
    fn build(&self, input: &PlanInput<'_>) -> Result<MpcProblem, Error> {
        let ctx = self.shifts.context(input.ego.time_s, input.ego.gear);
        build_shift_aware(input, self.settings.as_ref(), ctx)
    }
}

impl Default for Miqp {
    fn default() -> Self {
        Self::new(crate::settings::paper_defaults())
    }
}

impl Strategy for Miqp {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        // A single gear has no schedule to seed.
        if input.vehicle.n_gears() > 1 {
            for seed in &mut self.seeds {
                seed.prepare(input);
            }
        }
        self.prepared = Some((input.ego.time_s, self.build(input)));
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        // The budget covers the seeds' own solves too.
        let started = std::time::Instant::now();
        let s = self.settings.as_ref();
        let grid = *s.grid();
        let (n, dt) = (grid.steps(), grid.dt_s());
        let built = match self.prepared.take() {
            Some((t, b)) if t == input.ego.time_s || (t.is_nan() && input.ego.time_s.is_nan()) => b,
            _ => self.build(input),
        };
        let mp = match built {
            Ok(mp) => mp,
            Err(e) => {
                let mut stats = ecoshift_models::strategy::SolveStats::default();
                stats.extra.insert(e.stat_key().into(), 1.0);
                self.prev = None;
                // No problem this cycle: the previous one must not pass for it.
                self.last = None;
                self.last_outcome = None;
                // A cycle without a usable state cannot date its gear commands.
                self.shifts.reset();
                return fallback_plan(input, &grid, SolveStatus::Fallback, stats);
            }
        };
        // A single gear has no schedule to seed.
        let (names, schedules): (Vec<&'static str>, Vec<Vec<usize>>) = if mp.layout.n_gears > 1 {
            self.seeds
                .iter_mut()
                .filter_map(|seed| Some((seed.name(), seed.schedule(input, n)?)))
                .unzip()
        } else {
            (vec![], vec![])
        };
        let (starts, first_seed) = warm_starts_seeded(&mp, s, self.prev.as_ref(), &schedules);
        let left = input.time_limit_s - started.elapsed().as_secs_f64();
        let sol = solve_cycle(&mp, input.vehicle, s, left, &starts);
        let plan = match sol.plan {
            Some(mut p) => {
                // Which start each seed was (`incumbent_source` names the
                // start that won).
                for (k, name) in names.iter().enumerate() {
                    let at = (first_seed + k) as f64;
                    p.stats.extra.insert(format!("seed_start_{name}"), at);
                }
                if self.seeds_unavailable > 0 {
                    p.stats
                        .extra
                        .insert("seeds_unavailable".into(), self.seeds_unavailable as f64);
                }
                self.prev = Some(PreviousPlan {
                    t0_s: input.ego.time_s,
                    dt_s: dt,
                    gear: p.gear.clone(),
                });
                p
            }
            None => {
                // No incumbent: an "optimal" or "gap reached" tree without a
                // point is a numerical failure, the rest say why there is none.
                let status = match SolveStatus::from(sol.outcome.status) {
                    SolveStatus::Optimal | SolveStatus::GapReached => SolveStatus::NumericalFailure,
                    other => other,
                };
                let mut stats = base_stats(&sol.outcome);
                stats.extra.insert("fallback".into(), 1.0);
                self.prev = None;
                fallback_plan(input, &grid, status, stats)
            }
        };
        self.last = Some(mp);
        self.last_outcome = Some(sol.outcome);
        self.shifts
            .record(input.ego.time_s, input.ego.gear, plan.dt_s, &plan.gear);
        plan
    }
}
