//! `oracle` with a controlled error: the true lead over the horizon, degraded by
//! one seeded, levelled error, for the value-of-prediction curve (issue 25 item 2:
//! energy against the prediction's RMSE at 10 s, from the oracle to the real
//! predictors). It reads the true future, so it is labelled oracle.
//!
//! Kinds and what `level` means (level 0 is the oracle exactly, every kind):
//! * `noise` [m/s]: the predicted speed's error is a random walk over the horizon
//!   (Brownian, intensity `level / sqrt(10 s)`, so its std at 10 s ahead is
//!   `level`), integrated into the position (trapezoids, the predicted speed kept
//!   >= 0). Each prediction draws its own walk from (seed, scenario, prediction
//!   time), so a prediction depends on nothing but its time: the closed loop and
//!   the open-loop evaluation see the same numbers whatever cycles they call.
//!   σ = the walk's integrated std, `q sqrt(τ³ / 3)`.
//! * `delay` [s]: the lead's speed profile as it was `level` seconds earlier,
//!   anchored at the true position now: the prediction reacts late to every speed
//!   change. σ = `level` × the predicted speed change since now, the size of the
//!   error such a lag makes (from its own, lagged, profile).
//! * `bias` [%]: the lead assumed `level` % faster (negative: slower) than it
//!   will be, anchored now. σ = the error itself (a known systematic error).

use crate::baseline::Oracle;
use ecoshift_models::prediction::{LeadPrediction, Observation, Predictor};
use ecoshift_models::rng::SplitMix64;
use ecoshift_models::scenario::Trajectory;
use ecoshift_models::ModelError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorKind {
    Noise,
    Delay,
    Bias,
}

/// One degradation of the oracle: `{ kind = "noise", level = 1.0 }` in an
/// experiment's strategy entry (`prediction_error`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictionError {
    pub kind: ErrorKind,
    pub level: f64,
}

/// The horizon at which `noise`'s level is the speed error's std [s].
pub const NOISE_REF_S: f64 = 10.0;

impl ErrorKind {
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Noise => "noise",
            ErrorKind::Delay => "delay",
            ErrorKind::Bias => "bias",
        }
    }
    pub fn unit(self) -> &'static str {
        match self {
            ErrorKind::Noise => "m/s",
            ErrorKind::Delay => "s",
            ErrorKind::Bias => "%",
        }
    }
    /// The accepted levels: beyond them the "prediction" is no longer one.
    fn range(self) -> (f64, f64) {
        match self {
            ErrorKind::Noise => (0.0, 20.0),
            ErrorKind::Delay => (0.0, 30.0),
            ErrorKind::Bias => (-90.0, 200.0),
        }
    }
}

impl PredictionError {
    /// Errors name the field (`prediction_error.level`) and the accepted range.
    pub fn validate(&self) -> Result<(), ModelError> {
        let (lo, hi) = self.kind.range();
        if !(self.level.is_finite() && self.level >= lo && self.level <= hi) {
            return Err(ModelError::setting(
                "prediction_error.level",
                format!(
                    "must be a {} level in {} in [{lo}, {hi}], found {}",
                    self.kind.name(),
                    self.kind.unit(),
                    self.level
                ),
            ));
        }
        Ok(())
    }
    /// `noise 1 m/s`, `delay 2 s`, `bias -10 %`.
    pub fn label(&self) -> String {
        format!("{} {} {}", self.kind.name(), self.level, self.kind.unit())
    }
}

/// FNV-1a: a stable hash of a scenario id (std's hasher differs per process).
fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The oracle degraded by `error`, its noise drawn from `seed` and the scenario.
#[derive(Debug, Clone)]
pub struct Degraded {
    oracle: Oracle,
    error: PredictionError,
    stream: u64,
}

impl Degraded {
    /// `scenario_id` separates the noise of the scenarios of one seed.
    pub fn new(lead: Trajectory, error: PredictionError, seed: u64, scenario_id: &str) -> Self {
        Degraded {
            oracle: Oracle { lead },
            error,
            stream: seed ^ fnv1a(scenario_id).rotate_left(17),
        }
    }

    /// The prediction's own generator: a function of the prediction time only
    /// (in whole milliseconds), never of how many predictions came before.
    fn rng(&self, t0: f64) -> SplitMix64 {
        let ms = (t0 * 1e3).round() as i64 as u64;
        let mut r = SplitMix64(self.stream ^ ms.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        r.next_u64();
        r
    }

    fn noise(&self, p: &mut LeadPrediction) {
        let q = self.error.level / NOISE_REF_S.sqrt();
        let dt = p.dt_s;
        let mut rng = self.rng(p.t0_s);
        let (mut e, mut dpos, mut prev_dv) = (0.0, 0.0, 0.0);
        for k in 1..p.len() {
            e += q * dt.sqrt() * rng.normal_pair().0;
            // The predicted speed stays >= 0: the error applied is what is left.
            let dv = (p.speed_m_s[k] + e).max(0.0) - p.speed_m_s[k];
            dpos += 0.5 * (prev_dv + dv) * dt;
            prev_dv = dv;
            let tau = k as f64 * dt;
            p.pos_m[k] += dpos;
            p.speed_m_s[k] += dv;
            p.sigma_pos_m[k] = q * (tau.powi(3) / 3.0).sqrt();
        }
    }

    fn delay(&self, p: &mut LeadPrediction) {
        let d = self.error.level;
        let lead = &self.oracle.lead;
        let t0 = p.t0_s;
        let (p_then, v_then) = lead.at(t0 - d);
        let (p_now, _) = lead.at(t0);
        for k in 0..p.len() {
            let t = t0 + k as f64 * p.dt_s;
            let (pd, vd) = lead.at(t - d);
            // (lagged progress) - (true progress): exactly 0 at d = 0.
            p.pos_m[k] += (pd - p_then) - (p.pos_m[k] - p_now);
            p.speed_m_s[k] = vd;
            p.sigma_pos_m[k] = d * (vd - v_then).abs();
        }
    }

    fn bias(&self, p: &mut LeadPrediction) {
        let b = self.error.level / 100.0;
        let p_now = p.pos_m[0];
        for k in 0..p.len() {
            let err = b * (p.pos_m[k] - p_now);
            p.pos_m[k] += err;
            p.speed_m_s[k] *= 1.0 + b;
            p.sigma_pos_m[k] = err.abs();
        }
    }
}

impl Predictor for Degraded {
    /// Reads what the oracle reads (the observation's time) and nothing else.
    fn predict(&mut self, obs: &Observation, horizon_s: f64, dt_s: f64) -> LeadPrediction {
        let mut p = self.oracle.predict(obs, horizon_s, dt_s);
        match self.error.kind {
            ErrorKind::Noise => self.noise(&mut p),
            ErrorKind::Delay => self.delay(&mut p),
            ErrorKind::Bias => self.bias(&mut p),
        }
        p.source = format!("oracle+{}", self.error.kind.name());
        p
    }
    fn is_oracle(&self) -> bool {
        true
    }
}

#[cfg(test)]
#[path = "degraded_tests.rs"]
mod tests;
