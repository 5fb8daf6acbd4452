//! Parse, then resolve, then run: the settings `auv run` works with, from its arguments.

use std::path::{Path, PathBuf};

use auv_core::scenario::{Scenario, ScenarioError};

use crate::args::RunArgs;
use crate::error::{CliError, scenario_message};
use crate::overrides::{self, Override};

/// Where a scenario came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A file.
    File(PathBuf),
    /// A built-in scenario, by its full name.
    Builtin(String),
}

/// Everything `auv run` needs, resolved and validated.
#[derive(Debug)]
pub struct RunSettings {
    /// The validated scenario, overrides applied.
    pub scenario: Scenario,
    /// Where it came from.
    pub source: Source,
    /// The output file.
    pub output: PathBuf,
    /// No progress bar and no summary line.
    pub quiet: bool,
    /// The overrides, as given (recorded in the file's metadata).
    pub overrides: Vec<String>,
}

impl RunSettings {
    /// Resolves the arguments: reads the scenario (file or built-in), applies `--set`,
    /// `--rtol`, `--atol` and `--rate`, validates, and chooses the output path.
    ///
    /// # Errors
    /// A [`CliError`] naming the file, line and key of a scenario error, or the override at
    /// fault.
    pub fn resolve(args: &RunArgs) -> Result<Self, CliError> {
        let (text, source) = read_source(&args.scenario)?;
        let mut sets = args
            .set
            .iter()
            .map(|s| Override::parse(s))
            .collect::<Result<Vec<_>, _>>()?;
        let mut given: Vec<String> = args.set.clone();
        let mut flag = |key: &str, flag: &str, value: Option<f64>| -> Result<(), CliError> {
            if let Some(v) = value {
                if !(v.is_finite() && v > 0.0) {
                    return Err(CliError::new(format!(
                        "{flag} {v}: must be a finite positive number"
                    )));
                }
                let raw = format!("{v:?}");
                given.push(format!("{key}={raw}"));
                sets.push(Override::new(key, &raw));
            }
            Ok(())
        };
        flag("solver.rtol", "--rtol", args.rtol)?;
        flag("solver.atol", "--atol", args.atol)?;
        if let Some(hz) = args.rate
            && !(hz.is_finite() && hz > 0.0)
        {
            return Err(CliError::new(format!(
                "--rate {hz}: must be a finite positive number of samples per second"
            )));
        }
        flag("time.step", "--rate", args.rate.map(|hz| 1.0 / hz))?;
        let scenario = build(&text, &source, &sets)?;
        let output = args
            .output
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.mcap", file_stem(scenario.name()))));
        Ok(Self {
            scenario,
            source,
            output,
            quiet: args.quiet,
            overrides: given,
        })
    }
}

/// The scenario text: the file when `arg` names one, else the built-in it names.
pub fn read_source(arg: &str) -> Result<(String, Source), CliError> {
    let path = Path::new(arg);
    if path.exists() || arg.ends_with(".toml") || arg.contains(std::path::MAIN_SEPARATOR) {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::with_source(format!("cannot read the scenario `{arg}`"), e))?;
        return Ok((text, Source::File(path.to_owned())));
    }
    let builtin = Scenario::builtin(arg).map_err(|e| {
        CliError::new(format!(
            "`{arg}` is neither a scenario file nor a built-in scenario: {}",
            e.message
        ))
    })?;
    let name = builtin.name().to_owned();
    let text = auv_core::scenario::BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .map_or_else(|| builtin.to_toml(), |(_, t)| (*t).to_owned());
    Ok((text, Source::Builtin(name)))
}

fn locate(mut e: ScenarioError, source: &Source) -> ScenarioError {
    match source {
        Source::File(p) => e.path = Some(p.clone()),
        Source::Builtin(n) => e.path = Some(PathBuf::from(format!("<built-in {n}>"))),
    }
    e
}

/// Parses and validates the scenario with the overrides applied. Errors in the file itself
/// keep its line numbers; errors about an overridden key name the `--set`.
pub fn build(text: &str, source: &Source, sets: &[Override]) -> Result<Scenario, CliError> {
    if sets.is_empty() {
        return Scenario::from_toml_str(text).map_err(|e| locate(e, source).into());
    }
    let modified = overrides::apply(text, sets).map_err(|_| {
        // Not TOML at all: report the file's own syntax error.
        match Scenario::from_toml_str(text) {
            Err(e) => CliError::from(locate(e, source)),
            Ok(_) => CliError::new("cannot apply --set to the scenario"),
        }
    })?;
    match Scenario::from_toml_str(&modified) {
        Ok(s) => Ok(s),
        Err(e) => {
            if let Some(o) = e
                .key
                .as_deref()
                .and_then(|k| sets.iter().rev().find(|o| o.concerns(k)))
            {
                let key = e.key.clone().unwrap_or_default();
                return Err(CliError::new(format!(
                    "--set {}={}: {key}: {}",
                    o.key, o.raw, e.message
                )));
            }
            // An error of the file itself: its own line numbers when the file alone shows it.
            match Scenario::from_toml_str(text) {
                Err(orig) if orig.key == e.key => Err(locate(orig, source).into()),
                _ => {
                    let mut e = locate(e, source);
                    e.line = None;
                    Err(CliError::new(format!(
                        "{} (with the --set overrides)",
                        scenario_message(&e)
                    )))
                }
            }
        }
    }
}

/// A file name from a scenario name (path separators replaced).
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c == '/' || c == '\\' || c == '\0' {
                '_'
            } else {
                c
            }
        })
        .collect()
}
