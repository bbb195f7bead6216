//! What `cf-rollout` remembers of each connected vehicle: its recent broadcasts,
//! so the rollout can ask where a vehicle ahead *was* (Newell's shifted
//! trajectory reaches into the past for the first τ seconds) and how hard it was
//! accelerating when last heard. Only broadcasts up to now are ever stored.

use std::collections::BTreeMap;

/// How far back a track reaches [s]: more than any wave lag τ times the chain.
const KEEP_S: f64 = 20.0;

/// One broadcast: time, rear bumper, speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fix {
    pub t: f64,
    pub rear: f64,
    pub v: f64,
}

/// Recent fixes of every connected vehicle in range, by id, oldest first.
#[derive(Debug, Clone, Default)]
pub struct Tracks(BTreeMap<String, Vec<Fix>>);

impl Tracks {
    /// Record the vehicles heard at `t`; a vehicle not heard now is forgotten
    /// (out of range, or its broadcast lost: its old track would be stale).
    pub fn record<'a>(&mut self, t: f64, heard: impl Iterator<Item = (&'a str, f64, f64)>) {
        let mut next = BTreeMap::new();
        for (id, rear, v) in heard {
            let mut fixes = self.0.remove(id).unwrap_or_default();
            fixes.retain(|f| t - f.t < KEEP_S && f.t < t);
            fixes.push(Fix { t, rear, v });
            next.insert(id.to_owned(), fixes);
        }
        self.0 = next;
    }

    pub fn get(&self, id: &str) -> &[Fix] {
        self.0.get(id).map_or(&[], Vec::as_slice)
    }

    /// The vehicle's acceleration between its last two fixes (0 with fewer, or
    /// when they are more than 3 s apart).
    pub fn accel(&self, id: &str) -> f64 {
        match self.get(id) {
            [.., a, b] => accel_between((a.t, a.v), (b.t, b.v)).map_or(0.0, |x| x.clamp(-9.0, 5.0)),
            _ => 0.0,
        }
    }
}

/// The acceleration between two (time, speed) samples, unless they are under
/// 0.05 s or 3 s and more apart (too close to tell, or too far to be one move).
pub fn accel_between(then: (f64, f64), now: (f64, f64)) -> Option<f64> {
    let dt = now.0 - then.0;
    (dt > 0.05 && dt < 3.0).then(|| (now.1 - then.1) / dt)
}

/// The rear position at `ts` (≤ the last fix's time) along `fixes`, linear
/// between fixes; before the first one, back along the first fix's speed.
/// `now` is the state to use when there are no fixes.
pub fn rear_at(fixes: &[Fix], ts: f64, now: Fix) -> f64 {
    let first = fixes.first().copied().unwrap_or(now);
    if ts <= first.t {
        return first.rear - first.v * (first.t - ts);
    }
    fixes
        .windows(2)
        .find(|w| ts <= w[1].t)
        .map_or(now.rear, |w| {
            let f = (ts - w[0].t) / (w[1].t - w[0].t).max(1e-9);
            w[0].rear + f * (w[1].rear - w[0].rear)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_track_interpolates_its_past_and_forgets_what_is_no_longer_heard() {
        let mut tr = Tracks::default();
        tr.record(0.0, [("a", 0.0, 10.0), ("b", 50.0, 0.0)].into_iter());
        tr.record(1.0, [("a", 10.0, 12.0)].into_iter());
        assert_eq!(tr.get("b"), &[]);
        let now = *tr.get("a").last().unwrap();
        assert!((rear_at(tr.get("a"), 0.5, now) - 5.0).abs() < 1e-12);
        // Before the first fix: back along its speed.
        assert!((rear_at(tr.get("a"), -1.0, now) + 10.0).abs() < 1e-12);
        assert!((tr.accel("a") - 2.0).abs() < 1e-12);
        assert_eq!(tr.accel("b"), 0.0);
    }
}
