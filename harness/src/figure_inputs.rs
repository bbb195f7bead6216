//! `results/<experiment>/figure_inputs.json`: what the report's figures draw that
//! is not in the run tables (each vehicle's gear count, efficiency map, torque
//! envelope and P_drv fit residual; the lead and signal plan of the scenario the
//! lead figure shows; the prediction RMSE of the value-of-prediction curve), so `ecoshift report` needs the results folder only.
//!
//! Written by the bench and the gather just before the gathered tables, so
//! `tables.json` vouches for it like the other gathered files. It is derived
//! from the inputs, never from runs, so it changes no run key and rewriting it
//! on a resumed bench costs no rerun.

use crate::results::{file, Paths, RunSpec};
use anyhow::{Context, Result};
use ecoshift_models::scenario::{manifest, Signal};
use ecoshift_models::vehicle_override::load_with_overrides;
use ecoshift_models::Vehicle;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Bumped when a field changes meaning; the report refuses other versions.
pub const FORMAT: u32 = 1;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FigureInputs {
    pub format: u32,
    /// By the vehicle name runs carry (a sweep variant's own name).
    pub vehicles: BTreeMap<String, VehicleFigure>,
    /// Absent when the experiment ran no scenario with signals worth drawing.
    pub lead_signals: Option<LeadSignals>,
    /// Inputs that failed to load at bench time (their runs failed as rows too):
    /// what the report says instead of drawing them.
    #[serde(default)]
    pub unavailable: BTreeMap<String, String>,
    /// Each strategy entry's prediction RMSE at 10 s, for experiments that degrade
    /// the oracle ([`crate::prediction_value`]); empty (and not written) otherwise.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub prediction_points: Vec<crate::prediction_value::PredictionPoint>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VehicleFigure {
    pub gears: usize,
    /// Efficiency over motoring and generating torques; `None` outside the envelope.
    pub efficiency: CellGrid,
    pub envelope: Envelope,
    /// Fitted minus map electrical power [W], motoring only.
    pub fit_residual: CellGrid,
}

/// Cell-centred values on a regular grid: `values[i][j]` covers speeds
/// `[i, i+1] * speed_max / n_speed` and torques `torque_lo + [j, j+1] * step`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CellGrid {
    pub speed_max_rad_s: f64,
    pub torque_lo_nm: f64,
    pub torque_hi_nm: f64,
    pub values: Vec<Vec<Option<f64>>>,
}

impl CellGrid {
    fn build(
        w_max: f64,
        t_lo: f64,
        t_hi: f64,
        n: (usize, usize),
        f: impl Fn(f64, f64) -> Option<f64>,
    ) -> Self {
        let values = (0..n.0)
            .map(|i| {
                (0..n.1)
                    .map(|j| {
                        let w = w_max * (i as f64 + 0.5) / n.0 as f64;
                        let t = t_lo + (t_hi - t_lo) * (j as f64 + 0.5) / n.1 as f64;
                        f(w, t)
                    })
                    .collect()
            })
            .collect();
        CellGrid {
            speed_max_rad_s: w_max,
            torque_lo_nm: t_lo,
            torque_hi_nm: t_hi,
            values,
        }
    }

    /// Every cell with a value: ((w0, w1), (t0, t1), value).
    pub fn cells(&self) -> impl Iterator<Item = ((f64, f64), (f64, f64), f64)> + '_ {
        let nw = self.values.len() as f64;
        self.values.iter().enumerate().flat_map(move |(i, col)| {
            let nt = col.len() as f64;
            let dt = (self.torque_hi_nm - self.torque_lo_nm) / nt;
            col.iter().enumerate().filter_map(move |(j, v)| {
                let w0 = self.speed_max_rad_s * i as f64 / nw;
                let t0 = self.torque_lo_nm + dt * j as f64;
                v.map(|v| ((w0, w0 + self.speed_max_rad_s / nw), (t0, t0 + dt), v))
            })
        })
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Envelope {
    pub speed_rad_s: Vec<f64>,
    pub torque_max_nm: Vec<f64>,
    pub torque_min_nm: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LeadSignals {
    pub scenario: String,
    pub t: Vec<f64>,
    pub pos_m: Vec<f64>,
    pub speed_m_s: Vec<f64>,
    pub end_time_s: f64,
    pub signals: Vec<Signal>,
}

/// Rounds to a fixed number of decimals: the figures cannot show more, and the
/// file stays small for sweeps with many variants.
fn round(x: f64, decimals: i32) -> f64 {
    let s = 10f64.powi(decimals);
    (x * s).round() / s
}

fn vehicle_figure(v: &Vehicle) -> VehicleFigure {
    let env = &v.envelope;
    let (w_max, t_pk) = (env.max_speed_rad_s, env.peak_torque());
    let inside = |w: f64, t: f64| t <= env.t_max(w) && t >= env.t_min(w);
    let efficiency = CellGrid::build(w_max, -t_pk, t_pk, (120, 80), |w, t| {
        inside(w, t)
            .then(|| v.motor.efficiency(w, t))
            .flatten()
            .map(|e| round(e, 4))
    });
    let f = v.power_fit;
    let fit_w = f.max_speed_rad_s;
    let fit_residual = CellGrid::build(fit_w, 0.0, t_pk, (80, 60), |w, t| {
        (t <= env.t_max(w)).then(|| round(f.eval(w, t) - v.motor.electrical_power_w(w, t), 1))
    });
    // Sampled, not the table's breakpoints: a figure cut at any speed then still
    // draws the envelope up to its edge.
    let ws: Vec<f64> = (0..=300).map(|k| w_max * k as f64 / 300.0).collect();
    VehicleFigure {
        gears: v.n_gears(),
        efficiency,
        envelope: Envelope {
            torque_max_nm: ws.iter().map(|w| round(env.t_max(*w), 2)).collect(),
            torque_min_nm: ws.iter().map(|w| round(env.t_min(*w), 2)).collect(),
            speed_rad_s: ws.iter().map(|w| round(*w, 2)).collect(),
        },
        fit_residual,
    }
}

/// The scenario the lead figure shows: the first th55-like run (the paper's
/// road-test figure), else the first paper-sumo run, among those benched.
fn lead_scenario(specs: &[RunSpec]) -> Option<&RunSpec> {
    let mut s: Vec<&RunSpec> = specs.iter().collect();
    s.sort_by(|a, b| a.scenario.cmp(&b.scenario));
    ["th55-like/", "paper-sumo/"]
        .iter()
        .find_map(|p| s.iter().find(|r| r.scenario.starts_with(p)).copied())
}

/// Never fails: an input that does not load is named in `unavailable`, as
/// its runs are recorded as failed rows rather than stopping the bench.
pub fn collect(paths: &Paths, specs: &[RunSpec]) -> FigureInputs {
    let mut vehicles = BTreeMap::new();
    let mut unavailable = BTreeMap::new();
    for s in specs {
        if vehicles.contains_key(&s.vehicle) || unavailable.contains_key(&s.vehicle) {
            continue;
        }
        match load_with_overrides(&paths.vehicle(s.vehicle_file()), s.overrides()) {
            Ok(v) => {
                vehicles.insert(s.vehicle.clone(), vehicle_figure(&v));
            }
            Err(e) => {
                unavailable.insert(s.vehicle.clone(), e.to_string());
            }
        }
    }
    let lead_signals = match lead_scenario(specs) {
        None => None,
        Some(s) => match manifest::load_scenario(&s.scenario_path) {
            Err(e) => {
                unavailable.insert(s.scenario.clone(), e.to_string());
                None
            }
            Ok(sc) => Some(LeadSignals {
                scenario: s.scenario.clone(),
                t: sc.lead.t.clone(),
                pos_m: sc.lead.pos.iter().map(|p| round(*p, 2)).collect(),
                speed_m_s: sc.lead.speed.iter().map(|v| round(*v, 3)).collect(),
                end_time_s: sc.end_time_s,
                signals: sc.signals.clone(),
            }),
        },
    };
    FigureInputs {
        format: FORMAT,
        vehicles,
        lead_signals,
        unavailable,
        prediction_points: crate::prediction_value::collect(specs),
    }
}

/// Writes `figure_inputs.json` for the experiment's runs (atomically).
pub fn record(paths: &Paths, exp: &str, specs: &[RunSpec]) -> Result<()> {
    let fi = collect(paths, specs);
    // Compact: the grids are most of it, and nobody reads them by eye.
    crate::table::write_atomic(
        &paths.results(exp).join(file::FIGURE_INPUTS),
        &serde_json::to_vec(&fi)?,
    )
}

/// Reads the results folder's figure inputs: `Ok(None)` when results predate
/// them, an error when the file is damaged (its digest is in `tables.json`).
pub fn load(dir: &Path) -> Result<Option<FigureInputs>> {
    let f = dir.join(file::FIGURE_INPUTS);
    // First: a file `tables.json` lists must be there and intact.
    crate::resume::check_gathered(dir, file::FIGURE_INPUTS)?;
    if !f.is_file() {
        return Ok(None);
    }
    let bytes = std::fs::read(&f).with_context(|| format!("reading {}", f.display()))?;
    let fi: FigureInputs = serde_json::from_slice(&bytes)
        .map_err(|e| anyhow::anyhow!("{}: not a figure-inputs record: {e}", f.display()))?;
    if fi.format != FORMAT {
        anyhow::bail!(
            "{}: format {} (this build reads {FORMAT}); rerun `bench` to rewrite it",
            f.display(),
            fi.format
        );
    }
    Ok(Some(fi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_gear_counts_maps_inside_the_envelope_and_the_lead_scenario() {
        let paths = Paths::new(Path::new(env!("CARGO_MANIFEST_DIR")).join(".."));
        let exp = crate::experiment::Experiment::load(&paths.experiment("quick")).unwrap();
        let fi = collect(&paths, &crate::runner::expand(&exp, &paths).unwrap());
        let gears: Vec<(&str, usize)> = fi
            .vehicles
            .iter()
            .map(|(k, v)| (k.as_str(), v.gears))
            .collect();
        assert_eq!(gears, [("single-speed", 1), ("three-speed", 3)]);
        let v = &fi.vehicles["three-speed"];
        let env = |w: f64| {
            let e = &v.envelope;
            let i = e
                .speed_rad_s
                .partition_point(|s| *s < w)
                .min(e.speed_rad_s.len() - 1);
            e.torque_max_nm[i]
        };
        let mut n = 0;
        for ((w0, w1), (t0, t1), eta) in v.efficiency.cells() {
            // Generating at crawling speed the losses exceed the shaft power: eta < 0 is real.
            assert!(w0 < w1 && t0 < t1 && eta.is_finite() && eta <= 1.0);
            assert!(
                0.5 * (t0 + t1) <= env(0.5 * (w0 + w1)) + 5.0,
                "cell above the envelope"
            );
            n += 1;
        }
        assert!(n > 1000, "{n} efficiency cells");
        assert!(v.fit_residual.cells().all(|(_, (t0, _), _)| t0 >= 0.0));
        let ls = fi.lead_signals.expect("quick runs paper-sumo/run-01");
        assert_eq!(ls.scenario, "paper-sumo/run-01");
        assert!(!ls.signals.is_empty() && ls.t.len() == ls.pos_m.len());
    }
}
