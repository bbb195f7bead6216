//! The lines of the solve-time CDF: per strategy label and vehicle, the sorted
//! solve times of the optimizing runs' cycles; pooled per base vehicle when a
//! sweep's variants would make more lines than a legend can tell apart.

use super::super::ReportData;
use super::select::{optimizing, time_limit_note, vehicle_label};
use crate::results::label;
use crate::results::RunRow;
use crate::table::{f64_col, str_col};
use std::collections::{BTreeMap, BTreeSet};

/// More lines than this, or more variants of one base vehicle per strategy
/// than dash patterns, and variants of one base vehicle are pooled.
pub const MAX_LINES: usize = 15;
const MAX_VARIANTS: usize = 3;

pub struct Series {
    pub label: String,
    /// The vehicle (or, pooled, the base vehicle): what the line style keys on.
    pub vehicle: String,
    /// The vehicle as the legend names it (`3sp` for the only three-gear one).
    pub variant: String,
    pub runs: usize,
    /// Vehicle variants pooled into this line (1 = not pooled).
    pub variants: usize,
    /// Sorted solve times [ms].
    pub times: Vec<f64>,
    /// ", 95 % of cycles time-limited" or "".
    pub time_limited: String,
}

impl Series {
    pub fn name(&self) -> String {
        format!("{}/{}", self.label, self.variant)
    }
    pub fn legend(&self) -> String {
        let runs = if self.runs == 1 { "run" } else { "runs" };
        let variants = if self.variants > 1 {
            format!("{} variants, ", self.variants)
        } else {
            String::new()
        };
        format!(
            "{} ({variants}{} {runs}{})",
            self.name(),
            self.runs,
            self.time_limited
        )
    }
}

/// The CDF's lines (name order) and whether variants were pooled.
pub fn series(data: &ReportData) -> (Vec<Series>, bool) {
    let runs: Vec<&RunRow> = data.rows.iter().filter(|r| r.ok && optimizing(r)).collect();
    let per_vehicle: BTreeSet<(String, &str, &str)> = runs
        .iter()
        .map(|r| (label(r), r.vehicle_base.as_str(), r.vehicle.as_str()))
        .collect();
    let mut per_base: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    for (l, base, _) in &per_vehicle {
        *per_base.entry((l.as_str(), *base)).or_default() += 1;
    }
    let pooled = per_vehicle.len() > MAX_LINES || per_base.values().any(|n| *n > MAX_VARIANTS);
    let mut groups: BTreeMap<(String, String), Vec<&RunRow>> = BTreeMap::new();
    for r in &runs {
        let v = if pooled {
            r.vehicle_base.clone()
        } else {
            r.vehicle.clone()
        };
        groups.entry((label(r), v)).or_default().push(r);
    }
    let mut times: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    if let Some(c) = &data.cycles {
        if let (Ok(keys), Ok(solve)) = (str_col(c, "key"), f64_col(c, "solve_s")) {
            for (k, t) in keys.iter().zip(solve) {
                times.entry(k.clone()).or_default().push(t * 1e3);
            }
        }
    }
    let out = groups
        .into_iter()
        .filter_map(|((label, vehicle), rs)| {
            let mut t: Vec<f64> = rs
                .iter()
                .flat_map(|r| times.get(&r.key))
                .flatten()
                .copied()
                .collect();
            t.sort_by(f64::total_cmp);
            let variants: BTreeSet<&str> = rs.iter().map(|r| r.vehicle.as_str()).collect();
            let variant = if pooled {
                vehicle.clone()
            } else {
                vehicle_label(data, &vehicle)
            };
            (!t.is_empty()).then(|| Series {
                label,
                vehicle,
                variant,
                runs: rs.len(),
                variants: variants.len(),
                times: t,
                time_limited: time_limit_note(rs.iter().copied()),
            })
        })
        .collect();
    (out, pooled)
}

/// The sorted sample's value at quantile q.
fn quantile(v: &[f64], q: f64) -> f64 {
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Pairs of lines so alike (every decile within 3 %) that one hides the other.
pub fn coinciding(st: &[Series]) -> Vec<(usize, usize)> {
    let deciles = |s: &Series| {
        (1..10)
            .map(|k| quantile(&s.times, k as f64 / 10.0))
            .collect::<Vec<_>>()
    };
    let d: Vec<Vec<f64>> = st.iter().map(deciles).collect();
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x.max(1e-9) / y.max(1e-9)).ln().abs() < 1.03f64.ln())
    };
    let mut out = Vec::new();
    for i in 0..st.len() {
        for j in i + 1..st.len() {
            if close(&d[i], &d[j]) {
                out.push((i, j));
            }
        }
    }
    out
}

#[cfg(test)]
#[path = "cdf_series_tests.rs"]
mod tests;
