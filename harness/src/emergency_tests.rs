//! `emergency_braking` on an experiment entry: keyed only when set, and its
//! presets in lead-guard.toml differ from their plain twins by that alone.

use crate::experiment::Experiment;
use crate::results::Paths;
use crate::runner::expand;
use std::collections::BTreeSet;

fn repo() -> Paths {
    Paths::new(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
}

#[test]
fn an_emergency_braking_entry_is_its_own_run_and_an_unset_one_keeps_the_old_key() {
    let paths = repo();
    let exp = Experiment::load(&paths.experiment("lead-guard")).unwrap();
    let specs = expand(&exp, &paths).unwrap();
    let keys: BTreeSet<String> = specs.iter().map(|s| s.key(&paths)).collect();
    assert_eq!(keys.len(), specs.len(), "two runs share a key");
    let find = |preset: &str| {
        specs
            .iter()
            .find(|s| s.strategy.preset == preset && s.strategy.kind.name() == "nmpc")
            .unwrap()
    };
    let (plain, eb) = (find("brake-safe"), find("brake-safe-eb"));
    assert!(eb.strategy.emergency_braking && !plain.strategy.emergency_braking);
    assert_eq!(plain.strategy.settings, eb.strategy.settings);
    let mut unset = eb.clone();
    unset.strategy.emergency_braking = false;
    assert_eq!(unset.settings_hash(&paths), plain.settings_hash(&paths));
    assert_ne!(eb.settings_hash(&paths), plain.settings_hash(&paths));
    let default = find("default");
    assert_eq!(
        default.settings_hash(&paths),
        default.hash_before_optional_fields(&paths)
    );
}
