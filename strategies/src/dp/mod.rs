//! `dp`: the offline optimum with perfect knowledge of the lead — the energy lower
//! bound of a scenario on the plant model. An explicitly labelled **oracle**: it
//! reads the whole true lead trajectory (`PlanInput::oracle`).
//!
//! * State: ego position (in a window that moves with the lead) and speed at every
//!   stage ([`grid`]), plus the engaged gear when shifts cost something.
//! * Control: the next speed node (constant acceleration over the stage) and gear.
//! * Stage cost: plant battery energy ([`stage_cost`]), built once per trip.
//! * Backward recursion on a consistent grid: every transition lands on a node, no
//!   interpolation ([`backward`]).
//! * Forward pass: a closed-loop policy lookup at the actual state ([`policy`]),
//!   used both to extract the DP trajectory at solve time and to answer every
//!   `plan()` call from wherever the plant really is.
//!
//! What the optimum is over, stated:
//! * controls: one constant acceleration per stage (1 s in both presets) on the
//!   speed grid, and a gear per stage; the MPC's 0.2 s control steps are richer;
//! * SOC frozen at its start value in the stage-cost table (it only moves the
//!   battery's power limits; the lookup simulates with the actual SOC);
//! * jerk only as a rate limit between stages at lookup (see [`policy`]);
//! * spacing: hard lower bound d_min + h_min v at every plant step, hard
//!   speed-dependent upper bound d_max(v) (see [`settings`]); a start outside the
//!   band is relaxed and recovered at a set rate;
//! * end: whole stages only, then the remainder (< one stage) at constant speed;
//!   the terminal condition (default: moving with the lead) at the last whole stage;
//! * signals are not modelled separately: the ego is bound to the true lead, which
//!   obeys them.

pub mod backward;
pub mod grid;
pub mod policy;
pub mod settings;
pub mod stage_cost;
mod strategy;

use crate::error::Error;
use crate::settings::Resolved;
pub use settings::{DpSettings, Terminal};
pub use strategy::Dp;

use backward::Values;
use ecoshift_models::plant::EgoState;
use ecoshift_models::scenario::Trajectory;
use ecoshift_models::Vehicle;
use grid::StateGrid;
use policy::{fallback, lookup, Choice, LookupCtx};
use serde::{Deserialize, Serialize};
use stage_cost::Transitions;
use std::time::Instant;

/// One stage of the DP trajectory (state at the stage start, command over it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DpStep {
    pub time_s: f64,
    pub pos_m: f64,
    pub speed_m_s: f64,
    pub gap_m: f64,
    pub accel_m_s2: f64,
    pub gear: usize,
    /// Plant energy of the stage [J].
    pub energy_j: f64,
    /// Smallest excess gap over the lower bound inside the stage [m].
    pub min_margin_m: f64,
    pub feasible: bool,
    pub jerk_relaxed: bool,
}

impl DpStep {
    /// The stage from `state` under `choice`, its gap to the lead at the start.
    fn new(
        state: &EgoState,
        lead_pos_m: f64,
        c: &Choice,
        feasible: bool,
        jerk_relaxed: bool,
    ) -> Self {
        DpStep {
            time_s: state.time_s,
            pos_m: state.pos_m,
            speed_m_s: state.speed_m_s,
            gap_m: lead_pos_m - state.pos_m,
            accel_m_s2: c.accel_m_s2,
            gear: c.gear,
            energy_j: c.energy_j,
            min_margin_m: c.min_margin_m,
            feasible,
            jerk_relaxed,
        }
    }
}

/// The offline DP's policy lookup: the true lead, stages priced on the plant,
/// no comfort price.
fn lookup_ctx<'a>(
    grid: &'a StateGrid,
    lead: &'a Trajectory,
    settings: &DpSettings,
    vehicle: &'a Vehicle,
) -> LookupCtx<'a> {
    LookupCtx {
        grid,
        vehicle,
        lead,
        shift_penalty_j: settings.shift_penalty_j,
        jerk_rate_limit: settings.jerk_rate_limit,
        cost: stage_cost::StageCost::Plant,
        accel_weight: 0.0,
    }
}

/// Size and timing of a solve.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DpSolveStats {
    pub stages: usize,
    pub speed_nodes: usize,
    pub position_nodes: usize,
    pub state_gears: usize,
    pub controls_per_state: usize,
    pub stage_cost_s: f64,
    pub backward_s: f64,
    pub forward_s: f64,
    /// Peak bytes held by value tables during the solve.
    pub value_bytes: usize,
    pub value_checkpointed: bool,
}

/// A solved trip: the value function and the trajectory extracted from it.
pub struct DpSolution {
    pub grid: StateGrid,
    pub settings: Resolved<DpSettings>,
    transitions: Transitions,
    values: Values,
    lead: Trajectory,
    /// The DP trajectory from the start, one entry per stage (plant-exact stages).
    pub trajectory: Vec<DpStep>,
    /// Value function at the start state [J], if feasible (exact if the start is a node).
    pub value_at_start_j: Option<f64>,
    /// Energy of the extracted trajectory [J]: the DP's prediction of the trip.
    pub predicted_energy_j: f64,
    pub stats: DpSolveStats,
}

/// Memory budget for keeping every stage's values (beyond it, checkpoints).
pub const VALUE_MEMORY_BUDGET_BYTES: usize = 256 << 20;

impl DpSolution {
    /// Solve the whole trip from `start` (on the plant's clock) behind `lead` up to `end_time_s`.
    pub fn solve(
        settings: &Resolved<DpSettings>,
        vehicle: &Vehicle,
        lead: &Trajectory,
        end_time_s: f64,
        start: EgoState,
    ) -> Result<DpSolution, Error> {
        let grid = StateGrid::new(
            settings,
            vehicle,
            lead,
            start.time_s,
            end_time_s,
            start.pos_m,
            start.speed_m_s,
        )?;
        let t = Instant::now();
        let transitions = Transitions::build(&grid, vehicle, start.soc);
        let stage_cost_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let values = Values::solve(&grid, &transitions, settings, VALUE_MEMORY_BUDGET_BYTES);
        let backward_s = t.elapsed().as_secs_f64();
        let mut sol = DpSolution {
            stats: DpSolveStats {
                stages: grid.n_stages(),
                speed_nodes: grid.nv,
                position_nodes: grid.nw,
                state_gears: grid.state_gears,
                controls_per_state: grid.n_off * grid.n_gears,
                stage_cost_s,
                backward_s,
                value_checkpointed: !values.is_whole(),
                ..Default::default()
            },
            grid,
            settings: settings.clone(),
            transitions,
            values,
            lead: lead.clone(),
            trajectory: vec![],
            value_at_start_j: None,
            predicted_energy_j: 0.0,
        };
        let t = Instant::now();
        let mut state = start;
        let mut peak = sol.values.bytes();
        for k in 0..sol.grid.n_stages() {
            let (mut c, ok) = sol.choose(vehicle, k, state);
            if k == 0 && ok {
                sol.value_at_start_j = Some(c.value_j);
            }
            // The trip may end inside the last stage: count only its steps before the end.
            let steps = sol.grid.steps_in_stage(k);
            if steps < sol.grid.substeps {
                let mut scratch = Vec::new();
                if let Some(e) = stage_cost::simulate_stage(
                    vehicle,
                    stage_cost::StageCost::Plant,
                    state,
                    c.accel_m_s2,
                    c.gear,
                    steps,
                    sol.grid.sub_dt,
                    &mut scratch,
                ) {
                    c.energy_j = e;
                }
            }
            let lead_pos = sol.lead.at(state.time_s).0;
            sol.trajectory
                .push(DpStep::new(&state, lead_pos, &c, ok, c.jerk_relaxed));
            sol.predicted_energy_j += c.energy_j;
            state = c.end;
            peak = peak.max(sol.values.bytes());
        }
        if let Some(c) = sol.tail(vehicle, state) {
            let lead_pos = sol.lead.at(state.time_s).0;
            let feasible = c.min_margin_m >= 0.0;
            sol.trajectory
                .push(DpStep::new(&state, lead_pos, &c, feasible, false));
            sol.predicted_energy_j += c.energy_j;
        }
        sol.stats.forward_s = t.elapsed().as_secs_f64();
        sol.stats.value_bytes = peak;
        Ok(sol)
    }

    /// Stage index for a plant time (re-plans are expected on stage boundaries).
    pub fn stage_of(&self, t: f64) -> usize {
        ((t - self.grid.t0) / self.grid.stage_s()).round().max(0.0) as usize
    }

    /// The policy's command for stage k from `state`, and whether it is feasible
    /// (otherwise it is the braking fallback).
    pub fn choose(&mut self, vehicle: &Vehicle, k: usize, state: EgoState) -> (Choice, bool) {
        if k >= self.grid.n_stages() {
            let ctx = self.ctx(vehicle);
            return match self.tail(vehicle, state) {
                Some(c) => (c, true),
                None => (fallback(&ctx, state), false),
            };
        }
        let next = self
            .values
            .stage(&self.grid, &self.transitions, &self.settings, k + 1);
        // Field by field: `next` holds `self.values` borrowed.
        let ctx = lookup_ctx(&self.grid, &self.lead, &self.settings, vehicle);
        match lookup(&ctx, k, state, next) {
            Some(c) => (c, true),
            None => (fallback(&ctx, state), false),
        }
    }

    fn ctx<'a>(&'a self, vehicle: &'a Vehicle) -> LookupCtx<'a> {
        lookup_ctx(&self.grid, &self.lead, &self.settings, vehicle)
    }

    /// The remainder of the trip after the last whole stage (< one stage): hold the
    /// speed in the engaged gear. `None` if there is no remainder.
    pub fn tail(&self, vehicle: &Vehicle, state: EgoState) -> Option<Choice> {
        let steps = self.grid.tail_steps();
        if steps == 0 {
            return None;
        }
        let mut states = Vec::new();
        let gears = std::iter::once(state.gear).chain(0..self.grid.n_gears);
        let (gear, energy) = gears
            .filter_map(|g| {
                stage_cost::simulate_stage(
                    vehicle,
                    stage_cost::StageCost::Plant,
                    state,
                    0.0,
                    g,
                    steps,
                    self.grid.sub_dt,
                    &mut states,
                )
                .map(|e| (g, e))
            })
            .next()?;
        let mut margin = f64::INFINITY;
        for st in &states {
            let gap = self.lead.at(st.time_s).0 - st.pos_m;
            margin = margin.min(gap - self.grid.d_min - self.grid.h_min * st.speed_m_s);
        }
        Some(Choice {
            accel_m_s2: 0.0,
            gear,
            energy_j: energy,
            value_j: energy,
            end: *states.last()?,
            min_margin_m: margin,
            jerk_relaxed: false,
        })
    }

    /// Roll the policy out from `state` for up to `stages` stages (stopping at the
    /// trip's end); returns the choices.
    pub fn rollout(
        &mut self,
        vehicle: &Vehicle,
        state: EgoState,
        stages: usize,
    ) -> Vec<(Choice, bool)> {
        let k0 = self.stage_of(state.time_s);
        let mut out = Vec::new();
        let mut s = state;
        for k in k0..(k0 + stages).min(self.grid.n_stages()) {
            let (c, ok) = self.choose(vehicle, k, s);
            s = c.end;
            out.push((c, ok));
        }
        if k0 + stages > self.grid.n_stages() {
            if let Some(c) = self.tail(vehicle, s) {
                out.push((c, true));
            }
        }
        out
    }

    /// Stages of the extracted trajectory on which the policy found no feasible
    /// command, and on which the jerk rate limit was dropped.
    pub fn counts(&self) -> (usize, usize) {
        (
            self.trajectory.iter().filter(|s| !s.feasible).count(),
            self.trajectory.iter().filter(|s| s.jerk_relaxed).count(),
        )
    }

    /// Value tables recomputed from checkpoints so far.
    pub fn recomputed_stages(&self) -> usize {
        self.values.recomputed_stages
    }
}
