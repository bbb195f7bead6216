//! One time grid: the experiment's `[loop]` owns the horizon, the step and the
//! spacing limits. Strategies take them as defaults; an explicit grid that is
//! longer or finer than the prediction, or a spacing smaller than the one
//! violations are counted against, is an error when the experiment loads,
//! naming the file, the strategy, the field and both values.

use ecoshift::experiment::Experiment;
use ecoshift::registry::{dp_mpc_settings, miqp_settings, StrategyKind};
use ecoshift::sim::LoopSettings;
use ecoshift_tests::{repo, scratch};

fn experiment(name: &str, body: &str) -> Result<Experiment, String> {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    // Named after the experiment: an experiment is its file.
    let path = dir.join(format!("{name}.toml"));
    let text = format!(
        "name = \"{name}\"\nsuites = [\"cycles/udds\"]\nvehicles = [\"three-speed\"]\n\
         predictor = \"constant-speed\"\n{body}"
    );
    std::fs::write(&path, text).unwrap();
    Experiment::load(&path).map_err(|e| format!("{e:#}"))
}

#[test]
fn every_committed_experiment_loads() {
    let mut n = 0;
    for e in std::fs::read_dir(repo().join("experiments")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            Experiment::load(&p).unwrap_or_else(|e| panic!("{e:#}"));
            n += 1;
        }
    }
    assert!(n >= 5, "only {n} experiments found");
}

#[test]
fn a_longer_strategy_horizon_than_the_prediction_is_rejected_at_load() {
    let e = experiment(
        "grid-long",
        "[loop]\nhorizon_s = 8.0\n[[strategies]]\nkind = \"miqp\"\npreset = \"long\"\n\
         settings = { horizon_s = 10.0 }\n",
    )
    .unwrap_err();
    for needle in [
        "grid-long.toml",
        "strategy `miqp` preset `long`",
        "`horizon_s` = 10",
        "`loop.horizon_s` = 8",
    ] {
        assert!(e.contains(needle), "`{needle}` missing from: {e}");
    }
}

#[test]
fn a_finer_step_or_a_smaller_spacing_is_rejected_at_load() {
    let e = experiment(
        "grid-fine",
        "[[strategies]]\nkind = \"nmpc\"\nsettings = { mpc = { dt_s = 0.1 } }\n",
    )
    .unwrap_err();
    assert!(
        e.contains("`mpc.dt_s` = 0.1") && e.contains("`loop.prediction_dt_s` = 0.2"),
        "{e}"
    );
    let e = experiment(
        "grid-spacing",
        "[loop]\nd_min_m = 6.0\n[[strategies]]\nkind = \"relaxed-nmpc\"\n\
         settings = { nmpc = { mpc = { d_min_m = 5.0 } } }\n",
    )
    .unwrap_err();
    assert!(
        e.contains("`nmpc.mpc.d_min_m` = 5") && e.contains("`loop.d_min_m` = 6"),
        "{e}"
    );
}

#[test]
fn enum_shift_steps_outside_the_horizon_are_rejected_and_defaults_follow_it() {
    let e = experiment(
        "grid-enum",
        "[loop]\nhorizon_s = 4.0\n[[strategies]]\nkind = \"enum\"\n\
         settings = { shift_steps = [0, 25] }\n",
    )
    .unwrap_err();
    assert!(e.contains("step 25") && e.contains("N = 20"), "{e}");
    // The default steps (chosen for N = 50) are cut to the shorter horizon.
    experiment(
        "grid-enum-default",
        "[loop]\nhorizon_s = 4.0\n[[strategies]]\nkind = \"enum\"\n",
    )
    .unwrap();
}

#[test]
fn strategies_default_to_the_loop_grid_and_keep_explicit_shorter_coarser_ones() {
    let ls = LoopSettings {
        horizon_s: 8.0,
        prediction_dt_s: 0.5,
        d_min_m: 6.0,
        ..LoopSettings::default()
    };
    let g = ls.grid();
    let s = miqp_settings(&toml::Table::new(), &g).unwrap();
    let on = s.grid();
    assert_eq!(
        (
            on.plan.horizon_s,
            on.plan.dt_s,
            on.spacing.d_min_m,
            on.spacing.h_min_s
        ),
        (8.0, 0.5, 6.0, 1.5)
    );
    assert_eq!(on.steps(), 16);
    // The settings themselves hold no copy of the loop's numbers.
    assert_eq!((s.horizon_s, s.dt_s, s.d_min_m), (None, None, None));
    let t: toml::Table = "horizon_s = 4.0\ndt_s = 1.0\nd_min_m = 7.0"
        .parse()
        .unwrap();
    let s = miqp_settings(&t, &g).unwrap();
    let on = s.grid();
    assert_eq!(
        (on.plan.horizon_s, on.plan.dt_s, on.spacing.d_min_m),
        (4.0, 1.0, 7.0)
    );
    let d = dp_mpc_settings(&toml::Table::new(), &g).unwrap();
    let on = d.grid();
    assert_eq!(
        (on.plan.horizon_s, on.plan.dt_s, on.spacing.d_min_m),
        (8.0, 0.5, 6.0)
    );
    // The MPCs' plan period is the loop's control period: no setting copies it.
    let t: toml::Table = "shift_s = 0.5".parse().unwrap();
    let e = miqp_settings(&t, &g).unwrap_err().to_string();
    assert!(e.contains("unknown field `shift_s`"), "{e}");
    // `external` has no default: its settings must name a command.
    let built_in = || {
        StrategyKind::all()
            .iter()
            .filter(|k| **k != StrategyKind::External)
    };
    for k in built_in() {
        k.build(&toml::Table::new(), &g)
            .unwrap_or_else(|e| panic!("{}: {e}", k.name()));
    }
    // Defaults fit a loop horizon shorter than any strategy's own default plan.
    let short = LoopSettings {
        horizon_s: 1.0,
        ..LoopSettings::default()
    }
    .grid();
    for k in StrategyKind::all() {
        k.build(&ecoshift_tests::test_settings(*k), &short)
            .unwrap_or_else(|e| panic!("{} on a 1 s horizon: {e}", k.name()));
    }
}

#[test]
fn settings_without_a_check_before_are_validated_at_load() {
    let e = experiment(
        "follower-bad",
        "[[strategies]]\nkind = \"follower\"\nsettings = { max_accel_m_s2 = -1.0 }\n",
    )
    .unwrap_err();
    assert!(
        e.contains("strategy `follower`") && e.contains("`max_accel_m_s2`"),
        "{e}"
    );
    let e = experiment(
        "enum-threads",
        "[[strategies]]\nkind = \"enum\"\nsettings = { threads = 0 }\n",
    )
    .unwrap_err();
    assert!(e.contains("`threads`"), "{e}");
    let e = experiment(
        "nmpc-mpc",
        "[[strategies]]\nkind = \"nmpc\"\nsettings = { mpc = { w1 = -1.0 } }\n",
    )
    .unwrap_err();
    assert!(
        e.contains("strategy `nmpc`") && e.contains("field `mpc.w1`"),
        "{e}"
    );
    let e = experiment(
        "nmpc-sqp",
        "[[strategies]]\nkind = \"nmpc\"\nsettings = { sqp = { armijo = 2.0 } }\n",
    )
    .unwrap_err();
    assert!(e.contains("field `sqp.armijo`"), "{e}");
}
