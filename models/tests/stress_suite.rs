//! The committed `stress` suite: every case loads and validates, the generator
//! reproduces it byte for byte, and its measurement perturbations are
//! deterministic, degrade only what the ego measures, and never read the future.

use ecoshift_models::scenario::manifest::{discover, load_scenario};
use ecoshift_models::scenario::observe::{observe, preceding};
use ecoshift_models::scenario::validate::{validate, Check};
use ecoshift_models::scenario::Scenario;
use std::path::PathBuf;

const CASES: [&str; 6] = [
    "cut-in",
    "emergency-brake",
    "late-red",
    "sensor-noise",
    "stop-and-go",
    "v2x-dropout",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

fn case(name: &str) -> Scenario {
    let p = root().join("stress").join(name).join("manifest.toml");
    load_scenario(&p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_case_is_committed_short_and_valid() {
    let ids: Vec<String> = discover(&root())
        .unwrap()
        .into_iter()
        .map(|(id, _)| id)
        .filter(|id| id.starts_with("stress/"))
        .collect();
    let want: Vec<String> = CASES.iter().map(|c| format!("stress/{c}")).collect();
    assert_eq!(ids, want);
    for c in CASES {
        let sc = case(c);
        let findings = validate(&sc);
        let errors: Vec<_> = findings.iter().filter(|f| f.is_error()).collect();
        assert!(errors.is_empty(), "{c}: {errors:?}");
        // The one expected warning: the late red stops the ego, not the lead.
        let warnings: Vec<Check> = findings.iter().map(|f| f.check).collect();
        let expected = if c == "late-red" {
            vec![Check::LeadStopsAtRed]
        } else {
            vec![]
        };
        assert_eq!(warnings, expected, "{c}: {findings:?}");
        assert!(
            (40.0..=90.0).contains(&sc.duration_s()),
            "{c}: {}",
            sc.duration_s()
        );
    }
}

#[test]
fn the_generator_reproduces_the_committed_files() {
    let tmp = tempfile::Builder::new()
        .prefix("ecoshift-stress-gen-")
        .tempdir()
        .unwrap();
    let out = tmp.path().join("stress");
    let gen = root().join("generate/stress.py");
    let status = std::process::Command::new("python3")
        .arg(&gen)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("python3 is needed to regenerate the stress suite");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    for c in CASES {
        let dir = root().join("stress").join(c);
        for f in std::fs::read_dir(&dir).unwrap().flatten() {
            let new = std::fs::read(out.join(c).join(f.file_name())).unwrap();
            assert!(
                new == std::fs::read(f.path()).unwrap(),
                "{c}/{:?} differs",
                f.file_name()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_cut_in_makes_the_measured_spacing_jump() {
    let sc = case("cut-in");
    let t = 6.3; // manifest: lead_changes time_s
    let ego = sc.ego_start.pos_m + 20.0 * t; // an ego that held 20 m/s
    let before = preceding(&sc, t - 0.1, ego - 2.0).unwrap().pos_m - (ego - 2.0);
    let after = preceding(&sc, t, ego).unwrap().pos_m - ego;
    assert!((before - 35.0).abs() < 0.5, "before the cut-in: {before}");
    assert!((after - 8.0).abs() < 0.05, "after the cut-in: {after}");
}

#[test]
fn lead_noise_is_seeded_and_the_outage_hides_the_lead() {
    let sc = case("sensor-noise");
    let w = sc.perturbations.sensor_outages[0];
    let mut moved = 0;
    for k in 0..600 {
        let t = k as f64 * 0.1;
        let (lp, _) = sc.lead.at(t);
        let a = observe(&sc, t, lp - 30.0, 15.0);
        assert_eq!(a, observe(&sc, t, lp - 30.0, 15.0), "t = {t}");
        match a.preceding {
            None => assert!(w.contains(t), "lost at {t} outside the outage"),
            Some(m) => {
                assert!(!w.contains(t), "seen at {t} inside the outage");
                moved += usize::from((m.pos_m - lp).abs() > 1e-6);
                assert!(
                    (m.pos_m - lp).abs() < 5.0 * 0.5,
                    "t = {t}: {} vs {lp}",
                    m.pos_m
                );
            }
        }
    }
    assert!(moved > 550, "noise on only {moved} samples");
}

#[test]
fn the_dropout_removes_connected_vehicles_only_inside_its_window() {
    let sc = case("v2x-dropout");
    let w = sc.perturbations.v2x_dropouts[0];
    assert!((5.0..=10.0).contains(&w.duration_s));
    for k in 0..600 {
        let t = k as f64 * 0.1;
        let (lp, _) = sc.lead.at(t);
        let o = observe(&sc, t, lp - 35.0, 20.0);
        assert_eq!(o.connected.is_empty(), w.contains(t), "t = {t}");
        assert!(
            o.preceding.is_some(),
            "the lead's sensor is unaffected at {t}"
        );
    }
}

#[test]
fn perturbed_observations_never_read_the_future() {
    for c in CASES {
        let sc = case(c);
        for t0 in [3.0, 12.5, 21.0, 30.0] {
            // Rewrite everything after t0: the observation up to t0 must not change.
            let mut fut = sc.clone();
            for tr in std::iter::once(&mut fut.lead).chain(fut.vehicles.values_mut()) {
                for i in 0..tr.t.len() {
                    if tr.t[i] > t0 + 1e-9 {
                        tr.pos[i] += 100.0;
                        tr.speed[i] = 0.0;
                    }
                }
            }
            for s in &mut fut.signals {
                s.changes.retain(|ch| ch.0 <= t0);
            }
            for k in 0..=(t0 * 10.0) as usize {
                let t = k as f64 * 0.1;
                let (lp, _) = sc.lead.at(t);
                let (a, b) = (
                    observe(&sc, t, lp - 20.0, 10.0),
                    observe(&fut, t, lp - 20.0, 10.0),
                );
                // SPaT's time to change is announced by the signal controller (not
                // traffic): compare everything else.
                assert_eq!(
                    (a.preceding, &a.connected),
                    (b.preceding, &b.connected),
                    "{c} t {t}"
                );
            }
        }
    }
}
