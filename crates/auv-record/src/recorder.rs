//! The streaming recorder: one MCAP file per run.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use mcap::Attachment;
use mcap::records::{MessageHeader, Metadata};

use crate::error::RecordError;
use crate::json::WriteJson;
use crate::mcap_writer::{McapWriter, WriterOptions};
use crate::messages::{
    self, FrameTransform, Log, Pose, PoseInFrame, PoseJson, PosesInFrame, State, Time,
};
use crate::path::DecimatedPath;
use crate::schemas::{self, MESSAGE_ENCODING, SchemaDef};
use crate::writer_thread::{Stopped, WriterThread};
use crate::{Level, Outcome, RecordSettings, RecordSummary, frames, topics};
use auv_core::Error;
use auv_core::scenario::{Scenario, ScenarioSample};

/// Channel ids, in the order the channels are added.
#[derive(Debug, Clone, Copy)]
struct Channels {
    tf: u16,
    pose: u16,
    path: u16,
    reference_path: u16,
    events: u16,
    state: u16,
}

/// Where messages go: the MCAP writer itself, or a thread that owns it.
enum Backend<W: Write + Seek> {
    Direct(Box<McapWriter<W>>),
    Thread(Box<WriterThread<W>>),
    /// The writer thread failed and the writer did not come back.
    Lost,
}

/// The writer with its counters.
struct Sink<W: Write + Seek> {
    backend: Backend<W>,
    sequence: u32,
    messages: u64,
    file: Option<PathBuf>,
}

impl<W: Write + Seek> Sink<W> {
    fn error(&self, source: std::io::Error) -> RecordError {
        io_error(self.file.as_deref(), source)
    }

    /// The writer thread stopped on an error: keep the writer (it finalizes the file when
    /// dropped) and report the error.
    fn stopped(&mut self, stopped: Stopped<W>) -> RecordError {
        self.backend = stopped.writer.map_or(Backend::Lost, Backend::Direct);
        self.error(stopped.error)
    }

    /// The MCAP writer, taken back from its thread (every message handed over is written
    /// first).
    fn writer(&mut self) -> Result<&mut McapWriter<W>, RecordError> {
        match std::mem::replace(&mut self.backend, Backend::Lost) {
            Backend::Thread(thread) => match thread.join() {
                Ok(writer) => self.backend = Backend::Direct(writer),
                Err(stopped) => return Err(self.stopped(stopped)),
            },
            other => self.backend = other,
        }
        match &mut self.backend {
            Backend::Direct(writer) => Ok(writer),
            _ => Err(lost()),
        }
    }

    fn write(
        &mut self,
        channel_id: u16,
        ns: u64,
        msg: &(impl WriteJson + ?Sized),
    ) -> Result<(), RecordError> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        match &mut self.backend {
            Backend::Thread(thread) => {
                if let Err(stopped) = thread.write(&header, msg) {
                    return Err(self.stopped(stopped));
                }
            }
            Backend::Direct(writer) => {
                if let Err(e) = writer.write_message(&header, |b| msg.write_json(b)) {
                    return Err(self.error(e));
                }
            }
            Backend::Lost => return Err(lost()),
        }
        self.messages += 1;
        Ok(())
    }
}

/// A write to `file` (or to an unnamed writer) failed.
fn io_error(file: Option<&Path>, source: std::io::Error) -> RecordError {
    match file {
        Some(path) => RecordError::Io {
            path: path.to_owned(),
            source,
        },
        None => RecordError::Write { source },
    }
}

/// The error once the writer is gone (its thread failed without handing it back).
fn lost() -> RecordError {
    RecordError::Write {
        source: std::io::Error::other("the MCAP writer was lost when its thread failed"),
    }
}

impl<W: Write + Seek + Send + 'static> Sink<W> {
    /// Moves the writer to a thread of its own (see [`RecordSettings::writer_thread`]); if no
    /// thread can be started, the recording goes on without one.
    fn spawn_writer_thread(&mut self) {
        self.backend = match std::mem::replace(&mut self.backend, Backend::Lost) {
            Backend::Direct(writer) => match WriterThread::spawn(writer) {
                Ok(thread) => Backend::Thread(Box::new(thread)),
                Err((writer, _)) => Backend::Direct(writer),
            },
            other => other,
        };
    }
}

/// Records a scenario run to an MCAP file that opens in Foxglove, one sample at a time
/// (memory stays flat however long the run).
///
/// Log and publish times are simulation time in nanoseconds (`t = 0` is time 0; a scenario
/// starting before 0 is shifted so that its start is time 0). See the [crate
/// documentation](crate) for the channels.
///
/// Call [`finish`](Self::finish) on every exit path: it writes the run's end event and the
/// summary section. A recorder dropped without `finish` (a panic) still finalizes the file
/// through the MCAP writer's `Drop`, without the end event.
///
/// # Example
/// ```
/// use auv_core::scenario::Scenario;
/// use auv_record::{Outcome, RecordSettings, Recorder};
///
/// let scenario = Scenario::builtin("book-4.3")?;
/// let mut out = std::io::Cursor::new(Vec::new());
/// let mut recorder = Recorder::new(&mut out, &scenario, RecordSettings::default())?;
/// let mut failed = None;
/// let result = scenario.run_streaming(|s| {
///     if failed.is_none() {
///         failed = recorder.sample(s).err();
///     }
/// });
/// assert!(failed.is_none());
/// let summary = recorder.finish(&Outcome::of_streaming(&result))?;
/// assert_eq!(summary.samples, 1001);
/// assert!(out.get_ref().starts_with(mcap::MAGIC));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Recorder<W: Write + Seek = BufWriter<File>> {
    sink: Sink<W>,
    channels: Channels,
    settings: RecordSettings,
    compensator_dim: usize,
    origin: f64,
    start: f64,
    path: DecimatedPath,
    reference_path: DecimatedPath,
    /// The vehicle's pose at the latest sample, with its JSON.
    vehicle: PoseJson,
    /// The reference's pose at the latest sample, with its JSON.
    reference: PoseJson,
    last_path_t: Option<f64>,
    since_path: usize,
    path_credit: f64,
    last: Option<ScenarioSample>,
    last_ns: u64,
    samples: usize,
}

impl Recorder<BufWriter<File>> {
    /// Creates the file at `path` and writes the file header, the schemas and channels, the
    /// scenario metadata and attachment, and the static `enu → ned` transform.
    ///
    /// # Errors
    /// [`RecordError::Io`] naming the path when the file cannot be created (a missing
    /// directory, a directory given as the path, no permission).
    pub fn create(
        path: impl AsRef<Path>,
        scenario: &Scenario,
        settings: RecordSettings,
    ) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let io = |source| RecordError::Io {
            path: path.to_owned(),
            source,
        };
        if path.is_dir() {
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory",
            )));
        }
        let file = File::create(path).map_err(io)?;
        Self::spawn(
            BufWriter::with_capacity(1 << 16, file),
            Some(path),
            scenario,
            settings,
        )
    }
}

impl<W: Write + Seek + Send + 'static> Recorder<W> {
    /// As [`Recorder::new`] (with the file named in errors), then the writer moves to a thread of its own when
    /// [`RecordSettings::writer_thread`] says so.
    fn spawn(
        writer: W,
        file: Option<&Path>,
        scenario: &Scenario,
        settings: RecordSettings,
    ) -> Result<Self, RecordError> {
        let threaded = settings.writer_thread;
        let mut recorder = Self::with_file(writer, file, scenario, settings)?;
        if threaded {
            recorder.sink.spawn_writer_thread();
        }
        Ok(recorder)
    }

    /// As [`new`](Recorder::new), with the MCAP writer (framing, CRCs, zstd) on a thread of
    /// its own when [`RecordSettings::writer_thread`] is set (the default): the recording
    /// thread only encodes messages. [`Recorder::create`] does this for files.
    ///
    /// # Errors
    /// [`RecordError`] when the writer fails.
    pub fn new_threaded(
        writer: W,
        scenario: &Scenario,
        settings: RecordSettings,
    ) -> Result<Self, RecordError> {
        Self::spawn(writer, None, scenario, settings)
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// A recorder writing to `writer` (a file, or a `Cursor<Vec<u8>>` for bytes in memory);
    /// see [`create`](Recorder::create).
    ///
    /// # Errors
    /// [`RecordError`] when the writer fails.
    pub fn new(
        writer: W,
        scenario: &Scenario,
        settings: RecordSettings,
    ) -> Result<Self, RecordError> {
        Self::with_file(writer, None, scenario, settings)
    }

    fn with_file(
        writer: W,
        file: Option<&Path>,
        scenario: &Scenario,
        settings: RecordSettings,
    ) -> Result<Self, RecordError> {
        let options = WriterOptions {
            compression_level: settings.compression_level,
            compression_threads: settings.compression_threads,
            chunk_size: settings.chunk_size,
            library: format!("auv-core/{}", env!("CARGO_PKG_VERSION")),
        };
        let created = McapWriter::new(writer, &options).map_err(|e| io_error(file, e))?;
        let mut sink = Sink {
            backend: Backend::Direct(Box::new(created)),
            sequence: 0,
            messages: 0,
            file: file.map(Path::to_owned),
        };
        let channels = add_channels(&mut sink)?;
        let spec = scenario.spec();
        let origin = spec.time.start.min(0.0);
        let max = settings.path_max_poses;
        let mut recorder = Self {
            sink,
            channels,
            compensator_dim: scenario.compensator_dim(),
            origin,
            start: spec.time.start,
            path: DecimatedPath::new(max),
            reference_path: DecimatedPath::new(max),
            vehicle: PoseJson::new(Pose::of_configuration(&nalgebra::Vector6::zeros())),
            reference: PoseJson::new(Pose::of_configuration(&nalgebra::Vector6::zeros())),
            last_path_t: None,
            since_path: 0,
            path_credit: max as f64,
            last: None,
            last_ns: 0,
            samples: 0,
            settings,
        };
        let start = recorder.ns(spec.time.start);
        recorder.last_ns = start;
        recorder.write_scenario(scenario, start)?;
        let ned_in_enu = PoseJson::new(Pose {
            position: messages::Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
            // A rotation by π about (1, 1, 0)/√2 swaps x and y and flips z: NED → ENU.
            orientation: messages::Quaternion {
                x: std::f64::consts::FRAC_1_SQRT_2,
                y: std::f64::consts::FRAC_1_SQRT_2,
                z: 0.0,
                w: 0.0,
            },
        });
        let ned_in_enu = FrameTransform {
            timestamp: Time::from_ns(start),
            parent_frame_id: frames::ENU,
            child_frame_id: frames::NED,
            pose: &ned_in_enu,
        };
        recorder.sink.write(channels.tf, start, &ned_in_enu)?;
        Ok(recorder)
    }

    /// Log time of simulation time `t` (ns; monotone even when two times round alike).
    fn ns(&self, t: f64) -> u64 {
        let ns = ((t - self.origin) * 1e9).round();
        // Saturating float-to-int conversion: negative or NaN → 0, huge → u64::MAX.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let ns = ns as u64;
        ns.max(self.last_ns)
    }

    fn write_scenario(&mut self, scenario: &Scenario, start: u64) -> Result<(), RecordError> {
        let spec = scenario.spec();
        let toml = scenario.to_toml();
        let mut m = BTreeMap::new();
        m.insert("name".to_owned(), spec.name.clone());
        m.insert("description".to_owned(), spec.description.clone());
        m.insert("toml".to_owned(), toml.clone());
        m.insert("json".to_owned(), serde_json::to_string(spec)?);
        m.insert(
            "auv_version".to_owned(),
            env!("CARGO_PKG_VERSION").to_owned(),
        );
        m.insert(
            "integrator".to_owned(),
            "RK45 (Dormand-Prince 5(4), scipy semantics)".to_owned(),
        );
        m.insert("rtol".to_owned(), spec.solver.rtol.to_string());
        m.insert("atol".to_owned(), spec.solver.atol.to_string());
        let opt = |v: Option<f64>| v.map_or_else(|| "auto".to_owned(), |v| v.to_string());
        m.insert("max_step".to_owned(), opt(spec.solver.max_step));
        m.insert("first_step".to_owned(), opt(spec.solver.first_step));
        m.insert(
            "max_steps".to_owned(),
            spec.solver
                .max_steps
                .map_or_else(|| "default".to_owned(), |n| n.to_string()),
        );
        m.insert(
            "singularity_margin".to_owned(),
            spec.solver.singularity_margin.to_string(),
        );
        m.insert("time_start".to_owned(), spec.time.start.to_string());
        m.insert("time_end".to_owned(), spec.time.end.to_string());
        m.insert("time_step".to_owned(), opt(spec.time.step));
        m.insert(
            "compensator_dim".to_owned(),
            self.compensator_dim.to_string(),
        );
        m.insert(
            "log_time".to_owned(),
            format!("simulation time in ns; log time 0 is t = {}", self.origin),
        );
        m.insert(
            "world_frame".to_owned(),
            "ned: x north, y east, z down (book 3.1.1); enu is its z-up parent".to_owned(),
        );
        for (k, v) in &self.settings.metadata {
            m.insert(k.clone(), v.clone());
        }
        let metadata = Metadata {
            name: crate::METADATA_SCENARIO.to_owned(),
            metadata: m,
        };
        let written = self.sink.writer()?.write_metadata(&metadata);
        written.map_err(|e| self.sink.error(e))?;
        let attachment = Attachment {
            log_time: start,
            create_time: start,
            name: crate::ATTACHMENT_SCENARIO.to_owned(),
            media_type: "application/toml".to_owned(),
            data: std::borrow::Cow::Owned(toml.into_bytes()),
        };
        let written = self.sink.writer()?.attach(&attachment);
        written.map_err(|e| self.sink.error(e))
    }

    /// Records one sample: `/tf` (vehicle, and reference when tracking), `/auv/pose`,
    /// `/auv/state`, and now and then `/auv/path` and `/auv/reference_path`.
    ///
    /// # Errors
    /// [`RecordError`] when writing fails; the recorder should then be dropped (the file is
    /// finalized as far as possible).
    pub fn sample(&mut self, s: &ScenarioSample) -> Result<(), RecordError> {
        let ns = self.ns(s.t);
        self.last_ns = ns;
        let timestamp = Time::from_ns(ns);
        let ch = self.channels;
        self.vehicle.set(Pose::of_configuration(&s.q));
        self.sink.write(
            ch.tf,
            ns,
            &FrameTransform {
                timestamp,
                parent_frame_id: frames::NED,
                child_frame_id: frames::VEHICLE,
                pose: &self.vehicle,
            },
        )?;
        if let Some(r) = &s.reference {
            self.reference.set(Pose::of_configuration(&r.q));
            self.sink.write(
                ch.tf,
                ns,
                &FrameTransform {
                    timestamp,
                    parent_frame_id: frames::NED,
                    child_frame_id: frames::REFERENCE,
                    pose: &self.reference,
                },
            )?;
            self.reference_path.push(&self.reference);
        }
        self.sink.write(
            ch.pose,
            ns,
            &PoseInFrame {
                timestamp,
                frame_id: frames::NED,
                pose: &self.vehicle,
            },
        )?;
        let zeta = &s.zeta.as_slice()[..self.compensator_dim.min(s.zeta.len())];
        self.sink
            .write(ch.state, ns, &State::new(timestamp, s, zeta))?;
        self.path.push(&self.vehicle);
        self.samples += 1;
        self.since_path += 1;
        self.last = Some(*s);
        let len = self.path.len().max(self.reference_path.len()) as f64;
        // Token bucket: each sample earns PATH_POSES_PER_SAMPLE poses, a path message costs
        // its length (capped, so a long wait cannot buy a burst).
        self.path_credit = (self.path_credit + crate::PATH_POSES_PER_SAMPLE)
            .min(2.0 * self.settings.path_max_poses as f64);
        let due = self
            .last_path_t
            .is_none_or(|t0| s.t - t0 >= self.settings.path_period && self.path_credit >= len);
        if due {
            self.path_credit -= len;
            self.publish_paths(ns)?;
            self.last_path_t = Some(s.t);
        }
        Ok(())
    }

    fn publish_paths(&mut self, ns: u64) -> Result<(), RecordError> {
        let timestamp = Time::from_ns(ns);
        for (path, channel) in [
            (&self.path, self.channels.path),
            (&self.reference_path, self.channels.reference_path),
        ] {
            if path.is_empty() {
                continue;
            }
            self.sink.write(
                channel,
                ns,
                &PosesInFrame {
                    timestamp,
                    frame_id: frames::NED,
                    poses: path,
                },
            )?;
        }
        self.since_path = 0;
        Ok(())
    }

    /// Records a message on `/auv/events` at the time of the latest sample.
    ///
    /// # Errors
    /// [`RecordError`] when writing fails.
    pub fn event(&mut self, level: Level, message: &str) -> Result<(), RecordError> {
        let ns = self.last_ns;
        self.sink.write(
            self.channels.events,
            ns,
            &Log {
                timestamp: Time::from_ns(ns),
                level: level as u8,
                message,
                name: "auv",
                file: "",
                line: 0,
            },
        )
    }

    /// Number of samples recorded so far.
    #[must_use]
    pub const fn samples(&self) -> usize {
        self.samples
    }

    /// The latest sample recorded.
    #[must_use]
    pub const fn last_sample(&self) -> Option<&ScenarioSample> {
        self.last.as_ref()
    }

    /// Ends the recording: the last path messages, an event saying how the run ended, a
    /// `result` metadata record, then the MCAP summary section (indexes, statistics, CRCs).
    ///
    /// # Errors
    /// [`RecordError`] when writing fails.
    pub fn finish(self, outcome: &Outcome<'_>) -> Result<RecordSummary, RecordError> {
        self.finish_into_inner(outcome).map(|(s, _)| s)
    }

    /// As [`finish`](Self::finish), and hands back the underlying writer (flushed).
    ///
    /// # Errors
    /// [`RecordError`] when writing fails.
    pub fn finish_into_inner(
        mut self,
        outcome: &Outcome<'_>,
    ) -> Result<(RecordSummary, W), RecordError> {
        if self.since_path > 0 {
            self.publish_paths(self.last_ns)?;
        }
        let mut t = self.last.map_or(self.start, |s| s.t);
        if let Outcome::Failed { error, .. } = outcome
            && let Some(te) = failure_time(error)
            && te > t
        {
            // The event happens at the failure, after the last output time.
            t = te;
            self.last_ns = self.ns(te);
        }
        let (level, message) = end_event(outcome, t, self.samples);
        self.event(level, &message)?;
        let result = self.result_metadata(outcome, t, &message);
        let written = self.sink.writer()?.write_metadata(&result);
        written.map_err(|e| self.sink.error(e))?;
        let finished = self.sink.writer()?.finish();
        finished.map_err(|e| self.sink.error(e))?;
        let summary = RecordSummary {
            samples: self.samples,
            messages: self.sink.messages,
            last: self.last,
            end_message: message,
        };
        let file = self.sink.file.clone();
        let Backend::Direct(writer) = std::mem::replace(&mut self.sink.backend, Backend::Lost)
        else {
            unreachable!("finish took the writer back from its thread")
        };
        let Some(inner) = writer.into_inner() else {
            return Err(io_error(
                file.as_deref(),
                std::io::Error::other("the MCAP writer no longer holds its output"),
            ));
        };
        Ok((summary, inner))
    }

    fn result_metadata(&self, outcome: &Outcome<'_>, t: f64, message: &str) -> Metadata {
        let mut m = BTreeMap::new();
        let status = match outcome {
            Outcome::Completed { .. } => "completed",
            Outcome::Failed { .. } => "failed",
            Outcome::Interrupted => "interrupted",
        };
        m.insert("status".to_owned(), status.to_owned());
        m.insert("message".to_owned(), message.to_owned());
        m.insert("t_end".to_owned(), t.to_string());
        m.insert("samples".to_owned(), self.samples.to_string());
        m.insert("messages".to_owned(), self.sink.messages.to_string());
        if let Some(stats) = outcome.stats() {
            m.insert("nfev".to_owned(), stats.nfev.to_string());
            m.insert("naccept".to_owned(), stats.naccept.to_string());
            m.insert("nreject".to_owned(), stats.nreject.to_string());
        }
        if let Outcome::Failed { error, .. } = outcome {
            m.insert("error".to_owned(), error.to_string());
            m.insert("error_kind".to_owned(), error_kind(error).to_owned());
        }
        if let Some(s) = &self.last {
            let e = messages::errors(s);
            let mut json = Vec::new();
            e.write_json(&mut json);
            if let Ok(json) = String::from_utf8(json) {
                m.insert("final_error".to_owned(), json);
            }
            m.insert("final_position_error".to_owned(), e.position.to_string());
            m.insert("final_chained_error".to_owned(), e.chained_norm.to_string());
        }
        Metadata {
            name: crate::METADATA_RESULT.to_owned(),
            metadata: m,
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

fn end_event(outcome: &Outcome<'_>, t: f64, samples: usize) -> (Level, String) {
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

fn add_channels<W: Write + Seek>(sink: &mut Sink<W>) -> Result<Channels, RecordError> {
    let mut add = |schema: SchemaDef, topic: &str| -> Result<u16, RecordError> {
        let added = sink
            .writer()?
            .add_schema(schema.name, schema.encoding, schema.data.as_bytes());
        let id = added.map_err(|e| sink.error(e))?;
        let added = sink
            .writer()?
            .add_channel(id, topic, MESSAGE_ENCODING, &BTreeMap::new());
        added.map_err(|e| sink.error(e))
    };
    Ok(Channels {
        tf: add(schemas::FRAME_TRANSFORM, topics::TF)?,
        pose: add(schemas::POSE_IN_FRAME, topics::POSE)?,
        path: add(schemas::POSES_IN_FRAME, topics::PATH)?,
        reference_path: add(schemas::POSES_IN_FRAME, topics::REFERENCE_PATH)?,
        events: add(schemas::LOG, topics::EVENTS)?,
        state: add(schemas::STATE, topics::STATE)?,
    })
}
