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
//! * **σ from its own error.** Each prediction is kept for the horizon; when the
//!   lead is sensed, every kept prediction that reached this time is scored, and
//!   the root mean square of its *over*-predictions of the lead's position (the
//!   direction that closes the gap) at that lead time is kept per second of lead
//!   time (over the last [`GuardConfig::error_window`] scores). σ at each step is
//!   at least that error, interpolated over the lead time, so the MPCs' β·σ band
//!   widens where this predictor has been too optimistic on this trip.
//!
//! The caps only lower a prediction: where the predictor foresees a slower lead
//! (braking, a queue ahead) its prediction stands. Without a sensed lead the
//! prediction is passed on unchanged. The guard reads nothing but the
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
    /// Scores kept per second of lead time for σ (60: the last minute at a 1 s period).
    pub error_window: usize,
}

impl Default for GuardConfig {
    fn default() -> Self {
        GuardConfig {
            rest_speed_m_s: 0.1,
            min_interval_s: 0.5,
            error_window: 60,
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
    /// The predictions still reaching into the future, as made (after the caps).
    kept: std::collections::VecDeque<LeadPrediction>,
    /// Squared over-predictions per whole second of lead time (index 0: 1 s).
    over_sq: Vec<std::collections::VecDeque<f64>>,
}

impl Guarded {
    pub fn new(inner: Box<dyn Predictor>, cfg: GuardConfig) -> Self {
        Guarded {
            inner,
            cfg,
            last: None,
            seen_accel_m_s2: 0.0,
            kept: Default::default(),
            over_sq: Vec::new(),
        }
    }

    /// Scores the kept predictions against the lead sensed at `t` (rear bumper
    /// `pos`), drops those that end before `t`.
    fn score(&mut self, t: f64, pos: f64) {
        self.kept
            .retain(|p| p.t0_s + (p.len() - 1) as f64 * p.dt_s >= t);
        for p in &self.kept {
            let lead_time = t - p.t0_s;
            let whole = lead_time.round();
            // Scored at whole seconds of lead time (the loop predicts every period).
            if whole < 1.0 || (lead_time - whole).abs() > 0.5 * p.dt_s {
                continue;
            }
            let (predicted, _, _) = p.at(t);
            let i = whole as usize - 1;
            if self.over_sq.len() <= i {
                self.over_sq.resize_with(i + 1, Default::default);
            }
            let q = &mut self.over_sq[i];
            if q.len() == self.cfg.error_window {
                q.pop_front();
            }
            q.push_back((predicted - pos).max(0.0).powi(2));
        }
    }

    /// The RMS over-prediction at `lead_time` s: linear between the whole seconds
    /// scored (0 at lead time 0), the last one held beyond them.
    fn own_error(&self, lead_time: f64) -> f64 {
        let rms = |i: usize| {
            let q = &self.over_sq[i];
            if q.is_empty() {
                0.0
            } else {
                (q.iter().sum::<f64>() / q.len() as f64).sqrt()
            }
        };
        if self.over_sq.is_empty() || lead_time <= 0.0 {
            return 0.0;
        }
        let x = lead_time.min(self.over_sq.len() as f64);
        let hi = x.ceil() as usize;
        let lo_val = if hi <= 1 { 0.0 } else { rms(hi - 2) };
        let f = x - (hi as f64 - 1.0);
        lo_val + f * (rms(hi - 1) - lo_val)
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
        self.score(obs.time_s, lead.pos_m);
        let a = self.allowed_accel(obs.time_s, lead.speed_m_s);
        let v0 = lead.speed_m_s.max(0.0);
        for k in 0..p.len() {
            let tau = p.t0_s + k as f64 * p.dt_s - obs.time_s;
            if tau < 0.0 {
                continue;
            }
            p.speed_m_s[k] = p.speed_m_s[k].min(v0 + a * tau);
            p.pos_m[k] = p.pos_m[k].min(lead.pos_m + v0 * tau + 0.5 * a * tau * tau);
            p.sigma_pos_m[k] = p.sigma_pos_m[k].max(self.own_error(tau));
        }
        p.source = format!("{}+guard", p.source);
        self.kept.push_back(p.clone());
        p
    }

    fn is_oracle(&self) -> bool {
        self.inner.is_oracle()
    }
}

#[cfg(test)]
#[path = "guarded_tests.rs"]
mod tests;
