//! The intelligent driver model, in the IDM+ form for a moving leader, that
//! drives each vehicle of `cf-rollout` on its own road.

/// Intelligent-driver-model parameters of one driver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Idm {
    pub desired_speed_m_s: f64,
    pub headway_s: f64,
    pub accel_m_s2: f64,
    pub decel_m_s2: f64,
    pub standstill_gap_m: f64,
}

impl Idm {
    /// Acceleration at speed `v` behind an obstacle `gap` ahead moving at `v_ahead`
    /// (`None`: free road), in the IDM+ form (Schakel, Knoop and van Arem 2010):
    /// the smaller of the free-road and the interaction term instead of their
    /// difference. The plain IDM's equilibrium gap grows without bound as `v`
    /// nears the desired speed, so a lead cruising with its platoon would be
    /// predicted to drop back from the car ahead that it in fact follows closely.
    pub(super) fn accel(&self, v: f64, ahead: Option<(f64, f64)>) -> f64 {
        let free = 1.0 - (v / self.desired_speed_m_s.max(0.1)).powi(4);
        let Some((gap, v_ahead)) = ahead else {
            return self.accel_m_s2 * free;
        };
        let dv = v - v_ahead;
        let s_star = self.standstill_gap_m
            + (v * self.headway_s + v * dv / (2.0 * (self.accel_m_s2 * self.decel_m_s2).sqrt()))
                .max(0.0);
        let ratio = (s_star / gap.max(0.1)).powi(2);
        // A standing obstacle (a stop line, a queue's tail) keeps the IDM's own
        // braking approach, which the minimum would delay.
        let a = if v_ahead < 0.1 {
            free - ratio
        } else {
            free.min(1.0 - ratio)
        };
        (self.accel_m_s2 * a).max(-9.0)
    }
}

#[cfg(test)]
mod idm_tests {
    use super::*;

    fn idm() -> Idm {
        Idm {
            desired_speed_m_s: 14.0,
            headway_s: 1.2,
            accel_m_s2: 1.5,
            decel_m_s2: 2.0,
            standstill_gap_m: 2.0,
        }
    }

    #[test]
    fn a_car_near_its_desired_speed_keeps_following_at_its_headway() {
        // 13.5 m/s behind a car at the same speed, at the headway gap s0 + v T = 18.2 m:
        // the IDM+ holds (the plain IDM would brake at 1.5 (1 - 0.86 - 1) = -1.3 m/s^2).
        let a = idm().accel(13.5, Some((2.0 + 13.5 * 1.2, 13.5)));
        assert!(a.abs() < 0.25, "{a}");
        // Closer than the headway it brakes, on a free road it accelerates.
        assert!(idm().accel(13.5, Some((10.0, 13.5))) < -1.0);
        assert!(idm().accel(10.0, None) > 0.5);
    }

    #[test]
    fn a_standing_obstacle_keeps_the_idms_braking_approach() {
        // 12 m/s, 60 m before a stop line: the IDM brakes already (s* = 2 + 14.4 + 41.6).
        let a = idm().accel(12.0, Some((60.0, 0.0)));
        let plain = 1.5 * ((1.0 - (12.0f64 / 14.0).powi(4)) - (57.97f64 / 60.0).powi(2));
        assert!((a - plain).abs() < 0.05 && a < -0.5, "{a} vs {plain}");
    }
}
