//! `dp-mpc`: receding-horizon dynamic programming on the **predicted** lead, on
//! the plant's own powertrain models, with a gear per stage — look-ahead control
//! in the style of Hellström et al. (2009). Not an oracle: it reads only
//! `PlanInput::lead` (never `PlanInput::oracle`), like the MPCs.
//!
//! Every control period it solves the offline `dp`'s problem over the MPC horizon,
//! with the same code:
//! * grid ([`crate::dp::grid`]): stages of `stage_s`, speed nodes, ego positions
//!   on a consistent grid in a window that moves with the prediction, limited to
//!   the speeds reachable from the start; the gear in the state only when shifts
//!   cost something;
//! * spacing: the MPCs' band with the prediction's β σ, hard (see [`settings`]),
//!   checked at every plant step;
//! * stage cost ([`crate::dp::stage_cost`]): the plant's battery energy per
//!   (speed node, next speed node, gear), or the paper's fit (`paper-fit`); the
//!   table depends on neither time nor spacing, so it is built once (in
//!   `prepare`, timed as build) and reused every cycle;
//! * backward recursion ([`crate::dp::backward`]) from terminal values that
//!   price what the horizon leaves to its successors: the final gap at the cruise
//!   energy per metre, the kinetic energy short of (or above) the predicted
//!   lead's at 1 J/J (0.8 J/J); without them a receding horizon is myopic (it
//!   falls back or coasts down in every look-ahead and pays it back in the next);
//! * policy ([`crate::dp::policy`]): the first stage is simulated on the plant
//!   from the actual (off-grid) state; the rest of the plan is read off the
//!   table from the nodes the rollout lands on.
//!
//! The plan: one acceleration and gear per stage, repeated on the MPCs' 0.2 s
//! grid over the horizon; no commanded friction (the plant blends regen first).

pub mod settings;

use crate::error::Error;
pub use settings::DpMpcSettings;

use crate::dp::backward::{terminal_stage, Values};
use crate::dp::grid::{LeadPath, PredictedLead, StateGrid};
use crate::dp::policy::{fallback, lookup, lookup_on_node, Choice, LookupCtx};
use crate::dp::stage_cost::{StageCost, Transitions, BIG_THRESHOLD};
use crate::dp::{DpSettings, Terminal, VALUE_MEMORY_BUDGET_BYTES};
use crate::mpc::solution::fallback_plan;
use crate::settings::{resolve, Resolved};
use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::strategy::{Plan, PlanInput, SolveStats, SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use std::time::Instant;

/// The cached stage-cost table and what it was built for.
struct Table {
    vehicle: String,
    /// The acceleration limits its transitions span (widened in an emergency,
    /// [`crate::emergency`]).
    accel_limits: (f64, f64),
    soc: f64,
    transitions: Transitions,
    /// The same with the comfort price folded in (the backward recursion's costs).
    priced: Option<Transitions>,
    build_s: f64,
}

pub struct DpMpc {
    settings: Resolved<DpMpcSettings>,
    /// The DP of each horizon, and of the relaxed re-solve (free end, wider band).
    dp: Resolved<DpSettings>,
    relaxed: Resolved<DpSettings>,
    table: Option<Table>,
    /// The table of the other acceleration limits last used (emergency cycles
    /// come and go; each switch would otherwise rebuild).
    spare: Option<Table>,
    /// Table builds so far (1 per run unless the SOC drifts or the vehicle changes).
    pub table_builds: usize,
}

/// A prediction extended beyond its last sample at its last speed (`at` would
/// hold the position, i.e. a lead that stops dead at the end of the prediction).
struct Extended<'a>(PredictedLead<'a>);

impl LeadPath for Extended<'_> {
    fn pos(&self, t: f64) -> f64 {
        let p = self.0.prediction;
        let t_end = p.t0_s + (p.len() - 1) as f64 * p.dt_s;
        if t > t_end {
            self.0.pos(t_end) + self.0.speed(t_end) * (t - t_end)
        } else {
            self.0.pos(t)
        }
    }
    fn speed(&self, t: f64) -> f64 {
        self.0.speed(t)
    }
    fn band_cut(&self, t: f64) -> f64 {
        self.0.band_cut(t)
    }
    fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Why a cycle could not be planned from its input.
fn bad_input(input: &PlanInput<'_>) -> Option<String> {
    let e = input.ego;
    let l: &LeadPrediction = input.lead;
    if ![e.time_s, e.pos_m, e.speed_m_s, e.accel_m_s2, e.soc]
        .iter()
        .all(|v| v.is_finite())
        || e.speed_m_s < 0.0
    {
        return Some("ego state is not finite or has a negative speed".into());
    }
    if l.len() < 2
        || l.speed_m_s.len() != l.len()
        || l.sigma_pos_m.len() != l.len()
        || !(l.dt_s.is_finite() && l.dt_s > 0.0 && l.t0_s.is_finite())
        || !l.is_finite()
    {
        return Some(format!("lead prediction from `{}` is unusable", l.source));
    }
    None
}

impl DpMpc {
    pub fn new(settings: Resolved<DpMpcSettings>) -> Result<DpMpc, Error> {
        let strict = settings.dp_settings(settings.grid());
        let relaxed = DpSettings {
            terminal: Terminal::FREE,
            min_band_m: strict.min_band_m + settings.relaxed_extra_band_m,
            ..strict.clone()
        };
        let on = |s: DpSettings| resolve(s, &settings.grid().on);
        Ok(DpMpc {
            dp: on(strict)?,
            relaxed: on(relaxed)?,
            settings,
            table: None,
            spare: None,
            table_builds: 0,
        })
    }

    pub fn settings(&self) -> &Resolved<DpMpcSettings> {
        &self.settings
    }

    /// Build (or keep) the stage-cost table for this vehicle and SOC.
    fn ensure_table(&mut self, vehicle: &Vehicle, grid: &StateGrid, soc: f64) {
        let lim = &vehicle.config.limits;
        let accel_limits = (lim.accel_min_m_s2, lim.accel_max_m_s2);
        let tol = self.settings.soc_rebuild_tol;
        let fits = |t: &Option<Table>| {
            t.as_ref().is_some_and(|t| {
                t.vehicle == vehicle.name()
                    && t.accel_limits == accel_limits
                    && (t.soc - soc).abs() <= tol
            })
        };
        if fits(&self.table) {
            return;
        }
        if fits(&self.spare) {
            std::mem::swap(&mut self.table, &mut self.spare);
            return;
        }
        let t = Instant::now();
        let transitions = Transitions::build_with(grid, vehicle, soc, self.settings.cost_model);
        let w = self.settings.accel_weight;
        let priced = (w > 0.0).then(|| transitions.with_accel_price(grid, w));
        self.spare = self.table.take();
        self.table = Some(Table {
            vehicle: vehicle.name().to_owned(),
            accel_limits,
            soc,
            transitions,
            priced,
            build_s: t.elapsed().as_secs_f64(),
        });
        self.table_builds += 1;
    }

    /// The grid of this cycle (band and terminal from `dp`).
    fn grid(
        &self,
        dp: &Resolved<DpSettings>,
        input: &PlanInput<'_>,
        lead: &dyn LeadPath,
    ) -> Option<StateGrid> {
        let e = input.ego;
        let mut grid = StateGrid::new(
            dp,
            input.vehicle,
            lead,
            e.time_s,
            e.time_s + self.settings.grid().plan.horizon_s,
            e.pos_m,
            e.speed_m_s,
        )
        .ok()?;
        let lim = &input.vehicle.config.limits;
        grid.limit_to_reachable(e.speed_m_s, lim.accel_min_m_s2, lim.accel_max_m_s2);
        Some(grid)
    }

    /// The plan when no grid or solve succeeded. Closer than the band's lower
    /// edge d_min + h_min v (or without a usable prediction): brake at the
    /// vehicle's limit. Further back: the MIQP's safe fallback
    /// ([`fallback_plan`], constant-time-gap following of the predicted lead).
    /// Braking in that case too left the ego parked for good once it fell behind
    /// the band (cycles/udds three-speed: the gap grew past 2 km, and the position
    /// grid with it, until one cycle took minutes).
    fn safe_plan(&self, input: &PlanInput<'_>, status: SolveStatus) -> Plan {
        let grid = self.settings.grid();
        let e = input.ego;
        let gap = if input.lead.is_empty() {
            f64::NAN
        } else {
            input.lead.at(e.time_s).0 - e.pos_m
        };
        let floor = grid.spacing.d_min_m + grid.spacing.h_min_s * e.speed_m_s.max(0.0);
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(gap >= floor) {
            return self.braking_plan(input, status);
        }
        fallback_plan(input, grid, status, SolveStats::default())
    }

    fn braking_plan(&self, input: &PlanInput<'_>, status: SolveStatus) -> Plan {
        let lim = &input.vehicle.config.limits;
        let (n, dt) = (self.settings.grid().steps(), self.settings.grid().dt_s());
        let v = input.ego.speed_m_s;
        let accel = if v > 0.0 && v.is_finite() {
            lim.accel_min_m_s2
        } else {
            0.0
        };
        Plan {
            dt_s: dt,
            accel_m_s2: vec![accel; n],
            gear: vec![input.ego.gear.min(input.vehicle.n_gears() - 1); n],
            friction_brake_n: vec![0.0; n],
            status,
            stats: SolveStats::default(),
        }
    }
}

/// One solve of the horizon: the rollout's choices (None if the start is infeasible).
struct Solved {
    choices: Vec<(Choice, bool)>,
    states_per_stage: usize,
    backward_s: f64,
    rollout_s: f64,
}

/// What a metre of gap at the horizon's end costs later [J/m]: `weight` times the
/// plant's energy per metre of steady cruise at the predicted lead's final speed
/// (at least 5 m/s) in the best gear, from the table. Without it every horizon
/// would "save" the distance it falls back inside the band and the next ones
/// would pay it back (the receding horizon's myopia); with it, ending further
/// back is worth only what it really saves.
fn distance_price_j_per_m(grid: &StateGrid, tr: &Transitions, weight: f64) -> f64 {
    if weight <= 0.0 {
        return 0.0;
    }
    let i = ((grid.lead_speed_end.max(5.0) / grid.dv).round() as usize).clamp(1, grid.nv - 1);
    let o = (-grid.off_min) as usize;
    let e = (0..grid.n_gears)
        .map(|g| tr.energy(grid, i, g, o))
        .fold(f32::INFINITY, f32::min);
    if e >= BIG_THRESHOLD || !e.is_finite() {
        return 0.0;
    }
    weight * (e as f64 / (grid.v(i) * grid.stage_s())).max(0.0)
}

/// The horizon's terminal values: `dp`'s end condition (0 inside, BIG outside),
/// plus the final gap at `distance_weight` times the cruise price per metre, plus
/// the kinetic energy short of (`kinetic.0` J/J) or above (`kinetic.1` J/J) the
/// predicted lead's final speed.
fn terminal_values(
    grid: &StateGrid,
    dp: &DpSettings,
    tr: &Transitions,
    vehicle: &Vehicle,
    distance_weight: f64,
    kinetic: (f64, f64),
) -> Vec<f32> {
    let mut terminal = terminal_stage(grid, dp);
    let k = grid.n_stages();
    let price = distance_price_j_per_m(grid, tr, distance_weight);
    let lead = grid.lead_at_stage(k);
    let m = vehicle.mass();
    let v_ref = grid.lead_speed_end.max(0.0);
    for i in 0..grid.nv {
        let d_ke = 0.5 * m * (v_ref * v_ref - grid.v(i) * grid.v(i));
        let kin = if d_ke > 0.0 { kinetic.0 } else { kinetic.1 } * d_ke;
        for g in 0..grid.state_gears {
            for w in 0..grid.nw {
                let at = grid.idx(i, g, w);
                if terminal[at] < BIG_THRESHOLD {
                    terminal[at] += (kin + price * (lead - grid.pos(k, w))) as f32;
                }
            }
        }
    }
    terminal
}

#[allow(clippy::too_many_arguments)]
fn solve_horizon(
    dp: &DpSettings,
    cost: StageCost,
    distance_weight: f64,
    accel_weight: f64,
    kinetic: (f64, f64),
    grid: &StateGrid,
    tr: &Transitions,
    priced: &Transitions,
    vehicle: &Vehicle,
    lead: &dyn LeadPath,
    ego: EgoState,
) -> Option<Solved> {
    let t = Instant::now();
    let terminal = terminal_values(grid, dp, tr, vehicle, distance_weight, kinetic);
    let tr_plain = tr;
    let tr = priced;
    let mut values = Values::solve_from(grid, tr, dp, VALUE_MEMORY_BUDGET_BYTES, terminal);
    let backward_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let ctx = LookupCtx {
        grid,
        vehicle,
        lead,
        shift_penalty_j: dp.shift_penalty_j,
        jerk_rate_limit: dp.jerk_rate_limit,
        cost,
        accel_weight,
    };
    let first = lookup(&ctx, 0, ego, values.stage(grid, tr, dp, 1))?;
    let mut choices = vec![(first, true)];
    let mut state = first.end;
    for k in 1..grid.n_stages() {
        let next = values.stage(grid, tr, dp, k + 1);
        let node = (state.speed_m_s / grid.dv).round();
        let on_node = (state.speed_m_s - node * grid.dv).abs() < 1e-6 && node >= 0.0;
        let c = if on_node {
            lookup_on_node(&ctx, tr_plain, k, node as usize, state, next)
        } else {
            None
        }
        .or_else(|| lookup(&ctx, k, state, next));
        let (c, ok) = match c {
            Some(c) => (c, true),
            None => (fallback(&ctx, state), false),
        };
        choices.push((c, ok));
        state = c.end;
    }
    Some(Solved {
        choices,
        states_per_stage: grid.nv * grid.state_gears * grid.nw,
        backward_s,
        rollout_s: t.elapsed().as_secs_f64(),
    })
}

impl Strategy for DpMpc {
    fn prepare(&mut self, input: &PlanInput<'_>) {
        if bad_input(input).is_some() {
            return;
        }
        let lead = Extended(PredictedLead::new(input.lead, self.settings.beta));
        if let Some(grid) = self.grid(&self.dp, input, &lead) {
            self.ensure_table(input.vehicle, &grid, input.ego.soc);
        }
    }

    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        if bad_input(input).is_some() {
            return self.safe_plan(input, SolveStatus::Fallback);
        }
        let lead = Extended(PredictedLead::new(input.lead, self.settings.beta));
        let (strict, relaxed) = (self.dp.clone(), self.relaxed.clone());
        let Some(grid) = self.grid(&strict, input, &lead) else {
            return self.safe_plan(input, SolveStatus::Fallback);
        };
        self.ensure_table(input.vehicle, &grid, input.ego.soc);
        let table = self.table.as_ref().expect("built above");
        let tr = &table.transitions;
        let cost = self.settings.cost_model;
        let dw = self.settings.terminal_distance_weight;
        let aw = self.settings.accel_weight;
        let kin = (
            self.settings.terminal_kinetic_price_below,
            self.settings.terminal_kinetic_price_above,
        );
        let priced = table.priced.as_ref().unwrap_or(tr);
        let mut solved = solve_horizon(
            &strict,
            cost,
            dw,
            aw,
            kin,
            &grid,
            tr,
            priced,
            input.vehicle,
            &lead,
            input.ego,
        );
        let mut was_relaxed = false;
        if solved.is_none() {
            if let Some(g) = self.grid(&relaxed, input, &lead) {
                solved = solve_horizon(
                    &relaxed,
                    cost,
                    dw,
                    aw,
                    kin,
                    &g,
                    tr,
                    priced,
                    input.vehicle,
                    &lead,
                    input.ego,
                );
                was_relaxed = solved.is_some();
            }
        }
        let Some(s) = solved else {
            let mut plan = self.safe_plan(input, SolveStatus::Infeasible);
            plan.stats.extra.insert("dp_mpc_relaxed".into(), 1.0);
            return plan;
        };
        let plan_grid = self.settings.grid().plan;
        let per = (self.settings.stage_s / plan_grid.dt_s).round() as usize;
        let n = plan_grid.steps();
        let mut accel = Vec::with_capacity(n);
        let mut gear = Vec::with_capacity(n);
        for (c, _) in &s.choices {
            for _ in 0..per {
                accel.push(c.accel_m_s2);
                gear.push(c.gear);
            }
        }
        // Whole stages cover the horizon (validated); pad defensively.
        while accel.len() < n {
            accel.push(0.0);
            gear.push(*gear.last().unwrap_or(&input.ego.gear));
        }
        accel.truncate(n);
        gear.truncate(n);
        let first = s.choices[0].0;
        let mut stats = SolveStats {
            objective: Some(first.value_j),
            iterations: s.choices.len() as u64,
            ..Default::default()
        };
        let infeasible_stages = s.choices.iter().filter(|c| !c.1).count();
        let x = &mut stats.extra;
        x.insert("dp_mpc_value_j".into(), first.value_j);
        x.insert("dp_mpc_first_stage_energy_j".into(), first.energy_j);
        x.insert("dp_mpc_backward_s".into(), s.backward_s);
        x.insert("dp_mpc_rollout_s".into(), s.rollout_s);
        x.insert("dp_mpc_states_per_stage".into(), s.states_per_stage as f64);
        x.insert("dp_mpc_table_build_s".into(), table.build_s);
        x.insert("dp_mpc_relaxed".into(), f64::from(u8::from(was_relaxed)));
        x.insert("dp_mpc_infeasible_stages".into(), infeasible_stages as f64);
        x.insert(
            "dp_mpc_jerk_relaxed".into(),
            f64::from(u8::from(first.jerk_relaxed)),
        );
        Plan {
            dt_s: plan_grid.dt_s,
            accel_m_s2: accel,
            gear,
            friction_brake_n: vec![0.0; n],
            status: SolveStatus::Optimal,
            stats,
        }
    }
}
