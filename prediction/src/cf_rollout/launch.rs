//! What `cf-rollout` remembers of the lead's own launches from a stop.
//!
//! After a queue discharges, the lead accelerates as the traffic ahead of it
//! lets it, not as its own driver would on a free road: with nobody ahead
//! observed, the IDM takes it to its own top speed (paper-sumo: 23.5 m/s
//! predicted 10 s after a launch where it held 19.6 behind the platoon). The
//! same platoon discharges the next queue much the same way, so the lead's last
//! observed launch, as acceleration against speed, bounds its acceleration in
//! the next one: from its move-off until as long after it as that launch was
//! recorded, the lead accelerates no harder than it did then at the same speed,
//! and not beyond the speed it settled at. Only observations up to now are ever
//! stored; before the first launch has been seen, nothing is bounded.

/// Standing below this speed [m/s]; moving off when it is passed.
pub(super) const STANDING_M_S: f64 = 0.3;
/// A launch is recorded at most this long after the move-off [s] ...
const RECORD_S: f64 = 30.0;
/// ... and ends earlier once the lead brakes harder than this [m/s²] ...
const END_BRAKING_M_S2: f64 = -0.5;
/// ... or accelerates less than this [m/s²] three samples in a row (settled).
const SETTLED_M_S2: f64 = 0.1;
/// A recording is a launch worth keeping only if it reached this speed [m/s].
const MIN_TOP_M_S: f64 = 8.0;

/// When a vehicle standing at the (time, speed) sample `prev` had moved off
/// by `now`: where its speed crossed [`STANDING_M_S`] between the two.
pub(super) fn move_off_time(prev: (f64, f64), now: (f64, f64)) -> Option<f64> {
    let ((tp, vp), (t, v)) = (prev, now);
    (vp < STANDING_M_S && v >= STANDING_M_S)
        .then(|| tp + (t - tp) * (STANDING_M_S - vp) / (v - vp).max(1e-9))
}

/// The lead's last complete launch: (time since move-off [s], speed [m/s]).
#[derive(Debug, Clone, Default)]
pub(super) struct Launches {
    last: Option<Vec<(f64, f64)>>,
    /// The launch being recorded.
    current: Option<Recording>,
    /// Last sample (time, speed) of the lead while standing or before.
    prev: Option<(f64, f64)>,
}

/// A launch being recorded: its move-off time, the samples since, and for how
/// many samples in a row it has hardly accelerated.
#[derive(Debug, Clone)]
struct Recording {
    t_off: f64,
    pts: Vec<(f64, f64)>,
    settled_for: usize,
}

/// The bound on the lead's launch for one rollout.
#[derive(Debug, Clone, Copy)]
pub(super) struct LaunchBound<'a> {
    profile: &'a [(f64, f64)],
    /// When the lead moved off (None: it has not, yet; it is standing).
    pub(super) moved_off_s: Option<f64>,
}

impl Launches {
    /// One sensed sample of the lead (None: not sensed now); the time it moved
    /// off, when this sample shows it just did.
    pub(super) fn observe(&mut self, sample: Option<(f64, f64)>) -> Option<f64> {
        let Some((t, v)) = sample else {
            self.current = None;
            self.prev = None;
            return None;
        };
        let mut moved_off = None;
        let off = self.prev.and_then(|prev| move_off_time(prev, (t, v)));
        match (&mut self.current, off) {
            (None, Some(t_off)) => {
                self.current = Some(Recording {
                    t_off,
                    pts: vec![(0.0, STANDING_M_S), (t - t_off, v)],
                    settled_for: 0,
                });
                moved_off = Some(t_off);
            }
            (Some(r), _) => {
                let (tl, vl) = *r.pts.last().expect("a recording has samples");
                let since = t - r.t_off;
                let a = (v - vl) / (since - tl).max(1e-9);
                r.settled_for = if a < SETTLED_M_S2 {
                    r.settled_for + 1
                } else {
                    0
                };
                if a < END_BRAKING_M_S2 || since > RECORD_S || r.settled_for >= 3 {
                    let pts = std::mem::take(&mut r.pts);
                    if pts.iter().any(|p| p.1 >= MIN_TOP_M_S) {
                        self.last = Some(pts);
                    }
                    self.current = None;
                } else {
                    r.pts.push((since, v));
                }
            }
            _ => {}
        }
        self.prev = Some((t, v));
        moved_off
    }

    /// The bound for a rollout from now, if a launch has been recorded and the
    /// lead (at `lead_speed_m_s` now) is standing or launching.
    pub(super) fn bound(&self, lead_speed_m_s: f64) -> Option<LaunchBound<'_>> {
        let profile = self.last.as_deref()?;
        let moved_off_s = match &self.current {
            Some(r) => Some(r.t_off),
            None if lead_speed_m_s < STANDING_M_S => None,
            None => return None,
        };
        Some(LaunchBound {
            profile,
            moved_off_s,
        })
    }
}

impl LaunchBound<'_> {
    /// The most the lead may accelerate at speed `v`, `since_s` after its
    /// move-off: the last launch's acceleration at that speed (0 at and above
    /// its top speed), or unbounded once past that launch's length.
    pub(super) fn max_accel(&self, v: f64, since_s: f64) -> f64 {
        let p = self.profile;
        let length = p.last().map_or(0.0, |x| x.0);
        if since_s > length {
            return f64::INFINITY;
        }
        for w in p.windows(2) {
            let ((t0, v0), (t1, v1)) = (w[0], w[1]);
            if v < v1 && v1 > v0 {
                return (v1 - v0) / (t1 - t0).max(1e-9);
            }
        }
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stop, then a launch to 20 m/s over 12 s, then cruising.
    fn launch(l: &mut Launches, t_stop: f64) {
        for k in 0..5 {
            l.observe(Some((t_stop + k as f64, 0.0)));
        }
        let speeds = [
            0.0, 2.0, 6.0, 10.0, 13.0, 15.5, 17.5, 18.8, 19.5, 19.9, 20.0, 20.0, 20.0, 20.0,
        ];
        for (k, v) in speeds.iter().enumerate() {
            l.observe(Some((t_stop + 5.0 + k as f64, *v)));
        }
    }

    #[test]
    fn a_launch_is_remembered_and_bounds_the_next_one() {
        let mut l = Launches::default();
        assert!(l.bound(0.0).is_none(), "nothing seen, nothing bounded");
        launch(&mut l, 0.0);
        // Standing again at the next red: the bound holds from the move-off.
        for k in 0..3 {
            l.observe(Some((40.0 + k as f64, 0.0)));
        }
        let b = l.bound(0.0).expect("a launch was recorded");
        assert!(b.moved_off_s.is_none());
        // 4 m/s/s between 2 and 6 m/s, 1.3 between 15.5 and 17.5 ... 0 at the top.
        assert!((b.max_accel(4.0, 2.0) - 4.0).abs() < 1e-9);
        assert!((b.max_accel(16.0, 6.0) - 2.0).abs() < 1e-9);
        assert_eq!(b.max_accel(20.0, 9.0), 0.0);
        // Past the recorded launch's length it no longer binds.
        assert!(b.max_accel(20.0, 60.0).is_infinite());
    }

    #[test]
    fn a_cruising_lead_is_not_bounded_and_a_creep_is_no_launch() {
        let mut l = Launches::default();
        launch(&mut l, 0.0);
        assert!(l.bound(20.0).is_none(), "cruising: no bound");
        let mut creep = Launches::default();
        for (k, v) in [0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 2.0, 0.0].iter().enumerate() {
            creep.observe(Some((k as f64, *v)));
        }
        assert!(creep.bound(0.0).is_none(), "2 m/s is a creep, not a launch");
    }
}
