//! Settings of the `dp` strategy: grid resolutions, the spacing band, the terminal
//! condition, and the two presets (`coarse`, `fine`) used to show convergence.
//!
//! The spacing band is the MPC's: d_min + h_min v <= gap <= d_max. With the paper's
//! d_max = 40 m that band is empty above ~23 m/s, so the DP uses the
//! documented speed-dependent ceiling d_max(v) = max(d_max, d_min + h_min v + min_band)
//! as a *hard* upper bound; the lower bound is always hard.

use crate::error::Error;
use crate::settings::{
    non_negative, or_loop, positive, spacing_on, PlanGrid, Resolved, StrategySettings,
};
use ecoshift_models::grid::{Grid, LoopGrid};
use serde::{Deserialize, Serialize};

/// What the trip's final state must satisfy (besides the spacing band).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Terminal {
    /// Largest |v_N - v_lead(t_N)| [m/s]; `None` leaves the final speed free.
    pub speed_tol_m_s: Option<f64>,
    /// Largest final excess gap s_N = gap - (d_min + h_min v) [m]; `None` = band only.
    pub max_excess_gap_m: Option<f64>,
}

impl Terminal {
    /// Only the spacing band. The DP then ends the trip by regenerating and coasting
    /// on its kinetic energy while the lead drives on (worth tens of kJ, ~35 % of a
    /// 60 s cruise), which no causal strategy does because none knows when the
    /// recording stops.
    pub const FREE: Terminal = Terminal {
        speed_tol_m_s: None,
        max_excess_gap_m: None,
    };
    /// The default: end moving with the lead, |v_N - v_lead(t_N)| <= 0.5 m/s (at
    /// least one speed node of either preset), spacing within the band.
    pub const WITH_LEAD: Terminal = Terminal {
        speed_tol_m_s: Some(0.5),
        max_excess_gap_m: None,
    };
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DpSettings {
    /// Stage length [s]; a whole multiple of the loop's plant step that divides
    /// its control period (re-plans fall on stage boundaries).
    pub stage_s: f64,
    /// Speed grid spacing [m/s]; the acceleration resolution is speed_step / stage
    /// and the position resolution speed_step * stage / 2 (see `grid`).
    pub speed_step_m_s: f64,
    /// Spacing; none (default) = the loop's. May only be larger.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub d_min_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h_min_s: Option<f64>,
    pub d_max_m: f64,
    /// Smallest band width kept at high speed (speed-dependent d_max: the paper's band is empty at highway speeds) [m].
    pub min_band_m: f64,
    /// Penalty per gear change [J] (0 = shifts are free, as in the plant; the value
    /// then does not depend on the engaged gear and that state dimension collapses).
    /// There is no separate minimum dwell: the gear is chosen once per stage, so
    /// two changes are always at least `stage_s` apart (1 s in both presets); a
    /// longer dwell would need a stages-since-shift state, multiplying the state
    /// space and the backward pass by the dwell in stages.
    pub shift_penalty_j: f64,
    /// If the ego starts outside the band, the violated bound is relaxed to the start
    /// state and tightened back at this rate [m/s].
    pub recovery_rate_m_s: f64,
    pub terminal: Terminal,
    /// Length of the plan returned per call [s] (rolled out with the DP policy);
    /// none (default) = the loop's horizon. The offline DP reads the true lead
    /// (an oracle), not the prediction, so its plan may be longer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan_horizon_s: Option<f64>,
    /// Enforce the jerk bounds as a rate limit |a_k - a_{k-1}| <= j stage between
    /// stages when the policy is looked up (see `policy`).
    pub jerk_rate_limit: bool,
}

impl DpSettings {
    /// 1 s stages, 0.2 m/s speed steps (0.2 m/s^2 acceleration, 0.1 m position).
    pub fn coarse() -> Self {
        DpSettings {
            stage_s: 1.0,
            speed_step_m_s: 0.2,
            ..Self::base()
        }
    }

    /// 1 s stages, 0.1 m/s speed steps (0.1 m/s^2 acceleration, 0.05 m position):
    /// the coarse grid nests in it, so its optimum is never higher.
    pub fn fine() -> Self {
        DpSettings {
            stage_s: 1.0,
            speed_step_m_s: 0.1,
            ..Self::base()
        }
    }

    fn base() -> Self {
        DpSettings {
            stage_s: 1.0,
            speed_step_m_s: 0.2,
            d_min_m: None,
            h_min_s: None,
            d_max_m: 40.0,
            min_band_m: 10.0,
            shift_penalty_j: 0.0,
            recovery_rate_m_s: 1.0,
            terminal: Terminal::WITH_LEAD,
            plan_horizon_s: None,
            jerk_rate_limit: true,
        }
    }

    /// Check every value but the grid's and spacing's (which resolving on a
    /// loop checks: [`StrategySettings`]).
    pub fn validate(&self) -> Result<(), Error> {
        let (pos, nonneg) = (positive, non_negative);
        pos("stage_s", self.stage_s)?;
        pos("speed_step_m_s", self.speed_step_m_s)?;
        pos("d_max_m", self.d_max_m)?;
        nonneg("min_band_m", self.min_band_m)?;
        nonneg("shift_penalty_j", self.shift_penalty_j)?;
        pos("recovery_rate_m_s", self.recovery_rate_m_s)?;
        if let Some(h) = self.plan_horizon_s {
            pos("plan_horizon_s", h)?;
        }
        if let Some(t) = self.terminal.speed_tol_m_s {
            nonneg("terminal.speed_tol_m_s", t)?;
        }
        if let Some(g) = self.terminal.max_excess_gap_m {
            nonneg("terminal.max_excess_gap_m", g)?;
        }
        Ok(())
    }
}

/// A DP's stages on loop `g`: each a whole number of plant steps (its cost
/// integrates the plant at the plant's own step: any other step would measure
/// a different energy than the plant does) that divides the control period.
pub(crate) fn check_stage(g: &LoopGrid, field: &str, stage_s: f64) -> Result<(), Error> {
    positive(field, stage_s)?;
    if !crate::settings::whole(stage_s / g.plant_dt_s) {
        return Err(Error::OffLoop(format!(
            "field `{field}` = {stage_s}: expected a whole multiple of the experiment's \
             `loop.plant_dt_s` = {}",
            g.plant_dt_s
        )));
    }
    Ok(g.check_divides_period(field, stage_s)?)
}

impl StrategySettings for DpSettings {
    /// The plan is `plan_horizon_s` at the stage step; its spacing at least the loop's.
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        check_stage(g, "stage_s", self.stage_s)?;
        let spacing = spacing_on(g, "", [self.d_min_m, self.h_min_s])?;
        non_negative("d_min_m", spacing.d_min_m)?;
        non_negative("h_min_s", spacing.h_min_s)?;
        Ok(PlanGrid {
            plan: Grid {
                horizon_s: or_loop(self.plan_horizon_s, g.prediction.horizon_s),
                dt_s: self.stage_s,
            },
            spacing,
            on: *g,
        })
    }
    fn validate_on(&self, grid: &PlanGrid) -> Result<(), Error> {
        self.validate()?;
        if self.d_max_m <= grid.spacing.d_min_m && self.min_band_m <= 0.0 {
            return Err(Error::setting(
                "d_max_m",
                "the spacing band is empty at every speed (d_max <= d_min, min_band 0)",
            ));
        }
        Ok(())
    }
}

impl Resolved<DpSettings> {
    /// Plant steps per stage.
    pub fn substeps(&self) -> usize {
        (self.stage_s / self.grid().on.plant_dt_s).round() as usize
    }

    /// Upper bound on the excess gap s at speed v: d_max(v) - d_min - h_min v.
    pub fn excess_ceiling_m(&self, v: f64) -> f64 {
        let sp = self.grid().spacing;
        (self.d_max_m - sp.d_min_m - sp.h_min_s * v).max(self.min_band_m)
    }

    /// Excess gap s = gap - (d_min + h_min v).
    pub fn excess_gap_m(&self, gap: f64, v: f64) -> f64 {
        let sp = self.grid().spacing;
        gap - sp.d_min_m - sp.h_min_s * v
    }
}

impl Default for DpSettings {
    fn default() -> Self {
        Self::coarse()
    }
}
