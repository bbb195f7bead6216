//! `follower`: the non-eco reference driver.
//!
//! Intelligent Driver Model (Treiber, Hennecke & Helbing 2000) car following with a
//! conventional speed-based shift schedule from the vehicle file. Each cycle it
//! simulates IDM forward against the predicted lead over the plan horizon, so a
//! predicted stop ahead is reacted to within the horizon; only the first control
//! period is applied by the harness.

use crate::error::Error;
use crate::settings::{
    non_negative, or_loop, positive, resolve, PlanGrid, Resolved, StrategySettings,
};
use ecoshift_models::grid::{Grid, LoopGrid};
use ecoshift_models::strategy::{Plan, PlanInput, SolveStats, SolveStatus, Strategy};
use serde::{Deserialize, Serialize};

/// IDM parameters; defaults are the textbook urban values, with the loop's
/// spacing limits (the paper's d_min = 5 m and h_min = 1.5 s) as jam distance
/// and time headway: the IDM's s0 and T are the limits it is measured against.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FollowerSettings {
    /// Desired free-road speed [m/s] (capped by the vehicle's v_lim).
    pub desired_speed_m_s: f64,
    /// T [s]; none (default) = the loop's `h_min_s`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_headway_s: Option<f64>,
    /// s0 [m]; none (default) = the loop's `d_min_m`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub jam_distance_m: Option<f64>,
    pub max_accel_m_s2: f64,
    pub comfortable_decel_m_s2: f64,
    pub exponent: f64,
    /// The IDM's own plan [s]; none (default) = 2 s or the loop's horizon if
    /// shorter: it re-plans every period and looks only at the lead's present.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizon_s: Option<f64>,
    /// Its step [s]; none (default) = the loop's prediction step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
}

impl FollowerSettings {
    /// The IDM's plan when `horizon_s` is not set [s].
    pub const DEFAULT_HORIZON_S: f64 = 2.0;
}

impl Default for FollowerSettings {
    fn default() -> Self {
        FollowerSettings {
            desired_speed_m_s: 32.0,
            time_headway_s: None,
            jam_distance_m: None,
            max_accel_m_s2: 1.5,
            comfortable_decel_m_s2: 2.0,
            exponent: 4.0,
            horizon_s: None,
            dt_s: None,
        }
    }
}

impl StrategySettings for FollowerSettings {
    fn plan_grid(&self, g: &LoopGrid) -> Result<PlanGrid, Error> {
        let p = g.prediction;
        let plan = Grid {
            horizon_s: or_loop(self.horizon_s, Self::DEFAULT_HORIZON_S.min(p.horizon_s)),
            dt_s: or_loop(self.dt_s, p.dt_s),
        };
        positive("horizon_s", plan.horizon_s)?;
        positive("dt_s", plan.dt_s)?;
        g.check_planning_grid(["horizon_s", "dt_s"], plan)?;
        if plan.horizon_s < plan.dt_s {
            return Err(Error::setting(
                "horizon_s",
                format!(
                    "{} s: expected at least one step of dt_s = {}",
                    plan.horizon_s, plan.dt_s
                ),
            ));
        }
        // Its own headway and jam distance are IDM parameters, not limits it
        // plans to keep: any positive value is its driver's choice.
        Ok(PlanGrid {
            plan,
            spacing: g.spacing,
            on: *g,
        })
    }

    fn validate_on(&self, _: &PlanGrid) -> Result<(), Error> {
        for (field, v) in [
            ("desired_speed_m_s", self.desired_speed_m_s),
            ("max_accel_m_s2", self.max_accel_m_s2),
            ("comfortable_decel_m_s2", self.comfortable_decel_m_s2),
            ("exponent", self.exponent),
        ] {
            positive(field, v)?;
        }
        if let Some(t) = self.time_headway_s {
            positive("time_headway_s", t)?;
        }
        if let Some(d) = self.jam_distance_m {
            non_negative("jam_distance_m", d)?;
        }
        Ok(())
    }
}

pub struct Follower {
    settings: Resolved<FollowerSettings>,
}

impl Follower {
    pub fn new(settings: Resolved<FollowerSettings>) -> Self {
        Follower { settings }
    }

    pub fn settings(&self) -> &Resolved<FollowerSettings> {
        &self.settings
    }

    fn idm(&self, v: f64, gap: f64, lead_v: f64, v0: f64) -> f64 {
        let s = &self.settings;
        let spacing = s.grid().spacing;
        let (s0, t_headway) = (
            or_loop(s.jam_distance_m, spacing.d_min_m),
            or_loop(s.time_headway_s, spacing.h_min_s),
        );
        let dv = v - lead_v;
        let s_star = s0
            + (v * t_headway
                + v * dv / (2.0 * (s.max_accel_m_s2 * s.comfortable_decel_m_s2).sqrt()))
            .max(0.0);
        let gap = gap.max(0.1);
        s.max_accel_m_s2 * (1.0 - (v / v0).powf(s.exponent) - (s_star / gap).powi(2))
    }
}

/// Conventional shift schedule with hysteresis (vehicle file, `transmission`).
pub fn scheduled_gear(current: usize, v: f64, up: &[f64], down: &[f64]) -> usize {
    let mut g = current.min(up.len());
    while g < up.len() && v > up[g] {
        g += 1;
    }
    while g > 0 && v < down[g - 1] {
        g -= 1;
    }
    g
}

/// The harness's safe plan when a strategy's plan is unusable or too late: IDM
/// car following with the default settings on loop `g`, marked as a fallback.
pub fn harness_fallback(input: &PlanInput<'_>, g: &LoopGrid) -> Plan {
    let settings = resolve(FollowerSettings::default(), g)
        .or_else(|_| resolve(FollowerSettings::default(), &LoopGrid::PAPER))
        .expect("the default follower resolves on the paper's loop");
    let mut plan = Follower::new(settings).plan(input);
    plan.status = SolveStatus::Fallback;
    plan
}

impl Strategy for Follower {
    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let (s, grid) = (self.settings.settings(), self.settings.grid().plan);
        let dt = grid.dt_s;
        let lim = &input.vehicle.config.limits;
        let tr = &input.vehicle.config.transmission;
        let v0 = s.desired_speed_m_s.min(lim.speed_max_m_s);
        let n = (grid.horizon_s / dt).round().max(1.0) as usize;
        let (mut p, mut v, mut gear) = (input.ego.pos_m, input.ego.speed_m_s, input.ego.gear);
        let (mut accel, mut gears) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            let t = input.ego.time_s + k as f64 * dt;
            let (lp, lv, _) = input.lead.at(t);
            let a = self
                .idm(v, lp - p, lv, v0)
                .clamp(lim.accel_min_m_s2, lim.accel_max_m_s2);
            // IDM may ask for more braking than the limit: never plan through the lead.
            let a = if v + a * dt < 0.0 { -v / dt } else { a };
            gear = scheduled_gear(gear, v, &tr.upshift_speeds_m_s, &tr.downshift_speeds_m_s);
            accel.push(a);
            gears.push(gear);
            let vn = (v + a * dt).max(0.0);
            p += 0.5 * (v + vn) * dt;
            v = vn;
        }
        Plan {
            dt_s: dt,
            friction_brake_n: vec![0.0; accel.len()],
            accel_m_s2: accel,
            gear: gears,
            status: SolveStatus::Rule,
            stats: SolveStats::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_schedule_has_hysteresis() {
        let (up, down) = ([12.0, 18.0], [9.0, 15.0]);
        assert_eq!(scheduled_gear(0, 5.0, &up, &down), 0);
        assert_eq!(scheduled_gear(0, 13.0, &up, &down), 1);
        assert_eq!(scheduled_gear(1, 10.0, &up, &down), 1);
        assert_eq!(scheduled_gear(1, 8.0, &up, &down), 0);
        assert_eq!(scheduled_gear(0, 25.0, &up, &down), 2);
        assert_eq!(scheduled_gear(0, 25.0, &[], &[]), 0);
    }
}
