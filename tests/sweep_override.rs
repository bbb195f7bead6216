//! A sweep override reaches the plant and the controller: on a fixed plan (the
//! rule-based follower does not read the gearbox efficiency) battery energy falls
//! strictly as the three-speed's efficiency rises, and the DP controller's own
//! predicted energy falls too. Also: variants get distinct keys, readable names
//! and their exact overrides in the result row; a bad value fails before any run
//! naming the vehicle file and the field.

use ecoshift::experiment::Experiment;
use ecoshift::registry::StrategyKind;
use ecoshift::results::Paths;
use ecoshift::runner::{execute, expand, Cache};
use ecoshift_tests::repo;

const EXP: &str = r#"
name = "sweep-test"
suites = ["paper-sumo/run-01"]
vehicles = ["single-speed", "three-speed"]
predictor = "constant-speed"
[loop]
max_cycles = MAXC
[[strategies]]
kind = "KIND"
[[sweeps]]
name = "eta"
field = "transmission.efficiency"
values = [VALUES]
vehicles = ["three-speed"]
"#;

fn experiment(kind: &str, values: &str, max_cycles: usize) -> Experiment {
    let text = EXP
        .replace("KIND", kind)
        .replace("VALUES", values)
        .replace("MAXC", &max_cycles.to_string());
    let dir = ecoshift_tests::scratch(&format!("sweep-{kind}"));
    let p = dir.join("sweep-test.toml");
    std::fs::write(&p, text).unwrap();
    Experiment::load(&p).unwrap()
}

/// (variant name, energy Wh, first-cycle objective, overrides JSON) of the three-speed runs.
fn run_three_speed(kind: &str, max_cycles: usize) -> Vec<(String, f64, Option<f64>, String)> {
    let paths = Paths::new(repo());
    let exp = experiment(kind, "0.83, 0.90, 0.97", max_cycles);
    let specs = expand(&exp, &paths).unwrap();
    assert_eq!(specs.len(), 4, "single-speed + three eta variants");
    let mut keys: Vec<String> = specs.iter().map(|s| s.key(&paths)).collect();
    keys.dedup();
    assert_eq!(keys.len(), 4, "every variant has its own key");
    let cache = Cache::default();
    specs
        .iter()
        .filter(|s| s.vehicle.starts_with("three-speed@"))
        .map(|s| {
            let out = execute(s, &exp.name, &paths, &cache);
            assert!(out.row.ok, "{}", out.row.error);
            assert_eq!(out.row.vehicle_base, "three-speed");
            (
                out.row.vehicle.clone(),
                out.row.metrics.energy_wh,
                out.cycles.first().and_then(|c| c.objective),
                out.row.overrides.clone(),
            )
        })
        .collect()
}

#[test]
fn efficiency_override_reaches_the_plant_on_a_fixed_plan() {
    let runs = run_three_speed(StrategyKind::Follower.name(), 40);
    let names: Vec<&str> = runs.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "three-speed@eta=0.83",
            "three-speed@eta=0.9",
            "three-speed@eta=0.97"
        ]
    );
    assert_eq!(runs[0].3, r#"{"transmission.efficiency":0.83}"#);
    for w in runs.windows(2) {
        assert!(
            w[1].1 < w[0].1,
            "energy must fall with efficiency: {runs:?}"
        );
    }
}

#[test]
fn efficiency_override_reaches_the_controller() {
    // The DP's predicted trip energy (its objective) is what the controller sees;
    // plant energy over 3 cycles is not comparable (the plans differ).
    let runs = run_three_speed(StrategyKind::Dp.name(), 3);
    for w in runs.windows(2) {
        let (a, b) = (w[0].2.expect("dp objective"), w[1].2.expect("dp objective"));
        assert!(
            b < a,
            "dp's predicted energy must fall with efficiency: {runs:?}"
        );
    }
}

#[test]
fn bad_sweep_value_names_file_and_field_before_any_run() {
    let paths = Paths::new(repo());
    let exp = experiment("follower", "0.9, 1.2", 1);
    let e = format!("{:#}", expand(&exp, &paths).unwrap_err());
    assert!(
        e.contains("three-speed@eta=1.2")
            && e.contains("three-speed.toml")
            && e.contains("transmission.efficiency")
            && e.contains("found 1.2"),
        "{e}"
    );
}
