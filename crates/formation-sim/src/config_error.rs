//! A scenario value refused by validation, named by its key path.

use std::fmt;

/// A refused configuration value: `path` is the dotted key path from the section root
/// (`delay.a`, `agents[3].mass`), which the scenario loader turns into a line and column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// dotted key path with `[index]` for array elements
    pub path: String,
    /// why the value is refused
    pub message: String,
}

impl ConfigError {
    /// An error at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self { path: path.into(), message: message.into() }
    }

    /// The same error seen from the enclosing section `prefix` (`prefix.path`).
    pub fn within(mut self, prefix: &str) -> Self {
        self.path = if self.path.is_empty() {
            prefix.to_string()
        } else if self.path.starts_with('[') {
            format!("{prefix}{}", self.path)
        } else {
            format!("{prefix}.{}", self.path)
        };
        self
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`: {}", self.path, self.message)
    }
}

impl std::error::Error for ConfigError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_join_into_a_key_path() {
        let e = ConfigError::new("a", "must be positive").within("delay").within("network");
        assert_eq!(e.path, "network.delay.a");
        assert_eq!(ConfigError::new("[3].mass", "x").within("agents").path, "agents[3].mass");
        assert_eq!(e.to_string(), "`network.delay.a`: must be positive");
    }
}
