//! Bad scenario input gives a clear error naming the file and what is wrong, and
//! validation catches traces that parse but cannot be real traffic.

use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::scenario::validate::{validate, Check, Severity};
use ecoshift_models::scenario::{EgoStart, Phase, Scenario, Signal, Trajectory};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A temporary directory, removed when dropped; derefs to its path.
struct Dir(tempfile::TempDir);

impl std::ops::Deref for Dir {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

fn temp(tag: &str) -> Dir {
    Dir(tempfile::Builder::new()
        .prefix(&format!("ecoshift-scenario-{tag}-"))
        .tempdir()
        .unwrap())
}

/// A fresh directory holding a copy of a committed paper-sumo run.
fn copy_of_run(tag: &str) -> Dir {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/paper-sumo/run-01");
    let dir = temp(tag);
    for f in ["manifest.toml", "fcd.xml.gz", "tls.xml.gz"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    dir
}

fn edit_manifest(dir: &Path, from: &str, to: &str) {
    let p = dir.join("manifest.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains(from), "manifest has no `{from}`");
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
}

fn load_err(dir: &Path) -> String {
    load_scenario(&dir.join("manifest.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn the_unmodified_copy_loads() {
    let dir = copy_of_run("ok");
    load_scenario(&dir.join("manifest.toml")).unwrap();
}

#[test]
fn truncated_gzip_names_the_file() {
    let dir = copy_of_run("trunc-gz");
    let p = dir.join("fcd.xml.gz");
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    let e = load_err(&dir);
    assert!(e.contains("fcd.xml.gz") && e.contains("truncated"), "{e}");
}

#[test]
fn truncated_xml_names_the_file_and_line() {
    let dir = copy_of_run("trunc-xml");
    std::fs::write(
        dir.join("fcd.xml"),
        "<fcd-export>\n  <timestep time=\"0.00\">\n    <vehicle id=\"v9\" x=\"5",
    )
    .unwrap();
    edit_manifest(&dir, "fcd = \"fcd.xml.gz\"", "fcd = \"fcd.xml\"");
    let e = load_err(&dir);
    assert!(e.contains("fcd.xml:3") && e.contains("truncated"), "{e}");

    let dir = copy_of_run("trunc-tls");
    std::fs::write(
        dir.join("tls.xml"),
        "<tlsStates>\n  <tlsState time=\"0.00\" id=\"J1\"",
    )
    .unwrap();
    edit_manifest(&dir, "tls = \"tls.xml.gz\"", "tls = \"tls.xml\"");
    let e = load_err(&dir);
    assert!(e.contains("tls.xml:2") && e.contains("tlsStates"), "{e}");
}

#[test]
fn a_vehicle_missing_from_the_fcd_is_named() {
    for (field, from, to) in [
        ("lead", "lead = \"v9\"", "lead = \"v99\""),
        ("ego", "ego = \"v10\"", "ego = \"v77\""),
        ("connected", "connected = [\"", "connected = [\"ghost\", \""),
    ] {
        let dir = copy_of_run(field);
        edit_manifest(&dir, from, to);
        let e = load_err(&dir);
        assert!(
            e.contains("manifest.toml")
                && e.contains(&format!("`{field}`"))
                && e.contains("is not in"),
            "{field}: {e}"
        );
    }
}

#[test]
fn a_signal_beyond_the_road_is_named() {
    let dir = copy_of_run("beyond");
    edit_manifest(&dir, "position_m = 612.80", "position_m = 2500.00");
    let e = load_err(&dir);
    assert!(
        e.contains("signals.position_m") && e.contains("J1") && e.contains("beyond the road"),
        "{e}"
    );
    let dir = copy_of_run("negative");
    edit_manifest(&dir, "position_m = 612.80", "position_m = -3.0");
    assert!(load_err(&dir).contains("beyond the road"));
}

#[test]
fn a_signal_without_states_is_named() {
    let dir = copy_of_run("nostates");
    edit_manifest(&dir, "id = \"J2\"", "id = \"J9\"");
    let e = load_err(&dir);
    assert!(e.contains("J9") && e.contains("no states"), "{e}");
}

// ---- validation on hand-made traces ----

fn cruise(t0: f64, x0: f64, v: f64, n: usize) -> Trajectory {
    let t: Vec<f64> = (0..n).map(|i| t0 + 0.1 * i as f64).collect();
    let pos = t.iter().map(|t| x0 + v * (t - t0)).collect();
    Trajectory {
        t,
        pos,
        speed: vec![v; n],
    }
}

fn scenario(lead: Trajectory, signals: Vec<Signal>) -> Scenario {
    let mut vehicles = BTreeMap::new();
    vehicles.insert("lead".to_owned(), lead.clone());
    Scenario {
        id: "test/run".into(),
        suite: "test".into(),
        source: PathBuf::from("test/manifest.toml"),
        lead_id: "lead".into(),
        lead_length_m: 0.0,
        ego_start: EgoStart {
            time_s: lead.t[0],
            pos_m: lead.pos[0] - 20.0,
            speed_m_s: lead.speed[0],
        },
        end_time_s: *lead.t.last().unwrap(),
        lead,
        vehicles,
        connected: BTreeSet::new(),
        signals,
        v2x_range_m: 500.0,
        seed: None,
        provenance: BTreeMap::new(),
        perturbations: Default::default(),
    }
}

fn checks(sc: &Scenario) -> Vec<Check> {
    validate(sc).into_iter().map(|f| f.check).collect()
}

#[test]
fn a_clean_cruise_without_signals_passes() {
    assert!(validate(&scenario(cruise(0.0, 0.0, 15.0, 200), vec![])).is_empty());
}

#[test]
fn a_position_jump_is_caught() {
    let mut tr = cruise(0.0, 0.0, 15.0, 200);
    for p in &mut tr.pos[100..] {
        *p += 3.0; // a 3 m teleport
    }
    let f = validate(&scenario(tr, vec![]));
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(f[0].check, Check::PositionIntegratesSpeed);
    assert!((f[0].time_s.unwrap() - 10.0).abs() < 1e-9, "{}", f[0]);
}

#[test]
fn time_going_back_and_negative_speed_are_caught() {
    let mut tr = cruise(0.0, 0.0, 15.0, 50);
    tr.t[20] = tr.t[18];
    tr.speed[30] = -0.5;
    let c = checks(&scenario(tr, vec![]));
    assert!(
        c.contains(&Check::MonotoneTime) && c.contains(&Check::SpeedNonNegative),
        "{c:?}"
    );
}

#[test]
fn crossing_on_red_and_never_stopping_are_caught() {
    // Red from 0 to 30 s, green after; the lead cruises through at 15 m/s, over
    // the line at 100 m after ~6.7 s.
    let red = Signal {
        id: "S".into(),
        pos_m: 100.0,
        changes: vec![(0.0, Phase::Red), (30.0, Phase::Green)],
    };
    let c = checks(&scenario(cruise(0.0, 0.0, 15.0, 200), vec![red.clone()]));
    assert!(
        c.contains(&Check::NoRedCrossing) && c.contains(&Check::LeadStopsAtRed),
        "{c:?}"
    );
    // The same on yellow is allowed (but the lead still never stops at red).
    let yellow = Signal {
        changes: vec![(0.0, Phase::Yellow), (30.0, Phase::Green)],
        ..red
    };
    let c = checks(&scenario(cruise(0.0, 0.0, 15.0, 200), vec![yellow]));
    assert_eq!(c, vec![Check::LeadStopsAtRed]);
}

#[test]
fn an_ego_ahead_of_its_lead_is_caught() {
    let mut sc = scenario(cruise(0.0, 0.0, 15.0, 50), vec![]);
    sc.ego_start.pos_m = 5.0;
    assert_eq!(checks(&sc), vec![Check::EgoBehindLead]);
}

#[test]
fn a_signal_off_the_recorded_road_is_caught_without_road_length() {
    let s = Signal {
        id: "far".into(),
        pos_m: 5000.0,
        changes: vec![(0.0, Phase::Green)],
    };
    let c = checks(&scenario(cruise(0.0, 0.0, 15.0, 200), vec![s]));
    assert!(c.contains(&Check::SignalOnRoad), "{c:?}");
}

// ---- errors (unusable) vs warnings (unusual but valid) ----

#[test]
fn a_green_wave_is_a_warning_not_an_error_and_reads_as_a_sentence() {
    // Three signals that stay green: the lead never stops, which is legitimate.
    let green = |id: &str, pos_m| Signal {
        id: id.into(),
        pos_m,
        changes: vec![(0.0, Phase::Green)],
    };
    let sc = scenario(
        cruise(0.0, 0.0, 15.0, 200),
        vec![green("A", 50.0), green("B", 150.0), green("C", 250.0)],
    );
    let f = validate(&sc);
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(f[0].check, Check::LeadStopsAtRed);
    assert_eq!(f[0].severity(), Severity::Warning);
    assert!(!f[0].is_error());
    let s = f[0].sentence(&sc.source);
    assert!(
        s.starts_with("test/manifest.toml: warning: vehicle `lead`: the lead never stops"),
        "{s}"
    );
    assert!(s.contains("3 signals"), "{s}");
}

#[test]
fn unusable_traces_are_errors_whose_sentences_name_file_vehicle_and_time() {
    let mut tr = cruise(0.0, 0.0, 15.0, 50);
    tr.speed[30] = -0.5;
    let sc = scenario(tr, vec![]);
    let f = validate(&sc);
    let neg = f
        .iter()
        .find(|f| f.check == Check::SpeedNonNegative)
        .expect("negative speed found");
    assert!(neg.is_error());
    let s = neg.sentence(&sc.source);
    assert!(
        s.starts_with("test/manifest.toml: error: vehicle `lead` at t = 3.00 s: speed -0.5 m/s"),
        "{s}"
    );
    let mut sc = scenario(cruise(0.0, 0.0, 15.0, 50), vec![]);
    sc.ego_start.pos_m = 5.0;
    assert!(validate(&sc).iter().all(|f| f.is_error()));
}

/// Regressions from the fuzz: TOML's `inf` / `-inf` in manifest numbers loaded
/// silently and put the lead or the ego at infinity.
#[test]
fn infinite_manifest_numbers_are_named() {
    for (from, to, field) in [
        ("x_origin_m = 0.0", "x_origin_m = inf", "x_origin_m"),
        ("v2x_range_m = 500.0", "v2x_range_m = -inf", "v2x_range_m"),
        (
            "lead_length_m = 5.0",
            "lead_length_m = nan",
            "lead_length_m",
        ),
    ] {
        let dir = copy_of_run(field);
        edit_manifest(&dir, from, to);
        let e = load_err(&dir);
        assert!(e.contains("manifest.toml") && e.contains(field), "{e}");
    }
    let m = repo_manifest("scenarios/cycles/udds/manifest.toml");
    let dir = temp("gap-inf");
    let gap_line = m
        .lines()
        .find(|l| l.starts_with("ego_start_gap_m"))
        .unwrap();
    std::fs::write(
        dir.join("manifest.toml"),
        m.replace(gap_line, "ego_start_gap_m = inf"),
    )
    .unwrap();
    let e = load_scenario(&dir.join("manifest.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("ego_start_gap_m"), "{e}");
}

fn repo_manifest(rel: &str) -> String {
    std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(rel),
    )
    .unwrap()
}
