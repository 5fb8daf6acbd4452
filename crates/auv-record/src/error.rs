//! Errors of the recorder.

use std::path::PathBuf;

/// A recording could not be written.
///
/// # How to fix
/// Check that the output path is a writable file in an existing directory (not a directory
/// itself) and that the disk is not full.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The output file could not be created or written.
    #[error("cannot write `{}`: {source}", .path.display())]
    Io {
        /// The output file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The writer (not a named file: e.g. a buffer or a stream) failed.
    #[error("cannot write the MCAP recording: {source}")]
    Write {
        /// The writer's error.
        #[source]
        source: std::io::Error,
    },
    /// A message could not be encoded as JSON.
    #[error("cannot encode a message as JSON: {0}")]
    Json(#[from] serde_json::Error),
}
