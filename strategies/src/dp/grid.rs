//! The DP's state grid for one trip: stages in time, speed nodes, ego-position
//! nodes in a window that moves with the true lead, and gears; plus the true lead
//! sampled at every plant step.
//!
//! **A consistent grid: every transition lands exactly on a node.** A control is the
//! next speed node (constant acceleration (v_j - v_i) / stage over the stage), so
//! the stage's displacement is (v_i + v_j) stage / 2 = (i + j) dx with the position
//! step dx = dv stage / 2. With positions on multiples of dx (from the ego's start)
//! the next state is again a node: no interpolation, no interpolation bias, and the
//! value function is the exact optimum over piecewise-constant accelerations on
//! the grid. (The plant integrates constant acceleration exactly, trapezoids at
//! 0.1 s.) Only a start speed off the grid, or a plant drift, needs interpolating,
//! which the policy lookup does linearly in position (see `policy`).
//!
//! The position window at stage k covers gaps from d_min (less if the ego starts
//! too close) to the largest speed-dependent d_max(v); nodes outside the band at
//! their speed are infeasible. Grids nest: halving dv halves dx, so the coarse
//! grid's trajectories are all on the fine grid and the fine optimum is never
//! higher (the convergence check).
//!
//! The lead is a [`LeadPath`]: the true trajectory for the offline `dp`, or a
//! prediction with its β·σ margin for `dp-mpc` (the band's lower bound is measured
//! against the prediction less β σ, its upper bound against the prediction plus
//! β σ, so the band narrows by 2 β σ, never below `min_band_m`). A receding-horizon
//! grid can also be limited to the speeds reachable from the start
//! ([`StateGrid::limit_to_reachable`]), which removes no feasible trajectory.

use super::settings::DpSettings;
use crate::error::Error;
use crate::settings::Resolved;
use ecoshift_models::grid::Grid;
use ecoshift_models::prediction::LeadPrediction;
use ecoshift_models::scenario::Trajectory;
use ecoshift_models::Vehicle;

/// The lead a DP grid is built against.
pub trait LeadPath: Sync {
    /// The position the lower spacing bound is measured from at time t [m] (for a
    /// prediction: the predicted position less β σ).
    fn pos(&self, t: f64) -> f64;
    /// The (predicted) lead speed at time t [m/s].
    fn speed(&self, t: f64) -> f64;
    /// How much narrower the band is at time t [m] (2 β σ for a prediction).
    fn band_cut(&self, _t: f64) -> f64 {
        0.0
    }
    fn is_empty(&self) -> bool;
}

impl LeadPath for Trajectory {
    fn pos(&self, t: f64) -> f64 {
        self.at(t).0
    }
    fn speed(&self, t: f64) -> f64 {
        self.at(t).1
    }
    fn is_empty(&self) -> bool {
        Trajectory::is_empty(self)
    }
}

/// A lead prediction with the MPCs' confidence margin β σ on its position.
///
/// The lower confidence bound p - β σ is raised to its running maximum over the
/// horizon: a lead does not reverse, so its position at t is at least any earlier
/// lower bound. Without that, a σ that grows faster than a stopped lead moves
/// (the constant-speed predictor's does) would demand that a stopped ego back up.
pub struct PredictedLead<'a> {
    pub prediction: &'a LeadPrediction,
    pub beta: f64,
    /// The monotone lower bound at the prediction's samples.
    lower: Vec<f64>,
}

impl<'a> PredictedLead<'a> {
    pub fn new(prediction: &'a LeadPrediction, beta: f64) -> Self {
        let mut best = f64::NEG_INFINITY;
        let lower = prediction
            .pos_m
            .iter()
            .zip(&prediction.sigma_pos_m)
            .map(|(p, s)| {
                best = best.max(p - beta * s);
                best
            })
            .collect();
        PredictedLead {
            prediction,
            beta,
            lower,
        }
    }

    fn lower_at(&self, t: f64) -> f64 {
        let p = self.prediction;
        let n = self.lower.len();
        if n == 1 {
            return self.lower[0];
        }
        let x = ((t - p.t0_s) / p.dt_s).clamp(0.0, (n - 1) as f64);
        let i = (x.floor() as usize).min(n - 2);
        let f = x - i as f64;
        self.lower[i] + f * (self.lower[i + 1] - self.lower[i])
    }
}

impl LeadPath for PredictedLead<'_> {
    fn pos(&self, t: f64) -> f64 {
        self.lower_at(t)
    }
    fn speed(&self, t: f64) -> f64 {
        self.prediction.at(t).1
    }
    /// The upper bound is measured from p + β σ: the band narrows by
    /// (p + β σ) - lower (2 β σ unless the lower bound was raised).
    fn band_cut(&self, t: f64) -> f64 {
        let (p, _, sigma) = self.prediction.at(t);
        p + self.beta * sigma - self.lower_at(t)
    }
    fn is_empty(&self) -> bool {
        self.prediction.is_empty()
    }
}

#[derive(Debug, Clone)]
pub struct StateGrid {
    pub t0: f64,
    /// The stages from `t0`: whole stages only, at the stage length.
    pub time: Grid,
    /// Plant steps per stage, and their length [s].
    pub substeps: usize,
    pub sub_dt: f64,
    /// The trip ends here (inside the last stage if the duration is not a whole
    /// number of stages).
    pub end_time_s: f64,
    pub nv: usize,
    pub dv: f64,
    /// Position step dx = dv stage / 2 [m], window width [nodes], and the absolute
    /// node index of window slot 0 at each stage (k = 0..=n_stages): slot w of
    /// stage k is at p_ref + (base[k] + w) dx.
    pub dx: f64,
    pub nw: usize,
    pub base: Vec<i64>,
    /// Position of node 0: the ego's start [m].
    pub p_ref: f64,
    /// Gears the controller may choose (the vehicle's).
    pub n_gears: usize,
    /// Gears kept in the state: 1 when shifts are free (the value is gear-independent).
    pub state_gears: usize,
    /// Speed-node offsets reachable in one stage: off_min ..= off_min + n_off - 1.
    pub off_min: i64,
    pub n_off: usize,
    /// Excess gap at the start [m], and how far it lies outside the band [m].
    pub s_start: f64,
    pub start_ceiling_excess_m: f64,
    /// Lead position at t0 + n sub_dt for n = 0 ..= n_stages * substeps.
    pub lead_sub: Vec<f64>,
    /// Lead speed at the end of the last stage.
    pub lead_speed_end: f64,
    pub d_min: f64,
    pub h_min: f64,
    pub recovery_rate: f64,
    settings_ceiling: (f64, f64, f64),
    /// Band narrowing at the start of each stage (k = 0..=n_stages) [m].
    pub band_cut: Vec<f64>,
    /// Speed nodes allowed at each stage (k = 0..=n_stages), inclusive; all by default.
    pub speed_range: Vec<(usize, usize)>,
}

impl StateGrid {
    /// Stage length [s].
    pub fn stage_s(&self) -> f64 {
        self.time.dt_s
    }

    /// Whole stages of the trip.
    pub fn n_stages(&self) -> usize {
        self.time.steps()
    }

    pub fn new(
        settings: &Resolved<DpSettings>,
        vehicle: &Vehicle,
        lead: &dyn LeadPath,
        t0: f64,
        end_time_s: f64,
        start_pos_m: f64,
        start_speed_m_s: f64,
    ) -> Result<StateGrid, Error> {
        if lead.is_empty() {
            return Err(Error::Scenario("the lead trajectory is empty".into()));
        }
        if end_time_s.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) {
            return Err(Error::Scenario(format!(
                "end time {end_time_s} s is not after the start {t0} s"
            )));
        }
        let lim = &vehicle.config.limits;
        let stage = settings.stage_s;
        let substeps = settings.substeps();
        let sub_dt = stage / substeps as f64;
        // Whole stages only; the remainder (< one stage) is driven at constant speed
        // (see `DpSolution::tail`), so no stage costs energy after the trip's end.
        let n_stages = ((end_time_s - t0) / stage + 1e-6).floor().max(1.0) as usize;
        let dv = settings.speed_step_m_s;
        let nv = (lim.speed_max_m_s / dv + 1e-9).floor() as usize + 1;
        let off_min = (lim.accel_min_m_s2 * stage / dv - 1e-9).ceil() as i64;
        let off_max = (lim.accel_max_m_s2 * stage / dv + 1e-9).floor() as i64;
        if off_max < off_min {
            return Err(Error::setting(
                "speed_step_m_s",
                "no speed step is reachable within the acceleration bounds",
            ));
        }
        let lead_sub: Vec<f64> = (0..=n_stages * substeps)
            .map(|n| lead.pos(t0 + n as f64 * sub_dt))
            .collect();
        let lead_speed_end = lead.speed(t0 + n_stages as f64 * stage);
        let band_cut: Vec<f64> = (0..=n_stages)
            .map(|k| lead.band_cut(t0 + k as f64 * stage).max(0.0))
            .collect();
        let s_start = settings.excess_gap_m(lead.pos(t0) - start_pos_m, start_speed_m_s.max(0.0));
        if !s_start.is_finite() {
            return Err(Error::Scenario(
                "the start gap is not a finite number".into(),
            ));
        }
        let start_ceiling_excess_m = (s_start
            - (settings.excess_ceiling_m(start_speed_m_s.max(0.0)) - band_cut[0])
                .max(settings.min_band_m))
        .max(0.0);
        let dx = dv * stage / 2.0;
        // Gap range any speed may need: d_min (+ a start deficit) .. max_v d_max(v).
        let vmax = (nv - 1) as f64 * dv;
        let spacing = settings.grid().spacing;
        let gap_lo = spacing.d_min_m + s_start.min(0.0);
        let gap_hi = spacing.d_min_m
            + spacing.h_min_s * vmax
            + settings.excess_ceiling_m(vmax)
            + start_ceiling_excess_m;
        let gap_hi = gap_hi.max(settings.d_max_m + start_ceiling_excess_m);
        let nw = ((gap_hi - gap_lo) / dx).ceil() as usize + 3;
        let base: Vec<i64> = (0..=n_stages)
            .map(|k| {
                let lk = lead_sub[k * substeps];
                ((lk - start_pos_m - gap_hi) / dx).floor() as i64 - 1
            })
            .collect();
        let n_gears = vehicle.n_gears();
        Ok(StateGrid {
            t0,
            time: Grid {
                horizon_s: n_stages as f64 * stage,
                dt_s: stage,
            },
            substeps,
            sub_dt,
            end_time_s,
            nv,
            dv,
            dx,
            nw,
            base,
            p_ref: start_pos_m,
            n_gears,
            state_gears: if settings.shift_penalty_j > 0.0 {
                n_gears
            } else {
                1
            },
            off_min,
            n_off: (off_max - off_min + 1) as usize,
            s_start,
            start_ceiling_excess_m,
            lead_sub,
            lead_speed_end,
            d_min: spacing.d_min_m,
            h_min: spacing.h_min_s,
            recovery_rate: settings.recovery_rate_m_s,
            settings_ceiling: (settings.d_max_m, spacing.d_min_m, settings.min_band_m),
            band_cut,
            speed_range: vec![(0, nv - 1); n_stages + 1],
        })
    }

    /// Allow at stage k only the speed nodes reachable from `v0` at stage 0 within
    /// the acceleration bounds (exact pruning: nothing feasible is removed).
    pub fn limit_to_reachable(&mut self, v0: f64, accel_min: f64, accel_max: f64) {
        let stage = self.stage_s();
        for (k, r) in self.speed_range.iter_mut().enumerate() {
            let tau = k as f64 * stage;
            let lo = ((v0 + accel_min * tau).max(0.0) / self.dv - 1e-6)
                .floor()
                .max(0.0) as usize;
            let hi = ((v0 + accel_max * tau) / self.dv + 1e-6).ceil().max(0.0) as usize;
            *r = (lo.min(self.nv - 1), hi.min(self.nv - 1));
        }
    }

    pub fn v(&self, i: usize) -> f64 {
        i as f64 * self.dv
    }
    /// Position of window slot w at stage k [m].
    pub fn pos(&self, k: usize, w: usize) -> f64 {
        self.p_ref + (self.base[k] + w as i64) as f64 * self.dx
    }
    /// Fractional window slot of position p at stage k.
    pub fn slot(&self, k: usize, p: f64) -> f64 {
        (p - self.p_ref) / self.dx - self.base[k] as f64
    }
    /// Lead position at the start of stage k.
    pub fn lead_at_stage(&self, k: usize) -> f64 {
        self.lead_sub[(k * self.substeps).min(self.lead_sub.len() - 1)]
    }
    /// Window slots inside the band at stage k and speed node i (may be empty).
    pub fn valid_slots(&self, k: usize, i: usize) -> (i64, i64) {
        let (r_lo, r_hi) = self.speed_range[k.min(self.n_stages())];
        if i < r_lo || i > r_hi {
            return (0, -1);
        }
        let v = self.v(i);
        let low_gap = self.d_min + self.h_min * v;
        let (gmin, gmax) = (low_gap + self.floor(k), low_gap + self.ceiling(k, v));
        let l = self.lead_at_stage(k);
        let lo = (self.slot(k, l - gmax) - 1e-6).ceil() as i64;
        let hi = (self.slot(k, l - gmin) + 1e-6).floor() as i64;
        (lo.max(0), hi.min(self.nw as i64 - 1))
    }
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.stage_s()
    }
    /// Values stored per stage.
    pub fn stage_len(&self) -> usize {
        self.nv * self.state_gears * self.nw
    }
    /// Index of (speed node, state gear, window slot) inside a stage's values.
    pub fn idx(&self, i: usize, g: usize, w: usize) -> usize {
        (i * self.state_gears + g) * self.nw + w
    }
    /// The state-gear slot that a stage driven in gear `g` leads to.
    pub fn state_gear(&self, g: usize) -> usize {
        if self.state_gears == 1 {
            0
        } else {
            g
        }
    }

    /// Lower bound on s at stage k: 0, relaxed to the start deficit and tightened at
    /// the recovery rate when the ego starts too close.
    pub fn floor(&self, k: usize) -> f64 {
        self.floor_at(k, 0)
    }

    /// The same floor at plant step n (0..=substeps) of stage k.
    pub fn floor_at(&self, k: usize, n: usize) -> f64 {
        let tau = k as f64 * self.stage_s() + n as f64 * self.sub_dt;
        (self.s_start + self.recovery_rate * tau).min(0.0)
    }

    /// Upper bound on s at stage k and speed v (speed-dependent d_max, plus the
    /// start's excess over it, recovered at the recovery rate).
    pub fn ceiling(&self, k: usize, v: f64) -> f64 {
        let (d_max, d_min, band) = self.settings_ceiling;
        let cut = self.band_cut[k.min(self.n_stages())];
        let base = (d_max - d_min - self.h_min * v - cut).max(band);
        let tau = k as f64 * self.stage_s();
        base + (self.start_ceiling_excess_m - self.recovery_rate * tau).max(0.0)
    }

    /// Plant steps between the end of the last stage and the end of the trip.
    pub fn tail_steps(&self) -> usize {
        let left = (self.end_time_s - self.time(self.n_stages())) / self.sub_dt;
        (left - 1e-6).ceil().max(0.0) as usize
    }

    /// Plant steps of stage k that fall before the end of the trip.
    pub fn steps_in_stage(&self, k: usize) -> usize {
        let left = (self.end_time_s - self.time(k)) / self.sub_dt;
        ((left - 1e-6).ceil().max(0.0) as usize).min(self.substeps)
    }

    /// Lead displacement from the start of stage k to its plant step n (0..=substeps).
    pub fn lead_rel(&self, k: usize, n: usize) -> f64 {
        let b = k * self.substeps;
        self.lead_sub[b + n] - self.lead_sub[b]
    }
}
