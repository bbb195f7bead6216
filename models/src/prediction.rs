//! The predictor interface: what the ego can measure now, and the predicted lead.
//!
//! The harness builds an [`Observation`] from the scenario at the current time
//! only (ego GPS, the immediate preceding vehicle from on-board sensors, connected
//! vehicles inside the V2X range, and signal phase and timing broadcast by
//! roadside units in range). A [`Predictor`] turns the stream of observations into
//! a [`LeadPrediction`]. Predictors that read the true future are labelled
//! `oracle` and must say so through [`Predictor::is_oracle`].

use crate::scenario::Phase;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleObs {
    pub pos_m: f64,
    pub speed_m_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConnectedObs {
    pub id: String,
    pub pos_m: f64,
    pub speed_m_s: f64,
}

/// Signal phase and timing (SPaT) as broadcast: the current phase and, as SPaT
/// messages carry it, the time until it changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalObs {
    pub id: String,
    pub pos_m: f64,
    pub phase: Phase,
    pub time_to_change_s: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    pub time_s: f64,
    /// The ego's own GPS.
    pub ego: VehicleObs,
    /// The immediate preceding vehicle, from on-board sensors (None if out of sight).
    pub preceding: Option<VehicleObs>,
    /// Connected vehicles within V2X range (ahead of the ego).
    pub connected: Vec<ConnectedObs>,
    /// Signals within V2X range ahead of the ego.
    pub signals: Vec<SignalObs>,
}

/// The predicted lead on a uniform grid: index k is time `t0 + k dt`; index 0 is now.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeadPrediction {
    pub t0_s: f64,
    pub dt_s: f64,
    pub pos_m: Vec<f64>,
    pub speed_m_s: Vec<f64>,
    /// Standard deviation of the predicted position sigma[d_lead(t)] [m].
    pub sigma_pos_m: Vec<f64>,
    /// Which predictor produced it (e.g. `ukf-pw`, `constant-speed`, `oracle`).
    pub source: String,
}

impl LeadPrediction {
    /// `n` samples from `t0_s` every `dt_s` that all say position `pos_m` and
    /// speed `speed_m_s`, σ = 0 (test situations: a lead seen standing, or a
    /// deliberately inconsistent one).
    pub fn held(t0_s: f64, dt_s: f64, n: usize, pos_m: f64, speed_m_s: f64, source: &str) -> Self {
        LeadPrediction {
            t0_s,
            dt_s,
            pos_m: vec![pos_m; n],
            speed_m_s: vec![speed_m_s; n],
            sigma_pos_m: vec![0.0; n],
            source: source.into(),
        }
    }
    pub fn len(&self) -> usize {
        self.pos_m.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos_m.is_empty()
    }
    /// Position and speed at time `t` (linear interpolation, clamped to the grid).
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let n = self.pos_m.len();
        let x = ((t - self.t0_s) / self.dt_s).clamp(0.0, (n - 1) as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(2));
        let f = x - i as f64;
        let l = |v: &[f64]| v[i] + f * (v[(i + 1).min(n - 1)] - v[i]);
        (l(&self.pos_m), l(&self.speed_m_s), l(&self.sigma_pos_m))
    }
    /// True if every value is a finite number.
    pub fn is_finite(&self) -> bool {
        self.pos_m
            .iter()
            .chain(&self.speed_m_s)
            .chain(&self.sigma_pos_m)
            .all(|v| v.is_finite())
    }
}

/// Turns observations into lead predictions. One required method.
pub trait Predictor: Send {
    /// Absorb the observation at `obs.time_s` and predict the lead over
    /// `horizon_s` on a grid of `dt_s`.
    fn predict(&mut self, obs: &Observation, horizon_s: f64, dt_s: f64) -> LeadPrediction;

    /// Whether this predictor reads the true future (labelled in results).
    fn is_oracle(&self) -> bool {
        false
    }
}
