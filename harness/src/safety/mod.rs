//! The closed loop's safety filter, applied to every strategy alike.
//!
//! Each plant step, before the plan's command is applied, the filter asks: if the
//! ego applies this acceleration for one step and then brakes as hard as its
//! friction brakes alone guarantee, (1) while the lead brakes at
//! [`LEAD_WORST_DECEL_M_S2`] from its *last measured* state, does the spacing stay
//! at or above d_min / 2, and (2) does the ego stop before a binding stop line
//! ([`signal::binding_line`]: red, or a yellow that turns red before the ego gets
//! there)? If not, it replaces the command by the largest acceleration that passes
//! (found by bisection), or by full braking if none does, and the step is counted
//! as an intervention. A stop line the ego can no longer stop before is driven
//! through rather than braked into.
//!
//! It reads only measurements
//! ([`ecoshift_models::scenario::observe::preceding`]: noise and outages
//! included): during an outage the last measurement is extrapolated with the lead
//! braking at the worst-case rate since it was taken, which is safe without
//! knowing anything newer. Regeneration is not counted on (it is cut at low speed
//! and by the battery's charge limit), so the guaranteed braking is
//! `brakes.friction_max_n / mass`.

mod kinematics;
pub mod signal;
pub mod unavoidable;

pub use kinematics::{braking, min_gap_both_braking};

use ecoshift_models::grid::SpacingLimits;
use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::{SignalObs, VehicleObs};
use ecoshift_models::Vehicle;

/// The hardest braking the filter assumes a lead can do [m/s^2] (1 g: more than a
/// passenger car's tyres give on dry asphalt, so emergency stops at 8-9 m/s^2
/// are covered).
pub const LEAD_WORST_DECEL_M_S2: f64 = 9.81;

/// One override: what the plant applies instead of the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Override {
    pub accel_m_s2: f64,
    /// Minimum friction force [N] (full braking sets the brakes' maximum).
    pub friction_brake_n: f64,
}

#[derive(Debug, Clone)]
pub struct SafetyFilter {
    /// Guaranteed ego braking [m/s^2] (friction only).
    ego_decel: f64,
    /// Commanded in full braking: friction plus what regeneration may add.
    full_brake_accel: f64,
    friction_max_n: f64,
    margin_m: f64,
    /// The latest measurement of the lead: (time, rear bumper, speed).
    last: Option<(f64, f64, f64)>,
}

impl SafetyFilter {
    pub fn new(vehicle: &Vehicle, limits: SpacingLimits) -> Self {
        let b = &vehicle.config.brakes;
        let ego_decel = b.friction_max_n / vehicle.mass();
        SafetyFilter {
            ego_decel,
            full_brake_accel: -(ego_decel + b.regen_max_decel_m_s2),
            friction_max_n: b.friction_max_n,
            margin_m: 0.5 * limits.d_min_m,
            last: None,
        }
    }

    /// The override for one plant step of `dt` from `ego`, or `None` when the
    /// commanded `accel` is safe. `measured` is this step's measurement of the
    /// preceding vehicle (None in an outage or out of sensor range), `signals` the
    /// SPaT the ego receives now.
    pub fn check(
        &mut self,
        ego: &EgoState,
        measured: Option<VehicleObs>,
        signals: &[SignalObs],
        accel: f64,
        dt: f64,
    ) -> Option<Override> {
        if let Some(m) = measured {
            self.last = Some((ego.time_s, m.pos_m, m.speed_m_s));
        }
        let be = self.ego_decel;
        let lead_ok = |a: f64| {
            let Some((tm, lp, lv)) = self.last else {
                return true;
            };
            let (ego_d, ego_v) = braking(ego.speed_m_s, -a, dt);
            let (ld, lv1) = braking(lv, LEAD_WORST_DECEL_M_S2, ego.time_s + dt - tm);
            let gap = lp + ld - (ego.pos_m + ego_d);
            min_gap_both_braking(gap, ego_v, lv1, be, LEAD_WORST_DECEL_M_S2) >= self.margin_m
        };
        let stop_at = |a: f64| {
            let (d, v) = braking(ego.speed_m_s, -a, dt);
            ego.pos_m + d + braking(v, be, f64::INFINITY).0
        };
        // A line that even full braking cannot stop at is driven through. The test
        // is against the line itself, not the margin before it: braking along the
        // margin's boundary must not read as "too late" by a rounding error (found
        // on stress/late-red, where it released the brake 0.8 m before a red).
        let line = signal::binding_line(signals, ego).filter(|&l| stop_at(-be) <= l);
        let safe =
            |a: f64| lead_ok(a) && line.is_none_or(|l| stop_at(a) <= l - signal::LINE_MARGIN_M);
        if safe(accel) {
            return None;
        }
        let mut lo = -be;
        if !safe(lo) {
            return Some(Override {
                accel_m_s2: self.full_brake_accel,
                friction_brake_n: self.friction_max_n,
            });
        }
        let mut hi = accel;
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if safe(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(Override {
            accel_m_s2: lo,
            friction_brake_n: 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filter() -> SafetyFilter {
        // The single-speed vehicle's brakes: 14418 N on 1848 kg.
        SafetyFilter {
            ego_decel: 14418.0 / 1848.0,
            full_brake_accel: -(14418.0 / 1848.0 + 1.962),
            friction_max_n: 14418.0,
            margin_m: 0.5 * SpacingLimits::default().d_min_m,
            last: None,
        }
    }

    fn ego(pos: f64, v: f64) -> EgoState {
        EgoState {
            time_s: 10.0,
            pos_m: pos,
            speed_m_s: v,
            accel_m_s2: 0.0,
            soc: 0.8,
            gear: 0,
        }
    }

    fn lead(pos: f64, v: f64) -> Option<VehicleObs> {
        Some(VehicleObs {
            pos_m: pos,
            speed_m_s: v,
        })
    }

    #[test]
    fn never_intervenes_when_the_gap_covers_a_stop_from_full_speed() {
        let mut f = filter();
        // Gap larger than the ego's own stopping distance plus a step at full
        // acceleration plus the margin: safe even if the lead stopped dead.
        for v in [0.0, 5.0, 15.0, 25.0, 32.0] {
            for lv in [0.0, 10.0, 25.0] {
                let vn = v + 2.0 * 0.1;
                let gap = vn * 0.1 + vn * vn / (2.0 * f.ego_decel) + f.margin_m + 0.01;
                let e = ego(0.0, v);
                assert_eq!(
                    f.check(&e, lead(gap, lv), &[], 2.0, 0.1),
                    None,
                    "v {v}, lead {lv}"
                );
            }
        }
    }

    #[test]
    fn brakes_when_the_lead_stops_close_ahead_and_brakes_fully_when_too_close() {
        let mut f = filter();
        // 30 m to a stopped lead at 20 m/s: cruising one more step leaves 2.4 m
        // after a full stop, below the 2.5 m margin; a little braking suffices.
        let o = f
            .check(&ego(0.0, 20.0), lead(30.0, 0.0), &[], 0.0, 0.1)
            .expect("must brake");
        assert!(o.accel_m_s2 < 0.0 && o.accel_m_s2 > -f.ego_decel, "{o:?}");
        assert_eq!(
            f.check(&ego(0.0, 20.0), lead(30.0, 0.0), &[], o.accel_m_s2, 0.1),
            None
        );
        let o = f
            .check(&ego(0.0, 20.0), lead(10.0, 0.0), &[], 0.0, 0.1)
            .expect("must brake");
        assert_eq!(o.accel_m_s2, f.full_brake_accel);
        assert_eq!(o.friction_brake_n, 14418.0);
    }

    #[test]
    fn holds_the_ego_behind_a_red_it_can_stop_for_but_not_one_it_cannot() {
        use ecoshift_models::scenario::Phase;
        let red = |pos| {
            vec![SignalObs {
                id: "S".into(),
                pos_m: pos,
                phase: Phase::Red,
                time_to_change_s: Some(20.0),
            }]
        };
        let mut f = filter();
        // 15 m/s stops in 14.4 m: 16.2 m is enough only when braking from now on.
        let o = f
            .check(&ego(0.0, 15.0), None, &red(16.2), 0.0, 0.1)
            .expect("must brake");
        assert!(o.accel_m_s2 < 0.0 && o.accel_m_s2 > -f.ego_decel, "{o:?}");
        assert_eq!(f.check(&ego(0.0, 15.0), None, &red(100.0), 2.0, 0.1), None);
        // 5 m: no stop is possible any more, so the line is driven through.
        assert_eq!(f.check(&ego(0.0, 15.0), None, &red(5.0), 0.0, 0.1), None);
    }

    #[test]
    fn an_outage_extrapolates_the_last_measurement_pessimistically() {
        let mut f = filter();
        // Measured at t = 10: 25 m ahead, both at 20 m/s: safe.
        assert_eq!(
            f.check(&ego(0.0, 20.0), lead(25.0, 20.0), &[], 0.0, 0.1),
            None
        );
        // One second later without a measurement the lead may have braked hard.
        let mut later = ego(20.0, 20.0);
        later.time_s = 11.0;
        assert!(f.check(&later, None, &[], 0.0, 0.1).is_some());
        // No measurement ever: nothing to act on.
        assert_eq!(filter().check(&later, None, &[], 0.0, 0.1), None);
    }
}
