//! Parameter sweeps: `[[sweeps]]` in an experiment turn each base vehicle into
//! variants, one per combination of sweep points that apply to it.
//!
//! ```toml
//! [[sweeps]]
//! name = "eta"                          # label in variant names
//! field = "transmission.efficiency"     # dotted path in the vehicle file
//! values = [0.83, 0.93]
//! vehicles = ["three-speed"]            # optional: default every vehicle
//! labels = ["0.83", "0.93"]             # optional: default the value itself
//! ```
//!
//! A variant is named `<base>@<name>=<label>,<name>=<label>` (sweeps in file
//! order), e.g. `three-speed@motor=pm100,eta=0.86`; that name is the run's
//! `vehicle` in keys, results and reports, and the exact overrides are written
//! into every result row. A table value replaces the whole table at `field`
//! (e.g. a complete `[motor]`); table values need `labels`.

use anyhow::{bail, Result};
use ecoshift_models::vehicle_override::FieldOverride;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub name: String,
    pub field: String,
    pub values: Vec<toml::Value>,
    #[serde(default)]
    pub labels: Option<Vec<String>>,
    #[serde(default)]
    pub vehicles: Option<Vec<String>>,
}

/// A base vehicle file plus overrides: one vehicle of the experiment matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleVariant {
    /// The variant's name (= `base` when nothing is overridden).
    pub name: String,
    /// The vehicle file's name (vehicles/<base>.toml).
    pub base: String,
    pub overrides: Vec<FieldOverride>,
}

impl Sweep {
    /// Checks the sweep's own shape (the values are checked against the vehicle later).
    pub fn check(&self, i: usize) -> Result<()> {
        let at = format!("sweeps[{i}] (`{}`)", self.name);
        if self.name.is_empty() || self.name.contains([',', '@', '=', '/']) {
            bail!("{at}: field `name`: expected a non-empty name without , @ = /");
        }
        if self.values.is_empty() {
            bail!("{at}: field `values`: expected at least one value");
        }
        if let Some(l) = &self.labels {
            if l.len() != self.values.len() {
                bail!(
                    "{at}: field `labels`: expected {} labels (one per value), found {}",
                    self.values.len(),
                    l.len()
                );
            }
        }
        for k in 0..self.values.len() {
            self.label(k).map_err(|e| anyhow::anyhow!("{at}: {e}"))?;
        }
        Ok(())
    }

    /// The readable label of point `k`.
    pub fn label(&self, k: usize) -> Result<String> {
        if let Some(l) = &self.labels {
            return Ok(l[k].clone());
        }
        Ok(match &self.values[k] {
            toml::Value::Float(f) => format!("{f}"),
            toml::Value::Integer(n) => n.to_string(),
            toml::Value::Boolean(b) => b.to_string(),
            toml::Value::String(s) => std::path::Path::new(s)
                .file_stem()
                .map_or(s.clone(), |x| x.to_string_lossy().into_owned()),
            _ => {
                bail!("field `labels`: expected a label per value when values are tables or arrays")
            }
        })
    }

    fn applies_to(&self, vehicle: &str) -> bool {
        self.vehicles
            .as_ref()
            .is_none_or(|v| v.iter().any(|x| x == vehicle))
    }
}

/// Every variant of `base` under `sweeps` (just `base` when none applies).
pub fn variants(base: &str, sweeps: &[Sweep]) -> Result<Vec<VehicleVariant>> {
    let mut out = vec![VehicleVariant {
        name: base.to_owned(),
        base: base.to_owned(),
        overrides: vec![],
    }];
    let mut first = true;
    for s in sweeps.iter().filter(|s| s.applies_to(base)) {
        let mut next = Vec::with_capacity(out.len() * s.values.len());
        for v in &out {
            for (k, value) in s.values.iter().enumerate() {
                let sep = if first { '@' } else { ',' };
                let mut o = v.overrides.clone();
                o.push(FieldOverride {
                    field: s.field.clone(),
                    value: value.clone(),
                });
                next.push(VehicleVariant {
                    name: format!("{}{sep}{}={}", v.name, s.name, s.label(k)?),
                    base: base.to_owned(),
                    overrides: o,
                });
            }
        }
        out = next;
        first = false;
    }
    Ok(out)
}

impl VehicleVariant {
    /// Whether a strategy's `vehicles` entry selects this variant: its base name
    /// (every variant of that vehicle), its exact name, or a pattern in which `*`
    /// stands for any text, e.g. `three-speed@motor=id3,*mass=1848*`.
    pub fn selected_by(&self, pattern: &str) -> bool {
        if pattern == self.base || pattern == self.name {
            return true;
        }
        pattern.contains('*') && glob_match(pattern, &self.name)
    }
}

/// `*`-only glob over the whole of `text`.
fn glob_match(pattern: &str, text: &str) -> bool {
    let parts: Vec<&str> = pattern.split('*').collect();
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !text.starts_with(first) || text.len() < first.len() + last.len() || !text.ends_with(last) {
        return false;
    }
    let mut rest = &text[first.len()..text.len() - last.len()];
    for p in &parts[1..parts.len() - 1] {
        match rest.find(p) {
            Some(i) => rest = &rest[i + p.len()..],
            None => return false,
        }
    }
    true
}

#[cfg(test)]
mod selection_tests {
    use super::*;

    fn variant(name: &str) -> VehicleVariant {
        VehicleVariant {
            name: name.into(),
            base: name.split('@').next().unwrap().into(),
            overrides: vec![],
        }
    }

    #[test]
    fn a_pattern_selects_by_base_exact_name_or_glob() {
        let v = variant("three-speed@motor=id3,eta=0.83,mass=1848");
        assert!(v.selected_by("three-speed"));
        assert!(v.selected_by("three-speed@motor=id3,eta=0.83,mass=1848"));
        assert!(v.selected_by("three-speed@motor=id3,*"));
        assert!(v.selected_by("three-speed@*mass=1848"));
        assert!(v.selected_by("*eta=0.83*"));
        assert!(!v.selected_by("three-speed@motor=pm100,*"));
        assert!(!v.selected_by("three-speed@*mass=1948"));
        assert!(!v.selected_by("single-speed"));
        // Without a `*` a pattern is a name: no prefix matching.
        assert!(!v.selected_by("three-speed@motor=id3"));
        assert!(!variant("three-speed@a=1").selected_by("three-speed@a=1*a=1"));
    }
}
