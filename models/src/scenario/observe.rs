//! What the ego can measure at time t, built from a scenario's ground truth.
//!
//! Only the present is read: the ego's own position, the immediate preceding
//! vehicle (on-board sensors, if within [`SENSOR_RANGE_M`]), connected vehicles ahead
//! within the V2X range, and SPaT of signals ahead within V2X range. The scenario's
//! declared [`super::perturb::Perturbations`] then degrade the measurements (noise,
//! sensor outages, V2X dropouts), as functions of the seed and `t` only.

use super::Scenario;
use crate::prediction::{ConnectedObs, Observation, SignalObs, VehicleObs};

/// Range of the ego's forward sensors (radar/camera) [m].
pub const SENSOR_RANGE_M: f64 = 150.0;

/// The on-board measurement of the preceding vehicle's rear bumper at `t`, if any.
/// The closed loop's safety filter reads this every plant step.
pub fn preceding(sc: &Scenario, t: f64, ego_pos: f64) -> Option<VehicleObs> {
    let p = &sc.perturbations;
    let (lp, lv) = sc.lead.at(t);
    let seen = lp - ego_pos <= SENSOR_RANGE_M && sc.lead.covers(t) || t > sc.lead.end_time();
    (seen && !p.sensor_out(t)).then(|| {
        let (ep, ev) = p.lead_error(t);
        VehicleObs {
            pos_m: lp + ep,
            speed_m_s: (lv + ev).max(0.0),
        }
    })
}

pub fn observe(sc: &Scenario, t: f64, ego_pos: f64, ego_speed: f64) -> Observation {
    let preceding = preceding(sc, t, ego_pos);
    let v2x_up = !sc.perturbations.v2x_out(t);
    let connected = sc
        .connected
        .iter()
        .filter(|_| v2x_up)
        .filter_map(|id| {
            let tr = sc.vehicles.get(id)?;
            if !tr.covers(t) {
                return None;
            }
            let (p, v) = tr.at(t);
            (p > ego_pos && p - ego_pos <= sc.v2x_range_m).then(|| ConnectedObs {
                id: id.clone(),
                pos_m: p,
                speed_m_s: v,
            })
        })
        .collect();
    let signals = sc
        .signals
        .iter()
        .filter(|s| s.pos_m > ego_pos && s.pos_m - ego_pos <= sc.v2x_range_m)
        .filter_map(|s| {
            let phase = s.phase_at(t)?;
            Some(SignalObs {
                id: s.id.clone(),
                pos_m: s.pos_m,
                phase,
                time_to_change_s: s.next_change(t).map(|c| c.0 - t),
            })
        })
        .collect();
    Observation {
        time_s: t,
        ego: VehicleObs {
            pos_m: ego_pos,
            speed_m_s: ego_speed,
        },
        preceding,
        connected,
        signals,
    }
}
