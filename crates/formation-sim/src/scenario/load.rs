//! Reading a scenario: parse and deserialise, every failure located in the file (the checks
//! across sections are `crate::scenario_check`).

use std::path::PathBuf;

use super::Scenario;
use super::locate::{location_of, path_at};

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

/// toml's "duplicate key" with the key it points at (its span covers the key's text).
fn named_duplicate(text: &str, span: Option<std::ops::Range<usize>>, message: &str) -> String {
    let key = span.and_then(|s| text.get(s)).map(str::trim).filter(|k| !k.is_empty() && !k.contains('\n'));
    match key {
        Some(k) if message == "duplicate key" => format!("duplicate key `{k}`: give each key once"),
        _ => message.to_string(),
    }
}

impl Scenario {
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
                message: named_duplicate(text, e.span(), e.message().trim()),
            }
        })
    }

    /// The scenario as TOML text (round-trips through `from_toml`).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_else(|e| format!("# cannot serialise: {e}"))
    }
}
