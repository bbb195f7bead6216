//! The start-up lag of queues, learnt from the move-offs `cf-rollout` sees.
//!
//! A vehicle standing before a red waits for the cars between it and the line
//! to leave: it moves off its reaction time plus one start-up lag per car after
//! the line opens. So each move-off seen from a wait at a known red (the lead by
//! the ego's sensor, a connected vehicle by its broadcasts) is one sample of the
//! lag: (move-off − opening − reaction) / cars ahead, the cars counted by the
//! jam spacing. Connected vehicles ahead of the lead move off before it does:
//! with them, the lag is known at the trip's first red, before the lead moves.
//! Only observations up to now are ever used.

use super::launch::STANDING_M_S;
use super::Samples;
use crate::spat::SignalPlan;
use std::collections::BTreeMap;

/// Whose move-off: the lead, or a connected vehicle by its id.
#[derive(Debug, Clone, Copy)]
pub(super) enum Who<'a> {
    Lead,
    Connected(&'a str),
}

/// A wait at a red: when the line opens, and how many cars stand between.
type Wait = (f64, f64);

#[derive(Debug, Clone, Default)]
pub(super) struct Startup {
    lead: Option<Wait>,
    connected: BTreeMap<String, Wait>,
    /// Each move-off seen: (cars ahead, delay after the opening [s]), the
    /// most recent `window`.
    seen: Vec<(f64, f64)>,
}

/// How a queue leaves: the first car a reaction time after the opening, each
/// car behind it a lag later.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Discharge {
    pub(super) reaction_s: f64,
    pub(super) lag_s: f64,
}

impl Startup {
    /// A vehicle (its front at `front_m`, its speed `speed_m_s`) seen at `t`:
    /// while it stands before a red, remember the wait.
    pub(super) fn observe(
        &mut self,
        who: Who<'_>,
        t: f64,
        plans: &[SignalPlan],
        front_m: f64,
        speed_m_s: f64,
        jam_m: f64,
    ) {
        if speed_m_s >= STANDING_M_S {
            return;
        }
        let red = plans
            .iter()
            .filter(|p| p.closed_at(t) && p.pos_m > front_m - 1.0 && p.pos_m < front_m + 250.0)
            .min_by(|a, b| a.pos_m.total_cmp(&b.pos_m));
        let Some(wait) = red.and_then(|p| {
            let ahead = ((p.pos_m - front_m) / jam_m).floor();
            p.closed.map(|(_, until)| (until, ahead))
        }) else {
            return;
        };
        match who {
            Who::Lead => self.lead = Some(wait),
            Who::Connected(id) => {
                self.connected.insert(id.to_owned(), wait);
            }
        }
    }

    /// The vehicle moved off at `t_off`: its wait, if one was seen, gives a
    /// sample.
    pub(super) fn moved_off(&mut self, who: Who<'_>, t_off: f64, window: usize) {
        let wait = match who {
            Who::Lead => self.lead.take(),
            Who::Connected(id) => self.connected.remove(id),
        };
        let Some((opens, ahead)) = wait else { return };
        if opens.is_finite() && t_off > opens && t_off - opens < 60.0 {
            if self.seen.len() == window {
                self.seen.remove(0);
            }
            self.seen.push((ahead, t_off - opens));
        }
    }

    /// Forget the waits of connected vehicles no longer heard.
    pub(super) fn keep_heard(&mut self, heard: impl Fn(&str) -> bool) {
        self.connected.retain(|id, _| heard(id));
    }

    /// The discharge the move-offs seen say, from `prior`. With cars ahead
    /// at three counts or more, both its reaction and lag are fitted (least
    /// squares); with fewer, the lag alone, as the median over the move-offs
    /// with cars ahead, less the prior reaction.
    pub(super) fn discharge(&self, prior: Discharge) -> Discharge {
        let behind: Vec<(f64, f64)> = self.seen.iter().copied().filter(|s| s.0 >= 1.0).collect();
        let counts = {
            let mut c: Vec<i64> = self.seen.iter().map(|s| s.0 as i64).collect();
            c.sort_unstable();
            c.dedup();
            c.len()
        };
        if counts >= 3 {
            let n = self.seen.len() as f64;
            let (sx, sy) = self
                .seen
                .iter()
                .fold((0.0, 0.0), |a, s| (a.0 + s.0, a.1 + s.1));
            let (mx, my) = (sx / n, sy / n);
            let sxx: f64 = self.seen.iter().map(|s| (s.0 - mx).powi(2)).sum();
            let sxy: f64 = self.seen.iter().map(|s| (s.0 - mx) * (s.1 - my)).sum();
            let lag_s = (sxy / sxx).clamp(0.2, 3.0);
            return Discharge {
                reaction_s: (my - lag_s * mx).clamp(0.0, 3.0),
                lag_s,
            };
        }
        let mut lags = Samples::default();
        for (cars, delay) in behind {
            lags.push(
                ((delay - prior.reaction_s) / cars).clamp(0.2, 3.0),
                usize::MAX,
            );
        }
        Discharge {
            lag_s: lags.quantile_of_at_least(0.5, 1).unwrap_or(prior.lag_s),
            ..prior
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PRIOR: Discharge = Discharge {
        reaction_s: 1.0,
        lag_s: 0.75,
    };

    fn red_until(t: f64) -> Vec<SignalPlan> {
        vec![SignalPlan {
            id: "s".into(),
            pos_m: 100.0,
            closed: Some((0.0, t)),
        }]
    }

    /// A vehicle standing `cars` jam spacings (7.5 m) before a line red until
    /// 20 s, seen at 10 s; it moves off at `t_off`.
    fn wait_and_go(s: &mut Startup, who: Who<'_>, cars: f64, t_off: f64) {
        s.observe(
            who,
            10.0,
            &red_until(20.0),
            100.0 - 7.5 * cars - 0.1,
            0.0,
            7.5,
        );
        s.moved_off(who, t_off, 10);
    }

    #[test]
    fn one_move_off_gives_the_lag_past_the_prior_reaction_and_a_stray_one_nothing() {
        let mut s = Startup::default();
        assert_eq!(s.discharge(PRIOR), PRIOR);
        // Four cars ahead, off 3 s after the opening: (3 - 1) / 4.
        wait_and_go(&mut s, Who::Connected("a"), 4.0, 23.0);
        assert_eq!(s.discharge(PRIOR).lag_s, 0.5);
        // A move-off without a wait seen (moving when first heard) adds nothing.
        s.moved_off(Who::Connected("b"), 24.0, 10);
        assert_eq!(s.seen.len(), 1);
    }

    #[test]
    fn move_offs_from_three_places_in_line_fit_reaction_and_lag() {
        // SUMO-like: 0.3 s to react, 0.45 s per car ahead.
        let mut s = Startup::default();
        for (k, cars) in [0.0, 2.0, 5.0, 6.0].into_iter().enumerate() {
            let id = format!("v{k}");
            wait_and_go(&mut s, Who::Connected(&id), cars, 20.0 + 0.3 + 0.45 * cars);
        }
        let d = s.discharge(PRIOR);
        assert!(
            (d.reaction_s - 0.3).abs() < 1e-9 && (d.lag_s - 0.45).abs() < 1e-9,
            "{d:?}"
        );
    }

    #[test]
    fn a_vehicle_no_longer_heard_is_forgotten() {
        let mut s = Startup::default();
        s.observe(Who::Connected("a"), 10.0, &red_until(20.0), 70.0, 0.0, 7.5);
        s.keep_heard(|id| id != "a");
        s.moved_off(Who::Connected("a"), 23.0, 10);
        assert_eq!(s.discharge(PRIOR), PRIOR);
    }
}
