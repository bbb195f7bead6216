//! `cf-rollout` reads only the present: altering the future of every trace after
//! t leaves each prediction up to t unchanged; and it stops at a red it can stop
//! for, so a queue forms in the prediction.

mod common;

use ecoshift_models::prediction::{
    ConnectedObs, LeadPrediction, Observation, Predictor, SignalObs, VehicleObs,
};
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
fn a_lead_cruising_to_a_red_stops_behind_the_cars_that_reach_it_first() {
    // 100 m before a line red for 30 s, at 12 m/s: the cars nobody broadcasts
    // ahead of the lead (about one per 21 m at the drivers' prior headway)
    // reach the line first, and the lead stops at the tail of their queue,
    // not at the line itself.
    let mut p = CfRollout::default();
    let pred = p.predict(&approaching_red(100.0, 12.0), 10.0, 0.2);
    let line = 20.0 + 100.0; // the lead's rear when its front is at the line
    let end = *pred.pos_m.last().unwrap();
    assert!(
        end < line - 2.0 * 7.5,
        "the lead ends at {end:.1} m, the line at {line}"
    );
    assert!(end > 20.0 + 40.0, "{end:.1}");
}

#[test]
fn with_nothing_in_sight_it_predicts_a_phantom_far_ahead() {
    let mut obs = approaching_red(60.0, 10.0);
    obs.preceding = None;
    let pred = CfRollout::default().predict(&obs, 10.0, 0.2);
    assert!(pred.pos_m[0] >= 500.0 && pred.is_finite());
}

/// The lead at `lead_m` and a connected vehicle `cv` (front, speed) ahead of
/// it at `t`, a red 150 m ahead of the lead for the next 30 s.
fn lead_behind(t: f64, lead: (f64, f64), cv: (f64, f64)) -> Observation {
    Observation {
        time_s: t,
        ego: VehicleObs {
            pos_m: lead.0 - 30.0,
            speed_m_s: lead.1,
        },
        preceding: Some(VehicleObs {
            pos_m: lead.0,
            speed_m_s: lead.1,
        }),
        connected: vec![ConnectedObs {
            id: "cv".into(),
            pos_m: cv.0,
            speed_m_s: cv.1,
        }],
        signals: vec![SignalObs {
            id: "s".into(),
            pos_m: lead.0 + 150.0,
            phase: Phase::Red,
            time_to_change_s: Some(130.0 - t),
        }],
    }
}

#[test]
fn a_connected_vehicle_braking_far_before_a_red_stands_behind_a_queue_nobody_broadcasts() {
    // The vehicle ahead of the lead brakes at 3 m/s² from 13 m/s, 120 m before
    // the line: it will stop about 28 m on, behind cars that do not broadcast.
    let mut p = CfRollout::default();
    p.predict(&lead_behind(99.0, (0.0, 13.0), (25.0, 13.0)), 10.0, 0.2);
    let pred = p.predict(&lead_behind(100.0, (12.0, 10.0), (37.0, 10.0)), 10.0, 0.2);
    let stop = 37.0 + 10.0 * 10.0 / 6.0; // the vehicle's front when it stops
    let end = *pred.pos_m.last().unwrap();
    assert!(
        end < stop - 5.0,
        "the lead ends at {end:.1} m, the queue's tail is {stop:.1}"
    );
    assert!(*pred.speed_m_s.last().unwrap() < 0.5);
    // Without the vehicle ahead braking, the lead rolls on towards the line.
    let mut p = CfRollout::default();
    p.predict(&lead_behind(99.0, (0.0, 10.0), (25.0, 10.0)), 10.0, 0.2);
    let free = p.predict(&lead_behind(100.0, (10.0, 10.0), (35.0, 10.0)), 10.0, 0.2);
    assert!(*free.pos_m.last().unwrap() > end + 20.0);
}

#[test]
fn a_standing_lead_moves_off_a_wave_lag_after_the_vehicle_ahead_did() {
    // Both stand at a jam spacing; the vehicle ahead moves off at t = 99 (its
    // red ended) and the lead has not moved yet at t = 100.
    let green = |t: f64, lead: (f64, f64), cv: (f64, f64)| {
        let mut o = lead_behind(t, lead, cv);
        o.signals.clear();
        o
    };
    let mut p = CfRollout::default();
    p.predict(&green(98.0, (0.0, 0.0), (12.5, 0.0)), 10.0, 0.2);
    p.predict(&green(99.0, (0.0, 0.0), (12.5, 0.0)), 10.0, 0.2);
    let pred = p.predict(&green(100.0, (0.0, 0.0), (13.5, 2.0)), 10.0, 0.2);
    // It waits for the wave (τ = the queue's start-up lag, 0.75 s a priori) ...
    assert!(pred.pos_m[2] < 0.2, "{:?}", &pred.pos_m[..6]);
    // ... then follows: 10 s on it is moving and has covered ground.
    assert!(
        pred.pos_m[50] > 20.0 && pred.speed_m_s[50] > 5.0,
        "{:?}",
        pred.pos_m[50]
    );
    // Never nearer the vehicle ahead than it is now, as the vehicle stood when
    // the lead was as far behind as now: the lead trails its track.
    assert!(pred.pos_m.windows(2).all(|w| w[1] >= w[0] - 1e-9));
}

#[test]
fn a_lead_cruising_among_faster_connected_drivers_keeps_its_own_speed() {
    // Far ahead (not followed), a connected vehicle cruises at 25 m/s; the
    // lead has held 20 m/s for ten seconds: its driver wants 20, not 25.
    let mut p = CfRollout::default();
    let mut pred = None;
    for k in 0..10 {
        let t = 100.0 + k as f64;
        let lead = (20.0 * k as f64, 20.0);
        let mut o = lead_behind(t, lead, (lead.0 + 300.0 + 5.0 * k as f64, 25.0));
        o.signals.clear();
        pred = Some(p.predict(&o, 10.0, 0.2));
    }
    let v_end = *pred.unwrap().speed_m_s.last().unwrap();
    assert!((v_end - 20.0).abs() < 0.3, "{v_end}");
}

/// The lead at `x` with speed `v` at time `t`, its line 60 m ahead green.
fn lead_before_a_green(t: f64, x: f64, v: f64) -> Observation {
    let mut o = approaching_red(60.0, v);
    o.time_s = t;
    o.preceding = Some(VehicleObs {
        pos_m: x,
        speed_m_s: v,
    });
    o.signals[0].pos_m = 20.0 + 5.0 + 60.0;
    o.signals[0].phase = Phase::Green;
    o
}

#[test]
fn a_lead_moving_off_at_a_green_is_not_held_behind_a_queue() {
    // The lead stood 60 m before a line that is now green, and has started to
    // move: what stood ahead of it is discharging, no queue is left to wait for.
    let at = lead_before_a_green;
    let mut p = CfRollout::default();
    p.predict(&at(99.0, 20.0, 0.0), 10.0, 0.2);
    let pred = p.predict(&at(100.0, 20.4, 0.8), 10.0, 0.2);
    // At 0.8 m/s and speeding up it covers more than 2 m in 2 s; held behind
    // an unseen queue's tail 2 m ahead it would have braked to a stop.
    assert!(pred.pos_m[10] > 20.4 + 2.0, "{:?}", &pred.pos_m[..11]);
    assert!(pred.speed_m_s[10] > 0.8);
}

#[test]
fn a_lead_braking_into_a_queue_after_the_green_is_not_held_all_horizon() {
    // The line ahead turned green; the lead still brakes (2 m/s² from 8 m/s),
    // 60 m before it, into the tail of the queue that is starting to move.
    // The queue its braking gives away is discharging: the lead slows, then
    // moves on. Held until the end of the *next* red (the only closing a green's
    // plan holds), it would stand still from about 16 m on.
    let at = |t: f64, x: f64, v: f64| {
        let mut o = lead_before_a_green(t, x, v);
        o.signals[0].time_to_change_s = Some(40.0);
        o
    };
    let mut p = CfRollout::default();
    p.predict(&at(99.0, 11.0, 10.0), 10.0, 0.2);
    let pred = p.predict(&at(100.0, 20.0, 8.0), 10.0, 0.2);
    let stop = 20.0 + 8.0 * 8.0 / (2.0 * 2.0); // where its braking would stop it
    let end = *pred.pos_m.last().unwrap();
    assert!(
        end > stop + 10.0,
        "the lead ends at {end:.1} m, held at {stop:.1}"
    );
    assert!(*pred.speed_m_s.last().unwrap() > 2.0);
}

#[test]
fn a_lead_braking_before_a_red_stops_where_its_braking_says_behind_cars_nobody_broadcasts() {
    // The lead brakes at 1.5 m/s² from 6.7 m/s, 60 m before a red; the
    // connected vehicle 21 m ahead of its front creeps on at 2.4 m/s (a car
    // nobody broadcasts stands between them). The lead's braking says it stops
    // about 15 m on: following the connected vehicle to the line it would not.
    let at = |t: f64, x: f64, v: f64, cv: f64| {
        let mut o = lead_behind(t, (x, v), (cv, 2.4));
        o.signals[0].pos_m = 65.0;
        o
    };
    let mut p = CfRollout::default();
    p.predict(&at(99.0, -7.4, 8.2, 23.6), 10.0, 0.2);
    let pred = p.predict(&at(100.0, 0.0, 6.7, 26.0 + 5.0), 10.0, 0.2);
    let stop = 6.7 * 6.7 / (2.0 * 1.5); // the lead's rear stops here
    let end = *pred.pos_m.last().unwrap();
    assert!(
        end < stop + 4.0,
        "the lead ends at {end:.1} m, its braking says {stop:.1}"
    );
    assert!(*pred.speed_m_s.last().unwrap() < 0.5);
}

#[test]
fn a_lead_lost_from_sight_for_a_moment_is_carried_on_not_replaced_by_an_empty_road() {
    // Sensed at 15 m/s, then the sensor drops out: the lead is still there,
    // 15 m on a second later, with a wider σ; only a long outage empties the road.
    let at = |t: f64, x: f64| {
        let mut o = approaching_red(60.0, 15.0);
        o.signals.clear();
        o.time_s = t;
        o.preceding = Some(VehicleObs {
            pos_m: x,
            speed_m_s: 15.0,
        });
        o
    };
    let mut p = CfRollout::default();
    p.predict(&at(99.0, 20.0), 10.0, 0.2);
    let seen = p.predict(&at(100.0, 35.0), 10.0, 0.2);
    let mut lost = at(101.0, 50.0);
    lost.preceding = None;
    let bridged = p.predict(&lost, 10.0, 0.2);
    assert!(
        (bridged.pos_m[0] - 50.0).abs() < 1e-6,
        "{}",
        bridged.pos_m[0]
    );
    assert!(bridged.sigma_pos_m[0] > seen.sigma_pos_m[0]);
    lost.time_s = 104.5;
    let empty = p.predict(&lost, 10.0, 0.2);
    assert!(empty.pos_m[0] >= 500.0, "{}", empty.pos_m[0]);
}

/// The lead stands 45 m (six cars) before a line red until 110 s, moves off
/// 1 s + 6 x 0.4 s after it opens (a queue discharging fast), drives to the
/// next line, 1 km on, and stands 45 m before it, red until 200 s. Observations
/// every second, (time, rear, speed, the line ahead, when it opens).
fn two_queues() -> Vec<Observation> {
    let (mut x, mut v, mut out) = (950.0_f64, 0.0_f64, vec![]);
    for k in 0..100 {
        let t = 100.0 + k as f64;
        let line = if x + 5.0 < 1000.0 {
            (1000.0, 110.0)
        } else {
            (2000.0, 200.0)
        };
        let stop_at = line.0 - 50.0;
        let braking = line.0 == 2000.0 && v * v / (2.0 * 2.0) >= stop_at - x - 0.5;
        let (phase, ttc) = if t < line.1 {
            (Phase::Red, line.1 - t)
        } else {
            (Phase::Green, 40.0)
        };
        out.push(Observation {
            time_s: t,
            ego: VehicleObs {
                pos_m: x - 30.0,
                speed_m_s: v,
            },
            preceding: Some(VehicleObs {
                pos_m: x,
                speed_m_s: v,
            }),
            connected: vec![],
            signals: vec![SignalObs {
                id: "s".into(),
                pos_m: line.0,
                phase,
                time_to_change_s: Some(ttc),
            }],
        });
        // One second of motion: off at 113.4 s, 2 m/s² to 20 m/s, braking at
        // 2 m/s² to stand 45 m before the second line.
        let a = if braking || (line.0 == 2000.0 && v == 0.0 && x > 1500.0) {
            -2.0
        } else if t + 1.0 > 113.4 && v < 20.0 {
            2.0
        } else {
            0.0
        };
        let dt = if v == 0.0 && a > 0.0 {
            t + 1.0 - 113.4_f64.max(t)
        } else {
            1.0
        };
        let v1 = (v + a * dt).clamp(0.0, 20.0);
        x = (x + 0.5 * (v + v1) * dt).min(if line.0 == 2000.0 {
            stop_at
        } else {
            f64::INFINITY
        });
        v = if x >= stop_at && line.0 == 2000.0 {
            0.0
        } else {
            v1
        };
    }
    out
}

#[test]
fn a_queue_is_taken_to_discharge_as_fast_as_the_last_one_the_lead_stood_in() {
    let obs = two_queues();
    let at = |t: f64| obs.iter().find(|o| o.time_s == t).expect("an observation");
    let stand = at(199.0).preceding.unwrap();
    assert_eq!(stand.speed_m_s, 0.0, "the lead stands at the second red");
    assert!((1949.0..1951.0).contains(&stand.pos_m), "{}", stand.pos_m);
    // Having seen the first queue leave 0.4 s per car, the lead is expected
    // to move off about 3.4 s after the green and be on its way by +10 s.
    let mut seen = CfRollout::default();
    let mut pred = None;
    for o in obs.iter().filter(|o| o.time_s <= 199.0) {
        pred = Some(seen.predict(o, 10.0, 0.2));
    }
    let moved = pred.unwrap().pos_m[50] - stand.pos_m;
    // A predictor that saw only the second wait keeps the prior (a jam
    // spacing over the wave speed, 0.75 s per car: six cars and its reaction
    // take it to +6.5 s).
    let mut fresh = CfRollout::default();
    let mut pred = None;
    for o in obs
        .iter()
        .filter(|o| o.time_s >= 190.0 && o.time_s <= 199.0)
    {
        pred = Some(fresh.predict(o, 10.0, 0.2));
    }
    let moved_fresh = pred.unwrap().pos_m[50] - stand.pos_m;
    assert!(moved > 15.0, "moved {moved:.1} m by +10 s");
    assert!(
        moved - moved_fresh > 10.0,
        "the prior moved {moved_fresh:.1} m, the learnt lag {moved:.1} m"
    );
}

/// When the predicted lead first passes 0.3 m/s (it moves off within the horizon).
fn move_off_s(pred: &LeadPrediction) -> f64 {
    let k = pred
        .speed_m_s
        .iter()
        .position(|&v| v > 0.3)
        .expect("moves off within the horizon");
    pred.t0_s + k as f64 * pred.dt_s
}

#[test]
fn a_queue_is_expected_to_leave_when_it_would_have_whether_seen_before_or_after_the_green() {
    // The lead stands six cars back from a line red until 110 s. Asked at
    // 109 s (red) and at 111 s (green, the lead not moved yet), the predictor
    // expects the same move-off: the start-up wave left the line at 110 s.
    // (Counted from each green cycle's "now", the move-off would slip a
    // second further with every prediction.)
    let obs = two_queues();
    let mut p = CfRollout::default();
    let mut preds = std::collections::BTreeMap::new();
    for o in obs.iter().filter(|o| o.time_s <= 112.0) {
        preds.insert(o.time_s as i64, p.predict(o, 10.0, 0.2));
    }
    let (before, after) = (move_off_s(&preds[&109]), move_off_s(&preds[&111]));
    assert!(
        obs[11].preceding.unwrap().speed_m_s == 0.0,
        "still standing at 111 s"
    );
    assert!(
        (before - after).abs() < 0.3,
        "move-off expected at {before:.1} s (red), {after:.1} s (green)"
    );
}

#[test]
fn a_lead_holding_a_lower_speed_than_it_drove_before_keeps_to_it() {
    // 24 m/s for 20 s, then down to 18 m/s, held for 8 s (a slower stretch of
    // road, or traffic nobody sees): it is not expected back at 24.
    let mut p = CfRollout::default();
    let (mut x, mut pred) = (0.0, None);
    for k in 0..34 {
        let t = 100.0 + k as f64;
        let v = match k {
            0..20 => 24.0,
            20..26 => 24.0 - (k - 19) as f64,
            _ => 18.0,
        };
        let mut o = approaching_red(60.0, v);
        o.signals.clear();
        o.time_s = t;
        o.preceding = Some(VehicleObs {
            pos_m: x,
            speed_m_s: v,
        });
        pred = Some(p.predict(&o, 10.0, 0.2));
        x += v;
    }
    let v_end = *pred.unwrap().speed_m_s.last().unwrap();
    assert!((v_end - 18.0).abs() < 0.3, "{v_end}");
}

#[test]
fn a_connected_vehicle_leaving_the_first_queue_teaches_its_lag_before_the_lead_moves() {
    // The lead stands six cars (45 m) before a line red until 20 s, a connected
    // vehicle three cars before it. The vehicle moves off at 22.2 s (1 s to
    // react, 0.4 s per car ahead); at 23 s the lead has not moved yet. Having
    // seen it, the predictor expects the queue ahead of the lead gone by
    // 20 + 6 x 0.4 s: the lead off a reaction after now (its speed past
    // 0.3 m/s by 24.5 s); without it (no vehicle connected), the prior's
    // 0.75 s per car hold it until 24.5 s and it is off about 2 s later.
    let line = 1000.0;
    let at = |t: f64, connected: bool| {
        let cv_v = if t > 22.2 { 2.0 * (t - 22.2) } else { 0.0 };
        let cv_front = line - 22.5 - 0.1 + 0.5 * cv_v * (t - 22.2).max(0.0);
        Observation {
            time_s: t,
            ego: VehicleObs {
                pos_m: line - 80.0,
                speed_m_s: 0.0,
            },
            preceding: Some(VehicleObs {
                pos_m: line - 45.0 - 0.1 - 5.0,
                speed_m_s: 0.0,
            }),
            connected: if connected {
                vec![ConnectedObs {
                    id: "cv".into(),
                    pos_m: cv_front,
                    speed_m_s: cv_v,
                }]
            } else {
                vec![]
            },
            signals: vec![SignalObs {
                id: "s".into(),
                pos_m: line,
                phase: if t < 20.0 { Phase::Red } else { Phase::Green },
                time_to_change_s: Some(if t < 20.0 { 20.0 - t } else { 40.0 }),
            }],
        }
    };
    let move_off = |connected: bool| {
        let mut p = CfRollout::default();
        let mut pred = None;
        for k in 0..=8 {
            pred = Some(p.predict(&at(15.0 + k as f64, connected), 10.0, 0.2));
        }
        move_off_s(&pred.unwrap())
    };
    let (seen, prior) = (move_off(true), move_off(false));
    assert!(
        seen < 24.5 && prior - seen > 1.5,
        "expected off at {seen:.1} s having seen the connected vehicle leave, {prior:.1} s without"
    );
}
