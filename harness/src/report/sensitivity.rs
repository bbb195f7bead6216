//! The gearbox-efficiency sensitivity section (issue 15): for every (suite, motor
//! map, strategy) the three-speed's energy relative to the single-speed's against
//! the three-speed's gearbox efficiency, the break-even efficiency, and the figure.
//!
//! Rows are read from sweep variants: the motor map is the `motor=<label>` part of
//! the variant name (`as-file` without one), the efficiency is the row's
//! `transmission.efficiency` override. The reference of a multi-speed strategy is
//! the same strategy on the single-speed with the same map, except `miqp` and
//! `relaxed-nmpc`, which are compared with the single-speed `nmpc` (the paper's
//! comparison; `relaxed-nmpc` on one ratio is `nmpc`). A variant's other swept
//! settings (e.g. `mass=1848`) make their own curve; a point labelled
//! [`AS_FILE`] is the vehicle file's own value and is left out of curve names.
//! Only scenarios both ran are compared.

use super::breakeven::break_even;
use super::figures::sensitivity_fig::Line;
use super::tables::wh_per_km;
use super::ReportData;
use super::SINGLE_SPEED;
use crate::results::label;
use crate::results::RunRow;
use anyhow::Result;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::Path;

/// The sweep label `name=` of a variant name, e.g. `motor` of `three-speed@motor=pm100,eta=0.86`.
pub fn variant_label(vehicle: &str, name: &str) -> Option<String> {
    let (_, rest) = vehicle.split_once('@')?;
    rest.split(',')
        .find_map(|kv| kv.strip_prefix(&format!("{name}=")).map(str::to_owned))
}

pub fn map_of(r: &RunRow) -> String {
    variant_label(&r.vehicle, "motor").unwrap_or_else(|| "as-file".into())
}

pub use crate::sweep::AS_FILE;

/// A variant name without its `name=as-file` parts (they keep the file's value):
/// `three-speed@motor=id3,eta=0.83,mass=as-file` reads `three-speed@motor=id3,eta=0.83`.
pub fn without_as_file(variant: &str) -> String {
    let Some((base, rest)) = variant.split_once('@') else {
        return variant.to_owned();
    };
    let kept: Vec<&str> = rest
        .split(',')
        .filter(|kv| kv.split_once('=').is_none_or(|(_, v)| v != AS_FILE))
        .collect();
    if kept.is_empty() {
        base.to_owned()
    } else {
        format!("{base}@{}", kept.join(","))
    }
}

/// The variant's other swept settings (not the motor map nor the efficiency),
/// e.g. `mass=1848` for the mass-neutral three-speed; empty for a plain one.
pub fn extras_of(r: &RunRow) -> String {
    let Some((_, rest)) = r.vehicle.split_once('@') else {
        return String::new();
    };
    rest.split(',')
        .filter(|kv| {
            let (k, v) = kv.split_once('=').unwrap_or((kv, ""));
            k != "motor" && k != "eta" && v != AS_FILE
        })
        .collect::<Vec<_>>()
        .join(",")
}

/// The curve a three-speed row belongs to: its motor map plus its other settings.
fn setting_of(r: &RunRow) -> String {
    match extras_of(r) {
        e if e.is_empty() => map_of(r),
        e => format!("{} {e}", map_of(r)),
    }
}

/// The row's swept gearbox efficiency, if any.
pub fn eta_of(r: &RunRow) -> Option<f64> {
    let v: serde_json::Value = serde_json::from_str(&r.overrides).ok()?;
    v.get("transmission.efficiency")?.as_f64()
}

fn is_single(r: &RunRow) -> bool {
    r.vehicle_base == SINGLE_SPEED
}

/// What a three-speed strategy is compared with on the single-speed: itself,
/// except the MPCs that need a gearbox to differ from `nmpc` (`miqp` is the
/// paper's comparison with the single-speed `nmpc`; `relaxed-nmpc` on one ratio
/// is `nmpc`).
fn reference_strategy(strategy: &str) -> &str {
    match strategy {
        "miqp" | "relaxed-nmpc" => "nmpc",
        s => s,
    }
}

/// One line of the figure: (suite, map, strategy) -> [(eta, % vs reference, runs)].
pub type Curves = BTreeMap<(String, String, String), Vec<(f64, f64, usize)>>;

pub fn curves(data: &ReportData) -> Curves {
    let ok: Vec<&RunRow> = data.rows.iter().filter(|r| r.ok).collect();
    let mut groups: BTreeMap<(String, String, String, u64), Vec<&RunRow>> = BTreeMap::new();
    for r in ok.iter().filter(|r| !is_single(r)) {
        if let Some(eta) = eta_of(r) {
            let key = (r.suite.clone(), setting_of(r), label(r), eta.to_bits());
            groups.entry(key).or_default().push(r);
        }
    }
    let mut out = Curves::new();
    for ((suite, map, strat, eta), rows) in groups {
        let reference = reference_strategy(&strat);
        // The single-speed reference has the same motor map (it has no gearbox
        // to make lighter and no shifts).
        let motor = map_of(rows[0]);
        let refs: BTreeMap<&str, &RunRow> = ok
            .iter()
            .filter(|r| is_single(r) && label(r) == reference && map_of(r) == motor)
            .map(|r| (r.scenario.as_str(), *r))
            .collect();
        let both: Vec<&RunRow> = rows
            .iter()
            .copied()
            .filter(|r| refs.contains_key(r.scenario.as_str()))
            .collect();
        if both.is_empty() {
            continue;
        }
        let one: Vec<&RunRow> = both.iter().map(|r| refs[r.scenario.as_str()]).collect();
        let pct = (wh_per_km(&both) / wh_per_km(&one) - 1.0) * 100.0;
        out.entry((suite, map, strat))
            .or_default()
            .push((f64::from_bits(eta), pct, both.len()));
    }
    for v in out.values_mut() {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// The markdown section with tables and one figure per suite; None without a
/// swept efficiency curve of two points or more.
pub fn section(data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let c = curves(data);
    // A curve needs two efficiencies: one swept point beside the vehicle file's
    // own (the paper experiment's `eta=0.93` beside the plain three-speed, whose
    // rows carry no override) is an ablation, not a sensitivity.
    if !c.values().any(|pts| pts.len() >= 2) {
        return Ok(None);
    }
    let mut md =
        String::from("## Gearbox-efficiency sensitivity (when does a three-speed pay?)\n\n");
    md.push_str("Three-speed battery energy relative to the single-speed with the same motor map, distance-weighted over the runs both made, against the three-speed's gearbox efficiency (the single-speed keeps the paper's 0.93). Each strategy is compared with itself on the single-speed (`dp` with `dp`: the bound against the bound), except `miqp` and `relaxed-nmpc`, compared with the single-speed `nmpc` (the paper's comparison; on one ratio relaxed-nmpc is nmpc). A setting after the map (`mass=1848`, `shift=0.5s`) is a three-speed variant that changes that one thing; its reference is the same single-speed. Negative = the three-speed uses less energy. Break-even: linear interpolation between the two bracketing sweep points.\n\n");
    md.push_str("| suite | motor map | strategy (vs reference) | runs per point | break-even efficiency | bracketing points |\n|---|---|---|---:|---:|---|\n");
    for ((suite, map, strat), pts) in &c {
        let xy: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
        let (be, br) = break_even(&xy).map_or(("-".into(), "-".into()), |b| b.cells());
        let runs: BTreeSet<usize> = pts.iter().map(|p| p.2).collect();
        let runs: Vec<String> = runs.iter().map(|n| n.to_string()).collect();
        writeln!(
            md,
            "| {suite} | {map} | {strat} (vs {}) | {} | {be} | {br} |",
            reference_strategy(strat),
            runs.join("/")
        )?;
    }
    let etas: BTreeSet<u64> = c.values().flatten().map(|p| p.0.to_bits()).collect();
    let etas: Vec<f64> = etas.into_iter().map(f64::from_bits).collect();
    md.push_str(
        "\nThe points, three-speed vs single-speed [%]:\n\n| suite | motor map | strategy |",
    );
    for e in &etas {
        write!(md, " {e:.2} |")?;
    }
    md.push_str("\n|---|---|---|");
    md.push_str(&"---:|".repeat(etas.len()));
    md.push('\n');
    for ((suite, map, strat), pts) in &c {
        write!(md, "| {suite} | {map} | {strat} |")?;
        for e in &etas {
            match pts.iter().find(|p| p.0 == *e) {
                Some(p) => write!(md, " {:+.2} |", p.1)?,
                None => md.push_str(" - |"),
            }
        }
        md.push('\n');
    }
    md.push('\n');
    let suites: BTreeSet<&String> = c.keys().map(|k| &k.0).collect();
    for suite in suites {
        let lines: Vec<Line<'_>> = c.iter().filter(|(k, _)| &k.0 == suite).collect();
        md.push_str(&super::figures::sensitivity_fig::draw(suite, &lines, dir)?);
    }
    Ok(Some(md))
}

#[cfg(test)]
mod tests {
    use super::super::test_rows::{data, row};
    use super::*;

    /// A run on a sweep variant, with its efficiency override as the runner writes it.
    fn variant(strategy: &str, scenario: &str, name: &str, eta: Option<f64>, wh: f64) -> RunRow {
        let mut r = row(strategy, scenario, name, 1.0, wh);
        r.vehicle_base = name.split('@').next().unwrap().into();
        if let Some(e) = eta {
            r.overrides = format!("{{\"transmission.efficiency\":{e}}}");
        }
        r
    }

    #[test]
    fn as_file_points_are_left_out_of_names() {
        assert_eq!(
            without_as_file("three-speed@motor=id3,eta=0.83,mass=as-file,shift=as-file"),
            "three-speed@motor=id3,eta=0.83"
        );
        assert_eq!(without_as_file("three-speed@mass=as-file"), "three-speed");
        assert_eq!(without_as_file("single-speed"), "single-speed");
        assert_eq!(
            without_as_file("three-speed@mass=1848,shift=as-file"),
            "three-speed@mass=1848"
        );
    }

    #[test]
    fn mass_and_shift_variants_are_their_own_curves_against_the_same_motor() {
        assert_eq!(
            extras_of(&variant(
                "dp",
                "s/a",
                "three-speed@motor=id3,eta=0.83,mass=as-file,shift=as-file",
                None,
                1.0
            )),
            ""
        );
        assert_eq!(
            extras_of(&variant(
                "dp",
                "s/a",
                "three-speed@motor=id3,eta=0.83,mass=1848,shift=as-file",
                None,
                1.0
            )),
            "mass=1848"
        );
        let rows = vec![
            variant("dp", "s/a", "single-speed@motor=id3", None, 100.0),
            variant(
                "dp",
                "s/a",
                "three-speed@motor=id3,eta=0.83,mass=as-file,shift=as-file",
                Some(0.83),
                110.0,
            ),
            variant(
                "dp",
                "s/a",
                "three-speed@motor=id3,eta=0.83,mass=1848,shift=as-file",
                Some(0.83),
                105.0,
            ),
            variant(
                "dp",
                "s/a",
                "three-speed@motor=id3,eta=0.83,mass=as-file,shift=0.5s",
                Some(0.83),
                112.0,
            ),
            // relaxed-nmpc is compared with the single-speed nmpc.
            variant("nmpc", "s/a", "single-speed@motor=id3", None, 120.0),
            variant(
                "relaxed-nmpc",
                "s/a",
                "three-speed@motor=id3,eta=0.83,mass=as-file,shift=as-file",
                Some(0.83),
                126.0,
            ),
        ];
        let c = curves(&data(rows));
        let at = |setting: &str, strat: &str| {
            c[&("s".to_owned(), setting.to_owned(), strat.to_owned())][0].1
        };
        assert!((at("id3", "dp") - 10.0).abs() < 1e-9);
        assert!((at("id3 mass=1848", "dp") - 5.0).abs() < 1e-9);
        assert!((at("id3 shift=0.5s", "dp") - 12.0).abs() < 1e-9);
        assert!((at("id3", "relaxed-nmpc") - 5.0).abs() < 1e-9);
        assert_eq!(c.len(), 4, "{:?}", c.keys().collect::<Vec<_>>());
    }

    #[test]
    fn one_swept_point_beside_the_plain_vehicle_is_no_sensitivity_section() {
        let one_point = vec![
            variant("dp", "s/a", "single-speed", None, 100.0),
            variant("dp", "s/a", "three-speed", None, 126.0),
            variant("dp", "s/a", "three-speed@eta=0.93", Some(0.93), 99.0),
        ];
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            curves(&data(one_point.clone()))
                .values()
                .map(Vec::len)
                .sum::<usize>(),
            1
        );
        assert!(section(&data(one_point.clone()), dir.path())
            .unwrap()
            .is_none());
        let mut two = one_point;
        two.push(variant(
            "dp",
            "s/a",
            "three-speed@eta=0.83",
            Some(0.83),
            126.0,
        ));
        assert!(section(&data(two), dir.path()).unwrap().is_some());
    }
}
