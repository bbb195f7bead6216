//! The recorded instance set (`benches/instances/`): control cycles captured from
//! the closed loop, replayed by the work-count and instruction gates and by the
//! criterion benchmark (`cargo bench -p ecoshift --bench recorded`).
//!
//! * [`classify`]: the situation label of a cycle.
//! * [`record`]: `instances record` (closed loop, label, deterministic selection).
//! * here: `instances list` and `instances export` (the `miqp` problem of one
//!   recorded cycle as MPS or LP, for external solvers).

pub mod classify;
pub mod record;

use crate::results::Paths;
use anyhow::{anyhow, bail, Result};
use ecoshift_models::recorded::{self, RecordedCycle};
use ecoshift_models::Vehicle;
use std::path::{Path, PathBuf};

/// The committed set's directory.
pub fn default_dir(paths: &Paths) -> PathBuf {
    paths.root.join("benches/instances")
}

/// Every recorded cycle in `dir` (sorted by id), or an error naming the directory.
pub fn load(dir: &Path) -> Result<Vec<RecordedCycle>> {
    let set = recorded::read_dir(dir)?;
    if set.is_empty() {
        bail!(
            "{}: no recorded instances (run `ecoshift instances record`)",
            dir.display()
        );
    }
    Ok(set)
}

/// One recorded cycle by id.
pub fn find<'a>(set: &'a [RecordedCycle], id: &str) -> Result<&'a RecordedCycle> {
    set.iter().find(|r| r.id == id).ok_or_else(|| {
        anyhow!(
            "no recorded instance `{id}` (`ecoshift instances list` shows the {} there are)",
            set.len()
        )
    })
}

/// The table printed by `instances list`.
pub fn list_table(set: &[RecordedCycle]) -> String {
    let mut s = format!(
        "{:<28} {:<20} {:>6} {:>8} {:>8} {:>8} {:>7}\n",
        "id", "situation", "t [s]", "v [m/s]", "a [m/s2]", "gap [m]", "signals"
    );
    for r in set {
        let gap = r.lead.pos_m.first().copied().unwrap_or(f64::NAN) - r.ego.pos_m;
        s += &format!(
            "{:<28} {:<20} {:>6.0} {:>8.2} {:>8.2} {:>8.1} {:>7}\n",
            r.id,
            r.situation,
            r.ego.time_s,
            r.ego.speed_m_s,
            r.ego.accel_m_s2,
            gap,
            r.signals.len()
        );
    }
    let mut counts = std::collections::BTreeMap::<&str, usize>::new();
    for r in set {
        *counts.entry(r.situation.as_str()).or_default() += 1;
    }
    let summary: Vec<String> = counts.iter().map(|(k, v)| format!("{k} {v}")).collect();
    s += &format!("{} instances: {}\n", set.len(), summary.join(", "));
    s
}

/// The `miqp` problem (default settings merged with `settings`) of a recorded
/// cycle with `vehicle`, written as MPS or LP text.
pub fn export_text(
    rec: &RecordedCycle,
    vehicle: &Vehicle,
    settings: &toml::Table,
    lp: bool,
) -> Result<String> {
    let s = crate::registry::miqp_settings(settings, &crate::sim::LoopSettings::default().grid())
        .map_err(anyhow::Error::msg)?;
    let mp = ecoshift_strategies::mpc::build(&rec.plan_input(vehicle), s.as_ref())
        .map_err(|e| anyhow!("instance {}: {e}", rec.id))?;
    use ecoshift_strategies::export::{write_lp, write_mps};
    Ok(if lp {
        write_lp(&mp.problem)
    } else {
        write_mps(&mp.problem)
    })
}
