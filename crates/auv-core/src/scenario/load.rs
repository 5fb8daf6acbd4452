//! Reading scenarios: TOML text and specs, validated; errors that name the line and key. The
//! core reads no file: a front end reads one and attaches its path to an error
//! ([`ScenarioError::in_file`]).

use super::Scenario;
use super::error::{ScenarioError, find_key_line, table_at_line};
use super::schema::ScenarioSpec;

impl Scenario {
    /// Parses and validates a scenario from TOML text.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the line and key of a syntax error, an unknown key, a missing
    /// key or an invalid value.
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        let spec: ScenarioSpec = toml::from_str(text).map_err(|e| toml_error(&e, text))?;
        let scenario = Self {
            spec,
            source: Some(text.to_owned()),
        };
        scenario.build()?;
        Ok(scenario)
    }

    /// A validated scenario from its spec (for programs that build scenarios in code).
    ///
    /// # Errors
    /// [`ScenarioError`] naming the key of an invalid value.
    pub fn from_spec(spec: ScenarioSpec) -> Result<Self, ScenarioError> {
        let scenario = Self { spec, source: None };
        scenario.build()?;
        Ok(scenario)
    }

    /// The scenario as TOML text (the source text if it was read from one).
    #[must_use]
    pub fn to_toml(&self) -> String {
        self.source.clone().unwrap_or_else(|| {
            toml::to_string_pretty(&self.spec)
                .unwrap_or_else(|e| format!("# cannot serialize: {e}\n"))
        })
    }
}

/// A TOML or schema error, located.
fn toml_error(e: &toml::de::Error, text: &str) -> ScenarioError {
    let line = e
        .span()
        .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
    let message = e.message().trim().to_owned();
    // The offending field: named in the message (unknown/missing field), or else the key
    // assigned on the line the error points at (a wrong type or value).
    let key_on_line = line
        .and_then(|l| text.lines().nth(l - 1))
        .and_then(|l| l.split_once('='))
        .map(|(k, _)| k.trim().to_owned())
        .filter(|k| !k.is_empty() && !k.starts_with('[') && !k.starts_with('#'));
    let field = message.split('`').nth(1).map(str::to_owned).or(key_on_line);
    let table = line.and_then(|l| table_at_line(text, l)).map(str::to_owned);
    let key = match (table, field) {
        (Some(t), Some(f)) if !message.starts_with("unknown variant") => Some(format!("{t}.{f}")),
        // An unknown variant of the table's `kind` names the table; of another key (`set`),
        // that key, found by its value.
        (Some(t), Some(variant)) => Some(
            key_with_value(text, &t, &variant)
                .filter(|k| k != "kind")
                .map_or_else(|| t.clone(), |k| format!("{t}.{k}")),
        ),
        (Some(t), None) => Some(t),
        (None, f) => f,
    };
    // Tagged tables are parsed as a whole, so the span points at the table; find the key's own
    // line when it is there.
    let line = key
        .as_deref()
        .filter(|k| k.contains('.'))
        .and_then(|k| find_key_line(text, k))
        .or(line);
    ScenarioError {
        path: None,
        line,
        key,
        message,
    }
}

/// The key of `table` in `text` whose value is the string `value` (`key = "value"`).
fn key_with_value(text: &str, table: &str, value: &str) -> Option<String> {
    let quoted = [format!("\"{value}\""), format!("'{value}'")];
    text.lines()
        .enumerate()
        .filter(|(i, _)| table_at_line(text, i + 1) == Some(table))
        .filter_map(|(_, l)| l.split_once('='))
        .find(|(_, v)| {
            let v = v.split('#').next().unwrap_or_default().trim();
            quoted.iter().any(|q| v == q)
        })
        .map(|(k, _)| k.trim().to_owned())
}
