//! [`Failed`]: an error together with the partial result computed before it.

use crate::Error;

/// An error together with the partial result computed up to the failure.
///
/// `solve_ivp` returns `Err(Failed { error, partial })`, where `partial` holds the output up to
/// the last accepted step (its status is [`Status::Failed`](super::Status::Failed)). `Display`
/// and `source` delegate to `error`.
#[derive(Debug, Clone, PartialEq)]
pub struct Failed<S> {
    /// Why the computation stopped.
    pub error: Error,
    /// What was computed before it stopped.
    pub partial: S,
}

impl<S> Failed<S> {
    /// Drops the partial result.
    #[must_use]
    pub fn into_error(self) -> Error {
        self.error
    }
}

impl<S> std::fmt::Display for Failed<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(&self.error, f)
    }
}

impl<S: std::fmt::Debug> std::error::Error for Failed<S> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        std::error::Error::source(&self.error)
    }
}

impl<S> From<Failed<S>> for Error {
    fn from(f: Failed<S>) -> Self {
        f.error
    }
}
