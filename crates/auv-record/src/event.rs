//! The events of `/auv/events`: their level, and the event that ends a recording.

use auv_core::Error;

use crate::outcome::{Outcome, error_kind};

/// Level of an event (`foxglove.LogLevel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Level {
    /// Debugging detail.
    Debug = 1,
    /// Information (the run's end).
    Info = 2,
    /// A warning (an interrupted run).
    Warning = 3,
    /// An error (a singularity or integration failure).
    Error = 4,
    /// A fatal error.
    Fatal = 5,
}

/// The level and text of the event saying how a run ended at time `t` after `samples` samples.
pub(crate) fn end_event(outcome: &Outcome<'_>, t: f64, samples: usize) -> (Level, String) {
    match outcome {
        Outcome::Completed { stats } => (
            Level::Info,
            format!(
                "run completed at t = {t}: {samples} samples, nfev = {}",
                stats.nfev
            ),
        ),
        Outcome::Failed { error, .. } => {
            let what = match error {
                Error::Singularity(e) => format!("singularity `{}`", e.kind.name()),
                Error::Integration(_) => "integration failure".to_owned(),
                other => format!("`{}` error", error_kind(other)),
            };
            (
                Level::Error,
                format!("run ended early at t = {t} ({samples} samples): {what}: {error}"),
            )
        }
        Outcome::Interrupted => (
            Level::Warning,
            format!("run interrupted at t = {t} ({samples} samples recorded)"),
        ),
    }
}
