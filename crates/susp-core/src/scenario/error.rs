//! Scenario errors: where (file, line, column, key) and what is allowed.

use core::fmt;

/// A scenario that cannot be run, located in its source.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    /// Scenario file, when read from one.
    pub file: Option<String>,
    /// 1-based line of the offending key or value (0 when not from a text).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted key path, e.g. `sim.dt` (empty for a syntax error outside any key).
    pub key: String,
    /// What is wrong, including the allowed range or values.
    pub message: String,
    /// A suggestion (nearest valid key, a valid value).
    pub help: Option<String>,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.as_deref().unwrap_or("<scenario>");
        write!(f, "{file}:{}:{}: ", self.line, self.column)?;
        if !self.key.is_empty() {
            write!(f, "`{}`: ", self.key)?;
        }
        write!(f, "{}", self.message)?;
        if let Some(h) = &self.help {
            write!(f, "\n  help: {h}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}
