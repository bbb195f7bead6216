//! The one closed loop: observe, predict, plan, apply on the plant.
//!
//! Every control period the loop builds the ego's [`Observation`] from the
//! scenario at the current time only, asks for the lead over the loop's
//! prediction grid, times `Strategy::prepare` (build) and `Strategy::plan`
//! (solve) separately, shows the plan to a [`LoopObserver`] (which may replace
//! it), and applies it on the plant in plant steps with `Plan::command_at`; each
//! command passes the observer first and each step is reported to it.
//!
//! The loop owns the timing, the stopping rule and the plant; what is done with
//! a plan, a command or a step is the observer's. The harness's run
//! (`ecoshift::sim`: the plan check and IDM fallback, the safety filter, the
//! recorded tables) and the strategies' synthetic loop (`mpc::testbed`: each
//! cycle's input kept for benchmarks) are two observers of this one loop, so
//! they cannot drift apart. Anything else that wants to see a run (a recorder
//! of plan inputs, a timer) watches it beside the run's own observer
//! ([`Observers`]) rather than wrapping the strategy.

use crate::grid::{Grid, LoopGrid};
use crate::plant::{Command, EgoState, Plant, StepRecord};
use crate::prediction::{LeadPrediction, Observation};
use crate::scenario::observe::observe;
use crate::scenario::Scenario;
use crate::strategy::{Plan, PlanInput, Strategy};
use crate::Vehicle;
use std::time::Instant;

/// Where a run starts and stops, and what each plan is given.
#[derive(Debug, Clone, Copy)]
pub struct LoopSpec {
    /// Control period, plant step and prediction grid.
    pub grid: LoopGrid,
    pub start: EgoState,
    /// The loop stops when the plant reaches this time (a last cycle is cut short).
    pub end_time_s: f64,
    /// Stop after this many control cycles (None: run to `end_time_s`).
    pub max_cycles: Option<usize>,
    /// Wall-clock budget handed to every `plan` call [s].
    pub time_limit_s: f64,
}

/// The ego at the scenario's start, in `gear`, with the battery's initial charge.
pub fn start_state(sc: &Scenario, vehicle: &Vehicle, gear: usize) -> EgoState {
    EgoState {
        time_s: sc.ego_start.time_s,
        pos_m: sc.ego_start.pos_m,
        speed_m_s: sc.ego_start.speed_m_s,
        accel_m_s2: 0.0,
        soc: vehicle.config.battery.initial_soc,
        gear,
    }
}

/// Wall-clock time of one cycle's `prepare` and `plan` calls [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanTiming {
    pub build_s: f64,
    pub solve_s: f64,
}

/// What a run does with what the loop produces. Only `on_plan` is required.
pub trait LoopObserver {
    /// Cycle `cycle`'s plan, before the plant runs it; the observer may replace it.
    fn on_plan(&mut self, cycle: usize, input: &PlanInput<'_>, plan: &mut Plan, timing: PlanTiming);

    /// The plan's command for the step starting at `before`; `Some` replaces it.
    fn on_command(&mut self, before: &EgoState, command: &Command, dt_s: f64) -> Option<Command> {
        let _ = (before, command, dt_s);
        None
    }

    /// One plant step from `before`; `replaced` if `on_command` replaced its command.
    fn on_step(&mut self, before: &EgoState, step: &StepRecord, replaced: bool) {
        let _ = (before, step, replaced);
    }
}

/// One observer that drives the run and others that only watch it, as one
/// [`LoopObserver`]: the run's own observer first, then the watchers in order.
///
/// A run's results must not depend on who watches it (recording the inputs a
/// strategy was given, timing its solves), so only `lead` may change what the
/// plant does. The watchers are told what is applied, not asked:
/// - `on_plan`: they see the plan as `lead` left it (e.g. the harness's IDM
///   fallback), through a copy, so a watcher that writes to it changes nothing;
/// - `on_command`: only `lead`'s replacement counts. The watchers are then shown
///   the command the plant will apply (the replacement, or the plan's), and what
///   they return is ignored. "First `Some` wins" would let a watcher replace a
///   command whenever `lead` does not (every step without a safety filter);
/// - `on_step`: everyone sees the step, with `replaced` as `lead` decided it.
pub struct Observers<'o, 'w> {
    pub lead: &'o mut dyn LoopObserver,
    pub watchers: &'o mut [&'w mut dyn LoopObserver],
}

impl LoopObserver for Observers<'_, '_> {
    fn on_plan(
        &mut self,
        cycle: usize,
        input: &PlanInput<'_>,
        plan: &mut Plan,
        timing: PlanTiming,
    ) {
        self.lead.on_plan(cycle, input, plan, timing);
        for w in self.watchers.iter_mut() {
            let mut shown = plan.clone();
            w.on_plan(cycle, input, &mut shown, timing);
        }
    }

    fn on_command(&mut self, before: &EgoState, command: &Command, dt_s: f64) -> Option<Command> {
        let replacement = self.lead.on_command(before, command, dt_s);
        let applied = replacement.as_ref().unwrap_or(command);
        for w in self.watchers.iter_mut() {
            let _ignored = w.on_command(before, applied, dt_s);
        }
        replacement
    }

    fn on_step(&mut self, before: &EgoState, step: &StepRecord, replaced: bool) {
        self.lead.on_step(before, step, replaced);
        for w in self.watchers.iter_mut() {
            w.on_step(before, step, replaced);
        }
    }
}

/// Run `strategy` on `sc` with `vehicle` as the plant; `predict` turns each
/// observation into the lead over the prediction grid. Returns the plant's
/// final state. A strategy that declares `needs_oracle` is given the scenario.
/// The loop stops early when the strategy reports a [`Strategy::fault`]; the
/// caller reads it, and calls [`Strategy::finish`].
pub fn run(
    sc: &Scenario,
    vehicle: &Vehicle,
    strategy: &mut dyn Strategy,
    predict: &mut dyn FnMut(&Observation, Grid) -> LeadPrediction,
    spec: &LoopSpec,
    observer: &mut dyn LoopObserver,
) -> EgoState {
    let g = spec.grid;
    let steps_per_cycle = (g.control_period_s / g.plant_dt_s).round() as usize;
    let end = spec.end_time_s - 1e-9;
    let oracle = strategy.needs_oracle().then_some(sc);
    let mut plant = Plant::new(vehicle, spec.start);
    strategy.begin(vehicle, spec.time_limit_s);
    let mut cycle = 0;
    while strategy.fault().is_none()
        && plant.state().time_s < end
        && spec.max_cycles.is_none_or(|m| cycle < m)
    {
        let ego = plant.state();
        let obs = observe(sc, ego.time_s, ego.pos_m, ego.speed_m_s);
        let lead = predict(&obs, g.prediction);
        let input = PlanInput {
            ego,
            lead: &lead,
            vehicle,
            signals: &obs.signals,
            time_limit_s: spec.time_limit_s,
            oracle,
        };
        let t0 = Instant::now();
        strategy.prepare(&input);
        let build_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let mut plan = strategy.plan(&input);
        let solve_s = t1.elapsed().as_secs_f64();
        if strategy.fault().is_some() {
            break;
        }
        observer.on_plan(cycle, &input, &mut plan, PlanTiming { build_s, solve_s });
        for k in 0..steps_per_cycle {
            if plant.state().time_s >= end {
                break;
            }
            let (accel_m_s2, gear, friction_brake_n) = plan.command_at(k as f64 * g.plant_dt_s);
            let planned = Command {
                accel_m_s2,
                gear,
                friction_brake_n,
            };
            let before = plant.state();
            let replacement = observer.on_command(&before, &planned, g.plant_dt_s);
            let step = plant.step(replacement.unwrap_or(planned), g.plant_dt_s);
            observer.on_step(&before, &step, replacement.is_some());
        }
        cycle += 1;
    }
    plant.state()
}
