//! The report's figures (PNG + SVG): the paper's figures with our data, energy
//! bars, solve-time distributions and Dolan–Moré performance profiles.

use super::plot::{pe, ramp, render, BLUE, ORANGE, PALETTE};
use super::tables::wh_per_km;
use super::ReportData;
use crate::runner::{Paths, RunRow};
use crate::table::f64_col;
use anyhow::Result;
use ecoshift_models::scenario::{manifest, Phase};
use ecoshift_models::Vehicle;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

pub fn write_all(paths: &Paths, data: &ReportData, dir: &Path) -> Result<String> {
    let mut md = String::from("## Figures\n\n");
    let sections: [(&str, Result<Option<String>>); 7] = [
        (
            "Energy per suite, strategy and vehicle",
            energy_bars(data, dir),
        ),
        ("Solve time per cycle (empirical CDF)", solve_cdf(data, dir)),
        (
            "Performance profiles over (scenario, vehicle) problems",
            profiles(data, dir),
        ),
        (
            "States: three-speed vs single-speed (fig. ev-eco-optimization-compare)",
            states(paths, data, dir),
        ),
        (
            "Motor operating points over the efficiency map (fig. ev-eco-operating-point)",
            operating_points(paths, data, dir),
        ),
        (
            "Residual of the fitted P_drv polynomial (fig. motor-power-residual-map)",
            residual_map(paths, dir),
        ),
        (
            "Lead trajectory with signal states (fig. ev-eco-th55-traj)",
            lead_with_signals(paths, dir),
        ),
    ];
    for (title, res) in sections {
        match res {
            Ok(Some(s)) => md.push_str(&format!("### {title}\n\n{s}")),
            Ok(None) => md.push_str(&format!(
                "### {title}\n\nNot drawn: the results hold no runs for it yet.\n\n"
            )),
            Err(e) => md.push_str(&format!("### {title}\n\nNot drawn: {e:#}\n\n")),
        }
    }
    Ok(md)
}

fn short(r: &RunRow) -> String {
    let v = if r.vehicle == "three-speed" {
        "3sp"
    } else if r.vehicle == "single-speed" {
        "1sp"
    } else if r.vehicle == "three-speed-eta93" {
        "3sp-eta93"
    } else {
        &r.vehicle
    };
    let s = if r.preset == "default" {
        r.strategy.clone()
    } else {
        format!("{}-{}", r.strategy, r.preset)
    };
    format!("{s}/{v}")
}

fn energy_bars(data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let mut by_suite: BTreeMap<String, BTreeMap<String, Vec<&RunRow>>> = BTreeMap::new();
    for r in data.rows.iter().filter(|r| r.ok) {
        by_suite
            .entry(r.suite.clone())
            .or_default()
            .entry(short(r))
            .or_default()
            .push(r);
    }
    if by_suite.is_empty() {
        return Ok(None);
    }
    let suites: Vec<(String, Vec<(String, f64)>)> = by_suite
        .into_iter()
        .map(|(s, m)| {
            (
                s,
                m.into_iter().map(|(k, rs)| (k, wh_per_km(&rs))).collect(),
            )
        })
        .collect();
    let h = 300 * suites.len() as u32;
    // Wide enough that every bar's label fits under it.
    let most = suites.iter().map(|s| s.1.len()).max().unwrap_or(1) as u32;
    let w = (110 * most).max(900);
    Ok(Some(render!(dir, "energy_bars", (w, h), |root| {
        let parts = root.split_evenly((suites.len(), 1));
        for (area, (suite, bars)) in parts.iter().zip(&suites) {
            let ymax = bars.iter().map(|b| b.1).fold(0.0, f64::max) * 1.15;
            let n = bars.len();
            let mut c = ChartBuilder::on(area)
                .caption(format!("{suite}: battery energy"), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), 0.0..ymax.max(1.0))
                .map_err(pe)?;
            let names: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
            c.configure_mesh()
                .disable_x_mesh()
                .x_labels(n)
                .x_label_formatter(&|x| {
                    names
                        .get(x.round() as usize)
                        .filter(|_| (x - x.round()).abs() < 1e-6)
                        .cloned()
                        .unwrap_or_default()
                })
                .y_desc("Wh/km")
                .draw()
                .map_err(pe)?;
            for (i, (name, v)) in bars.iter().enumerate() {
                let col = if name.ends_with("/3sp") {
                    BLUE
                } else if name.ends_with("/1sp") {
                    ORANGE
                } else {
                    PALETTE[2]
                };
                c.draw_series(std::iter::once(Rectangle::new(
                    [(i as f64 - 0.35, 0.0), (i as f64 + 0.35, *v)],
                    col.filled(),
                )))
                .map_err(pe)?;
                c.draw_series(std::iter::once(Text::new(
                    format!("{v:.1}"),
                    (i as f64 - 0.2, *v + ymax * 0.02),
                    ("sans-serif", 14),
                )))
                .map_err(pe)?;
            }
        }
        Ok(())
    })?))
}

/// Solve times [ms] per strategy/vehicle label, from the cycles table.
fn solve_times(data: &ReportData) -> BTreeMap<String, Vec<f64>> {
    let mut out: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let Some(c) = &data.cycles else { return out };
    let (Ok(keys), Ok(solve)) = (crate::table::str_col(c, "key"), f64_col(c, "solve_s")) else {
        return out;
    };
    let by_key: BTreeMap<&str, &RunRow> = data.rows.iter().map(|r| (r.key.as_str(), r)).collect();
    for (k, t) in keys.iter().zip(solve) {
        if let Some(r) = by_key.get(k.as_str()) {
            out.entry(short(r)).or_default().push(t * 1e3);
        }
    }
    for v in out.values_mut() {
        v.sort_by(f64::total_cmp);
    }
    out
}

fn solve_cdf(data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let st = solve_times(data);
    if st.is_empty() {
        return Ok(None);
    }
    let lo = st
        .values()
        .flat_map(|v| v.first())
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(1e-4);
    let hi = st
        .values()
        .flat_map(|v| v.last())
        .copied()
        .fold(0.0, f64::max)
        .max(lo * 10.0);
    Ok(Some(render!(dir, "solve_time_cdf", (900, 550), |root| {
        let mut c = ChartBuilder::on(root)
            .caption("Solve time per MPC cycle", ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d((lo..hi).log_scale(), 0.0..1.0)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("solve time [ms] (log)")
            .y_desc("fraction of cycles")
            .draw()
            .map_err(pe)?;
        for (i, (name, v)) in st.iter().enumerate() {
            let col = PALETTE[i % PALETTE.len()];
            let n = v.len() as f64;
            c.draw_series(LineSeries::new(
                v.iter()
                    .enumerate()
                    .map(|(k, t)| (t.max(lo), (k + 1) as f64 / n)),
                col.stroke_width(2),
            ))
            .map_err(pe)?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(pe)?;
        Ok(())
    })?))
}

/// Dolan–Moré profiles: for each (scenario, vehicle) problem, each strategy's
/// ratio to the best strategy, on mean solve time and on energy.
fn profiles(data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let mut probs: BTreeMap<(String, String), BTreeMap<String, (f64, f64)>> = BTreeMap::new();
    for r in data.rows.iter() {
        let s = if r.preset == "default" {
            r.strategy.clone()
        } else {
            format!("{}-{}", r.strategy, r.preset)
        };
        let (t, e) = if r.ok {
            (r.metrics.solve_mean_ms.max(1e-3), r.metrics.wh_per_km)
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        probs
            .entry((r.scenario.clone(), r.vehicle.clone()))
            .or_default()
            .insert(s, (t, e));
    }
    let strategies: Vec<String> = {
        let mut s: Vec<String> = probs.values().flat_map(|m| m.keys().cloned()).collect();
        s.sort();
        s.dedup();
        s
    };
    if strategies.len() < 2 {
        return Ok(None);
    }
    let ratios = |pick: fn(&(f64, f64)) -> f64| -> BTreeMap<String, Vec<f64>> {
        let mut out: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for m in probs.values() {
            let best = m.values().map(pick).fold(f64::INFINITY, f64::min);
            for s in &strategies {
                let v = m.get(s).map(pick).unwrap_or(f64::INFINITY);
                out.entry(s.clone()).or_default().push(if best > 0.0 {
                    v / best
                } else {
                    f64::INFINITY
                });
            }
        }
        out
    };
    let time = ratios(|x| x.0);
    let energy = ratios(|x| x.1);
    Ok(Some(render!(
        dir,
        "performance_profiles",
        (1200, 500),
        |root| {
            let parts = root.split_evenly((1, 2));
            for (area, (title, rs, tmax)) in parts.iter().zip([
                ("solve time", &time, 1000.0),
                ("energy (Wh/km)", &energy, 1.5),
            ]) {
                let mut c = ChartBuilder::on(area)
                    .caption(format!("Performance profile: {title}"), ("sans-serif", 18))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(50)
                    .build_cartesian_2d((1.0..tmax).log_scale(), 0.0..1.05)
                    .map_err(pe)?;
                c.configure_mesh()
                    .x_desc("ratio to best tau (log)")
                    .y_desc("fraction of problems")
                    .draw()
                    .map_err(pe)?;
                for (i, (s, v)) in rs.iter().enumerate() {
                    let col = PALETTE[i % PALETTE.len()];
                    let n = v.len() as f64;
                    let pts: Vec<(f64, f64)> = (0..=200)
                        .map(|k| {
                            let tau = (tmax as f64).powf(k as f64 / 200.0);
                            (
                                tau,
                                v.iter().filter(|&&x| x <= tau * (1.0 + 1e-12)).count() as f64 / n,
                            )
                        })
                        .collect();
                    c.draw_series(LineSeries::new(pts, col.stroke_width(2)))
                        .map_err(pe)?
                        .label(s.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                        });
                }
                c.configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .position(SeriesLabelPosition::LowerRight)
                    .draw()
                    .map_err(pe)?;
            }
            Ok(())
        }
    )?))
}

/// The pair of runs the paper compares on `scenario`: an eco strategy on the
/// three-speed vehicle and `nmpc` (else the same strategy) on the single-speed.
fn comparison_pair<'a>(data: &'a ReportData, scenario: &str) -> Option<(&'a RunRow, &'a RunRow)> {
    let find = |s: &str, v: &str| {
        data.rows.iter().find(|r| {
            r.ok && r.scenario == scenario
                && r.strategy == s
                && r.vehicle == v
                && r.preset == "default"
                && !r.oracle
        })
    };
    for eco in ["miqp", "enum", "relaxed-nmpc", "follower"] {
        if let Some(three) = find(eco, "three-speed") {
            if let Some(one) = find("nmpc", "single-speed").or_else(|| find(eco, "single-speed")) {
                return Some((three, one));
            }
        }
    }
    None
}

fn preferred_scenario(data: &ReportData, prefix: &str) -> Option<String> {
    let mut s: Vec<&str> = data
        .rows
        .iter()
        .filter(|r| r.scenario.starts_with(prefix))
        .map(|r| r.scenario.as_str())
        .collect();
    s.sort();
    s.first().map(|x| x.to_string())
}

struct Series {
    t: Vec<f64>,
    cols: BTreeMap<&'static str, Vec<f64>>,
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

fn states(paths: &Paths, data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let Some(sc) = preferred_scenario(data, "paper-sumo/").or_else(|| preferred_scenario(data, ""))
    else {
        return Ok(None);
    };
    let Some((three, one)) = comparison_pair(data, &sc) else {
        return Ok(None);
    };
    let (Some(a), Some(b)) = (load_steps(paths, data, three), load_steps(paths, data, one)) else {
        return Ok(None);
    };
    let title = format!("{sc}: {} (blue) vs {} (orange)", short(three), short(one));
    Ok(Some(render!(
        dir,
        "states_comparison",
        (1100, 1100),
        |root| {
            let root = root.titled(&title, ("sans-serif", 20)).map_err(pe)?;
            let parts = root.split_evenly((4, 1));
            let t0 = a.t[0];
            let t1 = *a.t.last().unwrap_or(&t0);
            let panels: [(&str, &str); 4] = [
                ("speed [m/s]", "speed_m_s"),
                ("spacing [m]", "gap_m"),
                ("gear", "gear"),
                ("motor torque [Nm]", "motor_torque_nm"),
            ];
            for (area, (ylabel, col)) in parts.iter().zip(panels) {
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for s in [&a, &b] {
                    for v in &s.cols[col] {
                        lo = lo.min(*v);
                        hi = hi.max(*v);
                    }
                }
                if col == "gap_m" {
                    hi = hi.max(45.0);
                    lo = lo.min(0.0);
                }
                if col == "gear" {
                    lo = -0.5;
                    hi += 0.5;
                }
                let pad = (hi - lo).max(1.0) * 0.05;
                let mut c = ChartBuilder::on(area)
                    .margin(6)
                    .x_label_area_size(30)
                    .y_label_area_size(60)
                    .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
                    .map_err(pe)?;
                c.configure_mesh()
                    .x_desc("time [s]")
                    .y_desc(ylabel)
                    // One tick per gear on the gear panel (the default count repeats labels).
                    .y_labels(if col == "gear" {
                        (hi - lo).round() as usize + 1
                    } else {
                        10
                    })
                    .y_label_formatter(&|y| {
                        if col == "gear" {
                            format!("{}", y.round() as i64 + 1)
                        } else {
                            format!("{y:.0}")
                        }
                    })
                    .draw()
                    .map_err(pe)?;
                if col == "speed_m_s" {
                    c.draw_series(LineSeries::new(
                        a.t.iter()
                            .zip(&a.cols["lead_speed_m_s"])
                            .map(|(t, v)| (*t, *v)),
                        BLACK.mix(0.5).stroke_width(1),
                    ))
                    .map_err(pe)?
                    .label("lead")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
                }
                if col == "gap_m" {
                    // The paper's spacing band: d_min + h_min v below, d_max above.
                    for (s, colr) in [(&a, RED), (&b, BLACK)] {
                        let pts =
                            s.t.iter()
                                .zip(&s.cols["speed_m_s"])
                                .map(|(t, v)| (*t, 5.0 + 1.5 * v));
                        c.draw_series(DashedLineSeries::new(pts, 4, 4, colr.stroke_width(1)))
                            .map_err(pe)?;
                    }
                    c.draw_series(DashedLineSeries::new(
                        vec![(t0, 40.0), (t1, 40.0)],
                        4,
                        4,
                        BLACK.stroke_width(1),
                    ))
                    .map_err(pe)?;
                }
                for (s, colr, name) in [(&a, BLUE, "three-speed"), (&b, ORANGE, "single-speed")] {
                    c.draw_series(LineSeries::new(
                        s.t.iter().zip(&s.cols[col]).map(|(t, v)| (*t, *v)),
                        colr.stroke_width(2),
                    ))
                    .map_err(pe)?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colr.stroke_width(2))
                    });
                }
                if col == "speed_m_s" {
                    c.configure_series_labels()
                        .background_style(WHITE.mix(0.8))
                        .border_style(BLACK)
                        .position(SeriesLabelPosition::UpperRight)
                        .draw()
                        .map_err(pe)?;
                }
            }
            Ok(())
        }
    )?))
}

fn efficiency_backdrop<DB: DrawingBackend>(
    c: &mut ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    v: &Vehicle,
    wmax: f64,
) -> Result<()> {
    let (nw, nt) = (90, 80);
    let tpk = v.envelope.peak_torque();
    for i in 0..nw {
        for j in 0..nt {
            let w0 = wmax * i as f64 / nw as f64;
            let w1 = wmax * (i + 1) as f64 / nw as f64;
            let t0 = -tpk + 2.0 * tpk * j as f64 / nt as f64;
            let t1 = -tpk + 2.0 * tpk * (j + 1) as f64 / nt as f64;
            let (wm, tm) = (0.5 * (w0 + w1), 0.5 * (t0 + t1));
            if tm > v.envelope.t_max(wm) || tm < v.envelope.t_min(wm) {
                continue;
            }
            if let Some(eta) = v.motor.efficiency(wm, tm) {
                let col = ramp((eta - 0.6) / 0.37);
                c.draw_series(std::iter::once(Rectangle::new(
                    [(w0, t0), (w1, t1)],
                    col.mix(0.55).filled(),
                )))
                .map_err(pe)?;
            }
        }
    }
    let (ws, ts) = v.envelope.table();
    let env: Vec<(f64, f64)> = ws
        .iter()
        .zip(ts)
        .map(|(w, t)| (*w, *t))
        .filter(|p| p.0 <= wmax)
        .collect();
    c.draw_series(LineSeries::new(env.clone(), BLACK.stroke_width(2)))
        .map_err(pe)?;
    c.draw_series(LineSeries::new(
        env.iter().map(|p| (p.0, -p.1)),
        BLACK.stroke_width(2),
    ))
    .map_err(pe)?;
    Ok(())
}

fn operating_points(paths: &Paths, data: &ReportData, dir: &Path) -> Result<Option<String>> {
    let Some(sc) = preferred_scenario(data, "paper-sumo/").or_else(|| preferred_scenario(data, ""))
    else {
        return Ok(None);
    };
    let Some((three, one)) = comparison_pair(data, &sc) else {
        return Ok(None);
    };
    let (Some(a), Some(b)) = (load_steps(paths, data, three), load_steps(paths, data, one)) else {
        return Ok(None);
    };
    let veh = Vehicle::load(&paths.vehicle("three-speed"))?;
    let wmax = 1100.0;
    let tpk = veh.envelope.peak_torque() * 1.05;
    Ok(Some(render!(
        dir,
        "operating_points",
        (1000, 700),
        |root| {
            let mut c = ChartBuilder::on(root)
            .caption(format!("{sc}: motor operating points, efficiency map shaded (yellow = 0.97, purple = 0.60)"), ("sans-serif", 17))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..wmax, -tpk..tpk)
            .map_err(pe)?;
            c.configure_mesh()
                .x_desc("motor speed [rad/s]")
                .y_desc("motor torque [Nm]")
                .draw()
                .map_err(pe)?;
            efficiency_backdrop(&mut c, &veh, wmax)?;
            for (s, colr, name) in [(&a, BLUE, "three-speed"), (&b, ORANGE, "single-speed")] {
                let pts: Vec<(f64, f64)> = s.cols["motor_speed_rad_s"]
                    .iter()
                    .zip(&s.cols["motor_torque_nm"])
                    .step_by(5)
                    .map(|(w, t)| (*w, *t))
                    .collect();
                c.draw_series(pts.into_iter().map(|p| Circle::new(p, 2, colr.filled())))
                    .map_err(pe)?
                    .label(name)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, colr.filled()));
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(pe)?;
            Ok(())
        }
    )?))
}

fn residual_map(paths: &Paths, dir: &Path) -> Result<Option<String>> {
    let veh = Vehicle::load(&paths.vehicle("three-speed"))?;
    let f = veh.power_fit;
    let wmax = f.max_speed_rad_s;
    let tpk = veh.envelope.peak_torque();
    let (nw, nt) = (80, 60);
    let mut cells = Vec::new();
    let mut amax: f64 = 1.0;
    for i in 0..nw {
        for j in 0..nt {
            let (w0, w1) = (
                wmax * i as f64 / nw as f64,
                wmax * (i + 1) as f64 / nw as f64,
            );
            let (t0, t1) = (tpk * j as f64 / nt as f64, tpk * (j + 1) as f64 / nt as f64);
            let (wm, tm) = (0.5 * (w0 + w1), 0.5 * (t0 + t1));
            if tm > veh.envelope.t_max(wm) {
                continue;
            }
            let res = f.eval(wm, tm) - veh.motor.electrical_power_w(wm, tm);
            amax = amax.max(res.abs());
            cells.push((w0, w1, t0, t1, res));
        }
    }
    Ok(Some(render!(
        dir,
        "power_fit_residual",
        (1000, 650),
        |root| {
            let mut c = ChartBuilder::on(root)
            .caption(format!("P_drv fit residual (fit - map), motoring; |max| = {:.1} kW (purple = -, yellow = +)", amax / 1e3), ("sans-serif", 17))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..wmax, 0.0..tpk * 1.02)
            .map_err(pe)?;
            c.configure_mesh()
                .x_desc("motor speed [rad/s]")
                .y_desc("motor torque [Nm]")
                .draw()
                .map_err(pe)?;
            for (w0, w1, t0, t1, r) in &cells {
                c.draw_series(std::iter::once(Rectangle::new(
                    [(*w0, *t0), (*w1, *t1)],
                    ramp(0.5 + 0.5 * r / amax).filled(),
                )))
                .map_err(pe)?;
            }
            Ok(())
        }
    )?))
}

fn lead_with_signals(paths: &Paths, dir: &Path) -> Result<Option<String>> {
    let all = manifest::discover(&paths.scenarios())?;
    let pick = all
        .iter()
        .find(|(id, _)| id.starts_with("th55-like/"))
        .or_else(|| all.iter().find(|(id, _)| id.starts_with("paper-sumo/")));
    let Some((id, path)) = pick else {
        return Ok(None);
    };
    let sc = manifest::load_scenario(path)?;
    let (t0, t1) = (sc.lead.start_time(), sc.end_time_s);
    let pmax = sc
        .lead
        .pos
        .iter()
        .copied()
        .fold(0.0, f64::max)
        .max(sc.signals.iter().map(|s| s.pos_m).fold(0.0, f64::max));
    Ok(Some(render!(dir, "lead_signals", (1100, 750), |root| {
        let parts = root.split_evenly((2, 1));
        let mut c = ChartBuilder::on(&parts[0])
            .caption(
                format!("{id}: lead trajectory and signal states"),
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, 0.0..pmax * 1.02)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("time [s]")
            .y_desc("position [m]")
            .draw()
            .map_err(pe)?;
        for s in &sc.signals {
            for (k, (ta, ph)) in s.changes.iter().enumerate() {
                let tb = s.changes.get(k + 1).map(|c| c.0).unwrap_or(t1);
                let col = match ph {
                    Phase::Green => GREEN,
                    Phase::Yellow => RGBColor(230, 180, 0),
                    Phase::Red => RED,
                };
                c.draw_series(std::iter::once(PathElement::new(
                    vec![(ta.max(t0), s.pos_m), (tb.min(t1), s.pos_m)],
                    col.stroke_width(3),
                )))
                .map_err(pe)?;
            }
        }
        c.draw_series(LineSeries::new(
            sc.lead.t.iter().zip(&sc.lead.pos).map(|(t, p)| (*t, *p)),
            BLUE.stroke_width(2),
        ))
        .map_err(pe)?;
        let vmax = sc.lead.speed.iter().copied().fold(0.0, f64::max);
        let mut c = ChartBuilder::on(&parts[1])
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, 0.0..vmax * 1.1 + 0.1)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("time [s]")
            .y_desc("lead speed [m/s]")
            .draw()
            .map_err(pe)?;
        c.draw_series(LineSeries::new(
            sc.lead.t.iter().zip(&sc.lead.speed).map(|(t, v)| (*t, *v)),
            BLUE.stroke_width(2),
        ))
        .map_err(pe)?;
        Ok(())
    })?))
}
