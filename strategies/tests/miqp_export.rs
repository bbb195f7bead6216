//! Instance export: JSON round trip, MPS/LP structure, and (ignored by default)
//! the cross-check set for `.ci/scip_check.py`:
//!
//! ```text
//! ECOSHIFT_EXPORT_DIR=/tmp/xcheck cargo test --release -p ecoshift-strategies \
//!     --test miqp_export -- --ignored export_crosscheck_set
//! python3 .ci/scip_check.py /tmp/xcheck
//! ```

use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::strategy::PlanInput;
use ecoshift_models::Vehicle;
use ecoshift_strategies::export::{export_files, read_instance, write_lp, write_mps, Instance};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::solve::solve_once;
use ecoshift_strategies::mpc::testbed::closed_loop;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_strategies::settings::StrategySettings;
use ecoshift_testkit::{repo, scenario, vehicle, Situation};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn small_instance() -> (Instance, Vehicle) {
    let veh = vehicle("three-speed");
    let sc = scenario("cycles/udds");
    let t = 30.0;
    let situation = Situation::behind_lead(&sc, t, 25.0, 1);
    let input = situation.input(&veh, 10.0);
    let s = MpcSettings::builder().horizon_s(1.0).build().unwrap();
    let (mp, sol) = solve_once(&input, s.as_ref(), 10.0).unwrap();
    let inst = Instance::solved(
        BTreeMap::from([("scenario".into(), "cycles/udds".into())]),
        mp.problem,
        &sol.outcome,
    );
    (inst, veh)
}

#[test]
fn json_round_trip_and_text_formats() {
    let (inst, _) = small_instance();
    let tmp = tempfile::Builder::new()
        .prefix("ecoshift-export-")
        .tempdir()
        .unwrap();
    let dir = tmp.path().join("export");
    let files = export_files(&dir, "udds-30", &inst).unwrap();
    let back = read_instance(&files[2]).unwrap();
    assert_eq!(back, inst);
    let mps = write_mps(&inst.problem);
    for sec in [
        "ROWS",
        "COLUMNS",
        "RHS",
        "BOUNDS",
        "SOS",
        "QUADOBJ",
        "ENDATA",
        "'INTORG'",
        " S1 gear_",
        " S2 lam_",
    ] {
        assert!(mps.contains(sec), "MPS lacks {sec}");
    }
    let lp = write_lp(&inst.problem);
    for sec in ["Minimize", "Subject To", "Bounds", "General", "SOS", "End"] {
        assert!(lp.contains(sec), "LP lacks {sec}");
    }
    // Every row and variable appears once in the MPS ROWS / BOUNDS sections.
    let rows = mps
        .lines()
        .skip_while(|l| *l != "ROWS")
        .take_while(|l| *l != "COLUMNS")
        .count()
        - 2;
    assert_eq!(rows, inst.problem.rows.len());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_instance_file_names_the_place() {
    let tmp = tempfile::Builder::new()
        .prefix("ecoshift-badinst-")
        .tempdir()
        .unwrap();
    let dir = tmp.path().to_path_buf();
    let p = dir.join("bad.json");
    std::fs::write(&p, "{\n \"format_version\": 1,\n \"meta\": 3 }").unwrap();
    let e = read_instance(&p).unwrap_err().to_string();
    assert!(e.contains("bad.json:3:"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Closed loops (the default 10 s MPC, 1 s time limit) on several scenarios and
/// both vehicles; at every 5th cycle's state, an instance with a 1 s horizon (so
/// that both solvers prove optimality in seconds), solved to a 1e-6 gap.
#[test]
#[ignore]
fn export_crosscheck_set() {
    let out =
        std::env::var("ECOSHIFT_EXPORT_DIR").unwrap_or_else(|_| "/tmp/ecoshift-xcheck".into());
    let out = PathBuf::from(out);
    let mut s = MpcSettings::builder()
        .horizon_s(1.0)
        .build()
        .unwrap()
        .into_settings();
    s.bnb.rel_gap = 1e-6;
    let s = s.on_paper_loop().unwrap();
    let mut count = 0;
    for scen in [
        "paper-sumo/run-01",
        "paper-sumo/run-02",
        "cycles/udds",
        "cycles/hwfet",
    ] {
        for vname in ["three-speed", "single-speed"] {
            let veh = Vehicle::load(&repo().join(format!("vehicles/{vname}.toml"))).unwrap();
            let sc =
                load_scenario(&repo().join(format!("scenarios/{scen}/manifest.toml"))).unwrap();
            // States from the paper's 10 s MPC in closed loop; instances with 1 s.
            let mut m = Miqp::new(MpcSettings::default().on_paper_loop().unwrap());
            let r = closed_loop(&veh, &sc, &mut m, 60.0, 1.0);
            for (i, c) in r.cycles.iter().enumerate().filter(|(i, _)| i % 5 == 2) {
                let input = PlanInput {
                    ego: c.ego,
                    lead: &c.lead,
                    vehicle: &veh,
                    signals: &[],
                    time_limit_s: 60.0,
                    oracle: None,
                };
                let (mp, sol) = solve_once(&input, s.as_ref(), 60.0).unwrap();
                let inst = Instance::solved(
                    BTreeMap::from([
                        ("scenario".into(), scen.into()),
                        ("vehicle".into(), vname.into()),
                        ("cycle".into(), i.into()),
                        ("time_s".into(), c.ego.time_s.into()),
                        ("speed_m_s".into(), c.ego.speed_m_s.into()),
                        ("formulation".into(), s.formulation.label().into()),
                    ]),
                    mp.problem,
                    &sol.outcome,
                );
                let stem = format!("{}-{vname}-c{i:03}", scen.replace('/', "-"));
                export_files(&out, &stem, &inst).unwrap();
                eprintln!(
                    "{stem}: {:?} obj {:?} nodes {}",
                    sol.outcome.status, sol.outcome.objective, sol.outcome.nodes
                );
                count += 1;
            }
        }
    }
    assert!(count >= 20, "only {count} instances");
}

/// Re-solve an exported instance (`ECOSHIFT_INSTANCE=path.json`) and list the
/// rows and bounds our incumbent violates most (a diagnostic).
#[test]
#[ignore]
fn inspect_instance() {
    use ecoshift_strategies::bnb::{self, BnbSettings, ClarabelBackend, ClarabelOptions};
    let Ok(path) = std::env::var("ECOSHIFT_INSTANCE") else {
        return;
    };
    let inst = read_instance(Path::new(&path)).unwrap();
    let p = &inst.problem;
    let mut be = ClarabelBackend::new(p, ClarabelOptions::default()).unwrap();
    let s = BnbSettings {
        rel_gap: 1e-6,
        ..Default::default()
    };
    let out = bnb::solve(p, &mut be, &s, &[]);
    eprintln!(
        "{:?} obj {:?} nodes {}",
        out.status, out.objective, out.nodes
    );
    let Some(x) = out.x else { return };
    let mut v: Vec<(f64, String)> = vec![];
    for (j, var) in p.vars.iter().enumerate() {
        v.push((
            (var.lb - x[j]).max(x[j] - var.ub),
            format!("bound {} = {} in [{}, {}]", var.name, x[j], var.lb, var.ub),
        ));
    }
    for r in &p.rows {
        let a = r.activity(&x);
        v.push((
            (r.lo - a).max(a - r.hi),
            format!("row {} = {} in [{}, {}]", r.name, a, r.lo, r.hi),
        ));
    }
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (viol, what) in v.iter().take(8) {
        eprintln!("{viol:.3e}  {what}");
    }
}

/// Rewrite the MPS and LP files of every JSON instance in `ECOSHIFT_EXPORT_DIR`
/// (after a writer change; the JSON holds the exact problem).
#[test]
#[ignore]
fn rewrite_text_formats() {
    let Ok(dir) = std::env::var("ECOSHIFT_EXPORT_DIR") else {
        return;
    };
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "json") {
            let inst = read_instance(&p).unwrap();
            std::fs::write(p.with_extension("mps"), write_mps(&inst.problem)).unwrap();
            std::fs::write(p.with_extension("lp"), write_lp(&inst.problem)).unwrap();
        }
    }
}
