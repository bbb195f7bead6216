//! Bad input gets an error naming the file, the line or field, and what was expected.

use ecoshift_models::scenario::cycle::load_cycle;
use ecoshift_models::scenario::manifest::load_scenario;
use ecoshift_models::Vehicle;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A scratch directory with the repository's data, so vehicle files can point at it.
/// Removed when dropped; derefs to its path.
fn scratch(name: &str) -> Dir {
    Dir(tempfile::Builder::new()
        .prefix(&format!("ecoshift-bad-input-{name}-"))
        .tempdir()
        .unwrap())
}

struct Dir(tempfile::TempDir);

impl std::ops::Deref for Dir {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

fn vehicle_text() -> String {
    let t = std::fs::read_to_string(repo().join("vehicles/three-speed.toml")).unwrap();
    t.replace("../data/", &format!("{}/data/", repo().display()))
}

fn load_vehicle_text(name: &str, text: &str) -> String {
    let d = scratch(name);
    let p = d.join("v.toml");
    std::fs::write(&p, text).unwrap();
    Vehicle::load(&p).unwrap_err().to_string()
}

#[test]
fn vehicle_with_missing_field() {
    let t = vehicle_text().replace("mass_kg = 1948.0", "");
    let e = load_vehicle_text("missing", &t);
    assert!(e.contains("v.toml") && e.contains("mass_kg"), "{e}");
}

#[test]
fn vehicle_with_negative_field() {
    let t = vehicle_text().replace("mass_kg = 1948.0", "mass_kg = -5.0");
    let e = load_vehicle_text("negative", &t);
    assert!(e.contains("body.mass_kg") && e.contains("positive"), "{e}");
    let t = vehicle_text().replace("efficiency = 0.83", "efficiency = 1.3");
    assert!(load_vehicle_text("eta", &t).contains("transmission.efficiency"));
    let t = vehicle_text().replace(
        "upshift_speeds_m_s = [12.0, 18.0]",
        "upshift_speeds_m_s = [12.0]",
    );
    assert!(load_vehicle_text("shift", &t).contains("expected 2 entries"));
}

fn with_map(name: &str, edit: impl Fn(String) -> String) -> String {
    let d = scratch(name);
    let map = std::fs::read_to_string(repo().join("data/motors/id3_motor_map.csv")).unwrap();
    std::fs::write(d.join("map.csv"), edit(map)).unwrap();
    let t = vehicle_text().replace(
        &format!("{}/data/motors/id3_motor_map.csv", repo().display()),
        &d.join("map.csv").display().to_string(),
    );
    load_vehicle_text(name, &t)
}

#[test]
fn motor_map_with_a_hole() {
    let e = with_map("hole", |m| {
        let mut lines: Vec<String> = m.lines().map(str::to_owned).collect();
        let mut f: Vec<&str> = lines[5].split(',').collect();
        f[2] = "";
        lines[5] = f.join(",");
        lines.join("\n")
    });
    assert!(
        e.contains("map.csv:6") && e.contains("efficiency") && e.contains("finite number"),
        "{e}"
    );
}

#[test]
fn motor_map_with_non_monotone_torque_axis() {
    // Two points of one speed level at the same torque: no strictly increasing axis.
    let e = with_map("monotone", |m| {
        let mut lines: Vec<String> = m.lines().map(str::to_owned).collect();
        let t2 = lines[2].split(',').nth(1).unwrap().to_owned();
        let mut f: Vec<String> = lines[3].split(',').map(str::to_owned).collect();
        f[1] = t2;
        lines[3] = f.join(",");
        lines.join("\n")
    });
    assert!(
        e.contains("map.csv") && e.contains("strictly increasing"),
        "{e}"
    );
}

#[test]
fn cycle_csv_with_bad_header() {
    let d = scratch("cycle");
    let p = d.join("c.csv");
    std::fs::write(&p, "t,v\n0,0\n1,1\n").unwrap();
    let e = load_cycle(&p).unwrap_err().to_string();
    assert!(
        e.contains("c.csv:1") && e.contains("time_s,speed_m_s"),
        "{e}"
    );
    std::fs::write(&p, "time_s,speed_m_s\n0,0\n1,-1\n").unwrap();
    let e = load_cycle(&p).unwrap_err().to_string();
    assert!(e.contains("c.csv:3") && e.contains("speed"), "{e}");
    std::fs::write(&p, "time_s,speed_m_s\n0,0\n0,1\n").unwrap();
    assert!(load_cycle(&p)
        .unwrap_err()
        .to_string()
        .contains("time must increase"));
}

fn sumo_dir(name: &str, fcd: &str, lead: &str) -> String {
    let d = scratch(name);
    std::fs::write(d.join("fcd.xml"), fcd).unwrap();
    std::fs::write(
        d.join("manifest.toml"),
        format!(
            "suite = \"t\"\nname = \"r\"\nkind = \"sumo\"\nfcd = \"fcd.xml\"\nlead = \"{lead}\"\n"
        ),
    )
    .unwrap();
    load_scenario(&d.join("manifest.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn fcd_problems_are_named() {
    let ok = "<fcd-export>\n<timestep time=\"0\">\n<vehicle id=\"a\" x=\"1\" speed=\"1\"/>\n</timestep>\n</fcd-export>";
    let e = sumo_dir("nolead", ok, "b");
    assert!(
        e.contains("manifest.toml") && e.contains("`b` is not in"),
        "{e}"
    );
    let e = sumo_dir("trunc", &ok[..60], "a");
    assert!(e.contains("fcd.xml:") && e.contains("truncated"), "{e}");
    let unsorted = "<fcd-export>\n<timestep time=\"1\"/>\n<timestep time=\"0\"/>\n</fcd-export>";
    let e = sumo_dir("unsorted", unsorted, "a");
    assert!(
        e.contains("fcd.xml:3") && e.contains("increasing time"),
        "{e}"
    );
    let nan = ok.replace("speed=\"1\"", "speed=\"nan\"");
    assert!(sumo_dir("nan", &nan, "a").contains("fcd.xml:3"));
    let neg = ok.replace("speed=\"1\"", "speed=\"-1\"");
    assert!(sumo_dir("neg", &neg, "a").contains("speed >= 0"));
}

#[test]
fn missing_file_is_named() {
    let e = Vehicle::load(Path::new("/nonexistent/v.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/v.toml") && e.contains("cannot read"),
        "{e}"
    );
}

/// Regressions from the fuzz (`ecoshift fuzz`): numbers that are positive and
/// finite but absurd loaded silently and made the plant compute infinities.
#[test]
fn absurd_magnitudes_are_named_not_loaded() {
    let t = vehicle_text().replace("cells_series = 108.0", "cells_series = 1e308");
    let e = load_vehicle_text("huge-cells", &t);
    assert!(
        e.contains("battery.cells_series") && e.contains("1e308"),
        "{e}"
    );
    let t = vehicle_text().replace(
        "ratios = [32.3, 23.6, 17.1]",
        "ratios = [32.3, 23.6, 1e-320]",
    );
    let e = load_vehicle_text("tiny-ratio", &t);
    assert!(e.contains("transmission.ratios[2]"), "{e}");
    let e = with_map("huge-loss", |m| {
        let mut lines: Vec<String> = m.lines().map(str::to_owned).collect();
        let mut cells: Vec<String> = lines[10].split(',').map(str::to_owned).collect();
        cells[3] = "1e308".into();
        lines[10] = cells.join(",");
        lines.join("\n")
    });
    assert!(e.contains("map.csv:11") && e.contains("loss"), "{e}");
}

/// `data/<rel>` copied with one cell of data row `row` (0-based, after the header)
/// replaced by `value`, and the three-speed vehicle loaded with that copy.
fn with_cell(name: &str, rel: &str, row: usize, col: usize, value: &str) -> String {
    let d = scratch(name);
    let text = std::fs::read_to_string(repo().join("data").join(rel)).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut cells: Vec<String> = lines[row + 1].split(',').map(str::to_owned).collect();
    cells[col] = value.into();
    lines[row + 1] = cells.join(",");
    let copy = d.join("copy.csv");
    std::fs::write(&copy, lines.join("\n")).unwrap();
    let t = vehicle_text().replace(
        &format!("{}/data/{rel}", repo().display()),
        &copy.display().to_string(),
    );
    load_vehicle_text(name, &t)
}

/// Regressions from the fuzz: absurd envelope torques, anchor-grid losses and
/// cell voltages loaded silently (a NaN power fit, a negative pack voltage).
#[test]
fn absurd_data_values_are_named_with_their_line() {
    let e = with_cell("env-huge", "motors/id3_motor_envelope.csv", 1, 1, "1e308");
    assert!(
        e.contains("copy.csv:3") && e.contains("torque_max_nm"),
        "{e}"
    );
    let e = with_cell(
        "grid-huge",
        "motors/id3_motor_lossmap_toolbox.csv",
        4,
        2,
        "1e308",
    );
    assert!(e.contains("copy.csv:6") && e.contains("loss_el_w"), "{e}");
    let e = with_cell(
        "ocv-neg",
        "battery/id3_battery_cell_ocv.csv",
        154,
        1,
        "-12.5",
    );
    assert!(
        e.contains("copy.csv:156") && e.contains("ocv_cell_v"),
        "{e}"
    );
}

/// The line of an unknown field is the line it is on (it was one too high).
#[test]
fn vehicle_with_unknown_field_names_its_line() {
    let t = vehicle_text().replace("mass_kg = 1948.0", "mass_kg = 1948.0\nmass_lb = 4295.0");
    let line = 1 + t.lines().position(|l| l.starts_with("mass_lb")).unwrap();
    let e = load_vehicle_text("unknown-field", &t);
    assert!(
        e.contains(&format!("v.toml:{line}:")) && e.contains("mass_lb"),
        "expected line {line}: {e}"
    );
}
