//! The streaming recorder: one MCAP file per run, one sample at a time.

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use auv_core::scenario::{Scenario, ScenarioSample};
use auv_core::simulate_dynamic::SaturationTime;

use crate::channels::Channels;
use crate::error::RecordError;
use crate::event::{Level, end_event};
use crate::frames;
use crate::mcap_writer::{McapWriter, WriterOptions};
use crate::messages::{
    Actuators, FrameTransform, Guidance, Log, Pose, PoseInFrame, PoseJson, PosesInFrame,
    Quaternion, SceneUpdate, State, Time, Vector3,
};
use crate::metadata;
use crate::outcome::{Outcome, failure_time};
use crate::path::DecimatedPath;
use crate::scene::{self, SceneState};
use crate::settings::{PATH_POSES_PER_SAMPLE, RecordSettings};
use crate::sink::{Sink, io_error};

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
    /// With `[model.actuators]`: the time (s) the actuators spent at a limit, the sum of the
    /// output intervals that start at a saturated sample (as
    /// [`DynamicRun::time_saturated`](auv_core::simulate_dynamic::DynamicRun::time_saturated)).
    pub time_saturated: Option<f64>,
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
    /// With actuators: the time at a limit so far.
    time_saturated: Option<SaturationTime>,
    /// When `/auv/scene` is drawn, and with what.
    scene: SceneState,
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
    /// As [`Recorder::new`] (with the file named in errors), then the writer moves to a thread
    /// of its own when [`RecordSettings::writer_thread`] says so.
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

    /// Writes everything before the first sample: the header, the channels, the scenario
    /// metadata and attachment, and the static `enu → ned` transform.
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
            // `auv-core/…` as when the recorder was part of the core: the files stay the same.
            library: format!("auv-core/{}", env!("CARGO_PKG_VERSION")),
        };
        let created = McapWriter::new(writer, &options).map_err(|e| io_error(file, e))?;
        let mut sink = Sink::new(created, file);
        let channels = Channels::add(&mut sink)?;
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
            time_saturated: None,
            scene: SceneState::new(scenario, settings.scene_period),
            settings,
        };
        let start = recorder.ns(spec.time.start);
        recorder.last_ns = start;
        recorder.write_scenario(scenario, start)?;
        let ned_in_enu = PoseJson::new(Pose {
            position: Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
            // A rotation by π about (1, 1, 0)/√2 swaps x and y and flips z: NED → ENU.
            orientation: Quaternion {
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
        recorder.write_mission(scenario, start)?;
        Ok(recorder)
    }

    /// `/auv/mission/path` and `/auv/mission/waypoints` at log time `start`, for a scenario
    /// with a `[mission]`: the planned path sampled every metre or so (at most 2001 poses),
    /// each pose along the path's course and flight-path angle, and the waypoints.
    fn write_mission(&mut self, scenario: &Scenario, start: u64) -> Result<(), RecordError> {
        let Some(path) = scenario.mission_path() else {
            return Ok(());
        };
        let pose = |p: nalgebra::Vector3<f64>, pitch: f64, yaw: f64| {
            Pose::of_configuration(&nalgebra::Vector6::new(p.x, p.y, p.z, 0.0, pitch, yaw))
        };
        let n = (path.length().ceil() as usize).clamp(1, 2000);
        let poses: Vec<Pose> = (0..=n)
            .map(|i| {
                let s = path.length() * i as f64 / n as f64;
                pose(path.point(s), path.flight_path_angle(s), path.course(s))
            })
            .collect();
        let points = scenario.mission_waypoints();
        let waypoints: Vec<Pose> = points.iter().map(|&p| pose(p, 0.0, 0.0)).collect();
        let timestamp = Time::from_ns(start);
        self.sink.write(
            self.channels.mission_scene,
            start,
            &SceneUpdate {
                entities: &scene::mission(timestamp, &path, &points),
            },
        )?;
        for (channel, poses) in [
            (self.channels.mission_path, &poses),
            (self.channels.mission_waypoints, &waypoints),
        ] {
            if poses.is_empty() {
                continue;
            }
            self.sink.write(
                channel,
                start,
                &PosesInFrame {
                    timestamp,
                    frame_id: frames::NED,
                    poses: poses.as_slice(),
                },
            )?;
        }
        Ok(())
    }

    /// Log time of simulation time `t` (ns; monotone even when two times round alike).
    fn ns(&self, t: f64) -> u64 {
        let ns = ((t - self.origin) * 1e9).round();
        // Saturating float-to-int conversion: negative or NaN → 0, huge → u64::MAX.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let ns = ns as u64;
        ns.max(self.last_ns)
    }

    /// The `scenario` metadata record and the `scenario.toml` attachment, at log time `start`.
    fn write_scenario(&mut self, scenario: &Scenario, start: u64) -> Result<(), RecordError> {
        let toml = scenario.to_toml();
        let extra = &self.settings.metadata;
        let metadata =
            metadata::scenario(scenario, &toml, self.compensator_dim, self.origin, extra)?;
        self.sink.with_writer(|w| w.write_metadata(&metadata))?;
        let attachment = metadata::scenario_attachment(toml, start);
        self.sink.with_writer(|w| w.attach(&attachment))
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
        self.log_changes(s)?;
        if let Some(entities) = self.scene.at(s, timestamp, false) {
            self.sink.write(
                ch.scene,
                ns,
                &SceneUpdate {
                    entities: &entities,
                },
            )?;
        }
        if let Some(a) = s.dynamics.as_ref().and_then(|d| d.actuators.as_ref()) {
            self.sink
                .write(ch.actuators, ns, &Actuators::new(timestamp, s.t, a))?;
            self.time_saturated
                .get_or_insert_default()
                .push(s.t, a.saturation.any());
        }
        if let Some(g) = &s.guidance {
            self.sink
                .write(ch.guidance, ns, &Guidance::new(timestamp, s.t, g))?;
        }
        self.path.push(&self.vehicle);
        self.samples += 1;
        self.since_path += 1;
        self.last = Some(*s);
        let len = self.path.len().max(self.reference_path.len()) as f64;
        // Token bucket: each sample earns PATH_POSES_PER_SAMPLE poses, a path message costs
        // its length (capped, so a long wait cannot buy a burst).
        self.path_credit = (self.path_credit + PATH_POSES_PER_SAMPLE)
            .min(2.0 * self.settings.path_max_poses as f64);
        // With a relative slack, as the scene's: an output step that divides the period
        // publishes every period though `t − t0` may fall a rounding short of it.
        let period = self.settings.path_period * (1.0 - 1e-9);
        let due = self
            .last_path_t
            .is_none_or(|t0| s.t - t0 >= period && self.path_credit >= len);
        if due {
            self.path_credit -= len;
            self.publish_paths(ns)?;
            self.last_path_t = Some(s.t);
        }
        Ok(())
    }

    /// Logs, at sample `s`, a switch of the active leg (INFO) and the onset of actuator
    /// saturation (WARNING, naming the limits reached), against the previous sample.
    fn log_changes(&mut self, s: &ScenarioSample) -> Result<(), RecordError> {
        let before_sample = self.last;
        let before = before_sample.as_ref();
        if let (Some(g), Some(g0)) = (s.guidance, before.and_then(|b| b.guidance))
            && g.segment != g0.segment
        {
            let message = format!(
                "leg {} -> {} at t = {} (s = {:.1} m)",
                g0.segment, g.segment, s.t, g.s
            );
            self.event(Level::Info, &message)?;
        }
        let saturation = |x: Option<&ScenarioSample>| {
            x.and_then(|x| x.dynamics)
                .and_then(|d| d.actuators)
                .map(|a| a.saturation)
        };
        if let Some(now) = saturation(Some(s))
            && now.any()
            && !saturation(before).is_some_and(|b| b.any())
        {
            const FINS: [&str; 4] = [
                "upper rudder",
                "lower rudder",
                "port plane",
                "starboard plane",
            ];
            let mut limits: Vec<String> = Vec::new();
            if now.shaft {
                limits.push("shaft speed".to_owned());
            }
            for (i, name) in FINS.iter().enumerate() {
                if now.fin_angle[i] {
                    limits.push(format!("{name} angle"));
                }
                if now.fin_rate[i] {
                    limits.push(format!("{name} rate"));
                }
            }
            let message = format!("actuators saturated at t = {}: {}", s.t, limits.join(", "));
            self.event(Level::Warning, &message)?;
        }
        Ok(())
    }

    /// Writes `/auv/path` and (when tracking) `/auv/reference_path` at log time `ns`.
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
        if let Some(last) = self.last.filter(|_| self.scene.pending()) {
            let ns = self.last_ns;
            if let Some(entities) = self.scene.at(&last, Time::from_ns(ns), true) {
                self.sink.write(
                    self.channels.scene,
                    ns,
                    &SceneUpdate {
                        entities: &entities,
                    },
                )?;
            }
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
        let summary = RecordSummary {
            samples: self.samples,
            messages: self.sink.messages,
            last: self.last,
            end_message: message,
            time_saturated: self.time_saturated.map(|t| t.total()),
        };
        let result = metadata::result(outcome, t, &summary);
        self.sink.with_writer(|w| w.write_metadata(&result))?;
        let inner = self.sink.finish()?;
        Ok((summary, inner))
    }
}
