//! How the errors met during a run are reported: with the time, as the run's failure.

use super::RunSummary;
use crate::controllers::Controller;
use crate::error::{SingularityError, SingularityKind};
use crate::integrate::{IntegrationError, Status};
use crate::reference::FlatTrajectory;
use crate::{Error, Failed};

/// A loop of controller `C` needs a reference if `C` tracks one.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `reference` when a tracking controller gets none.
pub(crate) fn check_reference<C: Controller<NC>, const NC: usize>(
    reference: Option<&dyn FlatTrajectory>,
) -> crate::Result<()> {
    if C::TRACKS_REFERENCE && reference.is_none() {
        return Err(Error::InvalidParameter {
            name: "reference",
            value: f64::NAN,
            reason: "this controller tracks a reference trajectory; none was given",
        });
    }
    Ok(())
}

/// The run ended with `error`: the summary so far, marked failed.
#[allow(clippy::result_large_err)]
pub(crate) fn failed(
    mut summary: RunSummary,
    error: Error,
) -> std::result::Result<RunSummary, Failed<RunSummary>> {
    summary.status = Status::Failed;
    summary.message = error.to_string();
    Err(Failed {
        error,
        partial: summary,
    })
}

/// A singularity without a time gets `t`.
pub(crate) fn with_time(e: Error, t: f64) -> Error {
    match e {
        Error::Singularity(s) if s.t.is_none() => s.at_time(t).into(),
        other => other,
    }
}

/// An error of the closed loop's right-hand side at time `t` of a run: a singularity gets the
/// time; an invalid value, which knows no time (non-finite flat outputs from a user's
/// reference, say), is reported as the right-hand side's failure at `t` with that value as its
/// source, so that the run fails there like any integrator failure, with its time and its
/// partial result, rather than like a bad argument before the start.
fn during_run(e: Error, t: f64) -> Error {
    match e {
        Error::InvalidParameter { .. } => IntegrationError::Rhs {
            t,
            source: Box::new(e),
        }
        .into(),
        other => with_time(other, t),
    }
}

/// [`during_run`] for the sample at output time `t`: an invalid value is the sample's failure
/// ([`IntegrationError::Sample`]), not the right-hand side's.
pub(crate) fn sample_failed(e: Error, t: f64) -> Error {
    match e {
        Error::InvalidParameter { .. } => IntegrationError::Sample {
            t,
            source: Box::new(e),
        }
        .into(),
        other => with_time(other, t),
    }
}

/// A right-hand-side failure that is a singularity is reported as the singularity itself; a
/// trial stage that stepped across a singular surface (out of the chained form's domain, θ or ψ
/// past ±π/2) is reported as that singularity; an invalid value stays the right-hand side's
/// failure at its time ([`during_run`]).
pub(crate) fn unwrap_rhs(e: Error) -> Error {
    match e {
        Error::Integration(IntegrationError::Rhs { t, source }) => match *source {
            Error::Domain(d) if d.quantity == "θ" || d.quantity == "ψ" => {
                let (kind, quantity) = if d.quantity == "θ" {
                    (SingularityKind::PitchGimbalLock, "cos θ")
                } else {
                    (SingularityKind::CosPsiCosThetaZero, "cos ψ")
                };
                SingularityError::new(kind, quantity, d.value.cos(), &[])
                    .at_time(t)
                    .into()
            }
            other => during_run(other, t),
        },
        other => other,
    }
}
