//! Whether a run's files in `results/<exp>/runs/<key>/` can be trusted on resume.
//!
//! `summary.json` is written last and names the SHA-256 of every table written
//! before it (`files`) and of its own row (`row_sha256`), so a resume detects not only a missing summary (a kill
//! mid-run) but a truncated or corrupted summary or Parquet file (a full disk, a
//! damaged copy, a hand edit): such a run is redone, with a warning naming the file.
//! Summaries from before `files` existed are checked by reading their tables.
//! [`completed_runs`] (for the runner) and [`read_summaries`] (for the report)
//! read only the runs that check out.

use crate::results::{file, Paths, ResultsDir, RunRow};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// What resume finds for one run.
#[derive(Debug)]
pub enum RunState {
    /// A summary whose tables all check out.
    Complete(Box<RunRow>),
    /// No summary: the run never finished.
    Missing,
    /// Files that cannot be trusted; the reason names the file.
    Corrupt(String),
}

/// The hash `summary.json` records for a table's bytes.
pub fn digest(bytes: &[u8]) -> String {
    format!("{:x}", Sha256::digest(bytes))
}

/// The digest of a row as read back from JSON: the row serialized after one
/// round trip, so the writer and any later reader hash the same text (float
/// parsing is a function of the digits written).
pub fn row_digest(row: &RunRow) -> anyhow::Result<String> {
    let back: RunRow = serde_json::from_str(&serde_json::to_string(row)?)?;
    Ok(digest(serde_json::to_string(&back)?.as_bytes()))
}

/// The safety columns (`[loop] safety_filter`, issue 18) as a row read from an
/// older summary serializes them: their defaults, where serde puts them.
const SAFETY_FILTER_FIELD: &str = ",\"safety_filter\":false";
const SAFETY_METRICS_TAIL: &str = ",\"below_d_min_s\":0.0,\"below_half_d_min_s\":0.0,\"safety_interventions\":0,\"safety_cycles\":0,\"red_crossings\":0}";

/// `text` (a serialized row) as the writer before the safety columns wrote it, so
/// results benched before them keep their digests (and are not redone).
pub fn before_safety_columns(text: &str) -> String {
    let t = text.replacen(SAFETY_FILTER_FIELD, "", 1);
    match t.strip_suffix(SAFETY_METRICS_TAIL) {
        Some(head) => format!("{head}}}"),
        None => t,
    }
}

/// The tables a summary vouches for: file name -> SHA-256 of its bytes.
pub type FileDigests = BTreeMap<String, String>;

/// Checks a gathered table against `tables.json` (written by the gather); a
/// folder without `tables.json` (gathered before it existed) is not checked.
pub fn check_gathered(dir: &Path, name: &str) -> anyhow::Result<()> {
    let index = dir.join(file::TABLES);
    let Ok(text) = std::fs::read(&index) else {
        return Ok(());
    };
    let digests: FileDigests = serde_json::from_slice(&text)
        .map_err(|e| anyhow::anyhow!("{}: not a table index: {e}", index.display()))?;
    let Some(want) = digests.get(name) else {
        return Ok(());
    };
    let f = dir.join(name);
    let bytes = std::fs::read(&f).map_err(|e| anyhow::anyhow!("{}: {e}", f.display()))?;
    if digest(&bytes) != *want {
        anyhow::bail!(
            "{}: contents differ from the SHA-256 in tables.json (damaged); `bench <experiment> --gather` rebuilds it",
            f.display()
        );
    }
    Ok(())
}

/// Checks the run in `dir`, whose key must be `key`.
pub fn check_run(dir: &Path, key: &str) -> RunState {
    let summary = dir.join(file::SUMMARY);
    let text = match std::fs::read(&summary) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return RunState::Missing,
        Err(e) => return RunState::Corrupt(format!("{}: cannot read: {e}", summary.display())),
    };
    let value: serde_json::Value = match serde_json::from_slice(&text) {
        Ok(v) => v,
        Err(e) => return RunState::Corrupt(format!("{}: not valid JSON: {e}", summary.display())),
    };
    let files: Option<FileDigests> = match value.get("files") {
        None => None,
        Some(f) => match serde_json::from_value(f.clone()) {
            Ok(f) => Some(f),
            Err(e) => {
                return RunState::Corrupt(format!("{}: field `files`: {e}", summary.display()))
            }
        },
    };
    let row_sha = value
        .get("row_sha256")
        .map(|v| v.as_str().unwrap_or_default().to_owned());
    let pre_safety_schema = value.get("safety_interventions").is_none();
    let row: RunRow = match serde_json::from_value(value) {
        Ok(r) => r,
        Err(e) => {
            return RunState::Corrupt(format!("{}: not a run summary: {e}", summary.display()))
        }
    };
    if let Some(want) = row_sha {
        let text = serde_json::to_string(&row).unwrap_or_default();
        // A row written before the safety columns existed hashes as it was written.
        let text = if pre_safety_schema {
            before_safety_columns(&text)
        } else {
            text
        };
        if digest(text.as_bytes()) != want {
            return RunState::Corrupt(format!(
                "{}: the row differs from its `row_sha256` (edited or corrupted)",
                summary.display()
            ));
        }
    }
    if row.key != key {
        return RunState::Corrupt(format!(
            "{}: field `key` is `{}`, expected `{key}`",
            summary.display(),
            row.key
        ));
    }
    let problem = match &files {
        Some(files) => files.iter().find_map(|(name, want)| {
            let f = dir.join(name);
            match std::fs::read(&f) {
                Ok(bytes) if digest(&bytes) == *want => None,
                Ok(_) => Some(format!(
                    "{}: contents differ from the SHA-256 in summary.json (truncated or corrupted)",
                    f.display()
                )),
                Err(e) => Some(format!("{}: {e}", f.display())),
            }
        }),
        None => [file::STEPS_PARQUET, file::CYCLES_PARQUET]
            .iter()
            .map(|n| dir.join(n))
            .filter(|f| row.ok || f.exists())
            .find_map(|f| {
                crate::table::read_parquet(&f)
                    .err()
                    .map(|e| format!("{e:#}"))
            }),
    };
    match problem {
        Some(p) => RunState::Corrupt(p),
        None => RunState::Complete(Box::new(row)),
    }
}

/// The completed runs among `keys`, and the keys that need running: no summary,
/// or files that fail [`check_run`] (each reported as a warning).
pub fn completed_runs(paths: &Paths, exp: &str, keys: &[String]) -> (Vec<RunRow>, Vec<String>) {
    let mut done = Vec::new();
    let mut todo = Vec::new();
    for k in keys {
        match check_run(ResultsDir::new(paths, exp).run(k).path(), k) {
            RunState::Complete(row) => done.push(*row),
            RunState::Missing => todo.push(k.clone()),
            RunState::Corrupt(why) => {
                tracing::warn!("{why}; the run will be redone");
                todo.push(k.clone());
            }
        }
    }
    (done, todo)
}

/// Reads every completed run's summary of an experiment. A run whose files fail
/// [`check_run`] is an error naming the file (a report must not
/// show damaged numbers); a run without a summary is skipped.
pub fn read_summaries(paths: &Paths, exp: &str) -> anyhow::Result<Vec<RunRow>> {
    let dir = ResultsDir::new(paths, exp).runs();
    let mut rows = Vec::new();
    let Ok(rd) = std::fs::read_dir(&dir) else {
        return Ok(rows);
    };
    for e in rd.flatten().filter(|e| e.path().is_dir()) {
        let key = e.file_name().to_string_lossy().into_owned();
        match check_run(&e.path(), &key) {
            RunState::Complete(row) => rows.push(*row),
            RunState::Missing => {}
            RunState::Corrupt(why) => {
                anyhow::bail!("{why}; run `bench {exp}` to redo the run")
            }
        }
    }
    rows.sort_by(|a: &RunRow, b| a.key.cmp(&b.key));
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_written_before_the_safety_columns_keep_their_digest() {
        let new = r#"{"experiment":"e","key":"k","scenario":"s/r","suite":"s","strategy":"follower","preset":"default","vehicle":"v","vehicle_base":"v","overrides":"{}","predictor":"p","oracle":false,"seed":0,"settings_hash":"h","ok":true,"error":"","wall_s":1.5,"safety_filter":false,"energy_wh":1.0,"distance_m":2.0,"wh_per_km":3.0,"delta_soc":0.0,"duration_s":4.0,"min_gap_m":5.0,"min_headway_s":6.0,"violation_s":0.0,"collisions":0,"rms_accel_m_s2":0.1,"rms_jerk_m_s3":0.2,"gear_shifts":1,"final_gap_m":7.0,"friction_energy_wh":0.0,"n_cycles":3,"solve_mean_ms":1.0,"solve_p50_ms":1.0,"solve_p95_ms":1.0,"solve_p99_ms":1.0,"solve_max_ms":1.0,"build_mean_ms":0.0,"over_budget":0,"fallbacks":0,"statuses":"rule=3","mccormick_gap_p50_w":null,"mccormick_gap_max_w":null,"nodes_total":0,"iterations_total":0,"below_d_min_s":0.0,"below_half_d_min_s":0.0,"safety_interventions":0,"safety_cycles":0,"red_crossings":0}"#;
        let row: RunRow = serde_json::from_str(new).unwrap();
        assert_eq!(
            serde_json::to_string(&row).unwrap(),
            new,
            "the fixture is the current schema"
        );
        // The old writer's text: the same row without the five columns.
        let old = before_safety_columns(new);
        assert!(!old.contains("safety") && !old.contains("below_") && !old.contains("red_"));
        let back: RunRow = serde_json::from_str(&old).unwrap();
        assert_eq!(
            before_safety_columns(&serde_json::to_string(&back).unwrap()),
            old
        );
        // A row with real safety figures is never rewritten.
        let real = new.replace("\"safety_interventions\":0", "\"safety_interventions\":4");
        assert_eq!(
            before_safety_columns(&real),
            real.replacen(SAFETY_FILTER_FIELD, "", 1)
        );
    }
}
