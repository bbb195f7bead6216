//! The evaluation on the drive cycles shipped under `scenarios/cycles` (lead
//! only: no connected vehicles, no signals), cut to their first 200 s so the
//! test stays quick in debug builds.

use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_prediction::eval::{default_predictors, evaluate};
use ecoshift_prediction::PwConfig;
use std::path::Path;

#[test]
fn cycles_evaluate_finite_and_clean() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/cycles");
    let scs: Vec<_> = ["udds", "hwfet"]
        .iter()
        .map(|r| {
            let mut s = load_scenario(&root.join(r).join("manifest.toml")).unwrap();
            s.end_time_s = s.ego_start.time_s + 200.0;
            s
        })
        .collect();
    let table = evaluate(&scs, &default_predictors(&PwConfig::default()), &[0.0], 7);
    println!("{}", table.to_markdown());
    assert_eq!(
        table.rows.len(),
        default_predictors(&PwConfig::default()).len() * 10
    );
    for r in &table.rows {
        assert_eq!(r.n, 2 * 191, "{r:?}");
        assert!(
            r.rmse_pos_m.is_finite() && r.rmse_speed_m_s.is_finite(),
            "{r:?}"
        );
    }
    let one_s = table
        .rows
        .iter()
        .find(|r| r.predictor == "ukf-pw" && r.horizon_s == 1.0)
        .unwrap();
    assert!(one_s.rmse_pos_m < 1.5, "{one_s:?}");
    for c in &table.counters {
        let bad = [
            "rejected_nan",
            "rejected_backward",
            "covariance_resets",
            "fallback_predictions",
        ];
        assert!(!(bad.contains(&c.name.as_str()) && c.value > 0), "{c:?}");
    }
}
