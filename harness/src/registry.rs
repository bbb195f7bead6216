//! Names to implementations: which strategies and predictors the harness can run.
//!
//! Strategies and predictors are chosen through these enums (by their kebab-case
//! names in experiment files and on the command line). Tests over all strategies
//! iterate over [`StrategyKind::all`] (`tests/loop_grid.rs`) or, for one test per
//! strategy, use `every_strategy!` in `tests/lib.rs`, which the compiler checks
//! against this enum (`tests/closed_loop.rs`). What the harness needs to know of
//! a strategy (its name, whether it optimizes, its cost for shard planning, how
//! to build it) is one exhaustive `match` here per property.

use ecoshift_models::grid::LoopGrid;
use ecoshift_models::prediction::Predictor;
use ecoshift_models::scenario::Scenario;
use ecoshift_models::strategy::Strategy;
use ecoshift_models::{ModelError, Vehicle};
use ecoshift_prediction::{
    CfRollout, ConstantAcceleration, ConstantSpeed, Degraded, Oracle, PredictionError, PwConfig,
    UkfPw,
};
use ecoshift_strategies::dp::{Dp, DpSettings};
use ecoshift_strategies::dp_mpc::{DpMpc, DpMpcSettings};
use ecoshift_strategies::enumerate::{Enum, EnumSettings};
use ecoshift_strategies::external::{External, ExternalSettings};
use ecoshift_strategies::follower::{scheduled_gear, Follower, FollowerSettings};
use ecoshift_strategies::miqp::Miqp;
use ecoshift_strategies::mpc::MpcSettings;
use ecoshift_strategies::nmpc::{Nmpc, NmpcSettings, RelaxedNmpc, RelaxedNmpcSettings};
use ecoshift_strategies::settings::{resolve, Resolved, StrategySettings};
use ecoshift_strategies::Error as StrategyError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum StrategyKind {
    /// IDM car following with a conventional shift schedule (non-eco reference).
    Follower,
    /// The paper's MIQP (big-M gears, SOS2, McCormick) by branch-and-bound.
    Miqp,
    /// Gear enumeration: constant and one-shift schedules, each a fixed-gear MIQP.
    Enum,
    /// The paper's baseline: fixed-ratio nonlinear MPC (exact w T, no McCormick), by SQP.
    Nmpc,
    /// NMPC with the ratio relaxed to a continuous variable; applies the better neighbour gear.
    RelaxedNmpc,
    /// Offline dynamic programming with the true lead: the energy bound (oracle).
    Dp,
    /// Receding-horizon DP on the predicted lead (plant models, a gear per stage).
    DpMpc,
    /// Any program as a controller, over the protocol of docs/protocol.md.
    External,
}

impl StrategyKind {
    /// Every registered strategy, in declaration order: derived from the enum
    /// (clap's `ValueEnum`), so there is no hand-kept list to forget.
    pub fn all() -> &'static [StrategyKind] {
        <StrategyKind as clap::ValueEnum>::value_variants()
    }

    pub fn name(self) -> &'static str {
        match self {
            StrategyKind::Follower => "follower",
            StrategyKind::Miqp => "miqp",
            StrategyKind::Enum => "enum",
            StrategyKind::Nmpc => "nmpc",
            StrategyKind::RelaxedNmpc => "relaxed-nmpc",
            StrategyKind::Dp => "dp",
            StrategyKind::DpMpc => "dp-mpc",
            StrategyKind::External => "external",
        }
    }

    /// The kind a results row names (its `strategy` column).
    pub fn from_name(name: &str) -> Option<StrategyKind> {
        Self::all().iter().copied().find(|k| k.name() == name)
    }

    /// Whether the strategy solves an optimization problem each cycle: the
    /// rule-based follower plans in microseconds, so solve-time comparisons
    /// (profiles, CDFs) leave it out.
    pub fn optimizes(self) -> bool {
        self != StrategyKind::Follower
    }

    /// Estimated CPU seconds per simulated second (1 s control period), for
    /// shard and Slurm planning: a run's wall time over its simulated time in
    /// `bench all` (`results/paper/runs.csv`, 2-core Xeon), loop overhead
    /// (predictor, plant) included. Time-limited strategies are charged their
    /// 1 s budget, and so is `external`, whose cost is the user's (a safe
    /// overestimate).
    pub fn cost_per_simulated_s(self) -> f64 {
        match self {
            StrategyKind::Follower => 0.0014,
            StrategyKind::DpMpc => 0.004,
            StrategyKind::Dp => 0.0045,
            StrategyKind::Nmpc => 0.008,
            StrategyKind::RelaxedNmpc => 0.013,
            StrategyKind::Miqp | StrategyKind::Enum | StrategyKind::External => 1.0,
        }
    }

    /// Builds the strategy on the loop's grid: `settings` is the experiment's TOML
    /// table for it (empty = defaults, which take the grid and spacing from
    /// `grid`); every value is checked here, once ([`resolve`]), so a bad one is
    /// an error when the experiment loads, naming the field.
    pub fn build(
        self,
        settings: &toml::Table,
        grid: &LoopGrid,
    ) -> Result<Box<dyn Strategy>, StrategyError> {
        let name = self.name();
        Ok(match self {
            StrategyKind::Follower => Box::new(Follower::new(on_grid(
                FollowerSettings::default(),
                settings,
                grid,
                name,
            )?)),
            StrategyKind::Miqp => Box::new(Miqp::new(miqp_settings(settings, grid)?)),
            StrategyKind::Enum => Box::new(Enum::new(on_grid(
                EnumSettings::default(),
                settings,
                grid,
                name,
            )?)),
            StrategyKind::Nmpc => Box::new(Nmpc::new(on_grid(
                NmpcSettings::default(),
                settings,
                grid,
                name,
            )?)),
            StrategyKind::RelaxedNmpc => Box::new(RelaxedNmpc::new(on_grid(
                RelaxedNmpcSettings::default(),
                settings,
                grid,
                name,
            )?)),
            StrategyKind::Dp => {
                // `base = "coarse" | "fine"` picks the grid preset the other keys override.
                let mut table = settings.clone();
                let base = match table.remove("base").as_ref().and_then(|v| v.as_str()) {
                    None | Some("coarse") => DpSettings::coarse(),
                    Some("fine") => DpSettings::fine(),
                    Some(other) => {
                        return Err(StrategyError::setting(
                            "base",
                            format!("expected \"coarse\" or \"fine\", found \"{other}\""),
                        )
                        .in_strategy(name))
                    }
                };
                Box::new(Dp::new(on_grid(base, &table, grid, name)?))
            }
            StrategyKind::DpMpc => Box::new(
                DpMpc::new(dp_mpc_settings(settings, grid)?).map_err(|e| e.in_strategy(name))?,
            ),
            StrategyKind::External => {
                let s: ExternalSettings = merged(ExternalSettings::default(), settings, name)?;
                s.validate().map_err(|e| e.in_strategy(name))?;
                Box::new(External::new(s, *grid))
            }
        })
    }
}

/// A strategy settings file (`run --settings`): TOML whose table `kind` accepts.
/// Errors name the file, and the line for TOML syntax errors.
pub fn read_settings_file(
    path: &std::path::Path,
    kind: StrategyKind,
    grid: &LoopGrid,
) -> anyhow::Result<toml::Table> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        let line = ecoshift_models::error::toml_error_line(&text, &e).unwrap_or(0);
        anyhow::anyhow!("{}:{line}: {}", path.display(), e.message())
    })?;
    kind.build(&table, grid)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(table)
}

/// `dp-mpc` settings from an experiment table: `base` names a preset
/// (`default`, `coarse`, `fine`, `paper-fit`) the other keys override; resolved
/// on the loop.
pub fn dp_mpc_settings(
    table: &toml::Table,
    grid: &LoopGrid,
) -> Result<Resolved<DpMpcSettings>, StrategyError> {
    let mut table = table.clone();
    let bad_base = |reason: String| StrategyError::setting("base", reason).in_strategy("dp-mpc");
    let base = match table.remove("base") {
        None => DpMpcSettings::default(),
        Some(toml::Value::String(name)) => DpMpcSettings::preset(&name).ok_or_else(|| {
            bad_base(format!(
                "expected one of {:?}, found \"{name}\"",
                DpMpcSettings::PRESETS
            ))
        })?,
        Some(other) => return Err(bad_base(format!("expected a preset name, found {other}"))),
    };
    on_grid(base, &table, grid, "dp-mpc")
}

/// `miqp` settings from an experiment table, resolved on the loop.
pub fn miqp_settings(
    table: &toml::Table,
    grid: &LoopGrid,
) -> Result<Resolved<MpcSettings>, StrategyError> {
    on_grid(MpcSettings::default(), table, grid, "miqp")
}

/// The defaults with the experiment's table merged over them, resolved on the
/// loop's grid: the one place settings meet the loop (an explicit grid may only
/// be shorter, coarser or more cautious; [`ecoshift_strategies::settings`]).
fn on_grid<T: Serialize + DeserializeOwned + StrategySettings>(
    defaults: T,
    overrides: &toml::Table,
    grid: &LoopGrid,
    what: &'static str,
) -> Result<Resolved<T>, StrategyError> {
    let s = merged(defaults, overrides, what)?;
    resolve(s, grid).map_err(|e| e.in_strategy(what))
}

/// `over` merged into `base`: nested tables key by key, any other value replaces
/// (or adds) the key. Optional fields serialize to nothing, so an override of
/// one is inserted and its type decides.
pub(crate) fn merge_tables(base: &mut toml::Table, over: &toml::Table) {
    for (k, v) in over {
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// Settings = the defaults with the experiment's table merged over them (nested
/// tables merge key by key), so a preset names only what it changes.
fn merged<T: Serialize + DeserializeOwned>(
    defaults: T,
    overrides: &toml::Table,
    what: &'static str,
) -> Result<T, StrategyError> {
    // A value of the wrong type or shape: toml's message names the key.
    let shape = |e: &dyn std::fmt::Display| StrategyError::Shape(e.to_string()).in_strategy(what);
    let mut base = toml::Table::try_from(&defaults).map_err(|e| shape(&e))?;
    merge_tables(&mut base, overrides);
    let out: T = toml::Value::Table(base).try_into().map_err(|e| shape(&e))?;
    // Reject keys the settings type silently ignored (typos).
    fn unknown(known: &toml::Table, over: &toml::Table, path: &str) -> Option<String> {
        over.iter().find_map(|(k, v)| match (known.get(k), v) {
            (None, _) => Some(format!("{path}{k}")),
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => {
                unknown(a, b, &format!("{path}{k}."))
            }
            _ => None,
        })
    }
    let known = toml::Table::try_from(&out).map_err(|e| shape(&e))?;
    match unknown(&known, overrides, "") {
        Some(k) => Err(StrategyError::Shape(format!("unknown field `{k}`")).in_strategy(what)),
        None => Ok(out),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum PredictorKind {
    /// Payne–Whitham traffic model + unscented Kalman filter (the paper's predictor;
    /// parameters in prediction/config/pw.toml, mirrored by `PwConfig::default`).
    UkfPw,
    ConstantSpeed,
    ConstantAcceleration,
    /// The observed vehicles ahead (lead, connected) rolled forward by IDM with
    /// parameters estimated online, stopping at closed stop lines (SPaT).
    CfRollout,
    /// The true future: an explicitly labelled oracle, for ablations.
    Oracle,
}

impl PredictorKind {
    pub fn name(self) -> &'static str {
        match self {
            PredictorKind::UkfPw => "ukf-pw",
            PredictorKind::ConstantSpeed => "constant-speed",
            PredictorKind::ConstantAcceleration => "constant-acceleration",
            PredictorKind::CfRollout => "cf-rollout",
            PredictorKind::Oracle => "oracle",
        }
    }

    pub fn build(self, sc: &Scenario) -> Box<dyn Predictor> {
        match self {
            PredictorKind::UkfPw => Box::new(UkfPw::new(PwConfig::default())),
            PredictorKind::ConstantSpeed => Box::new(ConstantSpeed::default()),
            PredictorKind::ConstantAcceleration => Box::new(ConstantAcceleration::default()),
            PredictorKind::CfRollout => Box::new(CfRollout::default()),
            PredictorKind::Oracle => Box::new(Oracle {
                lead: sc.lead.clone(),
            }),
        }
    }

    /// The run's predictor: [`Self::build`], or with an entry's
    /// `prediction_error` the oracle degraded by it, its noise drawn from the
    /// run's `seed` and the scenario ([`ecoshift_prediction::degraded`]). Only
    /// the oracle is degraded (the curve runs from the true lead towards the
    /// real predictors); [`crate::experiment::Experiment::load`] says so first.
    pub fn build_with(
        self,
        sc: &Scenario,
        error: Option<PredictionError>,
        seed: u64,
    ) -> Result<Box<dyn Predictor>, ModelError> {
        match (self, error) {
            (_, None) => Ok(self.build(sc)),
            (PredictorKind::Oracle, Some(e)) => {
                e.validate()?;
                Ok(Box::new(Degraded::new(sc.lead.clone(), e, seed, &sc.id)))
            }
            (other, Some(_)) => Err(ModelError::setting(
                "prediction_error",
                format!("degrades the `oracle` only, not `{}`", other.name()),
            )),
        }
    }
}

pub use ecoshift_strategies::follower::harness_fallback as fallback_plan;

/// Gear at the start of a run: the shift schedule's choice for the start speed.
pub fn initial_gear(v: &Vehicle, speed: f64) -> usize {
    let t = &v.config.transmission;
    scheduled_gear(0, speed, &t.upshift_speeds_m_s, &t.downshift_speeds_m_s)
}
