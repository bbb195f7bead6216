//! Closed-loop policy lookup: the best stage command at the *actual* ego state.
//!
//! At stage k and any state (not only grid nodes) every admissible gear and every
//! speed node reachable within the acceleration bounds is tried: the stage is
//! simulated exactly on the plant from the actual state, checked against the true
//! lead at every plant step, and scored as its energy plus V_{k+1} at the state it
//! reaches (a node, unless the start was off the grid) (plus the shift penalty). So the first stage of every plan
//! is exact and only the cost-to-go is approximated, and a drift of the ego off the
//! DP trajectory is corrected at the next call instead of accumulating (open-loop
//! replay would keep commanding the grid trajectory's accelerations).
//!
//! Jerk: the value function has no acceleration in its state (that would multiply
//! the grid by the number of acceleration steps). The jerk bounds are enforced here
//! as a rate limit between stages, j_min stage <= a_k - a_{k-1} <= j_max stage,
//! against the acceleration the ego is actually doing; if no candidate satisfies it
//! the limit is dropped for that stage and counted. With 1 s stages and the
//! vehicles' +-3 m/s^3 this rarely binds.

use super::grid::{LeadPath, StateGrid};
use super::stage_cost::{simulate_stage, StageCost, Transitions, BIG_THRESHOLD};
use ecoshift_models::plant::EgoState;
use ecoshift_models::Vehicle;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    pub accel_m_s2: f64,
    pub gear: usize,
    /// Plant energy of this stage [J].
    pub energy_j: f64,
    /// Energy of this stage plus the interpolated cost-to-go [J].
    pub value_j: f64,
    /// The state the plant reaches at the end of the stage.
    pub end: EgoState,
    /// Smallest excess gap over the floor inside the stage [m] (>= 0).
    pub min_margin_m: f64,
    /// Whether the jerk rate limit had to be dropped for this stage.
    pub jerk_relaxed: bool,
}

/// V_k at position `p` and speed node j: exact on a node, else linear between the
/// two neighbouring position nodes (only off-grid starts and plant drift need it);
/// `None` if infeasible.
pub fn value_at(
    grid: &StateGrid,
    values: &[f32],
    k: usize,
    p: f64,
    j: usize,
    gs: usize,
) -> Option<f64> {
    let x = grid.slot(k, p);
    if !(x > -1e-6 && x < (grid.nw - 1) as f64 + 1e-6) {
        return None;
    }
    let x = x.clamp(0.0, (grid.nw - 1) as f64);
    let mut q = x.floor() as usize;
    let mut f = x - q as f64;
    if f > 1.0 - 1e-6 {
        q += 1;
        f = 0.0;
    }
    let base = grid.idx(j, gs, 0);
    let v0 = values[base + q];
    let v = if f < 1e-6 {
        v0
    } else {
        let v1 = values[base + q + 1];
        v0 + f as f32 * (v1 - v0)
    };
    (v < BIG_THRESHOLD).then_some(v as f64)
}

pub struct LookupCtx<'a> {
    pub grid: &'a StateGrid,
    pub vehicle: &'a Vehicle,
    /// The lead the band is checked against (the truth for `dp`, the prediction
    /// less β σ for `dp-mpc`).
    pub lead: &'a dyn LeadPath,
    pub shift_penalty_j: f64,
    pub jerk_rate_limit: bool,
    /// How a stage simulated from the actual state is priced.
    pub cost: StageCost,
    /// Comfort price w a^2 stage on a stage's acceleration [J / (m/s^2)^2 s]
    /// (0 for `dp`); must match what the value function was built with.
    pub accel_weight: f64,
}

impl LookupCtx<'_> {
    /// What a candidate stage is worth: its energy, the comfort price of its
    /// acceleration, the cost-to-go where it ends, and the shift penalty.
    fn stage_value(&self, energy_j: f64, accel: f64, cost_to_go: f64, shifts: bool) -> f64 {
        let pen = if shifts { self.shift_penalty_j } else { 0.0 };
        energy_j + self.accel_weight * accel * accel * self.grid.stage_s() + cost_to_go + pen
    }
}

/// The cheapest candidate of a stage, and the cheapest that keeps the jerk rate
/// limit against the ego's current acceleration (preferred when there is one).
/// A candidate must beat the best so far by 1e-6 J, so earlier ones win ties.
struct Best {
    jerk_lo: f64,
    jerk_hi: f64,
    accel_now: f64,
    jerk_rate_limit: bool,
    any: Option<Choice>,
    within_jerk: Option<Choice>,
}

impl Best {
    fn new(ctx: &LookupCtx<'_>, state: &EgoState) -> Self {
        let lim = &ctx.vehicle.config.limits;
        let dt = ctx.grid.stage_s();
        Best {
            jerk_lo: lim.jerk_min_m_s3 * dt - 1e-9,
            jerk_hi: lim.jerk_max_m_s3 * dt + 1e-9,
            accel_now: state.accel_m_s2,
            jerk_rate_limit: ctx.jerk_rate_limit,
            any: None,
            within_jerk: None,
        }
    }

    fn offer(&mut self, c: Choice) {
        let da = c.accel_m_s2 - self.accel_now;
        let jerk_ok = !self.jerk_rate_limit || (da >= self.jerk_lo && da <= self.jerk_hi);
        let better = |b: &Option<Choice>| b.is_none_or(|b| c.value_j < b.value_j - 1e-6);
        if jerk_ok && better(&self.within_jerk) {
            self.within_jerk = Some(c);
        }
        if better(&self.any) {
            self.any = Some(c);
        }
    }

    /// The choice: within the jerk limit if any candidate was, else the cheapest
    /// with the limit dropped (and marked so).
    fn finish(self) -> Option<Choice> {
        self.within_jerk.or(self.any.map(|c| Choice {
            jerk_relaxed: true,
            ..c
        }))
    }
}

/// The best command for stage k from `state`, given V_{k+1} (`next`).
pub fn lookup(ctx: &LookupCtx<'_>, k: usize, state: EgoState, next: &[f32]) -> Option<Choice> {
    let grid = ctx.grid;
    let veh = ctx.vehicle;
    let lim = &veh.config.limits;
    let (m, dt) = (grid.substeps, grid.stage_s());
    let v = state.speed_m_s.max(0.0);
    let t = state.time_s;
    let lead: Vec<f64> = (0..=m)
        .map(|n| ctx.lead.pos(t + n as f64 * grid.sub_dt))
        .collect();
    let j_lo = ((v + lim.accel_min_m_s2 * dt) / grid.dv - 1e-9)
        .ceil()
        .max(0.0) as usize;
    let j_hi = (((v + lim.accel_max_m_s2 * dt) / grid.dv + 1e-9).floor() as usize).min(grid.nv - 1);
    let cur_gear = state.gear.min(grid.n_gears - 1);
    // The engaged gear first, so that ties keep it.
    let gears = std::iter::once(cur_gear).chain((0..grid.n_gears).filter(|&g| g != cur_gear));
    let mut best = Best::new(ctx, &state);
    let mut states = Vec::with_capacity(m);
    for g in gears {
        for j in j_lo..=j_hi {
            let accel = (grid.v(j) - v) / dt;
            // Constant acceleration ends at pos + (v + v_j) stage / 2 (the plant
            // integrates it exactly): skip the simulation where V_{k+1} is infeasible.
            let p_end = state.pos_m + 0.5 * (v + grid.v(j)) * dt;
            if value_at(grid, next, k + 1, p_end, j, grid.state_gear(g)).is_none() {
                continue;
            }
            let Some(energy) =
                simulate_stage(veh, ctx.cost, state, accel, g, m, grid.sub_dt, &mut states)
            else {
                continue;
            };
            let mut margin = f64::INFINITY;
            for (n, st) in states.iter().enumerate() {
                let s = lead[n + 1] - st.pos_m - grid.d_min - grid.h_min * st.speed_m_s;
                margin = margin.min(s - grid.floor_at(k, n + 1));
            }
            if margin < -1e-9 {
                continue;
            }
            let end = *states.last().expect("at least one plant step");
            let Some(cost_to_go) = value_at(grid, next, k + 1, end.pos_m, j, grid.state_gear(g))
            else {
                continue;
            };
            best.offer(Choice {
                accel_m_s2: accel,
                gear: g,
                energy_j: energy,
                value_j: ctx.stage_value(energy, accel, cost_to_go, g != cur_gear),
                end,
                min_margin_m: margin.max(0.0),
                jerk_relaxed: false,
            });
        }
    }
    best.finish()
}

/// The same choice as [`lookup`] for a state exactly on speed node `i` at the
/// start of stage k, read from the transition table instead of simulating the
/// plant (the table *is* the plant's stage from that speed; energy does not depend
/// on position or time). A receding-horizon rollout lands on speed nodes after its
/// first stage, so only that stage needs the plant. `None` if nothing is feasible.
pub fn lookup_on_node(
    ctx: &LookupCtx<'_>,
    tr: &Transitions,
    k: usize,
    i: usize,
    state: EgoState,
    next: &[f32],
) -> Option<Choice> {
    let grid = ctx.grid;
    let (m, dt) = (grid.substeps, grid.stage_s());
    let t = state.time_s;
    let lead: Vec<f64> = (0..=m)
        .map(|n| ctx.lead.pos(t + n as f64 * grid.sub_dt))
        .collect();
    let floor: Vec<f64> = (0..=m).map(|n| grid.floor_at(k, n)).collect();
    let cur_gear = state.gear.min(grid.n_gears - 1);
    let gears = std::iter::once(cur_gear).chain((0..grid.n_gears).filter(|&g| g != cur_gear));
    let mut best = Best::new(ctx, &state);
    for o in 0..grid.n_off {
        let j = i as i64 + grid.off_min + o as i64;
        if j < 0 || j >= grid.nv as i64 || !tr.any[i * grid.n_off + o] {
            continue;
        }
        let j = j as usize;
        let mut margin = f64::INFINITY;
        for n in 1..=m {
            let (dx, vn) = tr.kin(grid, i, o, n);
            let s = lead[n] - (state.pos_m + dx) - grid.d_min - grid.h_min * vn;
            margin = margin.min(s - floor[n]);
        }
        if margin < -1e-9 {
            continue;
        }
        let (dx, v_end) = tr.kin(grid, i, o, m);
        let accel = (grid.v(j) - grid.v(i)) / dt;
        let end_pos = state.pos_m + dx;
        for g in gears.clone() {
            let e = tr.energy(grid, i, g, o);
            if e >= BIG_THRESHOLD {
                continue;
            }
            let Some(cost_to_go) = value_at(grid, next, k + 1, end_pos, j, grid.state_gear(g))
            else {
                continue;
            };
            best.offer(Choice {
                accel_m_s2: accel,
                gear: g,
                energy_j: e as f64,
                value_j: ctx.stage_value(e as f64, accel, cost_to_go, g != cur_gear),
                end: EgoState {
                    time_s: t + dt,
                    pos_m: end_pos,
                    speed_m_s: v_end,
                    accel_m_s2: accel,
                    soc: state.soc,
                    gear: g,
                },
                min_margin_m: margin.max(0.0),
                jerk_relaxed: false,
            });
        }
    }
    best.finish()
}

/// What to do when no candidate is feasible: brake as hard as allowed in the
/// engaged gear (the plant blends regen and friction), simulated for the record.
pub fn fallback(ctx: &LookupCtx<'_>, state: EgoState) -> Choice {
    let grid = ctx.grid;
    let lim = &ctx.vehicle.config.limits;
    let v = state.speed_m_s.max(0.0);
    let accel = if v > 0.0 {
        lim.accel_min_m_s2.max(-v / grid.stage_s())
    } else {
        0.0
    };
    let mut plant = ecoshift_models::plant::Plant::new(ctx.vehicle, state);
    let mut energy = 0.0;
    for _ in 0..grid.substeps {
        let r = plant.step(
            ecoshift_models::plant::Command {
                accel_m_s2: accel,
                gear: state.gear,
                friction_brake_n: 0.0,
            },
            grid.sub_dt,
        );
        energy += r.energy_j;
    }
    Choice {
        accel_m_s2: accel,
        gear: plant.state().gear,
        energy_j: energy,
        value_j: f64::INFINITY,
        end: plant.state(),
        min_margin_m: f64::NAN,
        jerk_relaxed: false,
    }
}
