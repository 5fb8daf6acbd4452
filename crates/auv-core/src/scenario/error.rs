//! Errors in scenario files.

use std::fmt;
use std::path::PathBuf;

/// A scenario that could not be read or is invalid.
///
/// Says where (`path:line`), which key (`reference.speed`) and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The file, when the scenario came from one.
    pub path: Option<PathBuf>,
    /// 1-based line of the offending key, when known.
    pub line: Option<usize>,
    /// Dotted path of the offending key, e.g. `"controller.poles"`.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl ScenarioError {
    /// The error of a scenario read from the file `path` (its text given to
    /// [`Scenario::from_toml_str`](super::Scenario::from_toml_str)), which it names.
    #[must_use]
    pub fn in_file(mut self, path: impl Into<PathBuf>) -> Self {
        self.path = Some(path.into());
        self
    }

    /// The error of a scenario file that could not be read (`error`, the I/O error's text).
    #[must_use]
    pub fn unreadable(path: impl Into<PathBuf>, error: &impl fmt::Display) -> Self {
        Self {
            path: Some(path.into()),
            line: None,
            key: None,
            message: format!("cannot read the scenario: {error}"),
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.path, self.line) {
            (Some(p), Some(l)) => write!(f, "{}:{l}: ", p.display())?,
            (Some(p), None) => write!(f, "{}: ", p.display())?,
            (None, Some(l)) => write!(f, "line {l}: ",)?,
            (None, None) => {}
        }
        if let Some(k) = &self.key {
            write!(f, "`{k}`: ")?;
        }
        f.write_str(&self.message)
    }
}

impl ScenarioError {
    /// An error about `key` with `message`, located in `source` when given.
    #[must_use]
    pub fn at_key(key: &str, message: impl Into<String>, source: Option<&str>) -> Self {
        Self {
            path: None,
            line: source.and_then(|s| find_key_line(s, key)),
            key: Some(key.to_owned()),
            message: message.into(),
        }
    }
}

/// The 1-based line where `key` (dotted: `table.key`, or `table` for the table header) is
/// defined in the TOML `source`.
pub(crate) fn find_key_line(source: &str, key: &str) -> Option<usize> {
    let (table, name) = match key.rsplit_once('.') {
        Some((t, n)) => (t, Some(n)),
        None if source.lines().any(|l| header(l) == Some(key)) => (key, None),
        None => ("", Some(key)),
    };
    let mut current = "";
    for (i, line) in source.lines().enumerate() {
        if let Some(h) = header(line) {
            current = h;
            if name.is_none() && h == table {
                return Some(i + 1);
            }
            continue;
        }
        if let Some(n) = name {
            let t = line.trim_start();
            if current == table
                && t.strip_prefix(n)
                    .is_some_and(|rest| rest.trim_start().starts_with('='))
            {
                return Some(i + 1);
            }
        }
    }
    // A key inside a table that is present: point at the table header.
    name.and(
        source
            .lines()
            .position(|l| header(l) == Some(table))
            .map(|i| i + 1),
    )
}

fn header(line: &str) -> Option<&str> {
    let t = line.trim();
    let inner = t.strip_prefix('[')?.split(']').next()?;
    Some(inner.trim())
}

/// The table (by header) that contains the 1-based `line`.
pub(crate) fn table_at_line(source: &str, line: usize) -> Option<&str> {
    source.lines().take(line).filter_map(header).last()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_in_tables() {
        let src = "name = \"a\"\n# [not] a table\n[reference]\nkind = \"x\"\namplitude = 1.0\norigin = [0.0, 1.0]\n\n[time]\nend = 1.0\n";
        assert_eq!(find_key_line(src, "name"), Some(1));
        assert_eq!(find_key_line(src, "reference"), Some(3));
        assert_eq!(find_key_line(src, "reference.amplitude"), Some(5));
        assert_eq!(find_key_line(src, "reference.origin"), Some(6));
        assert_eq!(find_key_line(src, "time.end"), Some(9));
        assert_eq!(find_key_line(src, "time.start"), Some(8));
        assert_eq!(table_at_line(src, 6), Some("reference"));
    }
}
