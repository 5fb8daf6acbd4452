//! Recording a run that is already computed.

use std::io::{Seek, Write};
use std::path::Path;

use auv_core::Error;
use auv_core::scenario::{Scenario, ScenarioRun};

use crate::error::RecordError;
use crate::outcome::Outcome;
use crate::recorder::{RecordSummary, Recorder};
use crate::settings::RecordSettings;

/// Records an already computed run to the file at `path`.
///
/// `error` is the error of a run that ended early (its [`Failed::error`](auv_core::Failed)),
/// `None` for a completed run.
///
/// # Errors
/// [`RecordError`] when the file cannot be created or written.
pub fn write_run(
    path: impl AsRef<Path>,
    scenario: &Scenario,
    run: &ScenarioRun,
    error: Option<&Error>,
    settings: RecordSettings,
) -> Result<RecordSummary, RecordError> {
    let mut recorder = Recorder::create(path, scenario, settings)?;
    for s in &run.samples {
        recorder.sample(s)?;
    }
    recorder.finish(&Outcome::of_run(run, error))
}

/// As [`write_run`], to any seekable writer (e.g. `Cursor<Vec<u8>>` for the bytes); returns
/// the writer.
///
/// # Errors
/// [`RecordError`] when writing fails.
pub fn write_run_to<W: Write + Seek>(
    writer: W,
    scenario: &Scenario,
    run: &ScenarioRun,
    error: Option<&Error>,
    settings: RecordSettings,
) -> Result<(RecordSummary, W), RecordError> {
    let mut recorder = Recorder::new(writer, scenario, settings)?;
    for s in &run.samples {
        recorder.sample(s)?;
    }
    recorder.finish_into_inner(&Outcome::of_run(run, error))
}
