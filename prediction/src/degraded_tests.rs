use super::*;
use ecoshift_models::prediction::{ConnectedObs, VehicleObs};

/// A lead that cruises, brakes to a stop and pulls away again (0..120 s).
fn lead() -> Trajectory {
    let (mut t, mut pos, mut speed) = (vec![], vec![], vec![]);
    let (mut p, dt) = (0.0, 0.1);
    for k in 0..=1200 {
        let tk = k as f64 * dt;
        let v: f64 = match tk {
            x if x < 30.0 => 14.0,
            x if x < 44.0 => 14.0 - (x - 30.0),
            x if x < 60.0 => 0.0,
            x => (1.5 * (x - 60.0)).min(16.0),
        };
        t.push(tk);
        pos.push(p);
        speed.push(v);
        p += v * dt;
    }
    Trajectory { t, pos, speed }
}

fn obs(t: f64) -> Observation {
    Observation {
        time_s: t,
        ego: VehicleObs {
            pos_m: 0.0,
            speed_m_s: 0.0,
        },
        preceding: None,
        connected: vec![],
        signals: vec![],
    }
}

fn err(kind: ErrorKind, level: f64) -> PredictionError {
    PredictionError { kind, level }
}

const KINDS: [ErrorKind; 3] = [ErrorKind::Noise, ErrorKind::Delay, ErrorKind::Bias];

/// RMSE of the position 10 s ahead over predictions every second.
fn rmse_10s(e: PredictionError, seed: u64) -> f64 {
    let truth = lead();
    let mut p = Degraded::new(truth.clone(), e, seed, "s/run-01");
    let mut se = 0.0;
    let n = 100;
    for k in 0..n {
        let t = k as f64 + 5.0;
        let (pp, _, _) = p.predict(&obs(t), 10.0, 0.2).at(t + 10.0);
        se += (pp - truth.at(t + 10.0).0).powi(2);
    }
    (se / n as f64).sqrt()
}

#[test]
fn level_zero_is_the_oracle_exactly() {
    let mut oracle = Oracle { lead: lead() };
    for kind in KINDS {
        let mut d = Degraded::new(lead(), err(kind, 0.0), 7, "s/run-01");
        assert!(d.is_oracle());
        for t in [0.0, 12.5, 31.0, 50.0, 61.0, 100.0] {
            let (a, b) = (
                d.predict(&obs(t), 10.0, 0.2),
                oracle.predict(&obs(t), 10.0, 0.2),
            );
            assert_eq!(
                (&a.pos_m, &a.speed_m_s, &a.sigma_pos_m, a.t0_s, a.dt_s),
                (&b.pos_m, &b.speed_m_s, &b.sigma_pos_m, b.t0_s, b.dt_s),
                "{kind:?} at {t}"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_predictions_whatever_came_before() {
    let e = err(ErrorKind::Noise, 1.0);
    let mut a = Degraded::new(lead(), e, 3, "s/run-01");
    let mut b = Degraded::new(lead(), e, 3, "s/run-01");
    // b predicts other times first: its prediction at 40 s is still a's.
    for t in [1.0, 2.0, 3.0] {
        b.predict(&obs(t), 10.0, 0.2);
    }
    assert_eq!(
        a.predict(&obs(40.0), 10.0, 0.2),
        b.predict(&obs(40.0), 10.0, 0.2)
    );
    let other_seed = Degraded::new(lead(), e, 4, "s/run-01").predict(&obs(40.0), 10.0, 0.2);
    let other_run = Degraded::new(lead(), e, 3, "s/run-02").predict(&obs(40.0), 10.0, 0.2);
    let mine = a.predict(&obs(40.0), 10.0, 0.2);
    assert_ne!(mine.pos_m, other_seed.pos_m);
    assert_ne!(mine.pos_m, other_run.pos_m);
}

#[test]
fn the_error_grows_with_the_level() {
    for (kind, levels) in [
        (ErrorKind::Noise, [0.5, 1.0, 2.0, 4.0]),
        (ErrorKind::Delay, [0.5, 1.0, 2.0, 4.0]),
        (ErrorKind::Bias, [5.0, 10.0, 20.0, 40.0]),
    ] {
        let r: Vec<f64> = levels.iter().map(|l| rmse_10s(err(kind, *l), 0)).collect();
        assert!(r[0] > 0.0, "{kind:?}: {r:?}");
        assert!(r.windows(2).all(|w| w[1] > w[0]), "{kind:?}: {r:?}");
    }
    // Noise: the 10 s speed error's std is the level, so the position's RMSE at
    // 10 s is near level * sqrt(10^3 / 3) / sqrt(10) = 5.8 level (sampling error).
    let r = rmse_10s(err(ErrorKind::Noise, 2.0), 11);
    assert!(
        (r / (2.0 * (1000.0f64 / 3.0).sqrt() / 10f64.sqrt()) - 1.0).abs() < 0.35,
        "{r}"
    );
}

#[test]
fn sigma_is_the_injected_errors_scale() {
    let p = Degraded::new(lead(), err(ErrorKind::Noise, 1.0), 0, "x").predict(&obs(5.0), 10.0, 0.2);
    let s10 = p.sigma_pos_m.last().copied().unwrap();
    assert!(
        (s10 - (1000.0f64 / 3.0).sqrt() / 10f64.sqrt()).abs() < 1e-9,
        "{s10}"
    );
    assert!(p.sigma_pos_m.windows(2).all(|w| w[1] >= w[0]));
    assert!(p.speed_m_s.iter().all(|v| *v >= 0.0));
    assert!(
        p.pos_m.windows(2).all(|w| w[1] >= w[0] - 1e-9),
        "the lead drives backwards"
    );
    // Bias: the prediction's error is its sigma (a known systematic error).
    let truth = lead();
    let b = Degraded::new(truth.clone(), err(ErrorKind::Bias, -20.0), 0, "x").predict(
        &obs(5.0),
        10.0,
        0.2,
    );
    let e10 = b.pos_m.last().unwrap() - truth.at(15.0).0;
    assert!(e10 < 0.0 && (e10.abs() - b.sigma_pos_m.last().unwrap()).abs() < 1e-9);
}

#[test]
fn it_reads_nothing_of_the_observation_but_its_time() {
    let rich = Observation {
        ego: VehicleObs {
            pos_m: 55.0,
            speed_m_s: 9.0,
        },
        preceding: Some(VehicleObs {
            pos_m: 80.0,
            speed_m_s: 3.0,
        }),
        connected: vec![ConnectedObs {
            id: "v1".into(),
            pos_m: 200.0,
            speed_m_s: 20.0,
        }],
        ..obs(33.0)
    };
    for kind in KINDS {
        let e = err(kind, 2.0);
        let a = Degraded::new(lead(), e, 1, "x").predict(&obs(33.0), 10.0, 0.2);
        let b = Degraded::new(lead(), e, 1, "x").predict(&rich, 10.0, 0.2);
        assert_eq!(a, b, "{kind:?}");
    }
}

#[test]
fn levels_out_of_range_are_errors_naming_the_field() {
    for (kind, bad) in [
        (ErrorKind::Noise, -1.0),
        (ErrorKind::Noise, f64::NAN),
        (ErrorKind::Delay, 31.0),
        (ErrorKind::Bias, -100.0),
    ] {
        let e = err(kind, bad).validate().unwrap_err().to_string();
        assert!(
            e.contains("prediction_error.level") && e.contains(kind.name()),
            "{e}"
        );
    }
    assert!(err(ErrorKind::Bias, -10.0).validate().is_ok());
}
