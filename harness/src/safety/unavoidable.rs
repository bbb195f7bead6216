//! Which spacing losses no controller could have avoided (issue 25 item 4): the
//! largest minimum gap any ego could keep against a scenario's true lead.
//!
//! The proof is one trajectory. An ego that brakes at its hardest from the start
//! and then stands is, at every later time, behind every ego that obeys the same
//! braking limit (its speed can only be higher, never below zero), so its spacing
//! to the lead is the largest any controller could have at every time, and the
//! minimum of that spacing over the run bounds what any controller can keep. If
//! the bound is below d_min / 2, a run below d_min / 2 is unavoidable for that
//! limit. Two limits are checked: the service limit every planner is held to
//! (`limits.accel_min_m_s2`, the paper's a_min), and full braking (friction brakes
//! alone, what the safety filter counts on): a loss unavoidable at the first but
//! not at the second is one only braking beyond the planners' limit could prevent.
//!
//! That bound is loose by design: an ego may always stop early and stand, so on a
//! lead that never backs up it is the starting gap. The second, conditional bound
//! ([`min_gap_from_spacing_limit`]) asks what the paper's spacing rule allows: an
//! ego at d_min + h_min v at the worst moment, braking at once. Below d_min / 2,
//! a loss is unavoidable for any controller that follows at the rule's limit.

use super::braking;
use ecoshift_models::grid::SpacingLimits;
use ecoshift_models::scenario::Scenario;
use ecoshift_models::Vehicle;

/// The largest minimum spacing [m] any ego braking at most at `decel_m_s2` (> 0)
/// could keep against the true lead, and when that minimum falls [s]: the
/// hardest-braking ego's spacing sampled every `dt_s` over the run.
pub fn best_min_gap(sc: &Scenario, decel_m_s2: f64, dt_s: f64) -> (f64, f64) {
    let start = &sc.ego_start;
    let steps = (sc.duration_s() / dt_s).ceil() as usize;
    (0..=steps)
        .map(|k| {
            let tau = (k as f64 * dt_s).min(sc.duration_s());
            let (ahead, _) = braking(start.speed_m_s, decel_m_s2, tau);
            let lead = sc.lead.at(start.time_s + tau).0;
            (lead - start.pos_m - ahead, start.time_s + tau)
        })
        .fold((f64::INFINITY, start.time_s), |best, g| {
            if g.0 < best.0 {
                g
            } else {
                best
            }
        })
}

/// The conditional bound: the ego at the spacing limit (d_min + h_min v behind
/// the true lead, at its speed) at time t0 and braking at `decel_m_s2` at once;
/// the smallest spacing that follows, at the worst t0 of the run (sampled every
/// `dt_s`), and that t0 [s]. Below d_min / 2, a controller that lets itself reach
/// the spacing limit at that moment cannot recover within this braking limit:
/// only a larger spacing beforehand (or harder braking) avoids the loss. Each
/// ego stops within v / decel, after which its spacing only grows (the lead never
/// backs up), so each t0 is followed only until then.
pub fn min_gap_from_spacing_limit(
    sc: &Scenario,
    spacing: SpacingLimits,
    decel_m_s2: f64,
    dt_s: f64,
) -> (f64, f64) {
    let t_start = sc.ego_start.time_s;
    let t_end = t_start + sc.duration_s();
    let samples = (sc.duration_s() / dt_s).ceil() as usize;
    let mut worst = (f64::INFINITY, t_start);
    for i in 0..=samples {
        let t0 = (t_start + i as f64 * dt_s).min(t_end);
        let (lead0, v) = sc.lead.at(t0);
        let v = v.max(0.0);
        let ego0 = lead0 - spacing.d_min_m - spacing.h_min_s * v;
        let stop_s = v / decel_m_s2;
        let mut k = 0usize;
        loop {
            let tau = k as f64 * dt_s;
            let t = t0 + tau;
            if t > t_end {
                break;
            }
            let gap = sc.lead.at(t).0 - ego0 - braking(v, decel_m_s2, tau).0;
            if gap < worst.0 {
                worst = (gap, t0);
            }
            if tau > stop_s {
                break;
            }
            k += 1;
        }
    }
    worst
}

/// The bound at the planners' service limit and at full friction braking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub service_decel_m_s2: f64,
    pub service_gap_m: f64,
    pub full_decel_m_s2: f64,
    pub full_gap_m: f64,
    /// [`min_gap_from_spacing_limit`] at each limit, with its worst t0 [s].
    pub service_from_limit: (f64, f64),
    pub full_from_limit: (f64, f64),
}

pub fn bounds(sc: &Scenario, v: &Vehicle, spacing: SpacingLimits, dt_s: f64) -> Bounds {
    let service = -v.config.limits.accel_min_m_s2;
    let full = v.config.brakes.friction_max_n / v.mass();
    Bounds {
        service_decel_m_s2: service,
        service_gap_m: best_min_gap(sc, service, dt_s).0,
        full_decel_m_s2: full,
        full_gap_m: best_min_gap(sc, full, dt_s).0,
        service_from_limit: min_gap_from_spacing_limit(sc, spacing, service, dt_s),
        full_from_limit: min_gap_from_spacing_limit(sc, spacing, full, dt_s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ecoshift_models::scenario::Trajectory;

    /// A lead 40 m ahead of the ego, both at 20 m/s; the lead brakes at `bl`
    /// to a stop from t = 2 s.
    fn emergency(bl: f64) -> Scenario {
        let t: Vec<f64> = (0..=300).map(|k| k as f64 * 0.1).collect();
        let run = |t: f64| {
            if t < 2.0 {
                (20.0 * t, 20.0)
            } else {
                let (d, v) = braking(20.0, bl, t - 2.0);
                (40.0 + d, v)
            }
        };
        let lead = Trajectory {
            pos: t.iter().map(|&t| 40.0 + run(t).0).collect(),
            speed: t.iter().map(|&t| run(t).1).collect(),
            t,
        };
        ecoshift_testkit::synthetic_scenario("stress/test", lead, 20.0, 40.0, 30.0)
    }

    #[test]
    fn the_bound_matches_the_closed_form_of_two_braking_cars() {
        // Ego from t = 0 at 3 m/s^2: stops after 66.7 m; the lead stands at
        // 40 + 40 + 20^2 / 16 = 105 m: the best spacing is 105 - 66.7 = 38.3 m at the end.
        let sc = emergency(8.0);
        let (g, _) = best_min_gap(&sc, 3.0, 0.1);
        assert!((g - (105.0 - 400.0 / 6.0)).abs() < 0.05, "{g}");
        // Starting 40 m behind a lead that brakes at 8 m/s^2 one is safe; 5 m behind, not.
        let mut close = sc.clone();
        close.ego_start.pos_m = 35.0;
        let (g, _) = best_min_gap(&close, 3.0, 0.1);
        assert!((g - (105.0 - 35.0 - 400.0 / 6.0)).abs() < 0.05, "{g}");
        // Harder braking keeps more: a tighter bound never falls below a looser one.
        assert!(best_min_gap(&close, 9.0, 0.1).0 > g);
    }

    #[test]
    fn from_the_spacing_limit_the_closed_form_of_two_braking_cars() {
        // At t0 = 2 s both at 20 m/s, ego 5 + 1.5 * 20 = 35 m behind: the lead stops
        // after 400 / 16 = 25 m, the ego after 400 / 6 = 66.7 m: 35 + 25 - 66.7 = -6.7 m.
        // An earlier t0 only adds cruising both do alike, so t0 <= 2 s is the worst.
        let sc = emergency(8.0);
        let (g, t0) = min_gap_from_spacing_limit(&sc, SpacingLimits::PAPER, 3.0, 0.1);
        assert!((g - (35.0 + 25.0 - 400.0 / 6.0)).abs() < 0.05, "{g}");
        assert!(t0 <= 2.0 + 1e-9, "{t0}");
        // Braking as hard as the lead, an ego at the limit keeps its spacing, which
        // is smallest (d_min) when the limit is reached as the lead comes to rest.
        let (g, t0) = min_gap_from_spacing_limit(&sc, SpacingLimits::PAPER, 8.0, 0.1);
        assert!((g - 5.0).abs() < 0.05 && g >= 5.0 - 1e-9, "{g}");
        assert!(t0 > 4.0 && t0 <= 4.6, "{t0}");
        // The conditional bound never exceeds the unconditional one.
        let (loose, _) = best_min_gap(&sc, 3.0, 0.1);
        assert!(min_gap_from_spacing_limit(&sc, SpacingLimits::PAPER, 3.0, 0.1).0 <= loose);
    }

    #[test]
    fn no_controller_keeps_more_than_the_bound() {
        // Any braking profile within the limit: here braking later, or softer.
        let sc = emergency(8.0);
        let (bound, _) = best_min_gap(&sc, 3.0, 0.1);
        for (delay, decel) in [(0.5, 3.0), (0.0, 2.0), (1.0, 2.5)] {
            let kept = (0..=300)
                .map(|k| {
                    let t = k as f64 * 0.1;
                    let ahead = if t < delay {
                        20.0 * t
                    } else {
                        20.0 * delay + braking(20.0, decel, t - delay).0
                    };
                    sc.lead.at(t).0 - ahead
                })
                .fold(f64::INFINITY, f64::min);
            assert!(kept <= bound + 1e-9, "{kept} > {bound}");
        }
    }
}
