//! Physical sanity checks on a loaded scenario, and the summary that
//! `scenarios list/show` prints.
//!
//! The loaders reject input they cannot parse; this module rejects traces that
//! parse but cannot be real traffic: time running backwards, negative speeds,
//! positions that do not follow from the recorded speeds (a teleport or a
//! wrong `x_origin`), a lead that never stops at a red light although the suite
//! has signals, any vehicle crossing a stop line on red, a signal off the
//! recorded road, and an ego starting ahead of its lead. Findings are data,
//! not errors: each has a [`Severity`]. Errors mean the trace cannot be used
//! (time backwards, negative speed, a teleport, an ego starting at or ahead of its
//! lead); warnings are unusual but valid traffic (a green wave where the lead never
//! stops at red, a red-light runner, a signal the recorded road never reaches).
//! `scenarios validate` fails on errors only, and prints each finding as a
//! sentence naming the file, the vehicle and the time ([`Finding::sentence`]).

use super::manifest::{load_scenario, read_manifest, ScenarioKind};
use super::{Phase, Scenario, Signal, Trajectory};
use crate::error::Result;
use serde::Serialize;
use std::fmt;
use std::path::Path;

/// Slack of the position check [m]: the FCD rounds x to 0.01 m (two samples
/// enter each step) plus margin for speed rounding.
pub const POS_SLACK_M: f64 = 0.05;
/// A stop counts as held by a signal when it happens this close upstream of it [m]
/// (a queue of ~20 cars)...
pub const QUEUE_REACH_M: f64 = 150.0;
/// ...and the signal was not green at some time in this window before the stop [s]
/// (deep in a queue a car may reach standstill just after the green returns).
pub const RED_MEMORY_S: f64 = 20.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Check {
    MonotoneTime,
    SpeedNonNegative,
    PositionIntegratesSpeed,
    LeadStopsAtRed,
    NoRedCrossing,
    EgoBehindLead,
    SignalOnRoad,
    /// A recorded run (`ego` names a recorded vehicle, `road_length_m` is given)
    /// must last until the lead reaches the road's end: a trace cut short ends the
    /// run early, with the ego never reaching the end.
    TraceReachesRoadEnd,
}

/// Whether a finding makes the scenario unusable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Severity {
    /// Unusual but valid: reported, never fails validation.
    Warning,
    /// The data cannot be used as a scenario.
    Error,
}

impl Check {
    pub fn severity(self) -> Severity {
        match self {
            Check::MonotoneTime
            | Check::SpeedNonNegative
            | Check::PositionIntegratesSpeed
            | Check::EgoBehindLead
            | Check::TraceReachesRoadEnd => Severity::Error,
            // Real traffic has green waves, red-light runners and signals past the
            // end of a recording: the closed loop handles all of them.
            Check::LeadStopsAtRed | Check::NoRedCrossing | Check::SignalOnRoad => Severity::Warning,
        }
    }
}

/// One problem found in a scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    pub check: Check,
    pub vehicle: Option<String>,
    pub time_s: Option<f64>,
    pub what: String,
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:?}]", self.check)?;
        if let Some(v) = &self.vehicle {
            write!(f, " vehicle `{v}`")?;
        }
        if let Some(t) = self.time_s {
            write!(f, " at t = {t:.2} s")?;
        }
        write!(f, ": {}", self.what)
    }
}

impl Finding {
    pub fn severity(&self) -> Severity {
        self.check.severity()
    }
    pub fn is_error(&self) -> bool {
        self.severity() == Severity::Error
    }
    /// `<file>: error: vehicle `v9` at t = 12.30 s: ... (check MonotoneTime)`.
    pub fn sentence(&self, file: &Path) -> String {
        let level = match self.severity() {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let mut out = format!("{}: {level}: ", file.display());
        if let Some(v) = &self.vehicle {
            out += &format!("vehicle `{v}`");
            out += if self.time_s.is_some() { " " } else { ": " };
        }
        if let Some(t) = self.time_s {
            out += &format!("at t = {t:.2} s: ");
        }
        out += &format!("{} (check {:?})", self.what, self.check);
        out
    }
}

/// Every finding on `sc` (errors and warnings); no errors means the scenario passes.
///
/// Position check, per sample step i → i+1 of every vehicle: the distance
/// driven must lie between what the lower and the higher of the two end speeds
/// give over the step, i.e. |Δx − v̄·Δt| ≤ ½·|Δv|·Δt + [`POS_SLACK_M`]. This
/// holds for SUMO's Euler update (Δx = v₊·Δt), its ballistic update and the
/// cycles' trapezoidal integration alike, and fails on any jump.
pub fn validate(sc: &Scenario) -> Vec<Finding> {
    let mut out = Vec::new();
    let lead_in_vehicles = sc.vehicles.contains_key(&sc.lead_id);
    let lead = std::iter::once((&sc.lead_id, &sc.lead)).filter(|_| !lead_in_vehicles);
    for (id, tr) in sc.vehicles.iter().chain(lead) {
        check_trajectory(id, tr, &mut out);
        for s in &sc.signals {
            red_crossings(id, tr, s, &mut out);
        }
    }
    if !sc.signals.is_empty() && red_stops(sc).is_empty() {
        out.push(Finding {
            check: Check::LeadStopsAtRed,
            vehicle: Some(sc.lead_id.clone()),
            time_s: None,
            what: format!(
                "the lead never stops at a red light although the scenario has {} signals \
                 ({} stops in all)",
                sc.signals.len(),
                sc.lead_stops()
            ),
        });
    }
    // A signal must lie on the recorded road (the loader checks `road_length_m`
    // only when the manifest gives it).
    let front = sc.vehicles.get(&sc.lead_id).unwrap_or(&sc.lead);
    let (lo, hi) = front
        .pos
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
            (a.min(p), b.max(p))
        });
    for s in &sc.signals {
        if !(lo..=hi).contains(&s.pos_m) {
            out.push(Finding {
                check: Check::SignalOnRoad,
                vehicle: None,
                time_s: None,
                what: format!(
                    "signal `{}` at {:.2} m is outside the lead's recorded road ({lo:.2}..{hi:.2} m)",
                    s.id, s.pos_m
                ),
            });
        }
    }
    let (lp, _) = sc.lead.at(sc.ego_start.time_s);
    if !(sc.ego_start.pos_m < lp) {
        out.push(Finding {
            check: Check::EgoBehindLead,
            vehicle: None,
            time_s: Some(sc.ego_start.time_s),
            what: format!(
                "the ego starts at {:.2} m, not behind the lead at {lp:.2} m",
                sc.ego_start.pos_m
            ),
        });
    }
    out
}

/// Loads the scenario at `manifest` and returns its summary and findings; `Err`
/// only when it cannot be loaded (bad input).
pub fn validate_path(manifest: &Path) -> Result<(Summary, Vec<Finding>)> {
    let sc = load_scenario(manifest)?;
    let m = read_manifest(manifest)?;
    let mut findings = validate(&sc);
    if m.kind == ScenarioKind::Sumo && m.ego.is_some() {
        if let Some(len) = m.road_length_m {
            findings.extend(road_end(&sc, len));
        }
    }
    Ok((summarize(&sc), findings))
}

/// How far short of the road's end [m] a recorded lead's last sample may be,
/// beyond the distance it drives in its last step: SUMO removes a vehicle once its
/// front passes the end, so the last sample lies within one step of it (found
/// 0.3..2.2 m short in the committed suites); a vehicle length of margin.
pub const ROAD_END_SLACK_M: f64 = 5.0;

/// [`Check::TraceReachesRoadEnd`] for a recorded run on a road of `road_length_m`:
/// the lead's front must leave the road in its last recorded step. A recording cut
/// at 59.9 s on an 1800 m road ends with the lead mid-road, and the closed loop
/// would end there too (a run that never reaches the end of the road).
pub fn road_end(sc: &Scenario, road_length_m: f64) -> Option<Finding> {
    let tr = &sc.lead;
    let n = tr.t.len();
    if n == 0 {
        return None;
    }
    let front = tr.pos[n - 1] + sc.lead_length_m;
    let last_step = if n > 1 {
        tr.t[n - 1] - tr.t[n - 2]
    } else {
        0.0
    };
    let reach = tr.speed[n - 1].max(0.0) * last_step + ROAD_END_SLACK_M;
    let short = road_length_m - front;
    (!(short <= reach)).then(|| Finding {
        check: Check::TraceReachesRoadEnd,
        vehicle: Some(sc.lead_id.clone()),
        time_s: Some(tr.t[n - 1]),
        what: format!(
            "the recording ends with the lead at {front:.2} m, {short:.2} m before the \
             road's end (road_length_m = {road_length_m}): the trace is cut short and the \
             ego would never reach the end of the road"
        ),
    })
}

fn check_trajectory(id: &str, tr: &Trajectory, out: &mut Vec<Finding>) {
    let finding = |check, t: f64, what: String| Finding {
        check,
        vehicle: Some(id.to_owned()),
        time_s: Some(t),
        what,
    };
    // Report the first failure of each kind per vehicle, with a count.
    let mut first: [Option<Finding>; 3] = [None, None, None];
    let mut count = [0usize; 3];
    let mut note = |k: usize, f: Finding| {
        count[k] += 1;
        first[k].get_or_insert(f);
    };
    for i in 0..tr.t.len() {
        let v = tr.speed[i];
        if !(v >= 0.0) {
            note(
                1,
                finding(Check::SpeedNonNegative, tr.t[i], format!("speed {v} m/s")),
            );
        }
        if i == 0 {
            continue;
        }
        let dt = tr.t[i] - tr.t[i - 1];
        if !(dt > 0.0) {
            let what = format!("time {} follows {}", tr.t[i], tr.t[i - 1]);
            note(0, finding(Check::MonotoneTime, tr.t[i], what));
            continue;
        }
        let dx = tr.pos[i] - tr.pos[i - 1];
        let (v0, v1) = (tr.speed[i - 1], tr.speed[i]);
        let err = (dx - 0.5 * (v0 + v1) * dt).abs();
        let tol = 0.5 * (v1 - v0).abs() * dt + POS_SLACK_M;
        if !(err <= tol) {
            let what = format!(
                "moved {dx:.3} m in {dt:.3} s at {v0:.2}..{v1:.2} m/s (off by {err:.3} m, \
                 tolerance {tol:.3} m)"
            );
            note(2, finding(Check::PositionIntegratesSpeed, tr.t[i], what));
        }
    }
    for (k, f) in first.into_iter().enumerate() {
        if let Some(mut f) = f {
            if count[k] > 1 {
                f.what += &format!(" (and {} more samples)", count[k] - 1);
            }
            out.push(f);
        }
    }
}

fn red_crossings(id: &str, tr: &Trajectory, s: &Signal, out: &mut Vec<Finding>) {
    for i in 1..tr.t.len() {
        let (x0, x1) = (tr.pos[i - 1], tr.pos[i]);
        if x0 < s.pos_m && s.pos_m <= x1 {
            // Red at both ends of the step: the front crossed the line on red
            // (a crossing on yellow, or on the step the light turned, is allowed).
            let red = |t| s.phase_at(t) == Some(Phase::Red);
            if red(tr.t[i - 1]) && red(tr.t[i]) {
                out.push(Finding {
                    check: Check::NoRedCrossing,
                    vehicle: Some(id.to_owned()),
                    time_s: Some(tr.t[i]),
                    what: format!("crosses signal `{}` at {:.2} m on red", s.id, s.pos_m),
                });
            }
        }
    }
}

/// The lead's stops held by a red light: (signal id, time, front position). A stop is
/// held when it is within [`QUEUE_REACH_M`] upstream of a signal that was not
/// green at some time in the [`RED_MEMORY_S`] before it.
pub fn red_stops(sc: &Scenario) -> Vec<(String, f64, f64)> {
    // the front bumper's trace (`sc.lead` is the rear bumper)
    let tr = sc.vehicles.get(&sc.lead_id).unwrap_or(&sc.lead);
    let mut out = Vec::new();
    let mut moving = false;
    for i in 0..tr.t.len() {
        let v = tr.speed[i];
        if v > 2.0 {
            moving = true;
        } else if v < 0.1 && moving {
            moving = false;
            let (t, x) = (tr.t[i], tr.pos[i]);
            for s in &sc.signals {
                let ahead = s.pos_m - x;
                let held = (0..=(2.0 * RED_MEMORY_S) as usize)
                    .map(|k| t - RED_MEMORY_S + 0.5 * k as f64)
                    .any(|ts| matches!(s.phase_at(ts), Some(Phase::Red | Phase::Yellow)));
                if (0.0..=QUEUE_REACH_M).contains(&ahead) && held {
                    out.push((s.id.clone(), t, x));
                }
            }
        }
    }
    out
}

/// What `scenarios list` and `scenarios show` print about one scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub id: String,
    /// From the ego's start to the lead's last sample [s].
    pub duration_s: f64,
    /// Lead distance over that time [m].
    pub distance_m: f64,
    /// All lead stops ([`Scenario::lead_stops`]) and those held by a red light.
    pub lead_stops: usize,
    pub lead_red_stops: usize,
    /// (id, stop-line position [m]) in road order.
    pub signals: Vec<(String, f64)>,
    /// Recorded vehicles other than the ego, and how many of them are connected.
    pub vehicles: usize,
    pub connected: usize,
    pub connected_share: f64,
    /// Lead speed range over the run [m/s].
    pub lead_speed_min_m_s: f64,
    pub lead_speed_max_m_s: f64,
    pub v2x_range_m: f64,
    pub seed: Option<u64>,
    pub sumo_version: Option<String>,
}

pub fn summarize(sc: &Scenario) -> Summary {
    let t0 = sc.ego_start.time_s;
    let speeds = sc
        .lead
        .t
        .iter()
        .zip(&sc.lead.speed)
        .filter(|(t, _)| **t >= t0 - 1e-9)
        .map(|(_, v)| *v);
    let (vmin, vmax) = speeds.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let vehicles = sc.vehicles.len();
    Summary {
        id: sc.id.clone(),
        duration_s: sc.duration_s(),
        distance_m: sc.lead_distance_m(),
        lead_stops: sc.lead_stops(),
        lead_red_stops: red_stops(sc).len(),
        signals: sc.signals.iter().map(|s| (s.id.clone(), s.pos_m)).collect(),
        vehicles,
        connected: sc.connected.len(),
        connected_share: sc.connected.len() as f64 / vehicles.max(1) as f64,
        lead_speed_min_m_s: vmin,
        lead_speed_max_m_s: vmax,
        v2x_range_m: sc.v2x_range_m,
        seed: sc.seed,
        sumo_version: sc.provenance.get("sumo_version").cloned(),
    }
}

impl Summary {
    /// Column titles for [`Summary::row`].
    pub fn header() -> String {
        format!(
            "{:<24} {:>8} {:>9} {:>6} {:>4} {:>8}  {:<6} {}",
            "scenario", "dur [s]", "dist [m]", "stops", "red", "signals", "CV", "lead v [m/s]"
        )
    }

    /// One line for `scenarios list`.
    pub fn row(&self) -> String {
        format!(
            "{:<24} {:>8.1} {:>9.0} {:>6} {:>4} {:>8}  {:>2}/{:<3} {:>5.1}..{:<5.1}",
            self.id,
            self.duration_s,
            self.distance_m,
            self.lead_stops,
            self.lead_red_stops,
            self.signals.len(),
            self.connected,
            self.vehicles,
            self.lead_speed_min_m_s,
            self.lead_speed_max_m_s
        )
    }
}

/// The `scenarios show` block.
impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.id)?;
        writeln!(f, "  duration      {:.1} s", self.duration_s)?;
        writeln!(f, "  lead distance {:.0} m", self.distance_m)?;
        writeln!(
            f,
            "  lead stops    {} ({} at red lights)",
            self.lead_stops, self.lead_red_stops
        )?;
        writeln!(
            f,
            "  lead speed    {:.2} .. {:.2} m/s",
            self.lead_speed_min_m_s, self.lead_speed_max_m_s
        )?;
        writeln!(
            f,
            "  connected     {} of {} vehicles ({:.0} %), V2X range {:.0} m",
            self.connected,
            self.vehicles,
            100.0 * self.connected_share,
            self.v2x_range_m
        )?;
        let sig: Vec<String> = self
            .signals
            .iter()
            .map(|(id, x)| format!("{id}@{x:.0}"))
            .collect();
        writeln!(f, "  signals       {}: {}", sig.len(), sig.join(" "))?;
        if let Some(s) = self.seed {
            writeln!(f, "  seed          {s}")?;
        }
        if let Some(v) = &self.sumo_version {
            writeln!(f, "  SUMO          {v}")?;
        }
        Ok(())
    }
}
