use super::*;
use ecoshift_models::prediction::VehicleObs;

/// A predictor that extrapolates the sensed lead at a fixed acceleration `a`
/// (never below standstill), σ 1 m everywhere.
struct Extrapolate {
    a: f64,
}

impl Predictor for Extrapolate {
    fn predict(&mut self, obs: &Observation, horizon_s: f64, dt_s: f64) -> LeadPrediction {
        let l = obs.preceding.unwrap_or(VehicleObs {
            pos_m: obs.ego.pos_m + 500.0,
            speed_m_s: obs.ego.speed_m_s,
        });
        let n = (horizon_s / dt_s).round() as usize + 1;
        let (mut pos, mut speed) = (vec![], vec![]);
        for k in 0..n {
            let t = k as f64 * dt_s;
            // Time to standstill when braking.
            let t_run = if self.a < 0.0 {
                t.min(l.speed_m_s / -self.a)
            } else {
                t
            };
            speed.push((l.speed_m_s + self.a * t).max(0.0));
            pos.push(l.pos_m + l.speed_m_s * t_run + 0.5 * self.a * t_run * t_run);
        }
        LeadPrediction {
            t0_s: obs.time_s,
            dt_s,
            pos_m: pos,
            speed_m_s: speed,
            sigma_pos_m: vec![1.0; n],
            source: "extrapolate".into(),
        }
    }
}

fn obs(t: f64, lead: Option<(f64, f64)>) -> Observation {
    Observation {
        time_s: t,
        ego: VehicleObs {
            pos_m: 0.0,
            speed_m_s: 0.0,
        },
        preceding: lead.map(|(pos_m, speed_m_s)| VehicleObs { pos_m, speed_m_s }),
        connected: vec![],
        signals: vec![],
    }
}

fn guarded(a: f64) -> Guarded {
    Guarded::new(Box::new(Extrapolate { a }), GuardConfig::default())
}

#[test]
fn a_lead_at_rest_is_predicted_at_rest_until_it_is_seen_moving() {
    let mut g = guarded(2.0);
    let p = g.predict(&obs(0.0, Some((20.0, 0.0))), 10.0, 0.2);
    assert!(p.pos_m.iter().all(|&s| s == 20.0), "{:?}", p.pos_m);
    assert!(p.speed_m_s.iter().all(|&v| v == 0.0));
    assert_eq!(p.sigma_pos_m, vec![1.0; p.len()], "σ is the predictor's");
    assert_eq!(p.source, "extrapolate+guard");
    // Seen moving: 1 m/s after 1 s, so at most 1 m/s² from then on.
    let p = g.predict(&obs(1.0, Some((20.5, 1.0))), 10.0, 0.2);
    let k = 25; // 5 s ahead
    assert!(
        (p.speed_m_s[k] - (1.0 + 1.0 * 5.0)).abs() < 1e-9,
        "{}",
        p.speed_m_s[k]
    );
    assert!(
        (p.pos_m[k] - (20.5 + 5.0 + 0.5 * 25.0)).abs() < 1e-9,
        "{}",
        p.pos_m[k]
    );
}

#[test]
fn a_moving_lead_accelerates_no_faster_than_it_was_seen_to() {
    let mut g = guarded(3.0);
    g.predict(&obs(0.0, Some((50.0, 8.0))), 10.0, 0.2);
    // A short interval is not differenced (a noisy speed would read as a large acceleration).
    g.predict(&obs(0.2, Some((51.6, 9.0))), 10.0, 0.2);
    let p = g.predict(&obs(1.0, Some((58.0, 8.5))), 10.0, 0.2);
    // Seen: +0.5 m/s over 1 s.
    let k = 50;
    assert!(
        (p.speed_m_s[k] - (8.5 + 0.5 * 10.0)).abs() < 1e-9,
        "{}",
        p.speed_m_s[k]
    );
    assert!((p.pos_m[k] - (58.0 + 85.0 + 0.5 * 0.5 * 100.0)).abs() < 1e-9);
    // The caps never raise a prediction.
    let raw = Extrapolate { a: 3.0 }.predict(&obs(1.0, Some((58.0, 8.5))), 10.0, 0.2);
    assert!(p.pos_m.iter().zip(&raw.pos_m).all(|(g, r)| g <= r));
}

#[test]
fn a_braking_prediction_and_a_lead_out_of_sight_pass_unchanged() {
    let mut g = guarded(-2.0);
    g.predict(&obs(0.0, Some((50.0, 10.0))), 10.0, 0.2);
    let o = obs(1.0, Some((60.0, 10.0)));
    let raw = Extrapolate { a: -2.0 }.predict(&o, 10.0, 0.2);
    let p = g.predict(&o, 10.0, 0.2);
    assert_eq!((p.pos_m, p.speed_m_s), (raw.pos_m, raw.speed_m_s));
    let o = obs(2.0, None);
    let p = g.predict(&o, 10.0, 0.2);
    let raw = Extrapolate { a: -2.0 }.predict(&o, 10.0, 0.2);
    assert_eq!((p.pos_m, p.source), (raw.pos_m, raw.source));
}

#[test]
fn an_oracle_under_the_guard_is_still_an_oracle() {
    use crate::baseline::Oracle;
    use ecoshift_models::scenario::Trajectory;
    let lead = Trajectory {
        t: vec![0.0, 10.0],
        pos: vec![0.0, 100.0],
        speed: vec![10.0, 10.0],
    };
    let g = Guarded::new(Box::new(Oracle { lead }), GuardConfig::default());
    assert!(g.is_oracle());
}

#[test]
fn sigma_grows_to_the_predictors_own_over_prediction_on_this_trip() {
    // The lead brakes at 1 m/s^2 from 20 m/s; the predictor holds its speed, so
    // it over-predicts the position by a tau^2 / 2 at lead time tau.
    let lead = |t: f64| (50.0 + 20.0 * t - 0.5 * t * t, 20.0 - t);
    let mut g = guarded(0.0);
    for k in 0..5 {
        g.predict(&obs(k as f64, Some(lead(k as f64))), 10.0, 0.2);
    }
    let p = g.predict(&obs(5.0, Some(lead(5.0))), 10.0, 0.2);
    for (k, want) in [(10, 2.0), (15, 4.5)] {
        assert!(
            (p.sigma_pos_m[k] - want).abs() < 1e-6,
            "{k}: {}",
            p.sigma_pos_m[k]
        );
    }
    // Never below the predictor's own σ (1 m), nor raised where it was right.
    assert_eq!(p.sigma_pos_m[0], 1.0);
    // A predictor that under-predicts (the lead faster than held) is not penalised.
    let mut g = guarded(-1.0);
    let fast = |t: f64| (50.0 + 10.0 * t, 10.0);
    for k in 0..6 {
        let p = g.predict(&obs(k as f64, Some(fast(k as f64))), 10.0, 0.2);
        assert!(
            p.sigma_pos_m.iter().all(|&s| s == 1.0),
            "{:?}",
            p.sigma_pos_m
        );
    }
}
