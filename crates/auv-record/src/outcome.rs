//! How a run ended: what [`Recorder::finish`](crate::Recorder::finish) records of it.

use auv_core::integrate::Stats;
use auv_core::scenario::ScenarioRun;
use auv_core::simulate::RunSummary;
use auv_core::{Error, Failed};

/// How a run ended, for [`Recorder::finish`](crate::Recorder::finish).
#[derive(Debug, Clone, Copy)]
pub enum Outcome<'a> {
    /// The run reached the end of its time span.
    Completed {
        /// Integrator work counters.
        stats: Stats,
    },
    /// The run ended early (a singularity, an integration failure).
    Failed {
        /// Why.
        error: &'a Error,
        /// Integrator work counters up to the failure.
        stats: Stats,
    },
    /// The run was stopped from outside (Ctrl-C, SIGTERM) before its end.
    Interrupted,
}

impl<'a> Outcome<'a> {
    /// The outcome of [`Scenario::run_streaming`](auv_core::scenario::Scenario::run_streaming).
    #[must_use]
    pub fn of_streaming(result: &'a Result<RunSummary, Failed<RunSummary>>) -> Self {
        match result {
            Ok(s) => Self::Completed { stats: s.stats },
            Err(f) => Self::Failed {
                error: &f.error,
                stats: f.partial.stats,
            },
        }
    }

    /// The outcome of a computed run, with its error when it ended early.
    #[must_use]
    pub const fn of_run(run: &ScenarioRun, error: Option<&'a Error>) -> Self {
        match error {
            None => Self::Completed { stats: run.stats },
            Some(error) => Self::Failed {
                error,
                stats: run.stats,
            },
        }
    }

    /// The integrator counters, when known.
    #[must_use]
    pub const fn stats(&self) -> Option<Stats> {
        match self {
            Self::Completed { stats } | Self::Failed { stats, .. } => Some(*stats),
            Self::Interrupted => None,
        }
    }
}

/// The time of a failure, when the error knows it.
#[must_use]
pub fn failure_time(error: &Error) -> Option<f64> {
    use auv_core::integrate::IntegrationError as E;
    match error {
        Error::Singularity(e) => e.t,
        Error::Integration(
            E::StepSizeTooSmall { t, .. }
            | E::NonFinite { t, .. }
            | E::MaxSteps { t, .. }
            | E::Interrupted { t }
            | E::Rhs { t, .. }
            | E::Sample { t, .. },
        ) => Some(*t),
        _ => None,
    }
}

/// A stable snake_case name of an error's kind (the singularity's own name for singularities).
#[must_use]
pub(crate) fn error_kind(error: &Error) -> &'static str {
    match error {
        Error::Singularity(e) => e.kind.name(),
        Error::Domain(_) => "domain",
        Error::Integration(_) => "integration",
        Error::Scenario(_) => "scenario",
        Error::InvalidParameter { .. } => "invalid_parameter",
    }
}
