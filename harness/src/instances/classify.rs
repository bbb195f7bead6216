//! What the ego is doing at a control cycle, from what the controller could know
//! then (ego state, predicted lead, observed signals): the label that lets the
//! recorded instance set cover each kind of situation on purpose.
//!
//! The rules are checked in order and the first match wins, so a cycle has
//! exactly one label. Thresholds are plain driving quantities (m/s, m/s², m),
//! chosen so that each label means what a reader of the set expects.

use ecoshift_models::plant::EgoState;
use ecoshift_models::prediction::{LeadPrediction, SignalObs};
use ecoshift_models::scenario::Phase;

/// The labels, in the order the rules are checked.
pub const SITUATIONS: [&str; 6] = [
    "stop",
    "launch",
    "red-light-approach",
    "braking",
    "following",
    "cruise",
];

/// Below this the ego counts as standing [m/s].
const STANDING_M_S: f64 = 0.3;
/// A launch is a start from below this speed [m/s] ...
const LAUNCH_BELOW_M_S: f64 = 5.0;
/// ... with this much acceleration [m/s²], or not decelerating behind a lead
/// faster by 1 m/s.
const LAUNCH_ACCEL_M_S2: f64 = 0.2;
/// A non-green signal closer than this ahead makes a red-light approach [m].
const SIGNAL_RANGE_M: f64 = 200.0;
/// The ego decelerates harder than this [m/s²], or the lead is predicted to lose
/// `LEAD_SLOWDOWN_M_S` over the horizon: braking.
const BRAKING_M_S2: f64 = -0.4;
const LEAD_SLOWDOWN_M_S: f64 = 3.0;
/// Following: spacing within the MPC's d_max (+5 m) and speeds within 2 m/s.
const FOLLOW_GAP_M: f64 = 45.0;
const FOLLOW_DV_M_S: f64 = 2.0;

pub fn classify(ego: &EgoState, lead: &LeadPrediction, signals: &[SignalObs]) -> &'static str {
    let v = ego.speed_m_s;
    let vl0 = lead.speed_m_s.first().copied().unwrap_or(v);
    let vl_min = lead.speed_m_s.iter().copied().fold(vl0, f64::min);
    let gap = lead.pos_m.first().copied().unwrap_or(f64::INFINITY) - ego.pos_m;
    let red_ahead = signals.iter().any(|s| {
        s.phase != Phase::Green && s.pos_m > ego.pos_m && s.pos_m - ego.pos_m < SIGNAL_RANGE_M
    });
    if v < STANDING_M_S {
        "stop"
    } else if v < LAUNCH_BELOW_M_S
        && (ego.accel_m_s2 > LAUNCH_ACCEL_M_S2 || (ego.accel_m_s2 >= 0.0 && vl0 > v + 1.0))
    {
        "launch"
    } else if red_ahead {
        "red-light-approach"
    } else if ego.accel_m_s2 < BRAKING_M_S2 || vl_min < vl0 - LEAD_SLOWDOWN_M_S {
        "braking"
    } else if gap < FOLLOW_GAP_M && (vl0 - v).abs() < FOLLOW_DV_M_S {
        "following"
    } else {
        "cruise"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ego(v: f64, a: f64) -> EgoState {
        EgoState {
            time_s: 0.0,
            pos_m: 0.0,
            speed_m_s: v,
            accel_m_s2: a,
            soc: 0.8,
            gear: 0,
        }
    }
    fn lead(pos: f64, speeds: &[f64]) -> LeadPrediction {
        LeadPrediction {
            t0_s: 0.0,
            dt_s: 0.2,
            pos_m: speeds.iter().map(|_| pos).collect(),
            speed_m_s: speeds.to_vec(),
            sigma_pos_m: speeds.iter().map(|_| 0.0).collect(),
            source: "test".into(),
        }
    }
    fn signal(pos: f64, phase: Phase) -> SignalObs {
        SignalObs {
            id: "s".into(),
            pos_m: pos,
            phase,
            time_to_change_s: None,
        }
    }

    #[test]
    fn each_rule_and_its_precedence() {
        let red = [signal(100.0, Phase::Red)];
        assert_eq!(classify(&ego(0.0, 0.0), &lead(10.0, &[0.0]), &red), "stop");
        assert_eq!(
            classify(&ego(2.0, 0.5), &lead(10.0, &[3.0]), &red),
            "launch"
        );
        assert_eq!(classify(&ego(2.0, 0.0), &lead(10.0, &[3.5]), &[]), "launch");
        // Slowing down behind a faster lead is not a launch.
        assert_eq!(
            classify(&ego(4.0, -2.0), &lead(10.0, &[5.5]), &red),
            "red-light-approach"
        );
        assert_eq!(
            classify(&ego(10.0, 0.0), &lead(300.0, &[10.0]), &red),
            "red-light-approach"
        );
        // A green signal or one behind the ego does not count.
        let other = [signal(100.0, Phase::Green), signal(-5.0, Phase::Red)];
        assert_eq!(
            classify(&ego(10.0, -1.0), &lead(300.0, &[10.0]), &other),
            "braking"
        );
        assert_eq!(
            classify(&ego(10.0, 0.0), &lead(30.0, &[10.0, 6.0]), &[]),
            "braking"
        );
        assert_eq!(
            classify(&ego(10.0, 0.0), &lead(30.0, &[11.0, 11.0]), &[]),
            "following"
        );
        assert_eq!(
            classify(&ego(10.0, 0.0), &lead(80.0, &[11.0, 11.0]), &[]),
            "cruise"
        );
    }
}
