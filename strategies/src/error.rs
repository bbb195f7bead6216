//! The one error type of the strategies crate.
//!
//! `Err` means bad input: settings that do not fit the loop or hold a bad
//! value, plan input no problem can be built from, problem data a solver
//! rejects, a file that cannot be read, an external controller that broke the
//! protocol. Each variant names where the problem is (the dotted setting, the
//! solver, the file) and what was expected. How a solve *ended* (optimal, time
//! limit, infeasible) is never an error: it is a
//! [`SolveStatus`](ecoshift_models::strategy::SolveStatus) inside the result,
//! reached from each solver's own status by a `From` impl next to that solver.

use ecoshift_models::ModelError;
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An override that departs from the loop the wrong way (longer, finer,
    /// closer), or a grid the loop cannot run (a stage that does not divide the
    /// control period); the rules are in [`ecoshift_models::grid`], whose
    /// message (field, value, the loop's value, why) this keeps.
    #[error("{0}")]
    OffLoop(String),
    /// A setting out of its range; `field` is its dotted path inside the
    /// strategy's table.
    #[error("field `{field}`: {reason}")]
    Setting { field: String, reason: String },
    /// A settings table of the wrong shape: an unknown key, a value of the
    /// wrong type. The message (often the TOML deserializer's) names the key.
    #[error("{0}")]
    Shape(String),
    /// Plan input no problem can be built from (a lead behind the ego, a
    /// non-finite state, a prediction too short).
    #[error("bad plan input: {0}")]
    BadInput(String),
    /// A scenario an offline strategy cannot plan over (the DP's trip).
    #[error("scenario: {0}")]
    Scenario(String),
    /// Problem data a solver rejects (sizes, bounds out of order, non-finite
    /// entries), or a solver that could not be set up.
    #[error("{solver}: {reason}")]
    Solver {
        solver: &'static str,
        reason: String,
    },
    /// A file that cannot be read, written or parsed; `line` (1-based) where
    /// the parser knows it.
    #[error("{}{}: {reason}", .path.display(), .line.map(|l| format!(":{l}")).unwrap_or_default())]
    File {
        path: PathBuf,
        line: Option<usize>,
        reason: String,
    },
    /// The external controller's process: it did not start, died, or broke the
    /// protocol of `docs/protocol.md`. The message names the exchange (`hello`,
    /// `cycle 3`); it becomes the run's fault.
    #[error("{0}")]
    External(String),
    /// Any of the above in one strategy's settings (its table in an
    /// experiment, or a settings file), named by the strategy.
    #[error("{strategy} settings: {error}")]
    InStrategy {
        strategy: &'static str,
        error: Box<Error>,
    },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl From<ModelError> for Error {
    fn from(e: ModelError) -> Self {
        Error::OffLoop(e.to_string())
    }
}

impl Error {
    pub fn setting(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Setting {
            field: field.into(),
            reason: reason.into(),
        }
    }
    pub fn solver(solver: &'static str, reason: impl Into<String>) -> Self {
        Error::Solver {
            solver,
            reason: reason.into(),
        }
    }
    pub fn file(path: impl Into<PathBuf>, reason: impl std::fmt::Display) -> Self {
        Error::File {
            path: path.into(),
            line: None,
            reason: reason.to_string(),
        }
    }
    /// The setting inside table `table`: `mpc` + `w1` = `mpc.w1`. Other
    /// errors pass unchanged.
    pub fn in_table(self, table: &str) -> Self {
        match self {
            Error::Setting { field, reason } => Error::Setting {
                field: ecoshift_models::grid::field_in(table, &field),
                reason,
            },
            e => e,
        }
    }
    /// This error inside the settings of strategy `strategy`.
    pub fn in_strategy(self, strategy: &'static str) -> Self {
        match self {
            e @ Error::InStrategy { .. } => e,
            e => Error::InStrategy {
                strategy,
                error: Box::new(e),
            },
        }
    }
    /// The `SolveStats::extra` key a fallback plan records its cause under.
    pub fn stat_key(&self) -> &'static str {
        match self {
            Error::BadInput(_) => "bad_input",
            Error::Solver { .. } => "solver_input",
            _ => "bad_settings",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_setting_names_its_dotted_field_and_what_was_expected() {
        let e = Error::setting("w1", "expected a positive number, found 0").in_table("mpc");
        assert_eq!(
            e.to_string(),
            "field `mpc.w1`: expected a positive number, found 0"
        );
    }

    #[test]
    fn an_off_loop_override_keeps_the_models_message() {
        let g = ecoshift_models::grid::LoopGrid::PAPER;
        let e: Error = g.check_divides_period("stage_s", 0.3).unwrap_err().into();
        assert!(
            e.to_string()
                .starts_with("field `stage_s` = 0.3 does not divide"),
            "{e}"
        );
    }
}
