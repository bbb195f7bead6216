//! Recorded control cycles: the exact input one `Strategy::plan` call saw in the
//! closed loop (ego state, predicted lead, signals, time limit), saved so that any
//! strategy, backend or solver can be re-run on it outside the loop.
//!
//! A recorded cycle does not name a vehicle: the same cycle is replayed with each
//! vehicle file, so work counts and objectives separate the transmission from the
//! solver. It holds only what the controller could know at that time (never the
//! scenario's future), so replaying it needs no oracle.
//!
//! Files are JSON (`benches/instances/*.json`); [`write`] is atomic.

use crate::error::{ModelError, Result};
use crate::plant::EgoState;
use crate::prediction::{LeadPrediction, SignalObs};
use crate::strategy::PlanInput;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const FORMAT_VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedCycle {
    pub format_version: u32,
    /// Stable name, e.g. `paper-sumo-run-03-c0042`.
    pub id: String,
    /// `<suite>/<run>` the cycle came from.
    pub scenario: String,
    /// Control-cycle index in that run.
    pub cycle: usize,
    /// What the ego was doing: `red-light-approach`, `stop`, `launch`, `cruise`,
    /// `braking`, `following`.
    pub situation: String,
    /// Vehicle file and strategy of the closed loop it was captured from.
    pub captured_with: String,
    pub ego: EgoState,
    pub lead: LeadPrediction,
    pub signals: Vec<SignalObs>,
    pub time_limit_s: f64,
}

impl RecordedCycle {
    /// Capture `input`, the `cycle`-th plan call of a closed loop on
    /// `scenario` (`<suite>/<run>`); the id is `<suite>-<run>-cNNNN`.
    pub fn capture(
        input: &PlanInput<'_>,
        scenario: &str,
        cycle: usize,
        situation: &str,
        captured_with: &str,
    ) -> Self {
        RecordedCycle {
            format_version: FORMAT_VERSION,
            id: format!("{}-c{cycle:04}", scenario.replace('/', "-")),
            scenario: scenario.into(),
            cycle,
            situation: situation.into(),
            captured_with: captured_with.into(),
            ego: input.ego,
            lead: input.lead.clone(),
            signals: input.signals.to_vec(),
            time_limit_s: input.time_limit_s,
        }
    }

    /// The `plan` input for this cycle with `vehicle` (no oracle).
    pub fn plan_input<'a>(&'a self, vehicle: &'a Vehicle) -> PlanInput<'a> {
        PlanInput {
            ego: self.ego,
            lead: &self.lead,
            vehicle,
            signals: &self.signals,
            time_limit_s: self.time_limit_s,
            oracle: None,
        }
    }

    fn validate(&self, path: &Path) -> Result<()> {
        let bad = |field: &str, what: String| Err(ModelError::at_field(path, field, what));
        if self.format_version != FORMAT_VERSION {
            return bad(
                "format_version",
                format!("{} (expected {FORMAT_VERSION})", self.format_version),
            );
        }
        if self.lead.len() < 2 || !self.lead.is_finite() {
            return bad("lead", "at least 2 finite points expected".into());
        }
        if self.lead.speed_m_s.len() != self.lead.len()
            || self.lead.sigma_pos_m.len() != self.lead.len()
        {
            return bad(
                "lead",
                "pos_m, speed_m_s and sigma_pos_m of equal length expected".into(),
            );
        }
        let e = &self.ego;
        if ![e.time_s, e.pos_m, e.speed_m_s, e.accel_m_s2, e.soc]
            .iter()
            .all(|v| v.is_finite())
        {
            return bad("ego", "finite values expected".into());
        }
        if !(self.time_limit_s > 0.0) {
            return bad(
                "time_limit_s",
                format!("{} (expected > 0)", self.time_limit_s),
            );
        }
        Ok(())
    }
}

/// Read and validate one recorded cycle.
pub fn read(path: &Path) -> Result<RecordedCycle> {
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::io(path, e))?;
    let rec: RecordedCycle = serde_json::from_str(&text)
        .map_err(|e| ModelError::at_line(path, e.line(), e.to_string()))?;
    rec.validate(path)?;
    Ok(rec)
}

/// Every `*.json` in `dir`, sorted by file name (so order is deterministic).
pub fn read_dir(dir: &Path) -> Result<Vec<RecordedCycle>> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| ModelError::io(dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    paths.iter().map(|p| read(p)).collect()
}

/// Write atomically (temporary file in the same directory, then rename).
pub fn write(path: &Path, rec: &RecordedCycle) -> Result<()> {
    let text = serde_json::to_string_pretty(rec).map_err(|e| ModelError::Invalid {
        path: path.into(),
        line: None,
        field: None,
        what: e.to_string(),
    })?;
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, text).map_err(|e| ModelError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| ModelError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> RecordedCycle {
        RecordedCycle {
            format_version: FORMAT_VERSION,
            id: "t".into(),
            scenario: "s/r".into(),
            cycle: 3,
            situation: "cruise".into(),
            captured_with: "follower single-speed".into(),
            ego: EgoState {
                time_s: 3.0,
                pos_m: 10.0,
                speed_m_s: 5.0,
                accel_m_s2: 0.0,
                soc: 0.8,
                gear: 0,
            },
            lead: LeadPrediction {
                t0_s: 3.0,
                dt_s: 0.2,
                pos_m: vec![30.0, 31.0],
                speed_m_s: vec![5.0, 5.0],
                sigma_pos_m: vec![0.0, 0.1],
                source: "constant-speed".into(),
            },
            signals: vec![],
            time_limit_s: 1.0,
        }
    }

    #[test]
    fn round_trips_and_rejects_bad_fields() {
        let tmp = tempfile::Builder::new()
            .prefix("ecoshift-rec-")
            .tempdir()
            .unwrap();
        let dir = tmp.path().join("rec");
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.json");
        write(&p, &sample()).unwrap();
        assert_eq!(read(&p).unwrap(), sample());
        assert_eq!(read_dir(&dir).unwrap().len(), 1);
        let mut bad = sample();
        bad.time_limit_s = 0.0;
        write(&p, &bad).unwrap();
        let msg = read(&p).unwrap_err().to_string();
        assert!(msg.contains("time_limit_s"), "{msg}");
        std::fs::write(&p, "{\"format_version\": 1,\n \"nope\": 2}").unwrap();
        let msg = read(&p).unwrap_err().to_string();
        assert!(msg.contains("a.json:2"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
