//! `--set key.path=value`: overrides applied to a scenario's TOML document before it is
//! parsed, so the scenario schema validates them like any other key.

use crate::error::CliError;

/// One `--set` override.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The dotted key, e.g. `time.end`.
    pub key: String,
    /// The value as given.
    pub raw: String,
    /// The value: TOML when it parses as a TOML value, else a string.
    pub value: toml::Value,
}

impl Override {
    /// Parses `key.path=value`.
    ///
    /// # Errors
    /// A [`CliError`] when there is no `=` or the key is empty.
    pub fn parse(arg: &str) -> Result<Self, CliError> {
        let (key, raw) = arg.split_once('=').ok_or_else(|| {
            CliError::new(format!(
                "--set {arg}: expected KEY.PATH=VALUE, e.g. --set time.end=30"
            ))
        })?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
            return Err(CliError::new(format!(
                "--set {arg}: `{key}` is not a dotted key like `time.end`"
            )));
        }
        Ok(Self::new(key, raw.trim()))
    }

    /// The override of `key` with the value `raw`.
    pub fn new(key: &str, raw: &str) -> Self {
        let value = format!("value = {raw}")
            .parse::<toml::Table>()
            .ok()
            .and_then(|mut t| t.remove("value"))
            .unwrap_or_else(|| toml::Value::String(raw.to_owned()));
        Self {
            key: key.to_owned(),
            raw: raw.to_owned(),
            value,
        }
    }

    /// Whether a scenario error about `key` concerns this override.
    pub fn concerns(&self, key: &str) -> bool {
        key == self.key
            || key.starts_with(&format!("{}.", self.key))
            || self.key.starts_with(&format!("{key}."))
    }
}

/// Applies `overrides` to the TOML `text`, returning the new document.
///
/// # Errors
/// The TOML syntax error when `text` is not TOML (a non-table parent is replaced by a table,
/// so the scenario schema reports the key).
pub fn apply(text: &str, overrides: &[Override]) -> Result<String, toml::de::Error> {
    let mut doc: toml::Table = text.parse()?;
    for o in overrides {
        set(&mut doc, o);
    }
    Ok(toml::to_string(&doc).unwrap_or_else(|_| text.to_owned()))
}

fn set(doc: &mut toml::Table, o: &Override) {
    let parts: Vec<&str> = o.key.split('.').map(str::trim).collect();
    let (last, parents) = parts.split_last().unwrap_or((&"", &[]));
    let mut table = doc;
    for p in parents {
        let entry = table
            .entry((*p).to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if !entry.is_table() {
            // Replacing a non-table by a table lets the schema report the key's real type.
            *entry = toml::Value::Table(toml::Table::new());
        }
        let toml::Value::Table(t) = entry else {
            unreachable!("just made a table")
        };
        table = t;
    }
    table.insert((*last).to_owned(), o.value.clone());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_toml_or_strings() {
        assert_eq!(Override::new("a", "1e-6").value, toml::Value::Float(1e-6));
        assert_eq!(Override::new("a", "3").value, toml::Value::Integer(3));
        assert_eq!(
            Override::new("a", "sinusoid").value,
            toml::Value::String("sinusoid".into())
        );
        assert!(Override::new("a", "[0, 0, 1]").value.is_array());
        assert!(Override::parse("novalue").is_err());
        assert!(Override::parse("a..b=1").is_err());
    }

    #[test]
    fn sets_nested_keys() {
        let out = apply(
            "name = \"x\"\n[time]\nend = 1.0\n",
            &[
                Override::new("time.end", "30"),
                Override::new("solver.rtol", "1e-8"),
            ],
        )
        .unwrap();
        let t: toml::Table = out.parse().unwrap();
        assert_eq!(t["time"]["end"].as_integer(), Some(30));
        assert_eq!(t["solver"]["rtol"].as_float(), Some(1e-8));
    }
}
