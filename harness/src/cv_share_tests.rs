//! `cv_share` on an experiment entry: validated at load, keyed only when set,
//! and what the predictor then observes.

use crate::experiment::Experiment;
use crate::results::Paths;
use crate::runner::{connected_as_specified, expand, Cache};
use std::collections::BTreeSet;

fn repo() -> Paths {
    Paths::new(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
}

fn experiment() -> Experiment {
    Experiment::load(&repo().experiment("cv-share")).unwrap()
}

#[test]
fn each_share_is_its_own_run_and_an_unset_share_keeps_the_old_key() {
    let (paths, exp) = (repo(), experiment());
    let specs = expand(&exp, &paths).unwrap();
    let keys: BTreeSet<String> = specs.iter().map(|s| s.key(&paths)).collect();
    assert_eq!(keys.len(), specs.len(), "two runs share a key");
    let none = specs
        .iter()
        .find(|s| s.strategy.preset == "cf-rollout-cv0")
        .unwrap();
    let mut all = none.clone();
    all.strategy.cv_share = Some(1.0);
    assert_ne!(none.settings_hash(&paths), all.settings_hash(&paths));
    // Unset, the entry hashes exactly what it hashed before the field existed.
    let own = specs
        .iter()
        .find(|s| s.strategy.cv_share.is_none())
        .unwrap();
    assert_eq!(
        own.settings_hash(&paths),
        own.hash_before_optional_fields(&paths)
    );
}

#[test]
fn the_predictor_sees_the_share_the_entry_sets() {
    let (paths, exp) = (repo(), experiment());
    let specs = expand(&exp, &paths).unwrap();
    let cache = Cache::default();
    let spec = |preset: &str| {
        specs
            .iter()
            .find(|s| s.strategy.preset == preset && s.scenario == "paper-sumo/run-01")
            .unwrap()
            .clone()
    };
    let own = cache.scenario(&spec("cf-rollout").scenario_path).unwrap();
    let others = own.vehicles.keys().filter(|k| **k != own.lead_id).count();
    assert!(others > 0 && !own.connected.is_empty() && own.connected.len() < others);
    let as_run = |preset: &str| connected_as_specified(own.clone(), &spec(preset));
    assert!(std::sync::Arc::ptr_eq(&as_run("cf-rollout"), &own));
    assert!(as_run("cf-rollout-cv0").connected.is_empty());
    let all = as_run("cf-rollout-cv100");
    assert_eq!(all.connected.len(), others);
    assert!(
        !all.connected.contains(&own.lead_id),
        "the lead is sensed, not connected"
    );
}

#[test]
fn a_share_outside_0_to_1_fails_at_load_naming_the_entry_and_field() {
    let text = std::fs::read_to_string(repo().experiment("cv-share")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("cv-share.toml");
    std::fs::write(&f, text.replacen("cv_share = 1.0", "cv_share = 1.5", 1)).unwrap();
    let e = format!("{:#}", Experiment::load(&f).unwrap_err());
    assert!(
        e.contains("cv-share.toml")
            && e.contains("field `cv_share`")
            && e.contains("ukf-pw-cv100")
            && e.contains("1.5"),
        "{e}"
    );
}
