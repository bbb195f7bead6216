//! `cf-rollout` reads only the present: altering the future of every trace after
//! t leaves each prediction up to t unchanged; and it stops at a red it can stop
//! for, so a queue forms in the prediction.

mod common;

use ecoshift_models::prediction::{LeadPrediction, Observation, Predictor, SignalObs, VehicleObs};
use ecoshift_models::scenario::observe::observe;
use ecoshift_models::scenario::{Phase, Scenario, Trajectory};
use ecoshift_prediction::eval::{ego_reference, with_cv_share, EvalSettings};
use ecoshift_prediction::CfRollout;

fn predictions(sc: &Scenario, egos: &[(f64, f64)]) -> Vec<LeadPrediction> {
    let mut p = CfRollout::default();
    egos.iter()
        .enumerate()
        .map(|(k, &(ep, ev))| p.predict(&observe(sc, k as f64, ep, ev), 10.0, 0.2))
        .collect()
}

/// Every vehicle (the lead too) brakes to a stop right after `t`.
fn altered_after(tr: &Trajectory, t: f64) -> Trajectory {
    let mut out = tr.clone();
    let mut last = None;
    for i in 0..out.t.len() {
        if out.t[i] > t {
            let (p, _) = last.get_or_insert((out.pos[i - 1], 0.0));
            out.pos[i] = *p;
            out.speed[i] = 0.0;
        }
    }
    out
}

#[test]
fn the_prediction_at_t_ignores_the_future_of_every_trace() {
    let sc = with_cv_share(&common::Platoon::default().scenario(), 1.0, 3);
    let set = EvalSettings::default();
    let cut = 30.0;
    let egos: Vec<(f64, f64)> = (0..=cut as usize)
        .map(|k| ego_reference(&sc, k as f64, &set))
        .collect();
    let mut future = sc.clone();
    future.lead = altered_after(&sc.lead, cut + 0.05);
    for tr in future.vehicles.values_mut() {
        *tr = altered_after(tr, cut + 0.05);
    }
    assert_ne!(future.lead.at(cut + 5.0), sc.lead.at(cut + 5.0));
    let a = predictions(&sc, &egos);
    let b = predictions(&future, &egos);
    assert_eq!(a, b);
    // And it is not a constant: the connected vehicles ahead change it.
    assert!(a.iter().any(|p| p.speed_m_s[50] != p.speed_m_s[0]));
}

fn approaching_red(distance_m: f64, speed: f64) -> Observation {
    Observation {
        time_s: 100.0,
        ego: VehicleObs {
            pos_m: 0.0,
            speed_m_s: speed,
        },
        preceding: Some(VehicleObs {
            pos_m: 20.0,
            speed_m_s: speed,
        }),
        connected: vec![],
        signals: vec![SignalObs {
            id: "s".into(),
            pos_m: 20.0 + 5.0 + distance_m,
            phase: Phase::Red,
            time_to_change_s: Some(30.0),
        }],
    }
}

#[test]
fn the_lead_stops_at_a_red_it_can_stop_for_and_runs_one_it_cannot() {
    let mut p = CfRollout::default();
    let pred = p.predict(&approaching_red(60.0, 12.0), 10.0, 0.2);
    let line = 20.0 + 60.0; // the lead's rear when its front is at the line
    assert!(
        pred.pos_m.iter().all(|&x| x <= line + 1e-6),
        "{:?}",
        pred.pos_m
    );
    assert!(*pred.speed_m_s.last().unwrap() < 0.5);
    assert!(pred.sigma_pos_m.iter().all(|s| *s > 0.0));
    // 8 m before the line at 15 m/s it cannot stop (needs 28 m at 4 m/s²): it goes.
    let mut p = CfRollout::default();
    let pred = p.predict(&approaching_red(8.0, 15.0), 10.0, 0.2);
    assert!(*pred.pos_m.last().unwrap() > 20.0 + 8.0 + 50.0);
}

#[test]
fn with_nothing_in_sight_it_predicts_a_phantom_far_ahead() {
    let mut obs = approaching_red(60.0, 10.0);
    obs.preceding = None;
    let pred = CfRollout::default().predict(&obs, 10.0, 0.2);
    assert!(pred.pos_m[0] >= 500.0 && pred.is_finite());
}
