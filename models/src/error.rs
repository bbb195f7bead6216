//! The one error type for bad input to the models crate.
//!
//! Every variant names *where* the problem is (file, line or field) and *what* was
//! expected, so a user can fix the input without reading the code. Solver outcomes
//! are never errors: they are statuses inside results.

use std::path::PathBuf;

/// Bad input: a file that cannot be read, parsed or validated.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The OS error is part of the message, not a `source()`: a chain printer
    /// (`anyhow`'s `{:#}`) would otherwise print it twice.
    #[error("{path}: cannot read file: {err}")]
    Io { path: PathBuf, err: std::io::Error },
    /// A value at a known line (1-based) or field is malformed.
    #[error("{path}{}: {what}", location(.line, .field))]
    Invalid {
        path: PathBuf,
        line: Option<usize>,
        field: Option<String>,
        what: String,
    },
    /// A setting (not tied to a file: a strategy's override, a loop value) that
    /// does not fit; `field` is its dotted path, `what` what was expected.
    #[error("field `{field}` {what}")]
    Setting { field: String, what: String },
}

fn location(line: &Option<usize>, field: &Option<String>) -> String {
    match (line, field) {
        (Some(l), Some(f)) => format!(":{l} (field `{f}`)"),
        (Some(l), None) => format!(":{l}"),
        (None, Some(f)) => format!(" (field `{f}`)"),
        (None, None) => String::new(),
    }
}

impl ModelError {
    pub fn setting(field: impl Into<String>, what: impl Into<String>) -> Self {
        ModelError::Setting {
            field: field.into(),
            what: what.into(),
        }
    }
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ModelError::Io {
            path: path.into(),
            err: source,
        }
    }
    pub fn at_line(path: impl Into<PathBuf>, line: usize, what: impl Into<String>) -> Self {
        ModelError::Invalid {
            path: path.into(),
            line: Some(line),
            field: None,
            what: what.into(),
        }
    }
    pub fn at_field(
        path: impl Into<PathBuf>,
        field: impl Into<String>,
        what: impl Into<String>,
    ) -> Self {
        ModelError::Invalid {
            path: path.into(),
            line: None,
            field: Some(field.into()),
            what: what.into(),
        }
    }
    pub fn at(
        path: impl Into<PathBuf>,
        line: Option<usize>,
        field: Option<&str>,
        what: impl Into<String>,
    ) -> Self {
        ModelError::Invalid {
            path: path.into(),
            line,
            field: field.map(str::to_owned),
            what: what.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, ModelError>;

/// The 1-based line a TOML parse error points at, if it has a position.
pub fn toml_error_line(text: &str, e: &toml::de::Error) -> Option<usize> {
    e.span().map(|s| {
        let end = s.start.min(text.len());
        // Line k starts after k - 1 newlines (`lines().count()` of the text
        // before the span is one short when it ends with a newline).
        text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    })
}

#[cfg(test)]
mod tests {
    use super::toml_error_line;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct T {
        a: i64,
        b: i64,
    }

    fn line_of(text: &str) -> Option<usize> {
        let e = toml::from_str::<T>(text).unwrap_err();
        toml_error_line(text, &e)
    }

    #[test]
    fn unknown_field_error_points_at_its_own_line() {
        // The unknown field `c` is on line 3.
        assert_eq!(line_of("a = 1\nb = 2\nc = 3\n"), Some(3));
        // On line 1.
        assert_eq!(line_of("c = 3\na = 1\nb = 2\n"), Some(1));
        // After a comment and a blank line: line 4.
        assert_eq!(line_of("# x\na = 1\n\nzz = 1\nb = 2\n"), Some(4));
    }

    #[test]
    fn a_missing_file_names_the_os_error_once() {
        let e = super::read_to_string(std::path::Path::new("/nonexistent/ecoshift/v.toml"))
            .unwrap_err();
        let chain = format!("{:#}", anyhow_like(&e));
        assert_eq!(chain.matches("os error 2").count(), 1, "{chain}");
    }

    /// What `anyhow`'s `{:#}` prints: the error and each `source()` after `: `.
    fn anyhow_like(e: &dyn std::error::Error) -> String {
        let mut s = e.to_string();
        let mut cur = e.source();
        while let Some(c) = cur {
            s += &format!(": {c}");
            cur = c.source();
        }
        s
    }

    #[test]
    fn bad_value_error_points_at_its_line() {
        assert_eq!(line_of("a = 1\nb = \"x\"\n"), Some(2));
    }
}

/// Reads a whole file, naming it in the error.
pub fn read_to_string(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| ModelError::io(path, e))
}
