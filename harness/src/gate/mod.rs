//! Performance gates that do not depend on machine load: solver work counts
//! ([`work`]) and instruction counts under callgrind ([`instructions`]), both on
//! the recorded instance set and both against a committed baseline.
//!
//! What is replayed is data: `benches/gates.toml` lists the configurations
//! (strategy, settings preset, vehicle), so adding a backend is one `[[config]]`
//! entry plus `gate work --update`. Every replay builds a fresh strategy (no warm
//! start carried between instances) and replaces the recorded wall-clock budget by
//! `work.time_limit_s` (huge), so a solve ends on its own node / iteration limits
//! and the counts are the same on a loaded machine.

pub mod instructions;
pub mod work;

use crate::registry::StrategyKind;
use anyhow::{anyhow, bail, Context, Result};
use ecoshift_models::recorded::RecordedCycle;
use ecoshift_models::strategy::{Plan, Strategy};
use ecoshift_models::Vehicle;
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GateFile {
    pub work: WorkGate,
    pub instructions: InstructionGate,
    #[serde(rename = "config")]
    pub configs: Vec<GateConfig>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkGate {
    /// Recorded instances, relative to the repository root.
    pub instances: String,
    /// Baseline CSV, relative to the repository root.
    pub baseline: String,
    /// Fail when a configuration's total of any counter grows by more than this (relative).
    pub max_total_growth: f64,
    /// Fail when an instance's objective is worse than baseline by more than this,
    /// relative to max(|baseline|, 1).
    pub objective_rel_tol: f64,
    /// Time limit given to every replayed solve [s] (replaces the recorded 1 s).
    pub time_limit_s: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstructionGate {
    pub baseline: String,
    /// Fail when a (config, instance) instruction count grows by more than this (relative).
    pub max_growth: f64,
    /// Recorded instance ids measured (one solve each per configuration).
    pub instances: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GateConfig {
    /// Unique name used in the baselines, e.g. `miqp-three-speed`.
    pub name: String,
    pub strategy: StrategyKind,
    /// A short label of what `settings` changes, for people.
    #[serde(default)]
    pub preset: String,
    /// Vehicle name (vehicles/<name>.toml).
    pub vehicle: String,
    /// The strategy's settings table (merged over its defaults, as in experiments).
    #[serde(default)]
    pub settings: toml::Table,
    /// Present = measured by the instruction gate, with this table merged over
    /// `settings` (e.g. a smaller node limit, since callgrind is ~50x slower).
    #[serde(default)]
    pub instructions: Option<toml::Table>,
}

impl GateFile {
    pub fn load(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let f: GateFile = toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let mut seen = std::collections::BTreeSet::new();
        for c in &f.configs {
            if !seen.insert(c.name.as_str()) {
                bail!("{}: config `{}` appears twice", path.display(), c.name);
            }
            if c.strategy == StrategyKind::Dp {
                bail!(
                    "{}: config `{}`: `dp` reads the true future (oracle) and cannot replay a recorded cycle",
                    path.display(),
                    c.name
                );
            }
            c.build(false)
                .map_err(|e| anyhow!("{}: config `{}`: {e}", path.display(), c.name))?;
            if c.instructions.is_some() {
                c.build(true)
                    .map_err(|e| anyhow!("{}: config `{}`: {e}", path.display(), c.name))?;
            }
        }
        let w = &f.work;
        if !(w.max_total_growth >= 0.0 && w.objective_rel_tol >= 0.0 && w.time_limit_s > 0.0) {
            bail!(
                "{}: [work] thresholds must be >= 0 and time_limit_s > 0",
                path.display()
            );
        }
        if !(f.instructions.max_growth >= 0.0) {
            bail!("{}: [instructions] max_growth must be >= 0", path.display());
        }
        Ok(f)
    }

    pub fn config(&self, name: &str) -> Result<&GateConfig> {
        self.configs.iter().find(|c| c.name == name).ok_or_else(|| {
            let names: Vec<_> = self.configs.iter().map(|c| c.name.as_str()).collect();
            anyhow!("no gate config `{name}` (have: {})", names.join(", "))
        })
    }
}

impl GateConfig {
    /// A fresh strategy; `for_instructions` merges the `instructions` table over `settings`.
    pub fn build(
        &self,
        for_instructions: bool,
    ) -> Result<Box<dyn Strategy>, ecoshift_strategies::Error> {
        let mut table = self.settings.clone();
        if for_instructions {
            if let Some(over) = &self.instructions {
                crate::registry::merge_tables(&mut table, over);
            }
        }
        // Recorded instances come from loops on the default (paper) grid.
        self.strategy
            .build(&table, &crate::sim::LoopSettings::default().grid())
    }
}

/// One replayed solve: `prepare` then `plan` on a fresh strategy, with the
/// harness's plan check (an unusable plan counts as a numerical failure).
pub fn replay(
    strategy: &mut dyn Strategy,
    rec: &RecordedCycle,
    vehicle: &Vehicle,
    time_limit_s: f64,
) -> Plan {
    let mut input = rec.plan_input(vehicle);
    input.time_limit_s = time_limit_s;
    strategy.prepare(&input);
    let mut plan = strategy.plan(&input);
    if !crate::sim::plan_is_usable(&plan, vehicle.n_gears()) && plan.status.is_success() {
        plan.status = ecoshift_models::strategy::SolveStatus::NumericalFailure;
    }
    plan
}
