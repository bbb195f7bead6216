//! The rollout of `cf-rollout`: the observed chain driven forward over the
//! horizon (IDM on each vehicle's own road, Newell's bound behind the vehicle
//! ahead), and the queue that each vehicle's own braking gives away.

use super::launch::{LaunchBound, STANDING_M_S};
use super::tracks::{rear_at, Fix};
use super::{CfRollout, Idm};
use crate::spat::SignalPlan;

/// One vehicle of the rollout: rear bumper, speed, its acceleration as last
/// observed (carried over the rollout's first second) and its driver's
/// desired speed as estimated.
#[derive(Debug, Clone, Copy)]
pub(super) struct Car {
    pub(super) rear: f64,
    pub(super) v: f64,
    pub(super) accel: f64,
    pub(super) desired_m_s: f64,
}

/// Slower than this [m/s], a vehicle is standing (or creeping) in a queue.
const QUEUED_M_S: f64 = 1.0;

/// Newell's bound of a follower of the chain behind the vehicle ahead of it:
/// `cars` jam spacings back, `lag_s` later, and how much closer than that it
/// already is now (the bound holds relative to the present).
#[derive(Debug, Clone, Copy, Default)]
struct Link {
    cars: f64,
    lag_s: f64,
    excess_m: f64,
}

/// A queue of vehicles the ego cannot see, standing ahead of the front-most
/// observed vehicle until `release_s`: its tail (a rear bumper) at `tail_m`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Queue {
    tail_m: f64,
    release_s: f64,
}

/// When a line closed until `until` opens, seen from `t0`: a red with no known
/// end is taken to stay beyond any horizon.
fn opening_time(until: f64, t0: f64) -> f64 {
    if until.is_finite() {
        until
    } else {
        t0 + 1e3
    }
}

impl CfRollout {
    /// The queue ahead of `car` that its own motion gives away: a vehicle
    /// stopped, or braking to stop, well before a stop line stands behind
    /// cars, seen or not (every car of the chain gets its own: between two
    /// observed ones there may be cars nobody broadcasts). They leave one after
    /// the other once the line opens, a start-up lag apart, a jam spacing `jam_m`
    /// each. A vehicle already moving off at a green has none left ahead of it
    /// to wait for.
    pub(super) fn unseen_queue(
        &self,
        car: Car,
        plans: &[SignalPlan],
        jam_m: f64,
        t0: f64,
    ) -> Option<Queue> {
        let front = car.rear + self.cfg.length_m;
        let line = plans
            .iter()
            .map(|p| p.pos_m)
            .filter(|&x| x > front + 8.0 && x < front + 250.0)
            .min_by(f64::total_cmp)?;
        let b = -car.accel;
        let at_line = || plans.iter().filter(move |p| p.pos_m == line);
        let green = !at_line().any(|p| p.closed_at(t0));
        if green && car.accel > 0.2 {
            // Moving off at a green: what stood ahead of it is discharging.
            return None;
        }
        let stop_at = if car.v < QUEUED_M_S {
            front
        } else if b > 0.3 {
            front + car.v * car.v / (2.0 * b)
        } else {
            return None;
        };
        if stop_at > line - 8.0 {
            return None;
        }
        let ahead = ((line - stop_at) / jam_m).floor().max(1.0);
        let release_s = if green {
            // Green already: the start-up wave has been travelling since the
            // line opened, whether this car stands or still rolls up to the
            // tail; it reaches the tail as it would have from the red. Not
            // seen open (the red was not seen): it is taken to reach it now.
            match at_line()
                .filter_map(|p| self.opened_at(p, t0))
                .reduce(f64::max)
            {
                Some(opened) => (opened + ahead * self.discharge().lag_s).max(t0),
                None => t0 + self.discharge().lag_s,
            }
        } else {
            let until = at_line()
                .filter_map(|p| p.closed.map(|(_, until)| until))
                .fold(t0, f64::max);
            let opens = opening_time(until, t0);
            opens + ahead * self.discharge().lag_s
        };
        Some(Queue {
            tail_m: stop_at + self.cfg.prior.standstill_gap_m,
            release_s,
        })
    }

    /// The queue the traffic itself implies ahead of the chain's front-most
    /// vehicle `car`: it is seldom the first in line. Cars nobody broadcasts are
    /// taken to drive ahead of it at the spacing of the drivers' prior headway
    /// at its speed (the learnt headway is no measure of density: it is drawn
    /// from connected pairs with unseen cars between them), and those that
    /// reach the nearest closed line before it opens stand there, a jam
    /// spacing `jam_m` apart, leaving a start-up lag apart once it opens.
    pub(super) fn traffic_queue(
        &self,
        car: Car,
        plans: &[SignalPlan],
        jam_m: f64,
        t0: f64,
    ) -> Option<Queue> {
        let len = self.cfg.length_m;
        let front = car.rear + len;
        let (line, until) = plans
            .iter()
            .filter(|p| p.closed_at(t0) && p.pos_m > front + 8.0)
            .map(|p| (p.pos_m, p.closed.map_or(f64::INFINITY, |c| c.1)))
            .min_by(|a, b| a.0.total_cmp(&b.0))?;
        let opens = opening_time(until, t0);
        let spacing_m = len + self.cfg.prior.standstill_gap_m + self.cfg.prior.headway_s * car.v;
        let arriving = (line - front).min(car.v.max(5.0) * (opens - t0));
        let n = (arriving / spacing_m).floor();
        (n >= 1.0).then_some(Queue {
            tail_m: line - (n - 1.0) * jam_m - len,
            release_s: opens + n * self.discharge().lag_s,
        })
    }

    /// Roll `chain` (front-most first, the lead last; `pasts` their observed
    /// tracks) forward `n` grid points of `dt`; the lead's positions and speeds.
    /// `idm`'s desired speed is a factor on each vehicle's own.
    /// Every vehicle drives the IDM towards what stands on its own road (closed
    /// stop lines, the queue its own braking gives away); a follower then keeps
    /// Newell's bound behind the vehicle ahead, rear_i(s) ≤ rear_{i−1}(s − τ) −
    /// δ + e_i: τ the drivers' headway, δ the jam spacing `jam_m` (for a
    /// follower standing in a queue, n cars back, n δ and n start-up lags:
    /// [`Link`]), e_i ≥ 0 how much closer than the bound it is now (the bound holds relative to the present;
    /// a follower is never pushed back). Before t0, rear_{i−1} is its track.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn roll(
        &self,
        chain: &[Car],
        pasts: &[&[Fix]],
        plans: &[SignalPlan],
        queues: &[Option<Queue>],
        idm: Idm,
        jam_m: f64,
        launch: Option<LaunchBound<'_>>,
        t0: f64,
        n: usize,
        dt: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let len = self.cfg.length_m;
        let (headway, delta) = (idm.headway_s, jam_m);
        let discharge = self.discharge();
        let observed = |i: usize, ts: f64| {
            let c = chain[i];
            let now = Fix {
                t: t0,
                rear: c.rear,
                v: c.v,
            };
            rear_at(pasts[i], ts.min(t0), now)
        };
        // How each follower keeps behind the vehicle ahead of it in the chain.
        // A moving one trails it by the drivers' headway, a jam spacing back.
        // A standing one is in a queue: it moves off a start-up lag per car
        // after it (a queue leaves faster than drivers follow; counting cars
        // nobody broadcasts standing between, by the jam spacing).
        let links: Vec<Link> = (0..chain.len())
            .map(|i| {
                if i == 0 {
                    return Link::default();
                }
                let (me, ahead) = (chain[i], chain[i - 1]);
                let (cars, lag_s) = if me.v < QUEUED_M_S {
                    let cars = ((ahead.rear - me.rear) / delta).round().max(1.0);
                    (cars, cars * discharge.lag_s)
                } else {
                    (1.0, headway)
                };
                Link {
                    cars,
                    lag_s,
                    excess_m: (me.rear - (observed(i - 1, t0 - lag_s) - cars * delta)).max(0.0),
                }
            })
            .collect();
        let mut cars = chain.to_vec();
        let last = cars.len() - 1;
        // Rollout positions of every vehicle, for the shifted bound.
        let mut rolled: Vec<Vec<f64>> = cars.iter().map(|c| vec![c.rear]).collect();
        // A stopped driver moves off a reaction time after what held it moved or
        // cleared (start-up wave of a queue): since when each one's way is clear.
        let mut clear_since: Vec<Option<f64>> = vec![None; cars.len()];
        // When the lead moved off (rollout time), for its launch bound.
        let mut moved_off = launch.and_then(|b| b.moved_off_s);
        let (mut pos, mut speed) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            pos.push(cars[last].rear);
            speed.push(cars[last].v);
            if k + 1 == n {
                break;
            }
            let t = t0 + k as f64 * dt;
            let mut next = cars.clone();
            for i in 0..cars.len() {
                let me = cars[i];
                let front = me.rear + len;
                let mut ahead = None;
                if let Some(q) = queues[i].filter(|q| t < q.release_s) {
                    ahead = Some(((q.tail_m - front).max(0.1), 0.0));
                }
                for p in plans.iter().filter(|p| p.closed_at(t)) {
                    let dist = p.pos_m - front;
                    let can_stop = dist > me.v * me.v / (2.0 * self.cfg.stop_decel_m_s2);
                    if dist > -0.5 && can_stop && ahead.is_none_or(|(g, _)| dist < g) {
                        ahead = Some((dist.max(0.1), 0.0));
                    }
                }
                let blocked = ahead.is_some_and(|(g, v_ahead)| v_ahead < 0.1 && g < 30.0);
                clear_since[i] = if blocked {
                    None
                } else {
                    clear_since[i].or(Some(t))
                };
                let waiting =
                    me.v < 0.1 && clear_since[i].is_none_or(|c| t - c < discharge.reaction_s);
                let driver = Idm {
                    desired_speed_m_s: idm.desired_speed_m_s * me.desired_m_s,
                    ..idm
                };
                let mut a = if waiting {
                    0.0
                } else {
                    driver.accel(me.v, ahead)
                };
                if let Some(b) = launch.filter(|_| i == last) {
                    if moved_off.is_none() && me.v >= STANDING_M_S {
                        moved_off = Some(t);
                    }
                    a = a.min(b.max_accel(me.v, moved_off.map_or(0.0, |m| t - m)));
                }
                // The measured acceleration carries over the first second.
                let w = (-(k as f64 * dt)).exp();
                a = w * me.accel + (1.0 - w) * a;
                let v = (me.v + a * dt).max(0.0);
                next[i] = Car {
                    rear: me.rear + 0.5 * (me.v + v) * dt,
                    v,
                    ..me
                };
                if i > 0 {
                    let link = links[i];
                    let s = (k + 1) as f64 - link.lag_s / dt; // the shifted time, in steps
                    let ahead_then = if s < 0.0 {
                        observed(i - 1, t0 + s * dt)
                    } else {
                        let j = s.floor() as usize;
                        let r = &rolled[i - 1];
                        let r1 = r.get(j + 1).copied().unwrap_or(next[i - 1].rear);
                        r[j] + (s - j as f64) * (r1 - r[j])
                    };
                    let bound = (ahead_then - link.cars * delta + link.excess_m).max(me.rear);
                    if next[i].rear > bound {
                        next[i].v = ((bound - me.rear) / dt).min(v.max(me.v));
                        next[i].rear = bound;
                    }
                }
            }
            for (r, c) in rolled.iter_mut().zip(&next) {
                r.push(c.rear);
            }
            cars = next;
        }
        (pos, speed)
    }
}
