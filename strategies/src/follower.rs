//! `follower`: the non-eco reference driver.
//!
//! Intelligent Driver Model (Treiber, Hennecke & Helbing 2000) car following with a
//! conventional speed-based shift schedule from the vehicle file. Each cycle it
//! simulates IDM forward against the predicted lead over the plan horizon, so a
//! predicted stop ahead is reacted to within the horizon; only the first control
//! period is applied by the harness.

use ecoshift_models::grid::{Grid, SpacingLimits};
use ecoshift_models::strategy::{Plan, PlanInput, SolveStats, SolveStatus, Strategy};
use serde::{Deserialize, Serialize};

/// IDM parameters; defaults are the textbook urban values with the paper's
/// d_min = 5 m and h_min = 1.5 s as jam distance and time headway.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FollowerSettings {
    /// Desired free-road speed [m/s] (capped by the vehicle's v_lim).
    pub desired_speed_m_s: f64,
    pub time_headway_s: f64,
    pub jam_distance_m: f64,
    pub max_accel_m_s2: f64,
    pub comfortable_decel_m_s2: f64,
    pub exponent: f64,
    pub horizon_s: f64,
    pub dt_s: f64,
}

impl Default for FollowerSettings {
    fn default() -> Self {
        FollowerSettings {
            desired_speed_m_s: 32.0,
            // The IDM's s0 and T are the spacing limits it is measured against.
            time_headway_s: SpacingLimits::PAPER.h_min_s,
            jam_distance_m: SpacingLimits::PAPER.d_min_m,
            max_accel_m_s2: 1.5,
            comfortable_decel_m_s2: 2.0,
            exponent: 4.0,
            horizon_s: 2.0,
            dt_s: Grid::PAPER.dt_s,
        }
    }
}

pub struct Follower {
    pub settings: FollowerSettings,
}

impl FollowerSettings {
    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        for (field, v) in [
            ("desired_speed_m_s", self.desired_speed_m_s),
            ("time_headway_s", self.time_headway_s),
            ("max_accel_m_s2", self.max_accel_m_s2),
            ("comfortable_decel_m_s2", self.comfortable_decel_m_s2),
            ("exponent", self.exponent),
            ("horizon_s", self.horizon_s),
            ("dt_s", self.dt_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "field `{field}`: expected a positive number, found {v}"
                ));
            }
        }
        if !(self.jam_distance_m.is_finite() && self.jam_distance_m >= 0.0) {
            return Err(format!(
                "field `jam_distance_m`: expected a number >= 0, found {}",
                self.jam_distance_m
            ));
        }
        if self.horizon_s < self.dt_s {
            return Err(format!(
                "field `horizon_s` = {}: expected at least one step of dt_s = {}",
                self.horizon_s, self.dt_s
            ));
        }
        Ok(())
    }
}

impl Follower {
    pub fn new(settings: FollowerSettings) -> Self {
        Follower { settings }
    }

    fn idm(&self, v: f64, gap: f64, lead_v: f64, v0: f64) -> f64 {
        let s = &self.settings;
        let dv = v - lead_v;
        let s_star = s.jam_distance_m
            + (v * s.time_headway_s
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
/// car following with the default settings, marked as a fallback.
pub fn harness_fallback(input: &PlanInput<'_>) -> Plan {
    let mut plan = Follower::new(FollowerSettings::default()).plan(input);
    plan.status = SolveStatus::Fallback;
    plan
}

impl Strategy for Follower {
    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let s = self.settings.clone();
        let lim = &input.vehicle.config.limits;
        let tr = &input.vehicle.config.transmission;
        let v0 = s.desired_speed_m_s.min(lim.speed_max_m_s);
        let n = (s.horizon_s / s.dt_s).round().max(1.0) as usize;
        let (mut p, mut v, mut gear) = (input.ego.pos_m, input.ego.speed_m_s, input.ego.gear);
        let (mut accel, mut gears) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            let t = input.ego.time_s + k as f64 * s.dt_s;
            let (lp, lv, _) = input.lead.at(t);
            let a = self
                .idm(v, lp - p, lv, v0)
                .clamp(lim.accel_min_m_s2, lim.accel_max_m_s2);
            // IDM may ask for more braking than the limit: never plan through the lead.
            let a = if v + a * s.dt_s < 0.0 { -v / s.dt_s } else { a };
            gear = scheduled_gear(gear, v, &tr.upshift_speeds_m_s, &tr.downshift_speeds_m_s);
            accel.push(a);
            gears.push(gear);
            let vn = (v + a * s.dt_s).max(0.0);
            p += 0.5 * (v + vn) * s.dt_s;
            v = vn;
        }
        Plan {
            dt_s: s.dt_s,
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
