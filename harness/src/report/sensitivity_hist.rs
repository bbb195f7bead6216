//! Motor operating points of the sensitivity study, per motor map: the DP optimum
//! on the single-speed vs the three-speed (at the single-speed's own gearbox
//! efficiency 0.93, so only gear choice differs), on paper-sumo. Two histograms
//! per map (time share of motor speed; motoring electrical energy by motor
//! efficiency) and a table of energy-weighted mean efficiencies: what gear choice
//! does to where the motor runs.

use super::figures::legend::{legend, Sample};
use super::figures::looks::looks;
use super::figures::style::{line, Look};
use super::plot::{pe, render};
use super::sensitivity::{eta_of, extras_of, map_of};
use super::ReportData;
use super::{SINGLE_SPEED, THREE_SPEED};
use crate::results::{Paths, RunRow};
use crate::table::f64_col;
use anyhow::Result;
use plotters::prelude::*;
use std::collections::BTreeSet;
use std::fmt::Write;
use std::path::Path;

const ETA_SAME: f64 = 0.93;
const W_BIN: f64 = 50.0;
const W_BINS: usize = 30;
const E_LO: f64 = 0.60;
const E_BIN: f64 = 0.01;
const E_BINS: usize = 40;

/// Operating-point statistics of a set of runs.
#[derive(Default, Clone)]
struct Ops {
    speed_time: Vec<f64>,
    eff_energy: Vec<f64>,
    /// Motoring: sum of shaft and electrical energy; regenerating: the same.
    mot: (f64, f64),
    regen: (f64, f64),
    steps: usize,
}

fn collect(paths: &Paths, data: &ReportData, rows: &[&RunRow]) -> Option<Ops> {
    let mut o = Ops {
        speed_time: vec![0.0; W_BINS],
        eff_energy: vec![0.0; E_BINS],
        ..Ops::default()
    };
    for r in rows {
        let df = data.steps(paths, &r.key)?;
        let (w, t, p) = (
            f64_col(&df, "motor_speed_rad_s").ok()?,
            f64_col(&df, "motor_torque_nm").ok()?,
            f64_col(&df, "motor_power_w").ok()?,
        );
        for i in 0..w.len() {
            o.steps += 1;
            if w[i] > 1.0 {
                o.speed_time[((w[i] / W_BIN) as usize).min(W_BINS - 1)] += 1.0;
            }
            let mech = w[i] * t[i];
            if mech > 500.0 && p[i] > 0.0 {
                o.mot.0 += mech;
                o.mot.1 += p[i];
                let k = ((mech / p[i] - E_LO) / E_BIN).floor().max(0.0) as usize;
                o.eff_energy[k.min(E_BINS - 1)] += p[i];
            } else if mech < -500.0 {
                o.regen.0 += -mech;
                o.regen.1 += -p[i];
            }
        }
    }
    let norm = |v: &mut Vec<f64>| {
        let s: f64 = v.iter().sum();
        if s > 0.0 {
            v.iter_mut().for_each(|x| *x *= 100.0 / s);
        }
    };
    norm(&mut o.speed_time);
    norm(&mut o.eff_energy);
    Some(o)
}

pub fn section(paths: &Paths, data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let dp: Vec<&RunRow> = data
        .rows
        .iter()
        .filter(|r| {
            r.ok && r.strategy == "dp" && r.suite == "paper-sumo" && extras_of(r).is_empty()
        })
        .collect();
    let maps: BTreeSet<String> = dp.iter().map(|r| map_of(r)).collect();
    let mut md = format!("### Motor operating points per map (dp, paper-sumo; three-speed at gearbox efficiency {ETA_SAME})\n\nMotoring efficiency = shaft / electrical energy over steps with more than 0.5 kW shaft power; regeneration = electrical / shaft energy. Speed histogram: share of moving time per {W_BIN} rad/s bin; efficiency histogram: share of motoring electrical energy per {E_BIN} efficiency bin.\n\n| motor map | vehicle | runs | motoring efficiency | regeneration efficiency | moving time below 300 rad/s |\n|---|---|---:|---:|---:|---:|\n");
    let mut figs = String::new();
    for map in &maps {
        let one: Vec<&RunRow> = dp
            .iter()
            .copied()
            .filter(|r| &map_of(r) == map && r.vehicle_base == SINGLE_SPEED)
            .collect();
        let three: Vec<&RunRow> = dp
            .iter()
            .copied()
            .filter(|r| &map_of(r) == map && eta_of(r).is_some_and(|e| (e - ETA_SAME).abs() < 1e-9))
            .collect();
        let (Some(a), Some(b)) = (collect(paths, data, &one), collect(paths, data, &three)) else {
            continue;
        };
        for (name, o, n) in [
            (SINGLE_SPEED, &a, one.len()),
            (THREE_SPEED, &b, three.len()),
        ] {
            let low: f64 = o.speed_time[..(300.0 / W_BIN) as usize].iter().sum();
            writeln!(
                md,
                "| {map} | {name} | {n} | {:.3} | {:.3} | {low:.1} % |",
                o.mot.0 / o.mot.1,
                o.regen.1 / o.regen.0
            )?;
        }
        figs.push_str(&figure(map, &a, &b, dir)?);
    }
    if figs.is_empty() {
        return Ok(None);
    }
    md.push('\n');
    md.push_str(&figs);
    Ok(Some(md))
}

fn figure(map: &str, one: &Ops, three: &Ops, dir: &Path) -> Result<String> {
    let name = format!("operating_hist_{map}");
    // dp's fixed colour for both; the vehicle's line style tells them apart.
    let keys = [SINGLE_SPEED, THREE_SPEED].map(|v| ("dp".to_owned(), v.to_owned()));
    let lk: Vec<Look> = looks(&keys);
    let series = [(one, lk[0], SINGLE_SPEED), (three, lk[1], THREE_SPEED)];
    let rows: Vec<(String, Sample)> = series
        .iter()
        .map(|(_, l, v)| (format!("dp / {v}"), Sample::Line(*l)))
        .collect();
    render!(dir, name, (1400, 500), |root| {
        let (plots, side) = root.split_horizontally(1200);
        let panels = plots.split_evenly((1, 2));
        let top_w = series
            .iter()
            .flat_map(|s| s.0.speed_time.iter())
            .fold(1.0f64, |a, b| a.max(*b));
        let mut c = ChartBuilder::on(&panels[0])
            .caption(
                format!("{map}: motor speed (dp, paper-sumo)"),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..W_BIN * W_BINS as f64, 0.0..top_w * 1.1)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("motor speed [rad/s]")
            .y_desc("share of moving time [%]")
            .draw()
            .map_err(pe)?;
        for (o, look, _) in series {
            line(&mut c, steps(&o.speed_time, 0.0, W_BIN), look)?;
        }
        let top_e = series
            .iter()
            .flat_map(|s| s.0.eff_energy.iter())
            .fold(1.0f64, |a, b| a.max(*b));
        let mut c = ChartBuilder::on(&panels[1])
            .caption(
                format!("{map}: motor efficiency while motoring"),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(E_LO..E_LO + E_BIN * E_BINS as f64, 0.0..top_e * 1.1)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("motor efficiency (shaft / electrical)")
            .y_desc("share of motoring energy [%]")
            .draw()
            .map_err(pe)?;
        for (o, look, _) in series {
            line(&mut c, steps(&o.eff_energy, E_LO, E_BIN), look)?;
        }
        legend(&side, &rows)
    })
}

/// A histogram as a step outline.
fn steps(h: &[f64], x0: f64, bin: f64) -> Vec<(f64, f64)> {
    let mut v = vec![(x0, 0.0)];
    for (i, y) in h.iter().enumerate() {
        let x = x0 + bin * i as f64;
        v.push((x, *y));
        v.push((x + bin, *y));
    }
    v.push((x0 + bin * h.len() as f64, 0.0));
    v
}
