//! Recording runs to MCAP files that open in [Foxglove](https://foxglove.dev) (cargo feature
//! `mcap`, on by default).
//!
//! One implementation serves the `auv run` command and the Python module: a [`Recorder`]
//! takes a [`Scenario`] and its samples one at a time (memory stays flat however long the
//! run), and [`write_run`] records an already computed [`ScenarioRun`].
//!
//! # File content
//!
//! Every message is JSON with a jsonschema; chunks are zstd-compressed; the summary section,
//! message/chunk/metadata/attachment indexes and all CRCs are written. Log and publish times
//! are **simulation time in nanoseconds**, time 0 being `t = 0`.
//!
//! | topic | schema | content |
//! |-------|--------|---------|
//! | `/tf` | `foxglove.FrameTransform` | `enu → ned` once (static), then `ned → auv` and, when tracking, `ned → auv_reference` at every sample |
//! | `/auv/pose` | `foxglove.PoseInFrame` | the vehicle's pose in `ned` at every sample |
//! | `/auv/path` | `foxglove.PosesInFrame` | the path so far, decimated to at most [`RecordSettings::path_max_poses`] poses, now and then |
//! | `/auv/reference_path` | `foxglove.PosesInFrame` | the same for the reference (tracking only) |
//! | `/auv/events` | `foxglove.Log` | singularities, the run's end, warnings |
//! | `/auv/state` | `auv.State` | `t`, `q.{x,y,z,roll,pitch,yaw}`, `v.{v_x,omega_x,omega_y,omega_z}`, `x.{x1..x6}`, `u.{u1..u4}`, `zeta[]`, `reference.{q,v,x,u}`, `error.{x,y,z,roll,pitch,yaw,position,chained,chained_norm,input}` |
//!
//! The world frame `ned` is North–East–Down as in the book (z down). Foxglove's 3-D panel is
//! z-up, so the recording also publishes the fixed frame `enu` as the parent of `ned`
//! (a rotation by π about (1, 1, 0)/√2): choose `enu` as the display frame and depth points
//! down on screen.
//!
//! A metadata record `scenario` holds the scenario (TOML text and JSON), the crate version
//! and the integrator settings; the TOML is also attached as `scenario.toml`. A metadata
//! record `result` written by [`Recorder::finish`] holds how the run ended and its final
//! errors.
//!
//! # Example
//! ```no_run
//! use auv_core::scenario::Scenario;
//! use auv_record::RecordSettings;
//!
//! let scenario = Scenario::builtin("book-4.3")?;
//! let (run, error) = match scenario.run() {
//!     Ok(run) => (run, None),
//!     Err(failed) => (failed.partial, Some(failed.error)),
//! };
//! auv_record::write_run("book-4.3.mcap", &scenario, &run, error.as_ref(), RecordSettings::default())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod json;
mod mcap_writer;
mod messages;
mod path;
mod recorder;
pub mod schemas;
mod writer_thread;

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

pub use error::RecordError;
pub use recorder::{Recorder, failure_time};

use auv_core::integrate::Stats;
use auv_core::scenario::{Scenario, ScenarioRun, ScenarioSample};
use auv_core::simulate::RunSummary;
use auv_core::{Error, Failed};

/// The topics of a recording.
pub mod topics {
    /// Frame transforms (`foxglove.FrameTransform`).
    pub const TF: &str = "/tf";
    /// The vehicle's pose (`foxglove.PoseInFrame`).
    pub const POSE: &str = "/auv/pose";
    /// The vehicle's path (`foxglove.PosesInFrame`).
    pub const PATH: &str = "/auv/path";
    /// The reference's path (`foxglove.PosesInFrame`).
    pub const REFERENCE_PATH: &str = "/auv/reference_path";
    /// Events (`foxglove.Log`).
    pub const EVENTS: &str = "/auv/events";
    /// The closed-loop state (`auv.State`).
    pub const STATE: &str = "/auv/state";
    /// Every topic, in the order the channels are added.
    pub const ALL: [&str; 6] = [TF, POSE, PATH, REFERENCE_PATH, EVENTS, STATE];
}

/// The coordinate frames of a recording.
pub mod frames {
    /// The z-up display frame, parent of [`NED`].
    pub const ENU: &str = "enu";
    /// The world frame of the book: x north, y east, z down.
    pub const NED: &str = "ned";
    /// The vehicle's body frame (x forward, y starboard, z down).
    pub const VEHICLE: &str = "auv";
    /// The reference vehicle's frame (tracking only).
    pub const REFERENCE: &str = "auv_reference";
}

/// Name of the metadata record holding the scenario.
pub const METADATA_SCENARIO: &str = "scenario";
/// Name of the metadata record holding the run's result.
pub const METADATA_RESULT: &str = "result";
/// Name of the attachment holding the scenario's TOML text.
pub const ATTACHMENT_SCENARIO: &str = "scenario.toml";

/// Poses a path message may carry per recorded sample, on average (per path): path messages
/// wait until the samples since the last one have earned their length, so the paths cost
/// O(1) per sample however long the run.
pub const PATH_POSES_PER_SAMPLE: f64 = 4.0;

/// Default target size of a chunk before compression (1 MiB): see
/// [`RecordSettings::chunk_size`].
pub const CHUNK_SIZE: u64 = 1 << 20;

/// Settings of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSettings {
    /// Least simulated time between two `/auv/path` messages, in seconds (default `0.5`).
    /// A path message also waits until it fits the budget of [`PATH_POSES_PER_SAMPLE`], so
    /// on long runs the paths update about every `path_max_poses / 8` to `/ 4` samples.
    pub path_period: f64,
    /// Most poses kept in a path message (default `500`); older poses are decimated evenly.
    pub path_max_poses: usize,
    /// zstd compression level (default `1`, the fastest positive level; `0` means zstd's own
    /// default, 3). On a long run, level 3 makes the file about 5 % smaller for about 1.2× the
    /// CPU time (docs/benchmarks.md).
    pub compression_level: u32,
    /// zstd worker threads for each chunk (default `0`: a chunk is compressed in one call on
    /// the thread that compresses it, see [`writer_thread`](Self::writer_thread)). Workers
    /// help only with chunks of several MiB; with the writer thread the two cores already
    /// share the compression.
    pub compression_threads: u32,
    /// Whether the MCAP writer runs on a thread of its own (default `true`): the recording
    /// thread (in `auv run`, the simulation) encodes the messages as JSON straight into a
    /// chunk, and the writer thread compresses the full chunk (one zstd call), computes its
    /// CRC and writes it. When a chunk is full while the writer thread is still busy with the
    /// previous one, the recording thread compresses it itself, so the two cores share
    /// zstd's work. It takes effect for [`Recorder::create`] and [`Recorder::new_threaded`]
    /// (writers that can move to another thread); [`Recorder::new`] always writes on the
    /// calling thread. At most four chunks exist, so memory stays flat.
    pub writer_thread: bool,
    /// Target size of a chunk before compression, in bytes (default [`CHUNK_SIZE`], 1 MiB;
    /// a chunk closes with the first message that reaches it). Smaller chunks let the two
    /// threads take turns more evenly and use less memory; larger ones compress a little
    /// better. A reader seeking into the file decompresses one chunk.
    pub chunk_size: u64,
    /// Extra entries of the `scenario` metadata record (e.g. the command line).
    pub metadata: BTreeMap<String, String>,
}

impl Default for RecordSettings {
    fn default() -> Self {
        Self {
            path_period: 0.5,
            path_max_poses: 500,
            compression_level: 1,
            compression_threads: 0,
            writer_thread: true,
            chunk_size: CHUNK_SIZE,
            metadata: BTreeMap::new(),
        }
    }
}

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

/// How a run ended, for [`Recorder::finish`].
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
    /// The outcome of [`Scenario::run_streaming`].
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

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordSummary {
    /// Samples recorded.
    pub samples: usize,
    /// Messages written, on all channels.
    pub messages: u64,
    /// The last sample recorded.
    pub last: Option<ScenarioSample>,
    /// The text of the end event on `/auv/events`.
    pub end_message: String,
}

/// Records an already computed run to the file at `path` (what `auv.Result.to_mcap()` calls).
///
/// `error` is the error of a run that ended early (its [`Failed::error`]), `None` for a
/// completed run.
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
