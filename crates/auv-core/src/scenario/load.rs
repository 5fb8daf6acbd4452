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
    // (Backticks in `invalid type: integer `3`` quote the value, not a field.)
    let names_field = [
        "unknown field",
        "missing field",
        "duplicate field",
        "unknown variant",
    ]
    .iter()
    .any(|p| message.starts_with(p));
    let field = message
        .split('`')
        .nth(1)
        .filter(|_| names_field)
        .map(str::to_owned)
        .or(key_on_line);
    let table = line.and_then(|l| table_at_line(text, l)).map(str::to_owned);
    let key = match (table, field) {
        (Some(t), Some(f)) if !message.starts_with("unknown variant") => Some(format!("{t}.{f}")),
        // An unknown variant of the table's `kind` names the table; of another key (`set`),
        // that key, found by its value.
        (Some(t), Some(variant)) => Some(
            key_fitting(text, &t, &Unexpected::Str(variant))
                .map_or_else(|| t.clone(), |k| format!("{t}.{k}")),
        ),
        // A wrong type or length inside a tagged table names no field: find it by its value.
        (Some(t), None) => Some(
            Unexpected::parse(&message)
                .and_then(|u| key_fitting(text, &t, &u))
                .map_or_else(|| t.clone(), |k| format!("{t}.{k}")),
        ),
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

/// The value a serde type or length error describes: `invalid length 1, expected …`,
/// `invalid type: string "fast", expected …`, `invalid value: integer `-1`, expected …`.
#[derive(Debug, PartialEq)]
enum Unexpected {
    Length(usize),
    Str(String),
    Integer(i64),
    Float(f64),
    Boolean(bool),
    Sequence,
    Map,
}

impl Unexpected {
    fn parse(message: &str) -> Option<Self> {
        if let Some(rest) = message.strip_prefix("invalid length ") {
            return rest
                .split(',')
                .next()?
                .trim()
                .parse()
                .ok()
                .map(Self::Length);
        }
        let rest = message
            .strip_prefix("invalid type: ")
            .or_else(|| message.strip_prefix("invalid value: "))?;
        let (what, _) = rest.rsplit_once(", expected")?;
        let ticked = |prefix: &str| {
            what.strip_prefix(prefix)
                .and_then(|v| v.strip_prefix('`')?.strip_suffix('`'))
                .map(str::to_owned)
        };
        // Serde writes a string with Rust's escapes; one with escapes is left unmatched.
        if let Some(v) = what.strip_prefix("string ") {
            let inner = v.strip_prefix('"')?.strip_suffix('"')?;
            return (!inner.contains('\\')).then(|| Self::Str(inner.to_owned()));
        }
        if let Some(v) = ticked("integer ") {
            return v.parse().ok().map(Self::Integer);
        }
        if let Some(v) = ticked("floating point ") {
            return v.parse().ok().map(Self::Float);
        }
        if let Some(v) = ticked("boolean ") {
            return v.parse().ok().map(Self::Boolean);
        }
        match what {
            "sequence" => Some(Self::Sequence),
            "map" => Some(Self::Map),
            _ => None,
        }
    }

    fn fits(&self, value: &toml::Value) -> bool {
        use toml::Value as V;
        match (self, value) {
            (Self::Length(n), V::Array(a)) => a.len() == *n,
            (Self::Str(s), V::String(v)) => s == v,
            (Self::Integer(i), V::Integer(v)) => i == v,
            (Self::Float(f), V::Float(v)) => f == v || (f.is_nan() && v.is_nan()),
            (Self::Boolean(b), V::Boolean(v)) => b == v,
            (Self::Sequence, V::Array(_)) | (Self::Map, V::Table(_)) => true,
            _ => false,
        }
    }
}

/// The key under `table` (its sub-tables included, as a dotted path; never `kind`) whose value
/// is the one an error describes: a tagged table is parsed as a whole, its sub-tables with it,
/// and the error names no field. `None` unless exactly one key fits.
fn key_fitting(text: &str, table: &str, unexpected: &Unexpected) -> Option<String> {
    fn fitting(t: &toml::Table, prefix: &str, u: &Unexpected, out: &mut Vec<String>) {
        for (k, v) in t.iter().filter(|(k, _)| k.as_str() != "kind") {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            if u.fits(v) {
                out.push(path.clone());
            }
            if let toml::Value::Table(sub) = v {
                fitting(sub, &path, u, out);
            }
        }
    }
    let doc: toml::Table = text.parse().ok()?;
    let entries = table
        .split('.')
        .try_fold(&doc, |t, k| t.get(k)?.as_table())?;
    let mut keys = Vec::new();
    fitting(entries, "", unexpected, &mut keys);
    let key = keys.pop()?;
    keys.is_empty().then_some(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_value_of_a_type_or_length_error() {
        let cases = [
            (
                "invalid length 1, expected an array of length 2",
                Unexpected::Length(1),
            ),
            (
                "invalid type: string \"fast\", expected an array of length 2",
                Unexpected::Str("fast".into()),
            ),
            (
                "invalid type: integer `3`, expected a string",
                Unexpected::Integer(3),
            ),
            (
                "invalid type: floating point `1.5`, expected a string",
                Unexpected::Float(1.5),
            ),
            (
                "invalid type: boolean `true`, expected f64",
                Unexpected::Boolean(true),
            ),
            ("invalid type: sequence, expected f64", Unexpected::Sequence),
            (
                "invalid value: integer `-1`, expected u32",
                Unexpected::Integer(-1),
            ),
        ];
        for (message, value) in cases {
            assert_eq!(Unexpected::parse(message), Some(value), "{message}");
        }
        assert_eq!(Unexpected::parse("missing field `kp`"), None);
    }

    #[test]
    fn names_the_one_key_that_fits() {
        let text = "[controller]\nkind = \"x\"\nkv = [1.0, 2.0]\nkp = [1.0]\nname = \"fast\"\n";
        let key = |m| key_fitting(text, "controller", &Unexpected::parse(m)?);
        assert_eq!(
            key("invalid length 1, expected an array of length 2").as_deref(),
            Some("kp")
        );
        assert_eq!(
            key("invalid type: string \"fast\", expected f64").as_deref(),
            Some("name")
        );
        // Two arrays: no single key.
        assert_eq!(key("invalid type: sequence, expected f64"), None);
        // The tag is never the culprit of a field's error.
        assert_eq!(key("invalid type: string \"x\", expected f64"), None);
        // Sub-tables are parsed with their table: searched too, named by their path.
        let text = "[model]\nkind = \"m\"\ncurrent = [0.2, 0.2, 0.0]\n[model.actuators]\nweights = [1.0, 1.0, 1.0]\nroll = \"active\"\n";
        let key = |m| key_fitting(text, "model", &Unexpected::parse(m)?);
        assert_eq!(
            key("invalid length 3, expected 4 elements in sequence"),
            None
        );
        assert_eq!(
            key("invalid type: string \"active\", expected f64").as_deref(),
            Some("actuators.roll")
        );
    }
}
