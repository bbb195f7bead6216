//! `scenarios validate` (issue 18, part 4): a legitimate green wave (the lead never
//! stops at red) passes with a warning; unusable data fails.

use ecoshift::cli::{scenarios, ScenarioCommand};
use ecoshift::results::Paths;
use ecoshift_tests::{repo, scratch};

/// `paper-sumo/run-01` copied as suite `green`, with the signal states `tls`
/// (uncompressed: read as text when the name does not end in `.gz`) and its
/// manifest edited by `manifest`.
fn copy_run(name: &str, tls: &str, manifest: impl Fn(String) -> String) -> Paths {
    let root = scratch(name);
    let src = repo().join("scenarios/paper-sumo/run-01");
    let dst = root.join("scenarios/green/run-01");
    std::fs::create_dir_all(&dst).unwrap();
    std::fs::copy(src.join("fcd.xml.gz"), dst.join("fcd.xml.gz")).unwrap();
    std::fs::write(dst.join("tls.xml"), tls).unwrap();
    let m = std::fs::read_to_string(src.join("manifest.toml"))
        .unwrap()
        .replace("suite = \"paper-sumo\"", "suite = \"green\"")
        .replace("tls = \"tls.xml.gz\"", "tls = \"tls.xml\"");
    std::fs::write(dst.join("manifest.toml"), manifest(m)).unwrap();
    Paths::new(root)
}

const ALL_GREEN: &str = "<tlsStates>\n  <tlsState time=\"0.00\" id=\"J1\" programID=\"0\" phase=\"0\" state=\"GGGG\"/>\n  <tlsState time=\"0.00\" id=\"J2\" programID=\"0\" phase=\"0\" state=\"GGGG\"/>\n</tlsStates>\n";

#[test]
fn a_green_wave_passes_with_a_warning() {
    let paths = copy_run("green-wave", ALL_GREEN, |m| m);
    let (_, findings) = ecoshift_models::scenario::validate::validate_path(
        &paths.scenarios().join("green/run-01/manifest.toml"),
    )
    .unwrap();
    assert!(
        !findings.is_empty() && findings.iter().all(|f| !f.is_error()),
        "{findings:?}"
    );
    assert!(findings
        .iter()
        .any(|f| f.check == ecoshift_models::scenario::validate::Check::LeadStopsAtRed));
    scenarios(
        &paths,
        ScenarioCommand::Validate {
            name: Some("green".into()),
        },
    )
    .expect("warnings do not fail validation");
}

#[test]
fn an_ego_ahead_of_its_lead_fails() {
    // The ego takes the place of v1, far ahead of the lead v9.
    let paths = copy_run("ego-ahead", ALL_GREEN, |m| {
        m.replace("ego = \"v10\"", "ego = \"v1\"")
    });
    let e = scenarios(
        &paths,
        ScenarioCommand::Validate {
            name: Some("green".into()),
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("1 of 1 scenarios have errors"), "{e}");
}
