//! # auv-record
//!
//! Records [`auv_core`] scenario runs to MCAP files that open in [Foxglove](https://foxglove.dev).
//! One implementation serves the `auv run` command and the Python module: a [`Recorder`]
//! takes a [`Scenario`](auv_core::scenario::Scenario) and its samples one at a time (memory
//! stays flat however long the run), and [`write_run`] records an already computed
//! [`ScenarioRun`](auv_core::scenario::ScenarioRun).
//!
//! # File content
//!
//! Every message is JSON with a jsonschema ([`schemas`]): Foxglove's well-known schemas, so its
//! 3-D, Plot and Log panels understand them, and the recorder's own `auv.State`. Chunks are
//! zstd-compressed; the summary section, message/chunk/metadata/attachment indexes and all
//! CRCs are written. Log and publish times are **simulation time in nanoseconds**, time 0
//! being `t = 0`.
//!
//! | topic | schema | content |
//! |-------|--------|---------|
//! | `/tf` | `foxglove.FrameTransform` | `enu → ned` once (static), then `ned → auv` and, when tracking, `ned → auv_reference` at every sample |
//! | `/auv/pose` | `foxglove.PoseInFrame` | the vehicle's pose in `ned` at every sample |
//! | `/auv/path` | `foxglove.PosesInFrame` | the path so far, decimated to at most [`RecordSettings::path_max_poses`] poses, now and then |
//! | `/auv/reference_path` | `foxglove.PosesInFrame` | the same for the reference (tracking only) |
//! | `/auv/events` | `foxglove.Log` | singularities, the run's end, warnings |
//! | `/auv/state` | `auv.State` | `t`, `q.{x,y,z,roll,pitch,yaw}`, `v.{v_x,omega_x,omega_y,omega_z}`, `x.{x1..x6}`, `u.{u1..u4}`, `zeta[]`, `reference.{q,v,x,u}`, `error.{x,y,z,roll,pitch,yaw,position,chained,chained_norm,input}` |
//! | `/auv/scene` | `foxglove.SceneUpdate` | the vehicle's body with its fins at their angles, the reference's ghost, the active leg, the current (at most every [`RecordSettings::scene_period`]) |
//! | `/auv/mission/scene` | `foxglove.SceneUpdate` | a mission's planned path and waypoints, once |
//!
//! The world frame `ned` is North–East–Down as in the book (z down). Foxglove's 3-D panel is
//! z-up, so the recording also publishes the fixed frame `enu` as the parent of `ned`
//! (a rotation by π about (1, 1, 0)/√2): choose `enu` as the display frame and depth points
//! down on screen ([`frames`]).
//!
//! A metadata record [`METADATA_SCENARIO`] holds the scenario (TOML text and JSON), the
//! version and the integrator settings; the TOML is also attached as
//! [`ATTACHMENT_SCENARIO`]. A metadata record [`METADATA_RESULT`] written by
//! [`Recorder::finish`] holds how the run ended and its final errors.
//!
//! How to open a recording in Foxglove, and every field of every channel: `docs/foxglove.md`
//! of the repository.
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

mod channels;
mod computed;
mod error;
mod event;
pub mod frames;
mod json;
mod mcap_writer;
mod messages;
mod metadata;
mod outcome;
mod path;
mod recorder;
mod scene;
pub mod schemas;
mod settings;
mod sink;
pub mod topics;
mod writer_thread;

pub use computed::{write_run, write_run_to};
pub use error::RecordError;
pub use event::Level;
pub use metadata::{ATTACHMENT_SCENARIO, METADATA_RESULT, METADATA_SCENARIO};
pub use outcome::{Outcome, failure_time};
pub use recorder::{RecordSummary, Recorder};
pub use settings::{CHUNK_SIZE, PATH_POSES_PER_SAMPLE, RecordSettings};
