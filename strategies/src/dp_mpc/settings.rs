//! Settings of `dp-mpc`, with their defaults and reasons, and the named presets.
//!
//! The grid keys mean what they mean for the offline `dp` (they are passed to its
//! [`DpSettings`]), so a `dp-mpc` grid and a `dp` grid with the same keys are the
//! same grid. The spacing band is the MPCs': d_min + h_min v + β σ ≤ gap and
//! gap + β σ ≤ d_max(v), *hard*, with `dp`'s speed-dependent ceiling d_max(v) =
//! max(d_max, d_min + h_min v + 2 β σ + min_band) (the band never narrows below
//! `min_band_m`) and its start relaxation (a start outside the band relaxes the
//! violated bound to the start, tightened back at `recovery_rate_m_s`). If the
//! predicted band cannot be kept over the whole horizon, the cycle is re-solved
//! once with the terminal condition dropped and the band widened by
//! `relaxed_extra_band_m`; only if that fails too does it brake (status
//! `infeasible`).

use crate::dp::settings::check_stage;
use crate::dp::stage_cost::StageCost;
use crate::dp::{DpSettings, Terminal};
use crate::error::Error;
use crate::settings::{or_loop, spacing_on, whole, PlanGrid, StrategySettings};
use ecoshift_models::grid::{Grid, LoopGrid};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DpMpcSettings {
    /// Look-ahead [s]; none (default) = the loop's (the MPCs' 10 s). A whole
    /// number of stages; may only be shorter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub horizon_s: Option<f64>,
    /// DP stage length [s] (default 1 s: one control period); a whole multiple of
    /// the loop's plant step that divides its control period, and no finer than
    /// the prediction (the DP samples it at its stages).
    pub stage_s: f64,
    /// Speed grid spacing [m/s] (default 0.2: 0.2 m/s² acceleration steps at 1 s
    /// stages and 0.1 m position steps, `dp`'s coarse grid).
    pub speed_step_m_s: f64,
    /// Step of the returned plan [s]; none (default) = the loop's prediction
    /// step (the MPCs' 0.2 s). Divides `stage_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan_dt_s: Option<f64>,
    /// Confidence factor on the prediction's σ (the MPCs' β = 1).
    pub beta: f64,
    /// Spacing; none (default) = the loop's. May only be larger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_min_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h_min_s: Option<f64>,
    pub d_max_m: f64,
    /// Smallest band width kept (speed-dependent d_max, as in `dp`) [m].
    pub min_band_m: f64,
    /// Penalty per gear change [J]; 0 (default, as in the plant) keeps the gear out
    /// of the DP state, > 0 adds it.
    pub shift_penalty_j: f64,
    /// Rate at which a violated start bound is tightened back [m/s].
    pub recovery_rate_m_s: f64,
    /// Hard end condition besides the band (default: none; the end speed is
    /// priced instead, see `terminal_kinetic_price_*`). A speed tolerance below
    /// half a speed step is raised to it, so some node always qualifies. An end
    /// speed that is free *and* unpriced lets every look-ahead spend the ego's
    /// kinetic energy (0.5 m/s at 15 m/s is ~12 kJ, two seconds of cruising)
    /// and the next re-accelerate; a tight one (the nearest node to the
    /// predicted lead speed) makes the ego brake for every stop the predictor
    /// foresees: on paper-sumo/run-01 with `ukf-pw` 149 Wh/km single-speed
    /// against 142 with the priced free end.
    pub terminal: Terminal,
    /// Price of the final gap, as a multiple of the plant's energy per metre of
    /// steady cruise at the predicted lead's final speed (1 = default; 0 = the
    /// offline `dp`'s terminal, band only, which a receding horizon exploits by
    /// falling back in every look-ahead and catching up in the next).
    pub terminal_distance_weight: f64,
    /// Price of the final kinetic energy short of the predicted lead's,
    /// ½ m (v_lead² − v²) > 0, in J per J (default 1: re-accelerating costs at
    /// least that), and of any excess (< 0; default 0.8: what regenerating back
    /// recovers through motor and battery). 0, 0 = not priced (hold the end
    /// speed with `terminal` instead).
    pub terminal_kinetic_price_below: f64,
    pub terminal_kinetic_price_above: f64,
    /// Comfort price w a^2 per second of acceleration a [J / (m/s^2)^2 s], added
    /// to the plant energy in the DP's cost (the MPCs' w2 / w1 = 500; 0 = energy
    /// only, as the offline `dp`).
    pub accel_weight: f64,
    /// Jerk bounds as a rate limit between stages (see `dp::policy`).
    pub jerk_rate_limit: bool,
    /// Stage energy from the plant (default) or from the paper's P_drv fit.
    pub cost_model: StageCost,
    /// The transition table is built once (SOC frozen, as in `dp`) and rebuilt
    /// when the SOC has moved by more than this.
    pub soc_rebuild_tol: f64,
    /// Extra band width of the relaxed re-solve [m].
    pub relaxed_extra_band_m: f64,
}

impl Default for DpMpcSettings {
    fn default() -> Self {
        DpMpcSettings {
            horizon_s: None,
            stage_s: 1.0,
            speed_step_m_s: 0.2,
            plan_dt_s: None,
            beta: 1.0,
            d_min_m: None,
            h_min_s: None,
            d_max_m: 40.0,
            min_band_m: 10.0,
            shift_penalty_j: 0.0,
            recovery_rate_m_s: 1.0,
            terminal: Terminal::FREE,
            terminal_distance_weight: 1.0,
            terminal_kinetic_price_below: 1.0,
            terminal_kinetic_price_above: 0.8,
            accel_weight: 0.0,
            jerk_rate_limit: true,
            cost_model: StageCost::Plant,
            soc_rebuild_tol: 0.05,
            relaxed_extra_band_m: 20.0,
        }
    }
}

impl DpMpcSettings {
    /// Named presets: `default`; `coarse` (0.4 m/s speed steps), `fine` (0.1 m/s),
    /// `paper-fit` (stage cost from the paper's P_drv fit instead of the plant).
    pub fn preset(name: &str) -> Option<Self> {
        let d = Self::default();
        Some(match name {
            "default" => d,
            "coarse" => DpMpcSettings {
                speed_step_m_s: 0.4,
                ..d
            },
            "fine" => DpMpcSettings {
                speed_step_m_s: 0.1,
                ..d
            },
            "paper-fit" => DpMpcSettings {
                cost_model: StageCost::PaperFit,
                ..d
            },
            _ => return None,
        })
    }

    pub const PRESETS: &'static [&'static str] = &["default", "coarse", "fine", "paper-fit"];

    /// The offline DP's settings for this grid and band on `grid` (what these
    /// settings resolved to).
    pub fn dp_settings(&self, grid: &PlanGrid) -> DpSettings {
        DpSettings {
            stage_s: self.stage_s,
            speed_step_m_s: self.speed_step_m_s,
            d_min_m: Some(grid.spacing.d_min_m),
            h_min_s: Some(grid.spacing.h_min_s),
            d_max_m: self.d_max_m,
            min_band_m: self.min_band_m,
            shift_penalty_j: self.shift_penalty_j,
            recovery_rate_m_s: self.recovery_rate_m_s,
            terminal: Terminal {
                speed_tol_m_s: self
                    .terminal
                    .speed_tol_m_s
                    .map(|t| t.max(0.5 * self.speed_step_m_s + 1e-9)),
                ..self.terminal
            },
            plan_horizon_s: Some(grid.plan.horizon_s),
            jerk_rate_limit: self.jerk_rate_limit,
        }
    }

    /// Every value but the grid's, on the grid these settings resolved to.
    pub fn validate(&self, grid: &PlanGrid) -> Result<(), Error> {
        // The DP's own checks, named by this table's fields.
        self.dp_settings(grid).validate().map_err(|e| match e {
            Error::Setting { field, reason } if field == "plan_horizon_s" => {
                Error::setting("horizon_s", reason)
            }
            e => e,
        })?;
        for (field, v) in [
            ("beta", self.beta),
            ("terminal_distance_weight", self.terminal_distance_weight),
            (
                "terminal_kinetic_price_below",
                self.terminal_kinetic_price_below,
            ),
            (
                "terminal_kinetic_price_above",
                self.terminal_kinetic_price_above,
            ),
            ("accel_weight", self.accel_weight),
            ("soc_rebuild_tol", self.soc_rebuild_tol),
            ("relaxed_extra_band_m", self.relaxed_extra_band_m),
        ] {
            crate::settings::non_negative(field, v)?;
        }
        Ok(())
    }
}

impl StrategySettings for DpMpcSettings {
    /// The plan is the horizon at `plan_dt_s`; the stages sample the prediction.
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        let horizon_s = or_loop(self.horizon_s, g.prediction.horizon_s);
        check_stage(g, "stage_s", self.stage_s)?;
        g.check_planning_grid(
            ["horizon_s", "stage_s"],
            Grid {
                horizon_s,
                dt_s: self.stage_s,
            },
        )?;
        if !whole(horizon_s / self.stage_s) {
            return Err(Error::setting(
                "horizon_s",
                format!(
                    "expected a whole number of stages of stage_s = {} s, found {} s",
                    self.stage_s, horizon_s
                ),
            ));
        }
        let plan_dt_s = or_loop(self.plan_dt_s, g.prediction.dt_s);
        crate::settings::positive("plan_dt_s", plan_dt_s)?;
        if !whole(self.stage_s / plan_dt_s) {
            return Err(Error::setting(
                "plan_dt_s",
                format!(
                    "expected a step that divides stage_s = {} s, found {} s",
                    self.stage_s, plan_dt_s
                ),
            ));
        }
        Ok(PlanGrid {
            plan: Grid {
                horizon_s,
                dt_s: plan_dt_s,
            },
            spacing: spacing_on(g, "", [self.d_min_m, self.h_min_s])?,
            on: *g,
        })
    }
    fn validate_on(&self, grid: &PlanGrid) -> Result<(), Error> {
        self.validate(grid)
    }
}
