//! The closed loop's time grid and spacing limits, defined once.
//!
//! An experiment's `[loop]` owns these values ([`LoopGrid`]); the predictor is
//! called on its prediction grid, the metrics and the safety filter count
//! against its spacing limits, and every strategy takes them as its defaults.
//! A strategy may plan on a *shorter* or *coarser* grid, or keep a *larger*
//! spacing, only by saying so in its settings; anything else is rejected when
//! the experiment loads (a horizon longer than the prediction would silently
//! hold the last predicted lead value; a finer step would interpolate what was
//! never predicted; a smaller d_min would plan into counted violations).

use crate::error::ModelError;
use serde::{Deserialize, Serialize};

/// A uniform grid over a horizon [s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    pub horizon_s: f64,
    pub dt_s: f64,
}

impl Grid {
    /// The paper's MPC grid: 10 s at 0.2 s.
    pub const PAPER: Grid = Grid {
        horizon_s: 10.0,
        dt_s: 0.2,
    };

    /// Steps N = horizon / dt.
    pub fn steps(&self) -> usize {
        (self.horizon_s / self.dt_s).round() as usize
    }
}

/// Bumper-to-bumper spacing limits: d ≥ d_min + h_min v.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpacingLimits {
    pub d_min_m: f64,
    pub h_min_s: f64,
}

impl SpacingLimits {
    /// The paper's d_min = 5 m, h_min = 1.5 s.
    pub const PAPER: SpacingLimits = SpacingLimits {
        d_min_m: 5.0,
        h_min_s: 1.5,
    };
}

impl Default for SpacingLimits {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Everything about time and spacing the closed loop fixes for all strategies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoopGrid {
    /// Re-plan period: how much of each plan the plant runs [s].
    pub control_period_s: f64,
    /// The plant's step [s].
    pub plant_dt_s: f64,
    /// The lead prediction handed to every strategy.
    pub prediction: Grid,
    pub spacing: SpacingLimits,
}

impl LoopGrid {
    /// The paper's loop: 1 s control period, 0.1 s plant step, 10 s at 0.2 s predicted.
    pub const PAPER: LoopGrid = LoopGrid {
        control_period_s: 1.0,
        plant_dt_s: 0.1,
        prediction: Grid::PAPER,
        spacing: SpacingLimits::PAPER,
    };

    /// A strategy's planning grid against the prediction's: as long at most, and
    /// as fine at least. `fields` name the strategy's horizon and step settings
    /// in the error.
    pub fn check_planning_grid(&self, fields: [&str; 2], grid: Grid) -> Result<(), ModelError> {
        let p = self.prediction;
        let [horizon, step] = fields;
        if grid.horizon_s > p.horizon_s * (1.0 + 1e-9) {
            return Err(ModelError::setting(
                horizon,
                format!(
                    "= {} is longer than the experiment's `loop.horizon_s` = {} \
                 (the lead prediction ends there; a strategy may only plan over a shorter horizon)",
                    grid.horizon_s, p.horizon_s
                ),
            ));
        }
        if grid.dt_s < p.dt_s * (1.0 - 1e-9) {
            return Err(ModelError::setting(
                step,
                format!(
                    "= {} is finer than the experiment's `loop.prediction_dt_s` = {} \
                 (a strategy may only plan on a coarser grid than the prediction's)",
                    grid.dt_s, p.dt_s
                ),
            ));
        }
        Ok(())
    }

    /// A strategy's spacing limits against the experiment's: at least as large.
    /// `table` is where the strategy's `d_min_m` and `h_min_s` sit ("" = top level).
    pub fn check_spacing(&self, table: &str, s: SpacingLimits) -> Result<(), ModelError> {
        let e = self.spacing;
        for (name, mine, loops) in [
            ("d_min_m", s.d_min_m, e.d_min_m),
            ("h_min_s", s.h_min_s, e.h_min_s),
        ] {
            if mine < loops * (1.0 - 1e-9) {
                let field = field_in(table, name);
                return Err(ModelError::setting(field, format!(
                    "= {mine} is below the experiment's `loop.{name}` = {loops} \
                     (violations are counted against the experiment's limits; a strategy may only keep a larger spacing)"
                )));
            }
        }
        Ok(())
    }

    /// A period that must divide the control period (a DP stage, a plan step).
    pub fn check_divides_period(&self, field: &str, v: f64) -> Result<(), ModelError> {
        let k = self.control_period_s / v;
        if !(v > 0.0) || (k - k.round()).abs() > 1e-6 || k.round() < 1.0 {
            return Err(ModelError::setting(
                field,
                format!(
                    "= {v} does not divide the experiment's `loop.control_period_s` = {}",
                    self.control_period_s
                ),
            ));
        }
        Ok(())
    }
}

/// The dotted path of setting `name` inside table `table` ("" = top level).
pub fn field_in(table: &str, name: &str) -> String {
    if table.is_empty() {
        name.to_owned()
    } else {
        format!("{table}.{name}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_longer_horizon_or_finer_step_is_rejected_naming_both_values() {
        let g = LoopGrid::PAPER;
        let e = g
            .check_planning_grid(
                ["mpc.horizon_s", "mpc.dt_s"],
                Grid {
                    horizon_s: 12.0,
                    dt_s: 0.2,
                },
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("`mpc.horizon_s` = 12") && e.contains("`loop.horizon_s` = 10"));
        let e = g
            .check_planning_grid(
                ["mpc.horizon_s", "mpc.dt_s"],
                Grid {
                    horizon_s: 10.0,
                    dt_s: 0.1,
                },
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("`mpc.dt_s` = 0.1") && e.contains("`loop.prediction_dt_s` = 0.2"));
        // Shorter and coarser are allowed.
        g.check_planning_grid(
            ["mpc.horizon_s", "mpc.dt_s"],
            Grid {
                horizon_s: 6.0,
                dt_s: 0.5,
            },
        )
        .unwrap();
    }

    #[test]
    fn a_smaller_spacing_is_rejected_a_larger_one_kept() {
        let g = LoopGrid::PAPER;
        let small = SpacingLimits {
            d_min_m: 3.0,
            h_min_s: 1.5,
        };
        let e = g.check_spacing("mpc", small).unwrap_err().to_string();
        assert!(e.contains("`mpc.d_min_m` = 3") && e.contains("`loop.d_min_m` = 5"));
        let large = SpacingLimits {
            d_min_m: 8.0,
            h_min_s: 2.0,
        };
        g.check_spacing("mpc", large).unwrap();
    }

    #[test]
    fn a_stage_must_divide_the_control_period() {
        let g = LoopGrid::PAPER;
        g.check_divides_period("stage_s", 0.5).unwrap();
        assert!(g
            .check_divides_period("stage_s", 0.3)
            .unwrap_err()
            .to_string()
            .contains("`loop.control_period_s` = 1"));
    }
}
