//! Reading a scenario: parse, deserialise, validate; every failure located in the file.

use std::path::{Path, PathBuf};

use super::Scenario;
use super::locate::{location_of, path_at, span_of_path};
use super::validate::validate;

/// A scenario that cannot be used, with where and why.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// the file could not be read
    #[error("{}: cannot read the scenario: {source}", path.display())]
    Io {
        /// the file
        path: PathBuf,
        /// the operating system's reason
        source: std::io::Error,
    },
    /// the text is not a valid scenario
    #[error("{file}:{line}:{column}: {}{message}", if key.is_empty() { String::new() } else { format!("`{key}`: ") })]
    Invalid {
        /// the file (or `<string>`)
        file: String,
        /// dotted key path of the offending value, empty when unknown
        key: String,
        /// 1-based line
        line: usize,
        /// 1-based column
        column: usize,
        /// what is wrong
        message: String,
    },
}

impl Scenario {
    /// Reads and validates the scenario at `path`.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let text =
            std::fs::read_to_string(path).map_err(|source| ScenarioError::Io { path: path.to_path_buf(), source })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Parses and validates scenario `text`; `file` names it in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Self::parse(text, file)?.validated(text, file)
    }

    /// Parses scenario `text` without the checks across sections (to apply overrides first;
    /// call [`Scenario::validated`] before running it).
    pub fn parse(text: &str, file: &str) -> Result<Self, ScenarioError> {
        toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let at = location_of(text, offset);
            ScenarioError::Invalid {
                file: file.to_string(),
                key: e.span().and_then(|s| path_at(text, s.start)).unwrap_or_default(),
                line: at.line,
                column: at.column,
                message: e.message().trim().to_string(),
            }
        })
    }

    /// Validates a scenario built in code (`text` locates errors when given).
    pub fn validated(self, text: &str, file: &str) -> Result<Self, ScenarioError> {
        match validate(&self) {
            Ok(()) => Ok(self),
            Err(e) => {
                let offset = span_of_path(text, &e.path).map_or(0, |s| s.start);
                let at = location_of(text, offset);
                Err(ScenarioError::Invalid {
                    file: file.to_string(),
                    key: e.path,
                    line: at.line,
                    column: at.column,
                    message: e.message,
                })
            }
        }
    }

    /// The scenario as TOML text (round-trips through `from_toml`).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_else(|e| format!("# cannot serialise: {e}"))
    }
}
