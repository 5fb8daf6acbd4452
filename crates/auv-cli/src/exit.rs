//! The exit codes of `auv`.

use std::process::ExitCode;

/// How `auv` exits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum ExitStatus {
    /// 0: the command succeeded (for `run`: the run reached the end of its time span).
    Success = 0,
    /// 1: the run ended early, at a singularity or an integration failure; the recording is
    /// still finalized and valid, with the data up to that moment.
    Failure = 1,
    /// 2: bad arguments, a bad scenario, an I/O error or an internal error.
    Error = 2,
    /// 130: interrupted by SIGINT or SIGTERM; the recording is finalized and valid.
    Interrupted = 130,
}

impl From<ExitStatus> for ExitCode {
    fn from(status: ExitStatus) -> Self {
        Self::from(status as u8)
    }
}
