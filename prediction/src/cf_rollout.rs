//! `cf-rollout`: a microscopic lead predictor. The vehicles the ego can observe
//! ahead of it (the lead by its sensors, connected vehicles in V2X range) are
//! rolled forward over the horizon, front to back, stopping at the stop lines
//! SPaT says are closed (so queues form at a red). Each drives the intelligent
//! driver model on its own road; a vehicle behind another observed one also
//! keeps to Newell's simplified car following (Newell 2002): it is never further
//! than the vehicle ahead was τ earlier, a jam spacing δ back (τ the drivers'
//! headway; for one standing in a queue, the queue's start-up lag). Chaining IDM
//! followers compounds the model's lag at every link (a queue's discharge came
//! out 30–50 m slow at 10 s with all vehicles connected); Newell's shift reads the
//! car ahead's own observed track for the first τ seconds instead. Any observed
//! vehicle may stand behind vehicles nobody broadcasts: the queue its own
//! braking gives away before a red is placed ahead of it.
//!
//! The IDM parameters are the *drivers'*, which no car is told: they are estimated
//! online from what has been observed so far (desired speed from the fastest
//! speeds seen, the lead's own for the lead, or the speed it has held
//! steadily for a while; acceleration and braking from the
//! lead's observed speed changes; jam spacing from standing neighbours;
//! time headway from observed pairs of connected vehicles following each other),
//! starting from stated urban priors. Uncertainty comes from a fixed ensemble of
//! parameter perturbations around the estimate: σ at each step is the spread of
//! the members' lead positions plus a floor for the sensor error, so the MPCs'
//! β·σ band keeps a σ. Everything is deterministic (no random draws).
//!
//! Queues are learnt from the move-offs seen (`startup`): the lead's, and
//! those of connected vehicles, which leave the trip's first queue before the
//! lead does. The delay between a line opening and a vehicle moving off, against
//! the cars standing between it and the line (by the jam spacing), gives the
//! drivers' reaction time and the start-up lag per car the next queue is
//! released with (priors: 1 s, and a jam spacing over the congested wave speed
//! of `config/pw.toml`, 0.75 s per car; SUMO's platoons leave about 0.4–0.7 s
//! apart). The lines' openings are remembered, so a queue seen only after its
//! green leaves as it would have from the red. The lead's last
//! launch, acceleration against speed, bounds its next one while nobody ahead
//! of it is observed: with the traffic ahead unseen, the IDM alone would take
//! it to its own top speed (`launch`).
//!
//! A lead lost from sight (a sensor outage) is carried on from where it was last
//! sensed for a few seconds (`OUTAGE_BRIDGE_S`), its σ widened; only then is the road
//! ahead taken as empty.
//!
//! Positions: the lead is observed at its rear bumper; connected vehicles (as
//! broadcast) at their front, with an assumed length [`CfRolloutConfig::length_m`].

mod idm;
mod launch;
mod roll;
mod startup;
mod tracks;

use crate::config::PwConfig;
use crate::spat::SignalPlan;
use ecoshift_models::prediction::{LeadPrediction, Observation, Predictor, VehicleObs};
pub use idm::Idm;
use roll::Car;
use startup::{Discharge, Who};
use std::collections::BTreeMap;
use tracks::{accel_between, Fix, Tracks};

/// Settings of `cf-rollout`; the priors are what a new car would assume of
/// urban traffic before it has seen any.
#[derive(Debug, Clone)]
pub struct CfRolloutConfig {
    pub prior: Idm,
    /// Assumed length of every other vehicle [m] (SUMO's default passenger car).
    pub length_m: f64,
    /// A stop line is obeyed by a vehicle that can stop before it at this
    /// deceleration [m/s²]; a faster one runs the yellow.
    pub stop_decel_m_s2: f64,
    /// At most this many observed vehicles ahead of the lead are rolled out.
    pub max_ahead: usize,
    /// σ floor: sensor error at t = 0 [m] and its growth [m/s].
    pub sigma_floor_m: f64,
    pub sigma_rate_m_s: f64,
    /// Observed samples kept per estimate (the most recent).
    pub window: usize,
    /// A stopped driver moves off this long after its way clears [s] (the
    /// prior, until move-offs from three places in a queue have been seen).
    pub reaction_s: f64,
}

impl Default for CfRolloutConfig {
    fn default() -> Self {
        CfRolloutConfig {
            prior: Idm {
                desired_speed_m_s: 13.9,
                headway_s: 1.2,
                accel_m_s2: 1.5,
                decel_m_s2: 2.0,
                standstill_gap_m: 2.0,
            },
            length_m: 5.0,
            stop_decel_m_s2: 4.0,
            max_ahead: 4,
            sigma_floor_m: 0.3,
            sigma_rate_m_s: 0.15,
            window: 300,
            reaction_s: 1.0,
        }
    }
}

/// A lead unseen for up to this long [s] is carried on from where it was last
/// sensed; after that the road ahead counts as empty.
const OUTAGE_BRIDGE_S: f64 = 3.0;

/// A lead whose speed changed by less than this [m/s²] ...
const STEADY_M_S2: f64 = 0.15;
/// ... over this many observations in a row cruises at the speed it wants.
const STEADY_FOR: usize = 5;

/// Ensemble multipliers on (desired speed, headway, accel, decel): the nominal
/// member first, then one-at-a-time and paired perturbations.
const MEMBERS: [[f64; 4]; 9] = [
    [1.0, 1.0, 1.0, 1.0],
    [0.85, 1.0, 1.0, 1.0],
    [1.15, 1.0, 1.0, 1.0],
    [1.0, 0.7, 1.0, 1.0],
    [1.0, 1.4, 1.0, 1.0],
    [1.0, 1.0, 0.7, 1.0],
    [1.0, 1.0, 1.3, 1.0],
    [0.9, 1.25, 0.8, 1.2],
    [1.1, 0.8, 1.2, 0.8],
];

/// A bounded window of samples and its quantile.
#[derive(Debug, Clone, Default)]
struct Samples(Vec<f64>);

impl Samples {
    fn push(&mut self, x: f64, window: usize) {
        if x.is_finite() {
            if self.0.len() == window {
                self.0.remove(0);
            }
            self.0.push(x);
        }
    }
    /// The `q` quantile clamped to `range`, or `prior` while fewer than five
    /// samples are in.
    fn estimate(&self, q: f64, prior: f64, range: (f64, f64)) -> f64 {
        self.quantile(q)
            .map_or(prior, |x| x.clamp(range.0, range.1))
    }
    fn quantile(&self, q: f64) -> Option<f64> {
        self.quantile_of_at_least(q, 5)
    }
    /// The `q` quantile once `min_n` samples are in.
    fn quantile_of_at_least(&self, q: f64, min_n: usize) -> Option<f64> {
        if self.0.len() < min_n.max(1) {
            return None;
        }
        let mut s = self.0.clone();
        s.sort_by(f64::total_cmp);
        Some(s[((s.len() - 1) as f64 * q).round() as usize])
    }
}

#[derive(Debug, Clone)]
pub struct CfRollout {
    cfg: CfRolloutConfig,
    speeds: Samples,
    /// The lead's own speeds: its driver's desired speed, which the others'
    /// (a faster driver's) would overstate.
    lead_speeds: Samples,
    accels: Samples,
    decels: Samples,
    headways: Samples,
    /// Jam spacings (front to front) seen between standing neighbours.
    jams: Samples,
    last_lead: Option<(f64, f64)>,
    /// The lead as last sensed (time, rear, speed), to bridge a sensor outage.
    last_seen: Option<(f64, f64, f64)>,
    lead_accel: f64,
    /// For how many observations in a row the lead has cruised steadily.
    lead_steady_for: usize,
    tracks: Tracks,
    /// The lead's last launch from a stop, which bounds its next one.
    launches: launch::Launches,
    /// Start-up lags per queued car seen at move-offs (the lead's, the
    /// connected vehicles').
    startup: startup::Startup,
    /// How queues leave, as `startup` says after the last observation.
    discharge: Discharge,
    /// Per signal: the end of its last red as broadcast while it was red
    /// (once it is green, when it opened; a green's own message holds only
    /// the next red).
    red_until: BTreeMap<String, f64>,
    /// The traffic model's settings: its yellow rule and congested wave speed.
    traffic: PwConfig,
}

impl CfRollout {
    pub fn new(cfg: CfRolloutConfig) -> Self {
        let mut p = CfRollout {
            cfg,
            speeds: Samples::default(),
            lead_speeds: Samples::default(),
            accels: Samples::default(),
            decels: Samples::default(),
            headways: Samples::default(),
            jams: Samples::default(),
            last_lead: None,
            last_seen: None,
            lead_accel: 0.0,
            lead_steady_for: 0,
            tracks: Tracks::default(),
            launches: launch::Launches::default(),
            startup: startup::Startup::default(),
            discharge: Discharge {
                reaction_s: 0.0,
                lag_s: 0.0,
            },
            red_until: BTreeMap::new(),
            traffic: PwConfig::default(),
        };
        p.discharge = p.learnt_discharge();
        p
    }

    /// The drivers' parameters as estimated from everything observed so far.
    pub fn estimate(&self) -> Idm {
        let p = self.cfg.prior;
        Idm {
            desired_speed_m_s: self.speeds.estimate(0.95, p.desired_speed_m_s, (8.0, 40.0)),
            headway_s: self.headways.estimate(0.5, p.headway_s, (0.5, 3.0)),
            accel_m_s2: self.accels.estimate(0.9, p.accel_m_s2, (0.5, 4.0)),
            decel_m_s2: self.decels.estimate(0.9, p.decel_m_s2, (1.0, 5.0)),
            standstill_gap_m: p.standstill_gap_m,
        }
    }

    /// Newell's jam spacing δ (front to front) as estimated, or the prior one
    /// of a vehicle length, s0 and half a metre.
    fn jam_spacing_m(&self) -> f64 {
        let len = self.cfg.length_m;
        let prior = len + self.cfg.prior.standstill_gap_m + 0.5;
        self.jams.estimate(0.5, prior, (len + 0.5, 12.0))
    }

    /// How a queue leaves: fitted to the move-offs seen (`startup`), from the
    /// prior of a driver's reaction time and a lag per car of a jam spacing
    /// over the congested wave speed of the traffic model (`c_m_s` of
    /// `config/pw.toml`: the start-up wave travels back through the queue at
    /// it).
    fn discharge(&self) -> Discharge {
        self.discharge
    }

    /// [`Self::discharge`] from what has been seen so far.
    fn learnt_discharge(&self) -> Discharge {
        self.startup.discharge(Discharge {
            reaction_s: self.cfg.reaction_s,
            lag_s: self.jam_spacing_m() / self.traffic.c_m_s,
        })
    }

    /// When the line of `plan`, open at `t`, opened: the end of the red seen
    /// last, if that red was seen and ended less than a minute ago.
    pub(super) fn opened_at(&self, plan: &SignalPlan, t: f64) -> Option<f64> {
        let until = *self.red_until.get(&plan.id)?;
        (until <= t + 1e-9 && t - until < 60.0 && !plan.closed_at(t)).then_some(until)
    }

    /// Learn from one observation (only what it holds: the present; `plans`
    /// are its signals').
    fn absorb(&mut self, obs: &Observation, plans: &[SignalPlan]) {
        let w = self.cfg.window;
        let t = obs.time_s;
        let jam_m = self.jam_spacing_m();
        for p in plans {
            if let Some((_, until)) = p.closed.filter(|c| p.closed_at(t) && c.1.is_finite()) {
                self.red_until.insert(p.id.clone(), until);
            }
        }
        if let Some(l) = obs
            .preceding
            .filter(|l| l.pos_m.is_finite() && l.speed_m_s.is_finite())
        {
            self.speeds.push(l.speed_m_s, w);
            self.lead_speeds.push(l.speed_m_s, w);
            self.lead_accel = 0.0;
            let steady_for = std::mem::take(&mut self.lead_steady_for);
            if let Some((then, a)) = self
                .last_lead
                .and_then(|then| Some((then, accel_between(then, (t, l.speed_m_s))?)))
            {
                self.lead_accel = a.clamp(-9.0, 5.0);
                if a.abs() < STEADY_M_S2 && l.speed_m_s > 8.0 {
                    self.lead_steady_for = steady_for + 1;
                }
                if a > 0.2 && then.1 < 0.5 * self.estimate().desired_speed_m_s {
                    self.accels.push(a, w);
                } else if a < -0.5 {
                    self.decels.push(-a, w);
                }
            }
            self.last_lead = Some((t, l.speed_m_s));
            self.last_seen = Some((t, l.pos_m, l.speed_m_s.max(0.0)));
            let moved_off = self.launches.observe(Some((t, l.speed_m_s.max(0.0))));
            let front = l.pos_m + self.cfg.length_m;
            self.startup
                .observe(Who::Lead, t, plans, front, l.speed_m_s, jam_m);
            if let Some(t_off) = moved_off {
                self.startup.moved_off(Who::Lead, t_off, w);
            }
        } else {
            self.last_lead = None;
            self.launches.observe(None);
        }
        let mut ahead: Vec<(f64, f64)> = obs
            .connected
            .iter()
            .filter(|c| c.pos_m.is_finite() && c.speed_m_s.is_finite())
            .map(|c| (c.pos_m, c.speed_m_s))
            .collect();
        ahead.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, v) in &ahead {
            self.speeds.push(v, w);
        }
        // Steady following between consecutive connected vehicles: headway sample.
        for pair in ahead.windows(2) {
            let ((xf, vf), (xl, vl)) = (pair[0], pair[1]);
            let gap = xl - self.cfg.length_m - xf;
            if vf > 5.0 && (vf - vl).abs() < 1.0 && gap > 0.0 && gap < 60.0 {
                self.headways
                    .push((gap - self.cfg.prior.standstill_gap_m) / vf, w);
            }
        }
        // Standing neighbours (the lead's front among them): jam spacing samples.
        let len = self.cfg.length_m;
        if let Some(l) = obs.preceding.filter(|l| l.pos_m.is_finite()) {
            ahead.push((l.pos_m + len, l.speed_m_s));
            ahead.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        for pair in ahead.windows(2) {
            let ((xf, vf), (xl, vl)) = (pair[0], pair[1]);
            let d = xl - xf;
            if vf < 0.3 && vl < 0.3 && d > len && d < 15.0 {
                self.jams.push(d, w);
            }
        }
        // Connected vehicles' move-offs from a red (the lead's own, if it is
        // connected, counted once, above).
        let lead_front = obs
            .preceding
            .filter(|l| l.pos_m.is_finite())
            .map(|l| l.pos_m + len);
        for c in obs
            .connected
            .iter()
            .filter(|c| c.pos_m.is_finite() && c.speed_m_s.is_finite())
            .filter(|c| lead_front.is_none_or(|f| (c.pos_m - f).abs() > 1.0))
        {
            let who = Who::Connected(&c.id);
            let prev = self.tracks.get(&c.id).last().map(|p| (p.t, p.v));
            if let Some(t_off) = prev.and_then(|p| launch::move_off_time(p, (t, c.speed_m_s))) {
                self.startup.moved_off(who, t_off, w);
            }
            self.startup
                .observe(who, t, plans, c.pos_m, c.speed_m_s, jam_m);
        }
        self.startup
            .keep_heard(|id| obs.connected.iter().any(|c| c.id == id));
        self.tracks.record(
            t,
            obs.connected
                .iter()
                .filter(|c| c.pos_m.is_finite() && c.speed_m_s.is_finite())
                .map(|c| (c.id.as_str(), c.pos_m - len, c.speed_m_s)),
        );
        self.discharge = self.learnt_discharge();
    }
}

impl Default for CfRollout {
    fn default() -> Self {
        CfRollout::new(CfRolloutConfig::default())
    }
}

impl Predictor for CfRollout {
    fn predict(&mut self, obs: &Observation, horizon_s: f64, dt_s: f64) -> LeadPrediction {
        let t0 = obs.time_s;
        let plans: Vec<SignalPlan> = obs
            .signals
            .iter()
            .filter_map(|s| SignalPlan::from_obs(s, t0, &self.traffic).ok())
            .collect();
        self.absorb(obs, &plans);
        let n = (horizon_s / dt_s).round() as usize + 1;
        let len = self.cfg.length_m;
        // A lead lost from sight for a moment (a sensor outage) is still there:
        // it is carried on at its last sensed speed, its σ widened by how far a
        // braking driver could have got from that in the time.
        let sensed = obs
            .preceding
            .filter(|l| l.pos_m.is_finite() && l.speed_m_s.is_finite());
        let (lead, unseen_s) = match (sensed, self.last_seen) {
            (Some(l), _) => (
                Some(VehicleObs {
                    speed_m_s: l.speed_m_s.max(0.0),
                    ..l
                }),
                0.0,
            ),
            (None, Some((ts, x, v))) if t0 - ts <= OUTAGE_BRIDGE_S => (
                Some(VehicleObs {
                    pos_m: x + v * (t0 - ts),
                    speed_m_s: v,
                }),
                t0 - ts,
            ),
            (None, _) => (None, 0.0),
        };
        let Some(lead) = lead else {
            // Nothing in sight: a phantom far ahead at the ego's speed, as constant-speed.
            let v = obs.ego.speed_m_s;
            return LeadPrediction {
                t0_s: t0,
                dt_s,
                pos_m: (0..n)
                    .map(|k| obs.ego.pos_m + 500.0 + v * k as f64 * dt_s)
                    .collect(),
                speed_m_s: vec![v; n],
                sigma_pos_m: (0..n).map(|k| 0.5 * k as f64 * dt_s).collect(),
                source: "cf-rollout".into(),
            };
        };
        // The chain ahead of the lead: connected vehicles whose rear is ahead of the
        // lead's front (the lead itself, if connected, is thereby skipped).
        // Nobody is assumed to want to drive slower than it does now; the lead
        // as its own record says, the others as the drivers seen say. A lead
        // that has cruised steadily for a while wants the speed it holds: on
        // another stretch of road, or behind traffic nobody sees, it may want
        // less than the fastest it has driven (th55-like: 18.9 m/s held, 21.2
        // predicted at +10 s with the record's).
        let est = self.estimate();
        let lead_desired = if self.lead_steady_for >= STEADY_FOR {
            lead.speed_m_s
        } else {
            self.lead_speeds
                .estimate(0.95, self.cfg.prior.desired_speed_m_s, (8.0, 40.0))
                .max(lead.speed_m_s)
        };
        let mut ahead: Vec<(Car, &[Fix])> = obs
            .connected
            .iter()
            .filter(|c| c.pos_m.is_finite() && c.speed_m_s.is_finite())
            .map(|c| {
                let car = Car {
                    rear: c.pos_m - len,
                    v: c.speed_m_s.max(0.0),
                    accel: self.tracks.accel(&c.id),
                    desired_m_s: est.desired_speed_m_s.max(c.speed_m_s),
                };
                (car, self.tracks.get(&c.id))
            })
            .filter(|(c, _)| c.rear > lead.pos_m + len + 0.5)
            .collect();
        ahead.sort_by(|a, b| a.0.rear.total_cmp(&b.0.rear));
        // Only a vehicle directly ahead is a leader: behind a larger gap than the
        // drivers' headway explains there are cars nobody broadcasts, and
        // following the far one through them would close the gap in the rollout.
        let lead_car = Car {
            rear: lead.pos_m,
            v: lead.speed_m_s,
            accel: self.lead_accel,
            desired_m_s: lead_desired,
        };
        let mut chain = Vec::new();
        let mut follower = lead_car;
        for (c, past) in ahead {
            let gap = c.rear - (follower.rear + len);
            let explained = est.standstill_gap_m + 1.5 * est.headway_s * follower.v + 10.0;
            if gap > explained || chain.len() == self.cfg.max_ahead {
                break;
            }
            chain.push((c, past));
            follower = c;
        }
        chain.reverse(); // front-most first
        chain.push((lead_car, &[]));
        let (chain, pasts): (Vec<Car>, Vec<&[Fix]>) = chain.into_iter().unzip();
        let jam_m = self.jam_spacing_m();
        let mut queues: Vec<Option<roll::Queue>> = chain
            .iter()
            .map(|&c| self.unseen_queue(c, &plans, jam_m, t0))
            .collect();
        if queues[0].is_none() {
            queues[0] = self.traffic_queue(chain[0], &plans, jam_m, t0);
        }
        // The lead's last launch stands in for the traffic ahead that nobody
        // broadcasts; behind an observed car, the chain has it.
        let launch = self
            .launches
            .bound(lead.speed_m_s)
            .filter(|_| chain.len() == 1);
        let mut runs: Vec<(Vec<f64>, Vec<f64>)> = Vec::with_capacity(MEMBERS.len());
        for m in MEMBERS {
            // The member's desired speed scales every driver's own.
            let idm = Idm {
                desired_speed_m_s: m[0],
                headway_s: est.headway_s * m[1],
                accel_m_s2: est.accel_m_s2 * m[2],
                decel_m_s2: est.decel_m_s2 * m[3],
                standstill_gap_m: est.standstill_gap_m,
            };
            runs.push(self.roll(
                &chain, &pasts, &plans, &queues, idm, jam_m, launch, t0, n, dt_s,
            ));
        }
        let (pos, speed) = runs[0].clone();
        let unseen_sigma_m = 0.5 * est.decel_m_s2 * unseen_s * unseen_s;
        let sigma = (0..n)
            .map(|k| {
                let mean = runs.iter().map(|r| r.0[k]).sum::<f64>() / runs.len() as f64;
                let var =
                    runs.iter().map(|r| (r.0[k] - mean).powi(2)).sum::<f64>() / runs.len() as f64;
                var.sqrt()
                    + self.cfg.sigma_floor_m
                    + self.cfg.sigma_rate_m_s * k as f64 * dt_s
                    + unseen_sigma_m
            })
            .collect();
        LeadPrediction {
            t0_s: t0,
            dt_s,
            pos_m: pos,
            speed_m_s: speed,
            sigma_pos_m: sigma,
            source: "cf-rollout".into(),
        }
    }
}
