//! The parsers a user can feed, each as the files it may damage and the loader
//! that reads them (the same entry points the CLI uses), with what a loaded
//! object must satisfy to count as a valid success rather than a silently wrong one.

use crate::fuzz::sanity;
use ecoshift_models::scenario::{manifest, validate};
use std::path::{Path, PathBuf};

/// What one case did (a panic is caught outside).
#[derive(Debug)]
pub enum Outcome {
    /// Loaded, and the object passes validation.
    Accepted,
    /// Refused with this message (which must name a file).
    Rejected(String),
    /// Loaded, but the object is invalid: a silent success with a wrong number.
    Wrong(String),
}

/// One parser under test.
pub struct Target {
    pub name: &'static str,
    /// Files (relative to the work dir) a case may damage.
    pub files: Vec<PathBuf>,
    pub load: fn(work: &Path, damaged: &Path) -> Outcome,
}

fn rejected(e: impl std::fmt::Display) -> Outcome {
    Outcome::Rejected(format!("{e:#}"))
}

fn scenario(work: &Path, damaged: &Path) -> Outcome {
    let dir = damaged.parent().unwrap_or(work);
    match manifest::load_scenario(&dir.join("manifest.toml")) {
        Err(e) => rejected(e),
        Ok(sc) => match sanity::scenario(&sc) {
            Some(w) => Outcome::Wrong(w),
            None => {
                let findings = validate::validate(&sc);
                match findings.iter().find(|f| f.is_error()) {
                    Some(f) => rejected(f.sentence(&sc.source)),
                    None => Outcome::Accepted,
                }
            }
        },
    }
}

fn vehicle(work: &Path, damaged: &Path) -> Outcome {
    // A damaged data file is read through the vehicle that uses it.
    let toml = if damaged.extension().is_some_and(|e| e == "toml") {
        damaged.to_owned()
    } else {
        work.join("vehicles/three-speed.toml")
    };
    match ecoshift_models::Vehicle::load(&toml) {
        Err(e) => rejected(e),
        Ok(v) => sanity::vehicle(&v).map_or(Outcome::Accepted, Outcome::Wrong),
    }
}

fn experiment(_work: &Path, damaged: &Path) -> Outcome {
    match crate::experiment::Experiment::load(damaged) {
        Err(e) => rejected(e),
        Ok(x) => sanity::experiment(&x).map_or(Outcome::Accepted, Outcome::Wrong),
    }
}

/// `settings/<kind>-<n>.toml`: a strategy settings file as `run --settings` reads it.
fn settings(_work: &Path, damaged: &Path) -> Outcome {
    let stem = damaged.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let kind = stem.rsplit_once('-').map_or(stem, |(k, _)| k);
    let Some(kind) = crate::registry::StrategyKind::all()
        .iter()
        .find(|k| k.name() == kind)
    else {
        return Outcome::Wrong(format!("fuzz setup: no strategy `{kind}`"));
    };
    match crate::registry::read_settings_file(
        damaged,
        *kind,
        &crate::sim::LoopSettings::default().grid(),
    ) {
        Err(e) => rejected(e),
        Ok(_) => Outcome::Accepted,
    }
}

fn recorded(_work: &Path, damaged: &Path) -> Outcome {
    match ecoshift_models::recorded::read(damaged) {
        Err(e) => rejected(e),
        Ok(r) => sanity::recorded(&r).map_or(Outcome::Accepted, Outcome::Wrong),
    }
}

fn results(work: &Path, _damaged: &Path) -> Outcome {
    crate::fuzz::results::check(work)
}

/// Every target, over the files copied into `work` by [`super::setup`].
pub fn all(work: &Path) -> Vec<Target> {
    let under = |dir: &str, ext: &str| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(work.join(dir))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| Path::new(dir).join(e.file_name()))
            .filter(|p| p.to_string_lossy().ends_with(ext))
            .collect();
        v.sort();
        v
    };
    let p = |s: &str| vec![PathBuf::from(s)];
    vec![
        Target {
            name: "scenario manifest",
            files: [
                "scenarios/paper-sumo/run-01/manifest.toml",
                "scenarios/cycles/udds/manifest.toml",
                // lead_changes and [perturbations] (the stress suite's fields)
                "scenarios/stress/cut-in/manifest.toml",
                "scenarios/stress/sensor-noise/manifest.toml",
            ]
            .map(PathBuf::from)
            .to_vec(),
            load: scenario,
        },
        Target {
            name: "SUMO FCD",
            files: p("scenarios/paper-sumo/run-01/fcd.xml.gz"),
            load: scenario,
        },
        Target {
            name: "tlsStates",
            files: p("scenarios/paper-sumo/run-01/tls.xml.gz"),
            load: scenario,
        },
        Target {
            name: "cycle CSV",
            files: under("scenarios/cycles/udds", ".csv"),
            load: scenario,
        },
        Target {
            name: "vehicle TOML",
            files: under("vehicles", ".toml"),
            load: vehicle,
        },
        Target {
            name: "motor map CSV",
            files: [
                "data/motors/id3_motor_map.csv",
                "data/motors/id3_motor_map_extra_points.csv",
                "data/motors/id3_motor_lossmap_toolbox.csv",
            ]
            .map(PathBuf::from)
            .to_vec(),
            load: vehicle,
        },
        Target {
            name: "envelope CSV",
            files: p("data/motors/id3_motor_envelope.csv"),
            load: vehicle,
        },
        Target {
            name: "OCV CSV",
            files: p("data/battery/id3_battery_cell_ocv.csv"),
            load: vehicle,
        },
        Target {
            name: "experiment TOML",
            files: under("experiments", ".toml"),
            load: experiment,
        },
        Target {
            name: "strategy settings TOML",
            files: under("settings", ".toml"),
            load: settings,
        },
        Target {
            name: "recorded-cycle JSON",
            files: under("benches/instances", ".json"),
            load: recorded,
        },
        Target {
            name: "results (report)",
            files: crate::fuzz::results::files(work),
            load: results,
        },
    ]
}
