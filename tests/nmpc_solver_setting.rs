//! The `nmpc` solver setting through the registry: `solver = "ipopt"` is an error
//! at settings validation in a build without the `ipopt` feature (naming the
//! feature), an unknown solver name is rejected, and `relaxed-nmpc` stays on SQP.

use ecoshift::registry::StrategyKind;
use ecoshift_models::grid::LoopGrid;
use ecoshift_strategies::nmpc::ipopt::AVAILABLE;

fn table(s: &str) -> toml::Table {
    s.parse().unwrap()
}

#[test]
fn ipopt_solver_is_checked_against_the_build() {
    let r = StrategyKind::Nmpc.build(&table(r#"solver = "ipopt""#), &LoopGrid::PAPER);
    match (AVAILABLE, r) {
        (true, r) => assert!(r.is_ok()),
        (false, Err(e)) => {
            let e = e.to_string();
            assert!(
                e.contains("nmpc settings") && e.contains("feature `ipopt`"),
                "{e}"
            )
        }
        (false, Ok(_)) => panic!("solver = \"ipopt\" accepted without the feature"),
    }
    assert!(StrategyKind::Nmpc
        .build(&table(r#"solver = "sqp""#), &LoopGrid::PAPER)
        .is_ok());
    let e = StrategyKind::Nmpc
        .build(&table(r#"solver = "knitro""#), &LoopGrid::PAPER)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("nmpc settings"), "{e}");
    let e = StrategyKind::RelaxedNmpc
        .build(&table("[nmpc]\nsolver = \"ipopt\""), &LoopGrid::PAPER)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("relaxed-nmpc"), "{e}");
}
