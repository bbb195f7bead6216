//! The traction motor: measured loss map and torque envelope.
//!
//! **Interpolation.** The measured ID.3 points are not on a rectangular grid: they
//! come as 15 speed levels, each with up to 10 torque points whose speeds drift a
//! little. We interpolate *loss power* (not efficiency, which is singular at zero
//! torque) row-wise: linearly in torque within a speed level, then linearly in speed
//! between the two neighbouring levels. Each level's speed is the mean speed of its
//! points. Two anchors close the map where nothing was measured:
//! * a zero-torque line (spin loss vs speed; the toolbox's coasting fit, electrical
//!   plus mechanical) added to every level at T = 0, and
//! * a zero-speed level (the toolbox's linearly extrapolated zero-speed row).
//!
//! Above a level's highest measured torque the last segment is extrapolated
//! linearly (the envelope keeps this small); outside the speed range the nearest
//! level is used.
//!
//! **Generating mode.** No generating data was measured. We assume the loss at
//! (w, -T) equals the loss at (w, T), the toolbox's convention; the electrical power
//! is then P_elec = w*T + loss, which for T < 0 is the recovered power less loss.

use crate::csvfile::CsvFile;
use crate::error::{ModelError, Result};
use crate::table::Table1;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One measured operating point (motoring), as in the source file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasuredPoint {
    pub speed_rad_s: f64,
    pub torque_nm: f64,
    pub efficiency: f64,
    pub loss_w: f64,
}

#[derive(Debug, Clone)]
pub(crate) struct SpeedLevel {
    pub(crate) speed_rad_s: f64,
    pub(crate) loss_vs_torque: Table1,
}

/// Measured loss map with row-wise interpolation (see module docs).
#[derive(Debug, Clone)]
pub struct MotorMap {
    pub(crate) levels: Vec<SpeedLevel>,
    pub(crate) points: Vec<MeasuredPoint>,
}

/// Where the anchor lines come from: the toolbox's regularised loss grid.
pub struct MapFiles<'a> {
    pub measured: &'a Path,
    pub extra: Option<&'a Path>,
    pub toolbox_grid: &'a Path,
}

impl MotorMap {
    pub fn load(files: &MapFiles<'_>) -> Result<Self> {
        let main = CsvFile::read(files.measured)?;
        let mut points = read_points(&main)?;
        let rows = main.column("grid_row")?;
        let outlier = main.column("toolbox_outlier")?;
        let mut tagged: Vec<(usize, MeasuredPoint)> = Vec::new();
        for (i, p) in points.iter().enumerate() {
            // The one toolbox outlier has a loss below its lower-torque neighbour's,
            // which would make loss non-monotone in torque; it is kept in the data
            // (and in `points`) but not interpolated through.
            if outlier[i] == 0.0 {
                tagged.push((rows[i] as usize, *p));
            }
        }
        let mut level_speed = std::collections::BTreeMap::<usize, (f64, usize)>::new();
        for (r, p) in &tagged {
            let e = level_speed.entry(*r).or_insert((0.0, 0));
            e.0 += p.speed_rad_s;
            e.1 += 1;
        }
        let level_means: Vec<(usize, f64)> = level_speed
            .iter()
            .map(|(r, (s, n))| (*r, s / *n as f64))
            .collect();
        if let Some(extra) = files.extra {
            let f = CsvFile::read(extra)?;
            for p in read_points(&f)? {
                // Extra points belong to the level of nearest speed.
                let (r, _) = level_means
                    .iter()
                    .min_by(|a, b| {
                        (a.1 - p.speed_rad_s)
                            .abs()
                            .total_cmp(&(b.1 - p.speed_rad_s).abs())
                    })
                    .copied()
                    .ok_or_else(|| ModelError::at_line(files.measured, 2, "no data rows"))?;
                tagged.push((r, p));
                points.push(p);
            }
        }
        let (zero_torque, zero_speed) = read_anchor_lines(files.toolbox_grid)?;
        let mut levels = vec![SpeedLevel {
            speed_rad_s: 0.0,
            loss_vs_torque: zero_speed,
        }];
        for (r, mean) in &level_means {
            let mut pts: Vec<(f64, f64)> = tagged
                .iter()
                .filter(|(rr, _)| rr == r)
                .map(|(_, p)| (p.torque_nm, p.loss_w))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut t = vec![0.0];
            let mut l = vec![zero_torque.eval(*mean)];
            for (tq, loss) in pts {
                t.push(tq);
                l.push(loss);
            }
            let table = Table1::new(t, l).map_err(|e| {
                ModelError::at(
                    files.measured,
                    None,
                    Some("torque_nm"),
                    format!("speed level {r} (grid_row) is not a valid torque axis: {e}"),
                )
            })?;
            levels.push(SpeedLevel {
                speed_rad_s: *mean,
                loss_vs_torque: table,
            });
        }
        for w in levels.windows(2) {
            if w[1].speed_rad_s <= w[0].speed_rad_s {
                return Err(ModelError::at(
                    files.measured,
                    None,
                    Some("speed_rad_s"),
                    "speed levels (grid_row) must have strictly increasing mean speed",
                ));
            }
        }
        Ok(MotorMap { levels, points })
    }

    /// An idealised motor of constant motoring efficiency `eta` (0 < eta <= 1) up to
    /// `max_speed_rad_s` and `max_torque_nm`: loss = (1/eta - 1) w |T|, mirrored when
    /// generating like the measured map. For tests and ablations (e.g. with it,
    /// steady speed is energy-optimal behind a constant-speed lead); no measured points.
    pub fn constant_efficiency(eta: f64, max_speed_rad_s: f64, max_torque_nm: f64) -> Self {
        let eta = if eta.is_finite() {
            eta.clamp(1e-6, 1.0)
        } else {
            1.0
        };
        let c = 1.0 / eta - 1.0;
        let (w, t) = (max_speed_rad_s.max(1.0), max_torque_nm.max(1.0));
        let level = |speed: f64| SpeedLevel {
            speed_rad_s: speed,
            loss_vs_torque: Table1::new(vec![0.0, t], vec![0.0, c * speed * t])
                .expect("two increasing finite points"),
        };
        MotorMap {
            levels: vec![level(0.0), level(w)],
            points: vec![],
        }
    }

    /// Loss power [W] at motor speed `w` [rad/s] and torque `t` [Nm] (either sign).
    pub fn loss_w(&self, w: f64, t: f64) -> f64 {
        let w = w.abs();
        let t = t.abs();
        let at = |lvl: &SpeedLevel| lvl.loss_vs_torque.eval_extrapolated(t).max(0.0);
        let n = self.levels.len();
        if w <= self.levels[0].speed_rad_s {
            return at(&self.levels[0]);
        }
        if w >= self.levels[n - 1].speed_rad_s {
            return at(&self.levels[n - 1]);
        }
        let i = self.levels.partition_point(|l| l.speed_rad_s <= w) - 1;
        let (a, b) = (&self.levels[i], &self.levels[i + 1]);
        let f = (w - a.speed_rad_s) / (b.speed_rad_s - a.speed_rad_s);
        at(a) * (1.0 - f) + at(b) * f
    }

    /// Electrical input power [W] (negative when generating).
    pub fn electrical_power_w(&self, w: f64, t: f64) -> f64 {
        w * t + self.loss_w(w, t)
    }

    /// Efficiency in the direction of power flow (motoring: shaft/electric,
    /// generating: electric/shaft). `None` where shaft power is zero.
    pub fn efficiency(&self, w: f64, t: f64) -> Option<f64> {
        let pm = w * t;
        if pm.abs() < 1e-9 {
            return None;
        }
        let pe = self.electrical_power_w(w, t);
        Some(if pm > 0.0 { pm / pe } else { pe / pm })
    }

    /// Every measured point (motoring), including the excluded outlier.
    pub fn measured_points(&self) -> &[MeasuredPoint] {
        &self.points
    }
}

fn read_points(f: &CsvFile) -> Result<Vec<MeasuredPoint>> {
    let w = f.column("speed_rad_s")?;
    let t = f.column("torque_nm")?;
    let e = f.column("efficiency")?;
    let l = f.column("loss_w")?;
    let mut out = Vec::with_capacity(w.len());
    for i in 0..w.len() {
        // Upper bounds far above any traction motor: a value like 1e308 is a typo
        // that would make the power fit NaN (found by the fuzz).
        if !(0.0..=1e5).contains(&w[i])
            || !(t[i] > 0.0 && t[i] <= 1e5)
            || !(0.0..=1.0).contains(&e[i])
            || !(0.0..=1e7).contains(&l[i])
        {
            return Err(ModelError::at_line(
                f.path(),
                f.line_of(i),
                "expected 0 <= speed <= 1e5 rad/s, 0 < torque <= 1e5 Nm (motoring), 0 <= efficiency <= 1 and 0 <= loss <= 1e7 W",
            ));
        }
        out.push(MeasuredPoint {
            speed_rad_s: w[i],
            torque_nm: t[i],
            efficiency: e[i],
            loss_w: l[i],
        });
    }
    if out.is_empty() {
        return Err(ModelError::at_line(f.path(), 2, "no data rows"));
    }
    Ok(out)
}

/// Zero-torque spin loss vs speed, and loss vs torque at zero speed, from the toolbox grid.
fn read_anchor_lines(path: &Path) -> Result<(Table1, Table1)> {
    let f = CsvFile::read(path)?;
    let w = f.column("speed_rad_s")?;
    let t = f.column("torque_nm")?;
    let mech = f.column("loss_mech_w")?;
    let row = f.column("grid_row")?;
    let col = f.column("grid_col")?;
    // loss_el_w is empty for the removed outlier.
    let el = f.optional_column("loss_el_w")?;
    let (mut zt_w, mut zt_l, mut zs_t, mut zs_l) = (vec![], vec![], vec![], vec![]);
    for i in 0..w.len() {
        let Some(loss) = el[i] else { continue };
        // Bounded like the measured map: 1e308 made the power fit NaN (found by the fuzz).
        if !(loss.abs() <= 1e7 && mech[i].abs() <= 1e7 && w[i].abs() <= 1e5 && t[i].abs() <= 1e5) {
            return Err(ModelError::at_line(
                path,
                f.line_of(i),
                "expected |loss_el_w|, |loss_mech_w| <= 1e7 W, |speed| <= 1e5 rad/s, |torque| <= 1e5 Nm",
            ));
        }
        if col[i] == 1.0 {
            zt_w.push(w[i]);
            zt_l.push(loss + mech[i]);
        }
        if row[i] == 1.0 {
            zs_t.push(t[i]);
            zs_l.push(loss + mech[i]);
        }
    }
    let mk = |x, y, what: &str| {
        Table1::new(x, y).map_err(|e| {
            ModelError::at(
                path,
                None,
                Some("loss_el_w"),
                format!("{what} line invalid: {e}"),
            )
        })
    };
    Ok((
        mk(zt_w, zt_l, "zero-torque (grid_col = 1)")?,
        mk(zs_t, zs_l, "zero-speed (grid_row = 1)")?,
    ))
}

/// Torque envelope T_max(w) from a table; T_min(w) = -T_max(w) unless a separate
/// minimum column is given (the ID.3 minimum is mirrored, not measured).
#[derive(Debug, Clone, Serialize)]
pub struct TorqueEnvelope {
    pub(crate) max: Table1,
    pub(crate) min: Table1,
    pub max_speed_rad_s: f64,
}

impl TorqueEnvelope {
    pub fn load(path: &Path, max_speed_rad_s: f64) -> Result<Self> {
        let f = CsvFile::read(path)?;
        let w = f.column("speed_rad_s")?;
        let tmax = f.column("torque_max_nm")?;
        let tmin = f.column("torque_min_nm")?;
        for i in 0..w.len() {
            // Bounded: a torque of 1e308 made the power fit NaN (found by the fuzz).
            if !(tmax[i] > 0.0 && tmax[i] <= 1e5) || !(tmin[i] < 0.0 && tmin[i] >= -1e5) {
                return Err(ModelError::at_line(
                    path,
                    f.line_of(i),
                    "expected 0 < torque_max_nm <= 1e5 and -1e5 <= torque_min_nm < 0",
                ));
            }
        }
        let wrap = |r: std::result::Result<Table1, crate::table::TableError>| {
            r.map_err(|e| ModelError::at(path, None, Some("speed_rad_s"), e.to_string()))
        };
        Ok(TorqueEnvelope {
            max: wrap(Table1::new(w.clone(), tmax))?,
            min: wrap(Table1::new(w, tmin))?,
            max_speed_rad_s,
        })
    }

    /// Maximum (motoring) torque [Nm] at speed `w`; zero beyond the speed limit.
    pub fn t_max(&self, w: f64) -> f64 {
        if w.abs() > self.max_speed_rad_s {
            return 0.0;
        }
        self.max.eval(w.abs())
    }
    /// Minimum (generating, negative) torque [Nm] at speed `w`.
    pub fn t_min(&self, w: f64) -> f64 {
        if w.abs() > self.max_speed_rad_s {
            return 0.0;
        }
        self.min.eval(w.abs())
    }
    /// Overall peak torque (the box bound used by controllers).
    pub fn peak_torque(&self) -> f64 {
        self.max.max_y()
    }
    pub fn table(&self) -> (&[f64], &[f64]) {
        (self.max.xs(), self.max.ys())
    }
}
