//! Errors of the commands, and how they are reported.

use std::fmt;

/// An error that ends a command with exit code 2.
#[derive(Debug)]
pub struct CliError {
    message: String,
    source: Option<Box<dyn std::error::Error + Send + Sync>>,
}

impl CliError {
    /// An error with its message only.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            source: None,
        }
    }

    /// An error caused by `source`.
    pub fn with_source(
        message: impl Into<String>,
        source: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        Self {
            message: message.into(),
            source: Some(source.into()),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

impl From<auv_core::scenario::ScenarioError> for CliError {
    fn from(e: auv_core::scenario::ScenarioError) -> Self {
        Self::new(scenario_message(&e))
    }
}

impl From<auv_record::RecordError> for CliError {
    fn from(e: auv_record::RecordError) -> Self {
        Self::new(e.to_string())
    }
}

/// A scenario error as `path:line: key: message`.
pub fn scenario_message(e: &auv_core::scenario::ScenarioError) -> String {
    let mut out = String::new();
    match (&e.path, e.line) {
        (Some(p), Some(l)) => out.push_str(&format!("{}:{l}: ", p.display())),
        (Some(p), None) => out.push_str(&format!("{}: ", p.display())),
        (None, Some(l)) => out.push_str(&format!("line {l}: ")),
        (None, None) => {}
    }
    if let Some(k) = &e.key {
        out.push_str(k);
        out.push_str(": ");
    }
    out.push_str(&e.message);
    out
}

/// Prints `auv: error: …` and one `  caused by: …` line per link of the chain, on stderr.
pub fn report(e: &CliError) {
    eprintln!("auv: error: {e}");
    let mut cause = std::error::Error::source(e);
    while let Some(c) = cause {
        eprintln!("  caused by: {c}");
        cause = c.source();
    }
}
