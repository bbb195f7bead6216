//! Emergency braking: any strategy, allowed to brake beyond its service limit
//! when the service limit can no longer keep d_min behind the lead it predicts.
//!
//! Every planner is held to the vehicle's service braking `limits.accel_min_m_s2`
//! (the paper's a_min, a comfort limit). Against a lead that brakes harder than
//! that, a planner that kept the paper's spacing cannot keep d_min within it
//! (`reports/lead-guard`: the emergency-brake case ends 14 m *into* the lead),
//! though the friction brakes could (the same report's bound: 5.0 m kept from the
//! spacing limit at full braking). This wrapper checks, before each cycle, the
//! ego's hardest service stop (the jerk limit's ramp from the acceleration it
//! has, then a_min) against the predicted lead: if the gap would fall below d_min
//! on the way, the cycle is planned by the same strategy on the same vehicle with
//! its braking limit widened to the friction brakes' `friction_max_n / mass` (and
//! its jerk limit to `EMERGENCY_JERK_M_S3`: a brake builds pressure in about 0.3 s,
//! the comfort jerk takes 2.6 s to reach full braking). Whether to brake harder,
//! and how much, stays the strategy's own decision on its own cost; the wrapper
//! only widens its bounds when the comfort bound would force a loss of spacing.
//! Such cycles are counted in the plan's `stats.extra["emergency_braking"]`.
//!
//! Unlike the loop's safety filter, this reads nothing but the strategy's own
//! inputs (the prediction, not the true lead) and never overrides a command.

use ecoshift_models::strategy::{Artifact, Plan, PlanInput, Strategy};
use ecoshift_models::Vehicle;

/// Jerk allowed in an emergency [m/s³] (below zero): full friction braking
/// (7.4–7.8 m/s² on our vehicles) reached in about 0.3 s.
pub const EMERGENCY_JERK_M_S3: f64 = -25.0;

/// Wraps `inner`; `d_min_m` is the loop's minimum spacing.
pub struct EmergencyBraking {
    inner: Box<dyn Strategy>,
    d_min_m: f64,
    /// The vehicle with widened braking limits (built on first need, dropped
    /// at `begin`: a run has one vehicle).
    widened: Option<Vehicle>,
}

impl EmergencyBraking {
    pub fn new(inner: Box<dyn Strategy>, d_min_m: f64) -> Self {
        EmergencyBraking {
            inner,
            d_min_m,
            widened: None,
        }
    }
}

/// The hardest braking `v` can do [m/s², below zero] and the jerk it may reach
/// it with [m/s³, below zero]: the friction brakes' `friction_max_n / mass` at
/// `EMERGENCY_JERK_M_S3`, never milder than the service limits.
pub fn friction_limits(v: &Vehicle) -> (f64, f64) {
    let l = &v.config.limits;
    (
        l.accel_min_m_s2
            .min(-v.config.brakes.friction_max_n / v.mass()),
        l.jerk_min_m_s3.min(EMERGENCY_JERK_M_S3),
    )
}

/// `v` with its braking limit at the friction brakes' and the emergency jerk.
pub fn widen(v: &Vehicle) -> Vehicle {
    let mut w = v.clone();
    (
        w.config.limits.accel_min_m_s2,
        w.config.limits.jerk_min_m_s3,
    ) = friction_limits(v);
    w
}

/// Whether the ego's hardest stop within the service limits, from its state
/// now, comes closer than `d_min_m` to the predicted lead.
pub fn service_limit_too_weak(input: &PlanInput<'_>, d_min_m: f64) -> bool {
    let lim = &input.vehicle.config.limits;
    let lead = input.lead;
    let e = input.ego;
    if e.speed_m_s <= 0.0 || lead.pos_m.is_empty() || lead.dt_s.is_nan() || lead.dt_s <= 0.0 {
        return false;
    }
    let dt = lead.dt_s;
    let (mut x, mut v) = (0.0, e.speed_m_s);
    let mut a = e.accel_m_s2.min(lim.accel_max_m_s2);
    for (k, &p) in lead.pos_m.iter().enumerate() {
        let t = lead.t0_s + k as f64 * dt;
        if t + 1e-9 < e.time_s {
            continue;
        }
        if p - e.pos_m - x < d_min_m {
            return true;
        }
        if v <= 0.0 {
            // Stopped: a lead that only goes forward cannot come closer, but
            // the prediction is checked to its end anyway (it may stand closer).
            continue;
        }
        a = (a + lim.jerk_min_m_s3 * dt).max(lim.accel_min_m_s2);
        let v1 = (v + a * dt).max(0.0);
        x += 0.5 * (v + v1) * dt;
        v = v1;
    }
    false
}

/// The vehicle to plan this cycle on when the service limit is too weak
/// (widened once per run into `slot`), else `None`.
fn widened_for<'a>(
    slot: &'a mut Option<Vehicle>,
    input: &PlanInput<'_>,
    d_min_m: f64,
) -> Option<&'a Vehicle> {
    service_limit_too_weak(input, d_min_m)
        .then(|| &*slot.get_or_insert_with(|| widen(input.vehicle)))
}

impl Strategy for EmergencyBraking {
    fn plan(&mut self, input: &PlanInput<'_>) -> Plan {
        let Some(vehicle) = widened_for(&mut self.widened, input, self.d_min_m) else {
            return self.inner.plan(input);
        };
        let mut plan = self.inner.plan(&PlanInput { vehicle, ..*input });
        plan.stats.extra.insert("emergency_braking".into(), 1.0);
        plan
    }

    fn prepare(&mut self, input: &PlanInput<'_>) {
        match widened_for(&mut self.widened, input, self.d_min_m) {
            Some(vehicle) => self.inner.prepare(&PlanInput { vehicle, ..*input }),
            None => self.inner.prepare(input),
        }
    }

    fn needs_oracle(&self) -> bool {
        self.inner.needs_oracle()
    }

    fn begin(&mut self, vehicle: &Vehicle, time_limit_s: f64) {
        self.widened = None;
        self.inner.begin(vehicle, time_limit_s)
    }

    fn fault(&self) -> Option<String> {
        self.inner.fault()
    }

    fn finish(&mut self) -> Vec<Artifact> {
        self.inner.finish()
    }
}
