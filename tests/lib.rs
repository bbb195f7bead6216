//! Shared helpers for the workspace-level integration tests.

use std::path::PathBuf;

pub use ecoshift_testkit::{repo, scenario, vehicle, Situation};

/// A fresh output directory for one test, inside this test process's own
/// temporary directory, which is removed when the process exits (passing or
/// failing: the test harness leaves through `exit`), so `cargo test` leaves
/// nothing in the system temp folder.
pub fn scratch(name: &str) -> PathBuf {
    let d = process_dir().join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// `<temp>/ecoshift-it-XXXXXX/`, created once per process and removed at its exit.
fn process_dir() -> &'static std::path::Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    extern "C" fn remove_at_exit() {
        if let Some(d) = DIR.get() {
            let _ = std::fs::remove_dir_all(d);
        }
    }
    DIR.get_or_init(|| {
        let d = tempfile::Builder::new()
            .prefix("ecoshift-it-")
            .tempdir()
            .expect("temp dir")
            .keep();
        // SAFETY: registers a plain `extern "C" fn` that only reads a static.
        unsafe { libc::atexit(remove_at_exit) };
        d
    })
}

/// The settings a test runs `kind` with: the defaults, except for `external`,
/// which has none and runs the stdlib-only test controller
/// (`tests/external/controller.py gap`, a constant-time-gap follower).
pub fn test_settings(kind: ecoshift::registry::StrategyKind) -> toml::Table {
    let mut t = toml::Table::new();
    if kind == ecoshift::registry::StrategyKind::External {
        let script = repo().join("tests/external/controller.py");
        let argv = vec![
            "python3".into(),
            script.display().to_string().into(),
            "gap".into(),
        ];
        t.insert("command".into(), toml::Value::Array(argv));
    }
    t
}

/// One `#[test]` per registered strategy (ripgrep's `rgtest!` pattern):
/// `every_strategy!(module_name, |kind: StrategyKind| { ... });` expands to a
/// module with a test named after each strategy, so each runs, passes or fails
/// on its own. The `match` below lists the registry's variants without a
/// wildcard: adding a strategy to the registry fails to compile until it is
/// added here too, and from then on every behavioural test runs it.
#[macro_export]
macro_rules! every_strategy {
    ($module:ident, $body:expr) => {
        mod $module {
            use super::*;
            #[allow(dead_code)]
            fn registered(kind: ::ecoshift::registry::StrategyKind) {
                use ::ecoshift::registry::StrategyKind::*;
                match kind {
                    Follower | Miqp | Enum | Nmpc | RelaxedNmpc | Dp | DpMpc | External => {}
                }
            }
            $crate::every_strategy!(@one $body, follower, Follower);
            $crate::every_strategy!(@one $body, miqp, Miqp);
            $crate::every_strategy!(@one $body, enum_, Enum);
            $crate::every_strategy!(@one $body, nmpc, Nmpc);
            $crate::every_strategy!(@one $body, relaxed_nmpc, RelaxedNmpc);
            $crate::every_strategy!(@one $body, dp, Dp);
            $crate::every_strategy!(@one $body, dp_mpc, DpMpc);
            $crate::every_strategy!(@one $body, external, External);
        }
    };
    (@one $body:expr, $test:ident, $kind:ident) => {
        #[test]
        fn $test() {
            let body = $body;
            body(::ecoshift::registry::StrategyKind::$kind);
        }
    };
}

/// One run as `bench` would make it (experiment `test`, preset `test`, seed 0),
/// executed in process: `scenario` is a `suite/run` id.
pub fn run_one(
    kind: ecoshift::registry::StrategyKind,
    settings: toml::Table,
    scenario: &str,
    vehicle: &str,
    predictor: ecoshift::registry::PredictorKind,
    loop_settings: ecoshift::sim::LoopSettings,
) -> ecoshift::runner::RunOutput {
    use ecoshift::results::{Paths, RunSpec};
    use ecoshift::runner::{execute, Cache};
    let paths = Paths::new(repo());
    let found = ecoshift_models::scenario::manifest::resolve(&paths.scenarios(), scenario)
        .unwrap_or_else(|e| panic!("{scenario}: {e:#}"));
    let spec = RunSpec {
        scenario: found[0].0.clone(),
        scenario_path: found[0].1.clone(),
        vehicle: vehicle.into(),
        strategy: ecoshift::experiment::StrategySpec::new(kind, "test", settings),
        predictor,
        seed: 0,
        loop_settings,
        variant: None,
    };
    execute(&spec, "test", &paths, &Cache::default())
}
