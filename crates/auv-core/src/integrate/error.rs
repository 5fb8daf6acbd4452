//! Errors of the integrator.

/// Why an integration stopped before reaching the end of its time span.
///
/// Every variant carries the time `t` that was reached; the solution computed up to `t` is
/// returned beside the error (see [`Failed`](super::Failed)).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The step size fell below the resolution of floating-point time near `t`.
    #[error("required step size {h:e} is below the floating-point resolution at t = {t}")]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// The step size that would have been needed.
        h: f64,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("non-finite {what} in component {component} at t = {t}")]
    NonFinite {
        /// Time reached.
        t: f64,
        /// `"state"`, `"derivative"` or `"event function"`.
        what: &'static str,
        /// Index of the first non-finite component (for an event function: the index of the
        /// event).
        component: usize,
    },
    /// The step limit was reached.
    #[error("step limit of {steps} steps reached at t = {t}")]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// The limit.
        steps: usize,
    },
    /// The caller asked the integration to stop (an [`Observer`](super::Observer) whose
    /// `keep_going` said no: Ctrl-C in the command-line tool or in Python).
    #[error("interrupted at t = {t}")]
    Interrupted {
        /// Time reached (the last accepted step).
        t: f64,
    },
    /// The right-hand side returned an error.
    #[error("right-hand side failed at t = {t}: {source}")]
    Rhs {
        /// Time at which the right-hand side was evaluated.
        t: f64,
        /// The error it returned.
        source: Box<crate::Error>,
    },
    /// A sample of the solution (an output time's derived quantities: a closed loop's
    /// reference, inputs and errors) could not be computed, though the right-hand side could.
    #[error("the sample at t = {t} failed: {source}")]
    Sample {
        /// The output time.
        t: f64,
        /// Why the sample failed.
        source: Box<crate::Error>,
    },
}
