//! Instance export: the exact problem the solver saw, for external solvers.
//!
//! * [`mps`]: free MPS with `SOS` and `QUADOBJ` sections (SCIP, Gurobi, CPLEX).
//! * [`lp`]: CPLEX LP format.
//! * [`instance`]: our own JSON instance (the [`crate::milp::Problem`] plus our
//!   solver's result), read back by tests and by `.ci/scip_check.py`.
//!
//! The objective constant is written as a variable `obj_const` fixed to 1 with
//! the constant as its cost, so every reader gets the same objective value.
//! Names are sanitized to `[A-Za-z0-9_.]`.

pub mod instance;
pub mod lp;
pub mod mps;

pub use instance::{read_instance, write_instance, Instance, OurResult, FORMAT_VERSION};
pub use lp::write_lp;
pub use mps::write_mps;

/// Name of the fixed variable that carries the objective constant.
pub const CONST_VAR: &str = "obj_const";

pub(crate) fn clean(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Shortest round-tripping decimal form of a float.
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}")
}

/// Write `<dir>/<stem>.mps`, `.lp` and `.json` (the instance with `ours`).
/// The `SOS` section both text formats share: each set's name and type written
/// by `head`, each member's name and weight by `member`, `end` after a set.
fn write_sos(
    o: &mut String,
    p: &crate::milp::Problem,
    vn: &[String],
    head: fn(&mut String, &str, &str),
    member: fn(&mut String, &str, &str),
    end: &str,
) {
    if p.sets.is_empty() {
        return;
    }
    o.push_str("SOS\n");
    for s in &p.sets {
        let t = match s.kind {
            crate::milp::SosKind::Sos1 => "S1",
            crate::milp::SosKind::Sos2 => "S2",
        };
        head(o, &clean(&s.name), t);
        for (&j, w) in s.vars.iter().zip(&s.weights) {
            member(o, &vn[j], &num(*w));
        }
        o.push_str(end);
    }
}

pub fn export_files(
    dir: &std::path::Path,
    stem: &str,
    inst: &Instance,
) -> Result<Vec<std::path::PathBuf>, crate::error::Error> {
    use crate::error::Error;
    std::fs::create_dir_all(dir).map_err(|e| Error::file(dir, e))?;
    let paths = [
        dir.join(format!("{stem}.mps")),
        dir.join(format!("{stem}.lp")),
        dir.join(format!("{stem}.json")),
    ];
    let write =
        |p: &std::path::Path, s: String| std::fs::write(p, s).map_err(|e| Error::file(p, e));
    write(&paths[0], write_mps(&inst.problem))?;
    write(&paths[1], write_lp(&inst.problem))?;
    write_instance(&paths[2], inst)?;
    Ok(paths.to_vec())
}

/// Our result in the instance format, from a branch-and-bound outcome.
pub fn our_result(out: &crate::bnb::BnbOutcome) -> OurResult {
    let status = match out.status {
        crate::bnb::BnbStatus::Optimal => "optimal",
        crate::bnb::BnbStatus::GapReached => "gap-reached",
        crate::bnb::BnbStatus::TimeLimit => "time-limit",
        crate::bnb::BnbStatus::NodeLimit => "node-limit",
        crate::bnb::BnbStatus::Infeasible => "infeasible",
        crate::bnb::BnbStatus::NumericalFailure => "numerical-failure",
    };
    OurResult {
        status: status.into(),
        objective: out.objective,
        bound: out.bound.is_finite().then_some(out.bound),
        gap: out.gap,
        nodes: out.nodes,
    }
}
