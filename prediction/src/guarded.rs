//! `guard`: the lead the ego can be sure of, laid over any predictor's output
//! (issue 25 item 4), so that a controller's spacing constraint does not hang on
//! the prediction being right at a queue launch.
//!
//! Two rules, both from what the ego's own sensor has seen of its lead up to now:
//! * **At rest stays at rest.** A lead sensed below [`GuardConfig::rest_speed_m_s`]
//!   is predicted to stay where it is until it is seen moving: a model's launch
//!   (a traffic model's queue discharge, an IDM's free acceleration) is a guess,
//!   and the ego that follows the guess accelerates into a gap that is not opening.
//! * **No faster than seen.** A moving lead is predicted to accelerate at most at
//!   the largest acceleration it has been seen to reach (sensed speed change over
//!   one observation interval, at least [`GuardConfig::min_interval_s`] long):
//!   its position and speed at each step are capped by that kinematic bound.
//!
//! Only the caps bind: where the predictor foresees a slower lead (braking, a
//! queue ahead) its prediction stands, and σ is the predictor's. Without a sensed
//! lead the prediction is passed on unchanged. The guard reads nothing but the
//! observations handed to it; an oracle stays labelled oracle.

use ecoshift_models::prediction::{LeadPrediction, Observation, Predictor};

/// The guard's two settings, with their defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuardConfig {
    /// Below this sensed speed the lead is at rest (0.1 m/s: above the sensor
    /// noise of a standing car in our scenarios, below any launch).
    pub rest_speed_m_s: f64,
    /// Observations closer than this are not differenced (a noisy speed over a
    /// short interval would read as a large acceleration).
    pub min_interval_s: f64,
}

impl Default for GuardConfig {
    fn default() -> Self {
        GuardConfig {
            rest_speed_m_s: 0.1,
            min_interval_s: 0.5,
        }
    }
}

/// A predictor under the guard's caps.
pub struct Guarded {
    inner: Box<dyn Predictor>,
    cfg: GuardConfig,
    /// The last sensed (time, speed) of the lead that was differenced.
    last: Option<(f64, f64)>,
    /// The largest acceleration the lead has been seen to reach [m/s²].
    seen_accel_m_s2: f64,
}

impl Guarded {
    pub fn new(inner: Box<dyn Predictor>, cfg: GuardConfig) -> Self {
        Guarded {
            inner,
            cfg,
            last: None,
            seen_accel_m_s2: 0.0,
        }
    }

    /// The acceleration the caps allow now, after absorbing the lead's speed at `t`.
    fn allowed_accel(&mut self, t: f64, speed: f64) -> f64 {
        match self.last {
            Some((t0, v0)) if t - t0 >= self.cfg.min_interval_s => {
                self.seen_accel_m_s2 = self.seen_accel_m_s2.max((speed - v0) / (t - t0));
                self.last = Some((t, speed));
            }
            Some(_) => {}
            None => self.last = Some((t, speed)),
        }
        if speed < self.cfg.rest_speed_m_s {
            0.0
        } else {
            self.seen_accel_m_s2
        }
    }
}

impl Predictor for Guarded {
    fn predict(&mut self, obs: &Observation, horizon_s: f64, dt_s: f64) -> LeadPrediction {
        let mut p = self.inner.predict(obs, horizon_s, dt_s);
        let Some(lead) = obs.preceding else {
            return p;
        };
        let a = self.allowed_accel(obs.time_s, lead.speed_m_s);
        let v0 = lead.speed_m_s.max(0.0);
        for k in 0..p.len() {
            let tau = p.t0_s + k as f64 * p.dt_s - obs.time_s;
            if tau < 0.0 {
                continue;
            }
            p.speed_m_s[k] = p.speed_m_s[k].min(v0 + a * tau);
            p.pos_m[k] = p.pos_m[k].min(lead.pos_m + v0 * tau + 0.5 * a * tau * tau);
        }
        p.source = format!("{}+guard", p.source);
        p
    }

    fn is_oracle(&self) -> bool {
        self.inner.is_oracle()
    }
}

#[cfg(test)]
#[path = "guarded_tests.rs"]
mod tests;
