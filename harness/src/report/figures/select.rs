//! Which runs a figure draws and how it names them. Vehicle roles (single- vs
//! multi-speed) and short labels come from the gear counts in
//! `figure_inputs.json`, never from vehicle names.

use super::super::sensitivity::without_as_file;
use super::super::ReportData;
use crate::figure_inputs::{FigureInputs, VehicleFigure};
use crate::registry::StrategyKind;
use crate::results::label;
use crate::results::{Paths, RunRow};
use crate::table::f64_col;
use std::collections::BTreeMap;

/// The recorded figure inputs, or why a figure needing them cannot be drawn.
pub fn inputs(data: &ReportData) -> anyhow::Result<&FigureInputs> {
    data.figure_inputs.as_ref().ok_or_else(|| {
        anyhow::anyhow!(
            "results/{0}/{1} is missing (results benched before the report recorded its inputs); `bench {0}` writes it without rerunning any run",
            data.experiment,
            crate::results::file::FIGURE_INPUTS
        )
    })
}

pub fn vehicle<'a>(data: &'a ReportData, name: &str) -> anyhow::Result<&'a VehicleFigure> {
    let fi = inputs(data)?;
    fi.vehicles.get(name).ok_or_else(|| {
        let why = fi.unavailable.get(name).map_or(String::new(), |e| {
            format!(" (it did not load at bench time: {e})")
        });
        anyhow::anyhow!(
            "{} records no vehicle `{name}`{why}",
            crate::results::file::FIGURE_INPUTS
        )
    })
}

pub fn gears(data: &ReportData, name: &str) -> Option<usize> {
    data.figure_inputs
        .as_ref()?
        .vehicles
        .get(name)
        .map(|v| v.gears)
}

/// `3sp` for the only benched vehicle with three gears, else the vehicle's name.
pub fn vehicle_label(data: &ReportData, name: &str) -> String {
    let Some(g) = gears(data, name) else {
        return without_as_file(name);
    };
    let same: std::collections::BTreeSet<&str> = data
        .rows
        .iter()
        .map(|r| r.vehicle.as_str())
        .filter(|v| gears(data, v) == Some(g))
        .collect();
    if same.len() == 1 {
        format!("{g}sp")
    } else {
        without_as_file(name)
    }
}

pub fn run_label(data: &ReportData, r: &RunRow) -> String {
    format!("{}/{}", label(r), vehicle_label(data, &r.vehicle))
}

/// A run of a strategy that optimizes on predictions: not the rule-based
/// follower, not an oracle bound (`dp` is one whatever its row's flag says).
pub fn optimizing(r: &RunRow) -> bool {
    let kind = StrategyKind::from_name(&r.strategy);
    !r.oracle && kind != Some(StrategyKind::Dp) && kind.is_some_and(StrategyKind::optimizes)
}

/// (cycles stopped at their time limit, all cycles) of runs, from their
/// recorded statuses (`optimal=12;time-limit=3`).
pub fn time_limited<'a>(rs: impl IntoIterator<Item = &'a RunRow>) -> (u64, u64) {
    let mut out = (0, 0);
    for r in rs {
        for part in r.metrics.statuses.split(';') {
            let Some((status, n)) = part.split_once('=') else {
                continue;
            };
            let n: u64 = n.trim().parse().unwrap_or(0);
            out.1 += n;
            if status.trim() == "time-limit" {
                out.0 += n;
            }
        }
    }
    out
}

/// ", 95 % time-limited" for runs with time-limited cycles, else "".
pub fn time_limit_note<'a>(rs: impl IntoIterator<Item = &'a RunRow>) -> String {
    match time_limited(rs) {
        (0, _) | (_, 0) => String::new(),
        (tl, all) => {
            let pct = 100.0 * tl as f64 / all as f64;
            let pct = if pct < 1.0 {
                "<1".into()
            } else {
                format!("{pct:.0}")
            };
            format!(", {pct} % of cycles time-limited")
        }
    }
}

/// The pair of runs the paper compares on `scenario`: an eco strategy on a
/// multi-speed vehicle and `nmpc` (else the same strategy) on the single-speed.
/// Among several multi-speed vehicles the first by name is drawn.
pub fn comparison_pair<'a>(
    data: &'a ReportData,
    scenario: &str,
) -> Option<(&'a RunRow, &'a RunRow)> {
    let find = |s: &str, single: bool| {
        data.rows.iter().find(|r| {
            r.ok && r.scenario == scenario
                && r.strategy == s
                && r.preset == "default"
                && !r.oracle
                && gears(data, &r.vehicle).is_some_and(|g| (g == 1) == single)
        })
    };
    ["miqp", "enum", "relaxed-nmpc", "follower"]
        .into_iter()
        .find_map(|eco| {
            Some((
                find(eco, false)?,
                find("nmpc", true).or_else(|| find(eco, true))?,
            ))
        })
}

/// The paper-sumo scenario the state figures show (the first), else any.
pub fn preferred_scenario(data: &ReportData) -> Option<String> {
    let first = |prefix: &str| {
        data.rows
            .iter()
            .filter(|r| r.scenario.starts_with(prefix))
            .map(|r| r.scenario.clone())
            .min()
    };
    first("paper-sumo/").or_else(|| first(""))
}

/// The comparison pair on the preferred scenario with their steps, or why not.
pub fn compared(paths: &Paths, data: &ReportData) -> anyhow::Result<Option<Compared>> {
    inputs(data)?;
    let Some(scenario) = preferred_scenario(data) else {
        return Ok(None);
    };
    let Some((multi, single)) = comparison_pair(data, &scenario) else {
        return Ok(None);
    };
    let load = |r: &RunRow| {
        load_steps(paths, data, r)
            .ok_or_else(|| anyhow::anyhow!("run `{}` has no readable steps.parquet", r.key))
    };
    Ok(Some(Compared {
        multi: (multi.clone(), load(multi)?),
        single: (single.clone(), load(single)?),
        scenario,
    }))
}

pub struct Compared {
    pub scenario: String,
    pub multi: (RunRow, Series),
    pub single: (RunRow, Series),
}

pub struct Series {
    pub t: Vec<f64>,
    pub cols: BTreeMap<&'static str, Vec<f64>>,
}

fn load_steps(paths: &Paths, data: &ReportData, r: &RunRow) -> Option<Series> {
    let df = data.steps(paths, &r.key)?;
    let t = f64_col(&df, "time_s").ok()?;
    let mut cols = BTreeMap::new();
    for name in [
        "speed_m_s",
        "gap_m",
        "gear",
        "motor_torque_nm",
        "motor_speed_rad_s",
        "lead_speed_m_s",
    ] {
        cols.insert(name, f64_col(&df, name).ok()?);
    }
    Some(Series { t, cols })
}
