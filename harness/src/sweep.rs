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

/// The label of a sweep point that keeps the vehicle file's own value.
pub const AS_FILE: &str = "as-file";

/// Every variant of `base` under `sweeps` (just `base` when none applies). The
/// variant whose every point is [`AS_FILE`] changes nothing: it *is* `base`
/// (named so, without overrides), so a sweep can add a point to a vehicle
/// without renaming the vehicle itself (`experiments/paper.toml`'s
/// `three-speed@eta=0.93` beside `three-speed`); [`check_as_file`] holds each
/// such point to the file's value.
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
    for v in &mut out {
        let parts = v.name.split_once('@').map(|(_, rest)| rest);
        let all_as_file = parts.is_some_and(|rest| {
            rest.split(',')
                .all(|kv| kv.split_once('=').is_some_and(|(_, l)| l == AS_FILE))
        });
        if all_as_file {
            v.name = base.to_owned();
            v.overrides.clear();
        }
    }
    Ok(out)
}

/// Each point labelled [`AS_FILE`] that applies to `base` must hold the value
/// the vehicle file at `path` holds at the sweep's field: the label says
/// "unchanged", and a variant named so is the file itself. The file is read
/// only when such a point applies (a missing vehicle is otherwise a failed run,
/// not an error of the experiment).
pub fn check_as_file(base: &str, path: &std::path::Path, sweeps: &[Sweep]) -> Result<()> {
    let mut file: Option<toml::Value> = None;
    for s in sweeps.iter().filter(|s| s.applies_to(base)) {
        for (k, value) in s.values.iter().enumerate() {
            if s.label(k)? != AS_FILE {
                continue;
            }
            if file.is_none() {
                let t = ecoshift_models::vehicle_override::overridden_table(path, &[])?;
                file = Some(toml::Value::Table(t));
            }
            let mut at = file.as_ref();
            for key in s.field.split('.') {
                at = at.and_then(|t| t.get(key));
            }
            let same = match (at, value) {
                (Some(toml::Value::Float(a)), toml::Value::Float(b)) => a == b,
                (Some(toml::Value::Integer(a)), toml::Value::Float(b))
                | (Some(toml::Value::Float(b)), toml::Value::Integer(a)) => *a as f64 == *b,
                (Some(a), b) => a == b,
                (None, _) => false,
            };
            if !same {
                bail!(
                    "sweep `{}`: point {k} is labelled `{AS_FILE}` but its value {value} differs \
                     from the vehicle file `{base}`'s `{}` ({})",
                    s.name,
                    s.field,
                    at.map_or("absent".into(), |v| v.to_string())
                );
            }
        }
    }
    Ok(())
}

impl VehicleVariant {
    /// Whether a strategy's `vehicles` entry selects this variant: its base name
    /// (every variant of that vehicle), its exact name, or a pattern in which `*`
    /// stands for any text, e.g. `three-speed@motor=id3,*mass=1848*`.
    /// (A pattern that is exactly one variant's name selects that variant
    /// alone: [`select`].)
    pub fn selected_by(&self, pattern: &str) -> bool {
        if pattern == self.base || pattern == self.name {
            return true;
        }
        pattern.contains('*') && glob_match(pattern, &self.name)
    }
}

/// The variants a strategy's `vehicles` entry `pattern` selects: the one so
/// named when there is one (so `three-speed` names the plain vehicle when the
/// experiment also has `three-speed@eta=0.93`), else every variant it matches
/// ([`VehicleVariant::selected_by`]).
pub fn select<'a>(
    vehicles: &'a [VehicleVariant],
    pattern: &str,
) -> impl Iterator<Item = &'a VehicleVariant> + 'a {
    let exact = vehicles.iter().any(|v| v.name == pattern);
    let pattern = pattern.to_owned();
    vehicles.iter().filter(move |v| {
        if exact {
            v.name == pattern
        } else {
            v.selected_by(&pattern)
        }
    })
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

    fn eta_sweep() -> Sweep {
        Sweep {
            name: "eta".into(),
            field: "transmission.efficiency".into(),
            values: vec![toml::Value::Float(0.83), toml::Value::Float(0.93)],
            labels: Some(vec![AS_FILE.into(), "0.93".into()]),
            vehicles: Some(vec!["three-speed".into()]),
        }
    }

    #[test]
    fn the_variant_that_changes_nothing_is_the_vehicle_itself_and_an_exact_name_selects_it_alone() {
        let vs = variants("three-speed", &[eta_sweep()]).unwrap();
        let names: Vec<&str> = vs.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["three-speed", "three-speed@eta=0.93"]);
        assert!(vs[0].overrides.is_empty());
        assert_eq!(vs[1].overrides.len(), 1);
        let picked: Vec<&str> = select(&vs, "three-speed")
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(picked, ["three-speed"]);
        let picked: Vec<&str> = select(&vs, "three-speed@*")
            .map(|v| v.name.as_str())
            .collect();
        assert_eq!(picked, ["three-speed@eta=0.93"]);
        // Without a variant of that exact name, the base name selects them all.
        let motors = variants(
            "three-speed",
            &[Sweep {
                labels: None,
                ..eta_sweep()
            }],
        )
        .unwrap();
        assert_eq!(select(&motors, "three-speed").count(), 2);
    }

    #[test]
    fn an_as_file_point_must_hold_the_files_value() {
        let dir = tempfile::tempdir().unwrap();
        let (file, other) = (dir.path().join("a.toml"), dir.path().join("b.toml"));
        std::fs::write(&file, "[transmission]\nefficiency = 0.83").unwrap();
        std::fs::write(&other, "[transmission]\nefficiency = 0.85").unwrap();
        check_as_file("three-speed", &file, &[eta_sweep()]).unwrap();
        let e = check_as_file("three-speed", &other, &[eta_sweep()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`as-file`") && e.contains("transmission.efficiency") && e.contains("0.85"),
            "{e}"
        );
        // A sweep that does not apply to the vehicle does not read it.
        let missing = dir.path().join("none.toml");
        check_as_file("single-speed", &missing, &[eta_sweep()]).unwrap();
    }
}
