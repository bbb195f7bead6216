use super::super::test_rows::{data, row};
use super::*;
use ecoshift_prediction::{ErrorKind, PredictionError};

fn point(
    strategy: &str,
    preset: &str,
    predictor: &str,
    e: Option<(ErrorKind, f64)>,
    rmse: f64,
) -> PredictionPoint {
    PredictionPoint {
        strategy: strategy.into(),
        preset: preset.into(),
        predictor: predictor.into(),
        error: e.map(|(kind, level)| PredictionError { kind, level }),
        seeds: vec![0],
        scenarios: 2,
        horizon_s: 10.0,
        n: 200,
        rmse_pos_m: rmse,
        rmse_speed_m_s: rmse / 5.0,
    }
}

/// dp, and dp-mpc behind the oracle, two noise levels and ukf-pw, on two
/// scenarios of one vehicle (and nmpc behind the oracle on the other vehicle).
fn fixture() -> ReportData {
    let mut rows = Vec::new();
    let run = |s: &str, p: &str, sc: &str, v: &str, wh: f64| {
        let mut r = row(s, sc, v, 1.0, wh);
        r.preset = p.into();
        r
    };
    for (sc, k) in [("s/a", 0.0), ("s/b", 10.0)] {
        rows.push(run("dp", "default", sc, "single-speed", 100.0 + k));
        rows.push(run("dp-mpc", "oracle", sc, "single-speed", 102.0 + k));
        rows.push(run("dp-mpc", "noise-1", sc, "single-speed", 104.0 + k));
        rows.push(run("dp-mpc", "noise-2", sc, "single-speed", 108.0 + k));
        rows.push(run("dp-mpc", "ukf-pw", sc, "single-speed", 109.0 + k));
        rows.push(run("nmpc", "oracle", sc, "three-speed", 130.0 + k));
    }
    let mut d = data(rows);
    d.figure_inputs = Some(crate::figure_inputs::FigureInputs {
        format: crate::figure_inputs::FORMAT,
        vehicles: Default::default(),
        lead_signals: None,
        unavailable: Default::default(),
        prediction_points: vec![
            point("dp-mpc", "ukf-pw", "ukf-pw", None, 9.0),
            point(
                "dp-mpc",
                "noise-2",
                "oracle",
                Some((ErrorKind::Noise, 2.0)),
                11.0,
            ),
            point(
                "dp-mpc",
                "noise-1",
                "oracle",
                Some((ErrorKind::Noise, 1.0)),
                5.5,
            ),
            point("dp-mpc", "oracle", "oracle", None, 0.0),
            point("nmpc", "oracle", "oracle", None, 0.0),
        ],
    });
    d
}

#[test]
fn cells_pool_the_runs_and_compare_with_dp_over_the_same_scenarios() {
    let c = cells(&fixture());
    let labels: Vec<String> = c
        .iter()
        .map(|c| format!("{} {}", c.point.strategy, c.point.label()))
        .collect();
    // The oracle first, then its degradations by level, then the real predictors.
    assert_eq!(
        labels,
        [
            "dp-mpc oracle",
            "nmpc oracle",
            "dp-mpc oracle + noise 1 m/s",
            "dp-mpc oracle + noise 2 m/s",
            "dp-mpc ukf-pw"
        ]
    );
    let n1 = &c[2];
    assert_eq!((n1.runs, n1.vehicle.as_str()), (2, "single-speed"));
    assert!((n1.wh_km - 109.0).abs() < 1e-9 && (n1.dp_wh_km.unwrap() - 105.0).abs() < 1e-9);
    // No dp on the three-speed: no comparison, not a wrong one.
    assert_eq!(c[1].dp_wh_km, None);
}

#[test]
fn the_section_renders_the_table_and_the_figure() {
    let dir = tempfile::tempdir().unwrap();
    let md = section(&fixture(), dir.path()).unwrap().expect("a section");
    assert!(
        md.contains("| oracle + noise 2 m/s | 11.00 | 2.20 | 113.0 (+7.62 %) | - |"),
        "{md}"
    );
    assert!(
        md.contains("| oracle | 0.00 | 0.00 | 107.0 (+1.90 %) | 135.0 |"),
        "{md}"
    );
    assert!(
        md.contains("dp-mpc / single-speed | nmpc / three-speed |"),
        "{md}"
    );
    for f in ["prediction_value.png", "prediction_value.svg"] {
        assert!(dir.path().join(f).is_file(), "{f}");
        assert!(md.contains(&format!("(figures/{f})")), "{f} not linked");
    }
    // The degraded line starts at the oracle and climbs through the levels.
    let c = cells(&fixture());
    let mine: Vec<&Cell> = c.iter().filter(|c| c.vehicle == "single-speed").collect();
    let l = super::super::figures::prediction_value_fig::lines(&mine);
    let noise = &l[&("dp-mpc".to_owned(), "noise".to_owned())];
    assert_eq!(noise, &vec![(0.0, 107.0), (5.5, 109.0), (11.0, 113.0)]);
}

#[test]
fn no_section_without_recorded_points() {
    let d = data(vec![row("dp", "s/a", "v", 1.0, 100.0)]);
    let dir = tempfile::tempdir().unwrap();
    assert!(section(&d, dir.path()).unwrap().is_none());
}
