//! Braking-safe spacing rows: safety that does not rest on the prediction.
//!
//! The spacing rows ([`super::builder`]) hold against the *predicted* lead, so a
//! prediction that puts the lead further ahead than it will be lets a plan close
//! the gap it believes is there. A plan's first control period is executed
//! whatever happens next, so these rows ask that at every step k of that period
//! the ego could still stop d_min behind where the lead would stop if it braked
//! at b_l from its state *now* (the prediction's first point, the lead as
//! sensed). The ego's stop is jerk-limited: from a_{k−1} it ramps at the jerk
//! limit j down to its service limit −b_e and holds it, which takes
//!
//! D(v, a) = v T + (2a − b_e) T² / 6 + v₁² / (2 b_e),  T = (a + b_e) / j,
//! v₁ = v + (a² − b_e²) / (2 j),
//!
//! (ramp, then constant braking; at +2 m/s² and 13 m/s it is 47 m, where v² / 2b_e
//! says 28 m: the jerk limit is most of it). The row is d_k + D(v_k, a_{k−1}) ≤
//! p_lead,0 + v_lead,0² / (2 b_l) − d_min, made linear by upper bounds over the
//! step's reachable box (speeds [v_lo, v_hi], accelerations [a_lo, a_hi] from the
//! jerk link): v₁ ≤ v, v² by its secant, v·a by the McCormick over-estimator
//! v_hi a + a_lo v − v_hi a_lo, and the cubic in a by its larger end value (at
//! least 0). Every bound lies above the term it replaces, so a plan meeting the
//! row meets the condition (the tests check it against a simulated stop over the
//! box). The first bound is the loosest: exactly, D = v² / 2b_e + v (a + b_e)² /
//! (2 j b_e) + q(a), and v₁ ≤ v overstates it by v (b_e² − a²) / (2 j b_e), 9.5 m
//! at 19 m/s and a = 0. Tightened (commit ca92b2c: w by its secant over a's own
//! range), the MPCs came closer, braked later and used *more* energy
//! (reports/lead-guard/FINDINGS.md), so the looser rows stay. When the
//! lead brakes no harder than b_l, a plan meeting it at its period's end can
//! always be followed by a braking plan that keeps d_min. The rows share the
//! step's min-spacing slack, so a gap already too short (a cut-in) is recovered by
//! braking rather than made infeasible. Off unless `lead_brake_m_s2` is set.
//!
//! The rows hold over the executed period only, so the rest of the plan must
//! not be drawn closer than they allow: with them, d_max and the terminal target
//! are at least [`steady_gap_m`] behind the lead (the gap the rows ask of an ego
//! cruising at the lead's speed). Measured on th55-like at 22.8 m/s, without
//! that every cycle planned to close the 69 m gap after its first second (toward
//! d_max = 40 m and a plan that regenerates its speed in its last seconds), and
//! the rows braked it back inside the second: a 1 s cycle of −0.7 / +0.5 m/s²
//! that cost 12 % energy. The regeneration at the plan's end is the other half
//! ([`super::MpcSettings::terminal_kinetic_value`]).
//!
//! Which stop: by default (b_e, j) are the service limits the plan is held to.
//! With `brake_safe_stop = "friction"` they are the friction brakes' and the
//! emergency jerk ([`crate::emergency::friction_limits`]): the rows then keep a
//! hard stop possible, which only a strategy with `emergency_braking` makes, and
//! ask for far less room (at 13 m/s, v² / 2b_e is 11.4 m instead of 28.2 m, and
//! the ramp lasts 0.3 s instead of 1 s).

use serde::{Deserialize, Serialize};

/// One row d_k + v_coef v_k + a_coef a_{k−1} − s_min,k ≤ hi.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BrakingRow {
    pub k: usize,
    pub v_coef: f64,
    pub a_coef: f64,
    pub hi: f64,
}

/// What the rows need, in the MPC's frame (positions relative to the ego now).
pub struct BrakingInput<'a> {
    /// The lead's assumed hardest braking b_l [m/s², > 0].
    pub lead_brake_m_s2: f64,
    /// The braking b_e [m/s², > 0] and jerk [m/s³, < 0] of the ego's stop: its
    /// service limits, or its friction brakes' ([`super::settings::BrakeSafeStop`]).
    pub stop_brake_m_s2: f64,
    pub stop_jerk_m_s3: f64,
    /// The ego's acceleration limits [m/s²] and jerk limits [m/s³] (min < 0 < max).
    pub accel_m_s2: (f64, f64),
    pub jerk_m_s3: (f64, f64),
    /// The acceleration before a_0 (the jerk link's a_{−1}).
    pub a_prev_m_s2: f64,
    pub dt_s: f64,
    pub d_min_m: f64,
    /// Steps of the plan the loop executes (the control period / dt).
    pub period_steps: usize,
    pub lead_pos_m: f64,
    pub lead_speed_m_s: f64,
    /// Reachable speeds per step k = 0..=N.
    pub v_lb: &'a [f64],
    pub v_ub: &'a [f64],
}

/// The cubic part of D in a: (a + b)² (2a − b) / (6 j²) = (2a − b) T² / 6.
fn ramp_cubic(a: f64, b: f64, j: f64) -> f64 {
    let t = (a + b) / j;
    (2.0 * a - b) * t * t / 6.0
}

/// The gap the rows ask of an ego at the lead's speed v, not accelerating, their
/// box shrunk to that point: d_min + v T + D̄(v, 0) − v² / (2 b_l). T is the
/// executed period (the ego covers v T before the last row while the lead may
/// already be braking); D̄ = v² / 2b_e + v b_e / j is the rows' bound on the stop
/// distance at a = 0. At 22.8 m/s and b_l = 4.5 m/s² it is 79 m.
pub fn steady_gap_m(b: &BrakingInput<'_>, v_m_s: f64) -> f64 {
    let v = v_m_s.max(0.0);
    let (be, j) = (b.stop_brake_m_s2, -b.stop_jerk_m_s3);
    // The rows' cubic in a is clamped at 0, its value at a = 0.
    let stop = v * v / (2.0 * be) + v * be / j;
    let period_s = b.period_steps as f64 * b.dt_s;
    b.d_min_m + v * period_s + stop - v * v / (2.0 * b.lead_brake_m_s2)
}

/// The rows for k = 1..=min(K, N).
pub fn rows(b: &BrakingInput<'_>) -> Vec<BrakingRow> {
    let v_l = b.lead_speed_m_s.max(0.0);
    let lead_stop = b.lead_pos_m + v_l * v_l / (2.0 * b.lead_brake_m_s2);
    let (be, j) = (b.stop_brake_m_s2, -b.stop_jerk_m_s3);
    let last = b.period_steps.min(b.v_lb.len().saturating_sub(1));
    (1..=last)
        .map(|k| {
            let lo = b.v_lb[k].max(0.0);
            let hi = b.v_ub[k].max(lo);
            // a_{k−1}: k jerk-limited steps from a_{−1}, within the limits and
            // never below −b_e (the ramp ends there).
            let steps = k as f64 * b.dt_s;
            let a_lo = (b.a_prev_m_s2 + b.jerk_m_s3.0 * steps)
                .max(b.accel_m_s2.0)
                .max(-be);
            let a_hi = (b.a_prev_m_s2 + b.jerk_m_s3.1 * steps)
                .min(b.accel_m_s2.1)
                .max(a_lo);
            // Not below 0: near standstill the ego stops inside the ramp, where
            // the closed form's negative cubic would understate the distance.
            let cubic = ramp_cubic(a_lo, be, j)
                .max(ramp_cubic(a_hi, be, j))
                .max(0.0);
            BrakingRow {
                k,
                v_coef: (lo + hi) / (2.0 * be) + (a_lo + be) / j,
                a_coef: hi / j,
                hi: lead_stop - b.d_min_m + lo * hi / (2.0 * be) + hi * a_lo / j - cubic,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input<'a>(v_lb: &'a [f64], v_ub: &'a [f64]) -> BrakingInput<'a> {
        BrakingInput {
            lead_brake_m_s2: 3.0,
            stop_brake_m_s2: 3.0,
            stop_jerk_m_s3: -3.0,
            accel_m_s2: (-3.0, 2.0),
            jerk_m_s3: (-3.0, 3.0),
            a_prev_m_s2: 0.0,
            dt_s: 0.2,
            d_min_m: 5.0,
            period_steps: 5,
            lead_pos_m: 30.0,
            lead_speed_m_s: 12.0,
            v_lb,
            v_ub,
        }
    }

    /// The distance to a jerk-limited stop, by integration at 1 ms.
    fn simulated_stop(v: f64, a: f64, be: f64, j: f64) -> f64 {
        let (mut v, mut a, mut d, h) = (v, a, 0.0, 1e-3);
        while v > 0.0 {
            a = (a - j * h).max(-be);
            let vn = (v + a * h).max(0.0);
            d += 0.5 * (v + vn) * h;
            v = vn;
        }
        d
    }

    #[test]
    fn at_the_steady_gap_a_cruising_ego_meets_the_period_s_last_row_exactly() {
        // A point box (speed v, a = 0): the ego cruising at the lead's speed
        // covers v · period before the last row, so the steady gap includes it.
        for (v, b_l) in [(22.8, 4.5), (12.0, 3.0), (0.0, 4.5)] {
            let (lb, ub) = (vec![v; 51], vec![v; 51]);
            let mut b = input(&lb, &ub);
            b.jerk_m_s3 = (-1e-12, 1e-12);
            b.lead_brake_m_s2 = b_l;
            b.lead_speed_m_s = v;
            b.lead_pos_m = steady_gap_m(&b, v);
            let last = *rows(&b).last().unwrap();
            let d = v * 1.0;
            let slack = last.hi - (d + last.v_coef * v);
            assert!(slack.abs() < 1e-9, "v {v}: row slack {slack}");
        }
    }

    #[test]
    fn the_rows_cover_the_executed_period_only() {
        let (lb, ub) = (vec![10.0; 51], vec![12.0; 51]);
        let r = rows(&input(&lb, &ub));
        assert_eq!(r.iter().map(|r| r.k).collect::<Vec<_>>(), [1, 2, 3, 4, 5]);
        let short = rows(&input(&lb[..3], &ub[..3]));
        assert_eq!(short.len(), 2);
    }

    #[test]
    fn the_closed_form_is_the_simulated_stop() {
        for (v, a) in [(13.0, 2.0), (13.0, 0.0), (20.0, -3.0), (8.0, -1.0)] {
            let t = (a + 3.0) / 3.0;
            let v1: f64 = v + (a * a - 9.0) / 6.0;
            let closed = v * t + ramp_cubic(a, 3.0, 3.0) + v1 * v1 / 6.0;
            let sim = simulated_stop(v, a, 3.0, 3.0);
            assert!(
                (closed - sim).abs() < 0.02,
                "v {v} a {a}: {closed} vs {sim}"
            );
        }
        // The jerk limit is most of the distance when accelerating.
        assert!(simulated_stop(13.0, 2.0, 3.0, 3.0) > 46.0);
    }

    #[test]
    fn a_plan_meeting_a_row_can_stop_behind_the_lead() {
        // Every (v, a) of the reachable box, at the largest d the row admits: the
        // simulated stop ends at least d_min behind the lead's stop. Boxes at
        // speed, near standstill (the stop comes inside the ramp) and braking;
        // the stop at the service limit and at the friction brakes' (7.4 m/s²
        // reached at 25 m/s³), which the plan itself may not use.
        let lead_stop = 30.0 + 144.0 / 6.0;
        for (be, j) in [(3.0, 3.0), (7.4, 25.0)] {
            for (v_lo, v_hi, a_prev) in [(6.0, 11.0, 2.0), (0.0, 2.0, 1.0), (15.0, 19.0, -2.0)] {
                let (lb, ub) = (vec![v_lo; 6], vec![v_hi; 6]);
                let b = BrakingInput {
                    a_prev_m_s2: a_prev,
                    stop_brake_m_s2: be,
                    stop_jerk_m_s3: -j,
                    ..input(&lb, &ub)
                };
                for row in rows(&b) {
                    let steps = row.k as f64 * 0.2;
                    let a_lo = (a_prev - 3.0 * steps).max(-3.0);
                    let a_hi = (a_prev + 3.0 * steps).min(2.0);
                    for i in 0..=20 {
                        for m in 0..=20 {
                            let v = v_lo + (v_hi - v_lo) * i as f64 / 20.0;
                            let a = a_lo + (a_hi - a_lo) * m as f64 / 20.0;
                            let d_max = row.hi - row.v_coef * v - row.a_coef * a;
                            let end = d_max + simulated_stop(v, a, be, j);
                            assert!(
                                end <= lead_stop - 5.0 + 0.01,
                                "b_e {be} k {} v {v} a {a}: {end}",
                                row.k
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_friction_stop_admits_a_closer_plan_than_the_service_stop() {
        let (lb, ub) = (vec![12.0; 6], vec![14.0; 6]);
        let service = rows(&input(&lb, &ub));
        let friction = rows(&BrakingInput {
            stop_brake_m_s2: 7.4,
            stop_jerk_m_s3: -25.0,
            ..input(&lb, &ub)
        });
        for (s, f) in service.iter().zip(&friction) {
            let (v, a) = (13.0, 0.0);
            let d_s = s.hi - s.v_coef * v - s.a_coef * a;
            let d_f = f.hi - f.v_coef * v - f.a_coef * a;
            // 13 m/s: v²/2b 28.2 m at 3 m/s² and 11.4 m at 7.4, plus the ramps.
            assert!(d_f > d_s + 15.0, "k {}: {d_f} vs {d_s}", s.k);
        }
    }

    #[test]
    fn a_lead_at_rest_is_a_wall() {
        let (lb, ub) = (vec![0.0; 6], vec![0.0; 6]);
        let b = BrakingInput {
            lead_speed_m_s: 0.0,
            ..input(&lb, &ub)
        };
        // Standing, the ego may come to d_min of the lead, no closer.
        for r in rows(&b) {
            assert_eq!(r.a_coef, 0.0);
            assert!(r.hi <= 25.0 && r.hi > 24.0, "{}", r.hi);
        }
    }
}
