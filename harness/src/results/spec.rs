//! One cell of an experiment's matrix and its run key.

use super::Paths;
use crate::experiment::StrategySpec;
use crate::registry::PredictorKind;
use crate::sim::LoopSettings;
use crate::sweep::VehicleVariant;
use ecoshift_models::vehicle_override::FieldOverride;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

/// One cell of the experiment matrix.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunSpec {
    pub scenario: String,
    pub scenario_path: PathBuf,
    pub vehicle: String,
    pub strategy: StrategySpec,
    pub predictor: PredictorKind,
    pub seed: u64,
    pub loop_settings: LoopSettings,
    /// Set when `vehicle` is a sweep variant: its base file and overrides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<VehicleVariant>,
}

impl RunSpec {
    /// The vehicle file's name (the base of a sweep variant).
    pub fn vehicle_file(&self) -> &str {
        self.variant.as_ref().map_or(&self.vehicle, |v| &v.base)
    }
    /// The sweep overrides applied to the vehicle file (none for a plain vehicle).
    pub fn overrides(&self) -> &[FieldOverride] {
        self.variant.as_ref().map_or(&[], |v| &v.overrides)
    }

    /// Hash of everything that determines the result besides the key's names:
    /// strategy settings, loop settings, the vehicle file's bytes (and a sweep's
    /// overrides, a degraded prediction's error, a connected share, the guard).
    pub fn settings_hash(&self, paths: &Paths) -> String {
        let mut h = Sha256::new();
        h.update(serde_json::to_string(&self.strategy.settings).unwrap_or_default());
        h.update(serde_json::to_string(&self.loop_settings).unwrap_or_default());
        h.update(std::fs::read(paths.vehicle(self.vehicle_file())).unwrap_or_default());
        // Only variants hash their overrides, so plain runs keep their old keys.
        if !self.overrides().is_empty() {
            h.update(serde_json::to_string(self.overrides()).unwrap_or_default());
        }
        // Likewise only a degraded prediction hashes its error.
        if let Some(e) = &self.strategy.prediction_error {
            h.update(serde_json::to_string(e).unwrap_or_default());
        }
        // And only an entry that sets its connected share hashes it.
        if let Some(c) = self.strategy.cv_share {
            h.update(format!("cv_share={c}"));
        }
        if self.strategy.guard {
            h.update("guard");
        }
        if self.strategy.emergency_braking {
            h.update("emergency_braking");
        }
        format!("{:x}", h.finalize())[..10].to_owned()
    }
    /// The hash a plain run had before the optional fields (a variant's
    /// overrides, `prediction_error`, `cv_share`, `guard`) existed: what an
    /// entry that sets none of them must still hash (their tests compare).
    #[cfg(test)]
    pub(crate) fn hash_before_optional_fields(&self, paths: &Paths) -> String {
        let mut h = Sha256::new();
        h.update(serde_json::to_string(&self.strategy.settings).unwrap_or_default());
        h.update(serde_json::to_string(&self.loop_settings).unwrap_or_default());
        h.update(std::fs::read(paths.vehicle(self.vehicle_file())).unwrap_or_default());
        format!("{:x}", h.finalize())[..10].to_owned()
    }

    pub fn key(&self, paths: &Paths) -> String {
        format!(
            "{}__{}-{}__{}__{}__s{}__{}",
            self.scenario.replace('/', "+"),
            self.strategy.kind.name(),
            self.strategy.preset,
            self.vehicle,
            self.predictor.name(),
            self.seed,
            self.settings_hash(paths)
        )
    }
}

/// `{field: value}` as one JSON object, keys sorted (a string column in the tables).
pub fn overrides_json(o: &[FieldOverride]) -> String {
    let map: serde_json::Map<String, serde_json::Value> = o
        .iter()
        .map(|o| {
            let v = serde_json::to_value(&o.value).unwrap_or(serde_json::Value::Null);
            (o.field.clone(), v)
        })
        .collect();
    serde_json::Value::Object(map).to_string()
}
