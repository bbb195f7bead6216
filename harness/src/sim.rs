//! A harness run of the closed loop: the experiment's `[loop]` settings, and
//! what the harness does with the one loop of [`ecoshift_models::closed_loop`]
//! (observe, predict, plan, apply): it checks each plan (an unusable one is
//! replaced by the IDM fallback, and recorded so) and, with `[loop]
//! safety_filter` on, passes every step's command through the [`crate::safety`]
//! filter, which reads only the ego's measurements. Energy, safety and comfort come from the
//! plant's steps and the *true* lead (and true signal states), never from a
//! controller.

use crate::registry::fallback_plan;
use crate::safety::SafetyFilter;
use ecoshift_models::closed_loop::{self, LoopObserver, LoopSpec, PlanTiming};
use ecoshift_models::grid::{Grid, LoopGrid, SpacingLimits};
use ecoshift_models::plant::{Command, EgoState, StepRecord};
use ecoshift_models::prediction::Predictor;
use ecoshift_models::scenario::observe::observe;
use ecoshift_models::scenario::{Phase, Scenario};
use ecoshift_models::strategy::{Artifact, Plan, PlanInput, SolveStatus, Strategy};
use ecoshift_models::Vehicle;
use serde::{Deserialize, Serialize};

/// Loop timing; defaults are the paper's.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoopSettings {
    pub control_period_s: f64,
    pub plant_dt_s: f64,
    pub horizon_s: f64,
    pub prediction_dt_s: f64,
    /// Real-time budget per solve [s]; passed to strategies as their time limit.
    pub budget_s: f64,
    /// Stop after this many control cycles (instance export; None = whole run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_cycles: Option<usize>,
    /// Pass every plant step's command through the safety filter
    /// ([`crate::safety`]). Off by default, so the existing experiments (and their
    /// run keys: it is not serialized when off) are unchanged; `stress` turns it on.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub safety_filter: bool,
    /// Minimum spacing [m] every strategy plans with (unless it keeps a larger
    /// one explicitly) and violations are counted against. Serialized only when
    /// it differs from the paper's, so existing run keys are unchanged.
    #[serde(skip_serializing_if = "is_paper_d_min")]
    pub d_min_m: f64,
    /// Minimum time headway [s], as `d_min_m`.
    #[serde(skip_serializing_if = "is_paper_h_min")]
    pub h_min_s: f64,
}

fn is_paper_d_min(v: &f64) -> bool {
    *v == SpacingLimits::PAPER.d_min_m
}
fn is_paper_h_min(v: &f64) -> bool {
    *v == SpacingLimits::PAPER.h_min_s
}

impl Default for LoopSettings {
    fn default() -> Self {
        let g = LoopGrid::PAPER;
        LoopSettings {
            control_period_s: g.control_period_s,
            plant_dt_s: g.plant_dt_s,
            horizon_s: g.prediction.horizon_s,
            prediction_dt_s: g.prediction.dt_s,
            budget_s: 1.0,
            max_cycles: None,
            safety_filter: false,
            d_min_m: g.spacing.d_min_m,
            h_min_s: g.spacing.h_min_s,
        }
    }
}

impl LoopSettings {
    /// The grid and spacing every strategy, the predictor and the metrics share.
    pub fn grid(&self) -> LoopGrid {
        LoopGrid {
            control_period_s: self.control_period_s,
            plant_dt_s: self.plant_dt_s,
            prediction: Grid {
                horizon_s: self.horizon_s,
                dt_s: self.prediction_dt_s,
            },
            spacing: self.spacing(),
        }
    }
    pub fn spacing(&self) -> SpacingLimits {
        SpacingLimits {
            d_min_m: self.d_min_m,
            h_min_s: self.h_min_s,
        }
    }
}

/// One control cycle's outcome.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CycleRecord {
    pub cycle: usize,
    pub time_s: f64,
    pub build_s: f64,
    pub solve_s: f64,
    pub status: SolveStatus,
    /// The harness replaced an unusable plan (non-finite or empty) by its fallback.
    pub harness_fallback: bool,
    pub objective: Option<f64>,
    pub nodes: u64,
    pub relaxations: u64,
    pub iterations: u64,
    /// Inner QP iterations (SQP strategies: summed over the cycle's step QPs).
    #[serde(default)]
    pub qp_iterations: Option<u64>,
    pub mip_gap: Option<f64>,
    pub mccormick_gap_max_w: Option<f64>,
    pub mccormick_gap_median_w: Option<f64>,
    pub slack_active_steps: Option<u32>,
    pub planned_gear: usize,
    /// Plant steps of this cycle whose command the safety filter replaced.
    #[serde(default)]
    pub safety_interventions: u32,
}

/// A plant step with the true lead alongside.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StepRow {
    #[serde(flatten)]
    pub step: StepRecord,
    pub lead_pos_m: f64,
    pub lead_speed_m_s: f64,
    /// Bumper-to-bumper spacing to the true lead [m].
    pub gap_m: f64,
    /// gap / speed [s] (infinite at standstill).
    pub headway_s: f64,
    /// The safety filter replaced the plan's command on this step.
    #[serde(default)]
    pub safety_override: bool,
    /// The ego's front crossed a stop line while that signal was red at both ends
    /// of the step (true signal states; crossing on yellow is allowed).
    #[serde(default)]
    pub ran_red: bool,
}

pub struct RunTrace {
    pub start: EgoState,
    pub steps: Vec<StepRow>,
    pub cycles: Vec<CycleRecord>,
    /// The strategy's [`Strategy::fault`], which ended the run early.
    pub fault: Option<String>,
    /// Files the strategy asked to keep in the run's folder ([`Strategy::finish`]).
    pub artifacts: Vec<Artifact>,
}

/// Run `strategy` on `sc` through the one closed loop
/// ([`ecoshift_models::closed_loop`]), recording every cycle and plant step.
pub fn run_closed_loop(
    sc: &Scenario,
    vehicle: &Vehicle,
    strategy: &mut dyn Strategy,
    predictor: &mut dyn Predictor,
    settings: &LoopSettings,
) -> RunTrace {
    run_closed_loop_observed(sc, vehicle, strategy, predictor, settings, &mut [])
}

/// [`run_closed_loop`], with `watchers` shown every cycle's input and plan, every
/// command and every plant step after the harness's own observer (plan check,
/// safety filter, the recorded tables), in order.
/// They only watch ([`closed_loop::Observers`]): the trace is the same with or
/// without them.
pub fn run_closed_loop_observed(
    sc: &Scenario,
    vehicle: &Vehicle,
    strategy: &mut dyn Strategy,
    predictor: &mut dyn Predictor,
    settings: &LoopSettings,
    watchers: &mut [&mut dyn LoopObserver],
) -> RunTrace {
    let gear0 = crate::registry::initial_gear(vehicle, sc.ego_start.speed_m_s);
    let spec = LoopSpec {
        grid: settings.grid(),
        start: closed_loop::start_state(sc, vehicle, gear0),
        end_time_s: sc.end_time_s,
        max_cycles: settings.max_cycles,
        time_limit_s: settings.budget_s,
    };
    let mut recorder = Recorder {
        sc,
        grid: settings.grid(),
        n_gears: vehicle.n_gears(),
        filter: settings
            .safety_filter
            .then(|| SafetyFilter::new(vehicle, settings.spacing())),
        steps: Vec::new(),
        cycles: Vec::new(),
    };
    closed_loop::run(
        sc,
        vehicle,
        strategy,
        &mut |obs, g| predictor.predict(obs, g.horizon_s, g.dt_s),
        &spec,
        &mut closed_loop::Observers {
            lead: &mut recorder,
            watchers,
        },
    );
    RunTrace {
        start: spec.start,
        steps: recorder.steps,
        cycles: recorder.cycles,
        fault: strategy.fault(),
        artifacts: strategy.finish(),
    }
}

/// The harness's observer of the loop: checks each plan (an unusable one is
/// replaced by the IDM fallback, and recorded so), filters commands when the
/// safety filter is on, and records cycles and steps against the *true* lead and
/// signal states.
struct Recorder<'a> {
    sc: &'a Scenario,
    grid: LoopGrid,
    n_gears: usize,
    filter: Option<SafetyFilter>,
    steps: Vec<StepRow>,
    cycles: Vec<CycleRecord>,
}

impl LoopObserver for Recorder<'_> {
    fn on_plan(&mut self, cycle: usize, input: &PlanInput<'_>, plan: &mut Plan, t: PlanTiming) {
        let usable = plan_is_usable(plan, self.n_gears);
        if !usable {
            let status = plan.status;
            *plan = fallback_plan(input, &self.grid);
            plan.status = if status.is_success() {
                SolveStatus::NumericalFailure
            } else {
                status
            };
        }
        self.cycles.push(CycleRecord {
            cycle,
            time_s: input.ego.time_s,
            build_s: t.build_s,
            solve_s: t.solve_s,
            status: plan.status,
            harness_fallback: !usable,
            objective: plan.stats.objective,
            nodes: plan.stats.nodes,
            relaxations: plan.stats.relaxations,
            iterations: plan.stats.iterations,
            qp_iterations: plan.stats.extra.get("qp_iterations").map(|&v| v as u64),
            mip_gap: plan.stats.mip_gap,
            mccormick_gap_max_w: plan.stats.mccormick_gap_max_w,
            mccormick_gap_median_w: plan.stats.mccormick_gap_median_w,
            slack_active_steps: plan.stats.slack_active_steps,
            planned_gear: plan.gear.first().copied().unwrap_or(input.ego.gear),
            safety_interventions: 0,
        });
    }

    fn on_command(&mut self, before: &EgoState, cmd: &Command, dt_s: f64) -> Option<Command> {
        let filter = self.filter.as_mut()?;
        let o = observe(self.sc, before.time_s, before.pos_m, before.speed_m_s);
        let over = filter.check(before, o.preceding, &o.signals, cmd.accel_m_s2, dt_s)?;
        if let Some(c) = self.cycles.last_mut() {
            c.safety_interventions += 1;
        }
        Some(Command {
            accel_m_s2: over.accel_m_s2,
            gear: cmd.gear,
            friction_brake_n: cmd.friction_brake_n.max(over.friction_brake_n),
        })
    }

    fn on_step(&mut self, before: &EgoState, rec: &StepRecord, replaced: bool) {
        let sc = self.sc;
        let (lp, lv) = sc.lead.at(rec.time_s);
        let gap = lp - rec.pos_m;
        self.steps.push(StepRow {
            step: *rec,
            lead_pos_m: lp,
            lead_speed_m_s: lv,
            gap_m: gap,
            headway_s: if rec.speed_m_s > 0.1 {
                gap / rec.speed_m_s
            } else {
                f64::INFINITY
            },
            safety_override: replaced,
            ran_red: ran_red(sc, before.time_s, before.pos_m, rec.time_s, rec.pos_m),
        });
    }
}

/// Whether the ego's front went from before a stop line to at or past it in a step
/// with the signal red at both ends (the rule validation applies to SUMO's cars).
fn ran_red(sc: &Scenario, t0: f64, x0: f64, t1: f64, x1: f64) -> bool {
    let red = |s: &ecoshift_models::scenario::Signal, t| s.phase_at(t) == Some(Phase::Red);
    sc.signals
        .iter()
        .any(|s| x0 < s.pos_m && s.pos_m <= x1 && red(s, t0) && red(s, t1))
}

pub fn plan_is_usable(plan: &Plan, n_gears: usize) -> bool {
    !plan.accel_m_s2.is_empty()
        && plan.dt_s > 0.0
        && plan.gear.len() == plan.accel_m_s2.len()
        && plan.friction_brake_n.len() == plan.accel_m_s2.len()
        && plan
            .accel_m_s2
            .iter()
            .chain(&plan.friction_brake_n)
            .all(|v| v.is_finite())
        && plan.gear.iter().all(|&g| g < n_gears)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::{PredictorKind, StrategyKind};
    use ecoshift_models::scenario::manifest::load_scenario;
    use std::path::PathBuf;

    /// Watches a run and tries to change it at every turn: a plan it wipes, a
    /// command it replaces by full throttle.
    #[derive(Default)]
    struct Meddler {
        cycles: Vec<(usize, f64)>,
        commands: usize,
        steps: Vec<(f64, bool)>,
    }

    impl LoopObserver for Meddler {
        fn on_plan(&mut self, cycle: usize, input: &PlanInput<'_>, plan: &mut Plan, _: PlanTiming) {
            self.cycles.push((cycle, input.ego.time_s));
            plan.accel_m_s2.fill(3.0);
        }
        fn on_command(&mut self, _: &EgoState, c: &Command, _: f64) -> Option<Command> {
            self.commands += 1;
            Some(Command {
                accel_m_s2: 3.0,
                ..*c
            })
        }
        fn on_step(&mut self, _: &EgoState, step: &StepRecord, replaced: bool) {
            self.steps.push((step.time_s, replaced));
        }
    }

    /// The follower behind an emergency brake with the safety filter on, so the
    /// harness's own observer does replace commands; `watchers` watch.
    fn run(watchers: &mut [&mut dyn LoopObserver]) -> RunTrace {
        let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let sc =
            load_scenario(&repo.join("scenarios/stress/emergency-brake/manifest.toml")).unwrap();
        let veh = Vehicle::load(&repo.join("vehicles/three-speed.toml")).unwrap();
        let ls = LoopSettings {
            safety_filter: true,
            ..LoopSettings::default()
        };
        let mut strategy = StrategyKind::Follower
            .build(&toml::Table::new(), &ls.grid())
            .unwrap();
        let mut pred = PredictorKind::ConstantSpeed.build(&sc);
        run_closed_loop_observed(&sc, &veh, strategy.as_mut(), pred.as_mut(), &ls, watchers)
    }

    /// Everything in the trace but the wall-clock timings, exactly (`{:?}` prints
    /// every f64 so that it reads back to the same value).
    fn untimed(t: &RunTrace) -> String {
        let cycles: Vec<CycleRecord> = t
            .cycles
            .iter()
            .map(|c| CycleRecord {
                build_s: 0.0,
                solve_s: 0.0,
                ..c.clone()
            })
            .collect();
        format!("{:?} {:?} {cycles:?} {:?}", t.start, t.steps, t.fault)
    }

    #[test]
    fn a_watcher_sees_every_cycle_and_step_and_changes_nothing() {
        let alone = run(&mut []);
        let (mut a, mut b) = (Meddler::default(), Meddler::default());
        let watched = run(&mut [&mut a, &mut b]);
        assert_eq!(untimed(&watched), untimed(&alone));
        assert!(
            alone.steps.iter().any(|s| s.safety_override),
            "the filter never acted: the test would not show that watchers cannot replace"
        );
        for w in [&a, &b] {
            let cycles: Vec<_> = alone.cycles.iter().map(|c| (c.cycle, c.time_s)).collect();
            assert_eq!(w.cycles, cycles);
            let steps: Vec<_> = alone
                .steps
                .iter()
                .map(|s| (s.step.time_s, s.safety_override))
                .collect();
            assert_eq!(w.steps, steps);
            assert_eq!(w.commands, alone.steps.len());
        }
    }
}
