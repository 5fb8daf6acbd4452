//! The MCAP recorder as a library: `write_run_to` of a computed run, the streaming recorder,
//! bounded paths, the writer thread, write errors, and files checked by the `mcap` readers.

use std::io::Cursor;

use auv_core::scenario::{Scenario, ScenarioRun, ScenarioSample};
use auv_record::{Outcome, RecordSettings, RecordSummary, Recorder, schemas, topics};

mod common;
use common::messages;
use mcap::MessageStream;
use serde_json::Value;

#[test]
fn write_run_to_records_a_computed_run() {
    let scenario = Scenario::builtin("book-4.4").unwrap();
    let run = scenario.run().unwrap();
    let (summary, out) = auv_record::write_run_to(
        Cursor::new(Vec::new()),
        &scenario,
        &run,
        None,
        RecordSettings::default(),
    )
    .unwrap();
    assert_eq!(summary.samples, run.samples.len());
    let bytes = out.into_inner();
    let msgs = messages(&bytes);
    assert_eq!(msgs.len() as u64, summary.messages);
    let states: Vec<_> = msgs.iter().filter(|m| m.0 == topics::STATE).collect();
    assert_eq!(states.len(), run.samples.len());
    for ((_, schema, ns, json), s) in states.iter().zip(&run.samples) {
        assert_eq!(schema, schemas::STATE.name);
        assert_eq!(*ns, (s.t * 1e9).round() as u64);
        // The numbers are the run's, exactly (JSON round-trips f64).
        assert_eq!(json["t"].as_f64(), Some(s.t));
        assert_eq!(json["q"]["y"].as_f64(), Some(s.q[1]));
        assert_eq!(json["x"]["x6"].as_f64(), Some(s.x[5]));
        assert_eq!(json["zeta"].as_array().unwrap().len(), 2);
        assert_eq!(json["zeta"][0].as_f64(), Some(s.zeta[0]));
        let e = s.q_error().unwrap();
        assert_eq!(json["error"]["y"].as_f64(), Some(e[1]));
        assert_eq!(
            json["reference"]["q"]["x"].as_f64(),
            Some(s.reference.unwrap().q[0])
        );
    }
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert_eq!(summary.channels.len(), topics::ALL.len());
    assert_eq!(summary.metadata_indexes.len(), 2);
    assert_eq!(summary.attachment_indexes.len(), 1);
}

#[test]
fn failed_runs_record_the_error_event() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/scenarios/singular-compensator.toml"
    );
    let scenario = Scenario::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let failed = scenario.run().unwrap_err();
    let (_, out) = auv_record::write_run_to(
        Cursor::new(Vec::new()),
        &scenario,
        &failed.partial,
        Some(&failed.error),
        RecordSettings::default(),
    )
    .unwrap();
    let msgs = messages(out.get_ref());
    let event = msgs.iter().rfind(|m| m.0 == topics::EVENTS).unwrap();
    assert_eq!(event.3["level"], 4);
    assert!(event.3["message"].as_str().unwrap().contains("zeta1_zero"));
    let t_fail = auv_record::failure_time(&failed.error).unwrap();
    assert_eq!(event.2, (t_fail * 1e9).round() as u64);
}

#[test]
fn write_run_reports_unwritable_paths() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let run = scenario.run().unwrap();
    let e = auv_record::write_run(
        "/proc/nope/x.mcap",
        &scenario,
        &run,
        None,
        RecordSettings::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("cannot write `/proc/nope/x.mcap`"),
        "{e}"
    );
    let e = auv_record::write_run("/tmp", &scenario, &run, None, RecordSettings::default())
        .unwrap_err();
    assert!(e.to_string().contains("is a directory"), "{e}");
}

/// Synthetic samples: a helix-like motion (no simulation cost).
fn synthetic(k: usize, template: &ScenarioSample) -> ScenarioSample {
    let t = k as f64 * 0.01;
    let mut s = *template;
    s.t = t;
    s.q[0] = t;
    s.q[1] = t.sin();
    s.q[2] = 1.0 + 0.1 * t.cos();
    s.q[5] = 0.3 * t.cos();
    s.x[0] = t;
    if let Some(r) = s.reference.as_mut() {
        r.q[0] = t;
        r.q[1] = t.sin();
    }
    s
}

#[test]
fn paths_stay_bounded_on_long_runs() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let template = scenario.run().unwrap().samples[0];
    let settings = RecordSettings {
        path_max_poses: 64,
        path_period: 0.1,
        ..RecordSettings::default()
    };
    let mut rec = Recorder::new(Cursor::new(Vec::new()), &scenario, settings).unwrap();
    let n = 20_000;
    for k in 0..n {
        rec.sample(&synthetic(k, &template)).unwrap();
    }
    let (summary, out) = rec.finish_into_inner(&Outcome::Interrupted).unwrap();
    assert_eq!(summary.samples, n);
    let msgs = messages(out.get_ref());
    let paths: Vec<_> = msgs.iter().filter(|m| m.0 == topics::PATH).collect();
    assert!(paths.len() > 100, "{}", paths.len());
    let mut poses = 0;
    for p in &paths {
        let len = p.3["poses"].as_array().unwrap().len();
        assert!(len <= 65, "{len}");
        poses += len;
    }
    // Paths cost at most PATH_POSES_PER_SAMPLE poses per sample, plus the initial credit
    // and the final message.
    let budget = auv_record::PATH_POSES_PER_SAMPLE * n as f64 + 64.0 * 3.0;
    assert!(poses as f64 <= budget, "{poses} poses for {n} samples");
    let last = paths.last().unwrap().3["poses"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert_eq!(last["position"]["x"].as_f64(), Some((n - 1) as f64 * 0.01));
}

/// An output step that divides the path period publishes the paths every period, though
/// `t_{k+n} − t_k` can fall a rounding short of it (0.8 − 0.6 < 0.2): at 0, 0.2, 0.4, … s.
#[test]
fn paths_are_published_every_period_on_a_grid_that_divides_it() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let template = scenario.run().unwrap().samples[0];
    let settings = RecordSettings {
        path_period: 0.2,
        ..RecordSettings::default()
    };
    let mut rec = Recorder::new(Cursor::new(Vec::new()), &scenario, settings).unwrap();
    for k in 0..=10 {
        let mut s = synthetic(0, &template);
        s.t = k as f64 * 0.1;
        rec.sample(&s).unwrap();
    }
    let (_, out) = rec.finish_into_inner(&Outcome::Interrupted).unwrap();
    let times: Vec<u64> = messages(out.get_ref())
        .iter()
        .filter(|m| m.0 == topics::PATH)
        .map(|m| m.2)
        .collect();
    let expected: Vec<u64> = (0..=5).map(|k| k * 200_000_000).collect();
    assert_eq!(times, expected);
}

#[test]
fn compression_settings_change_the_chunks_not_the_messages() {
    let scenario = Scenario::builtin("book-4.4").unwrap();
    let run = scenario.run().unwrap();
    let record = |settings: RecordSettings| {
        let (_, out) =
            auv_record::write_run_to(Cursor::new(Vec::new()), &scenario, &run, None, settings)
                .unwrap();
        out.into_inner()
    };
    let default = record(RecordSettings::default());
    let other = record(RecordSettings {
        compression_level: 3,
        compression_threads: 0,
        chunk_size: 64 << 10,
        ..RecordSettings::default()
    });
    assert_eq!(raw(&default), raw(&other));
    let chunks = |bytes: &[u8]| {
        let summary = mcap::Summary::read(bytes).unwrap().unwrap();
        assert!(
            summary
                .chunk_indexes
                .iter()
                .all(|c| c.compression == "zstd")
        );
        summary.chunk_indexes.len()
    };
    assert!(chunks(&other) > chunks(&default));
}

/// The raw messages of a file: topic, sequence, log time and bytes.
fn raw(bytes: &[u8]) -> Vec<(String, u32, u64, Vec<u8>)> {
    MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (
                m.channel.topic.clone(),
                m.sequence,
                m.log_time,
                m.data.into_owned(),
            )
        })
        .collect()
}

#[test]
fn the_writer_thread_writes_the_same_messages_as_the_calling_thread() {
    let scenario = Scenario::builtin("book-4.4").unwrap();
    let run = scenario.run().unwrap();
    let record = |writer_thread: bool, compression_threads: u32| {
        let settings = RecordSettings {
            writer_thread,
            compression_threads,
            ..RecordSettings::default()
        };
        let mut rec = Recorder::new_threaded(Cursor::new(Vec::new()), &scenario, settings).unwrap();
        for s in &run.samples {
            rec.sample(s).unwrap();
        }
        let (summary, out) = rec.finish_into_inner(&Outcome::of_run(&run, None)).unwrap();
        let bytes = out.into_inner();
        assert_eq!(raw(&bytes).len() as u64, summary.messages);
        bytes
    };
    let direct = raw(&record(false, 0));
    assert!(direct.len() > 4 * run.samples.len());
    assert_eq!(raw(&record(true, 0)), direct);
    assert_eq!(raw(&record(true, 1)), direct);
}

/// A file that fails with "no space left" after `room` bytes.
struct FullDisk {
    inner: Cursor<Vec<u8>>,
    room: usize,
}

impl std::io::Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.inner.get_ref().len() + buf.len() > self.room {
            return Err(std::io::Error::new(
                std::io::ErrorKind::StorageFull,
                "no space left on device",
            ));
        }
        self.inner.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for FullDisk {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(pos)
    }
}

#[test]
fn a_failing_writer_thread_is_a_typed_error_not_a_hang() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let template = scenario.run().unwrap().samples[0];
    for writer_thread in [true, false] {
        let settings = RecordSettings {
            writer_thread,
            chunk_size: 256 << 10,
            ..RecordSettings::default()
        };
        let disk = FullDisk {
            inner: Cursor::new(Vec::new()),
            room: 1 << 20,
        };
        let mut rec = Recorder::new_threaded(disk, &scenario, settings).unwrap();
        // 200 000 samples are ≈ 600 MB of JSON: far beyond the room; the error must come
        // back from `sample` (or at the latest from `finish`), never a panic or a hang.
        let mut failed = None;
        for k in 0..200_000 {
            if let Err(e) = rec.sample(&synthetic(k, &template)) {
                failed = Some(e);
                break;
            }
        }
        let error = match failed {
            Some(e) => e,
            None => rec.finish(&Outcome::Interrupted).unwrap_err(),
        };
        let text = error.to_string();
        assert!(
            text.contains("no space left"),
            "writer thread {writer_thread}: {text}"
        );
    }
}

#[test]
fn a_recorder_dropped_without_finish_leaves_a_valid_file_with_every_message() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let run = scenario.run().unwrap();
    let dir = std::env::temp_dir().join(format!("auv-record-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("dropped.mcap");
    let mut rec = Recorder::create(&path, &scenario, RecordSettings::default()).unwrap();
    for s in &run.samples[..500] {
        rec.sample(s).unwrap();
    }
    drop(rec);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    // Finalized: the summary and its CRCs read back, and every state message is there.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.stats.is_some());
    let states = raw(&bytes)
        .into_iter()
        .filter(|m| m.0 == topics::STATE)
        .count();
    assert_eq!(states, 500);
}

/// The recorder's own MCAP writer, checked by the `mcap` crate's readers: every record parses,
/// every CRC (each chunk, the data section, the summary, the attachment) is validated, the
/// statistics count the messages, and each chunk index and message index points at what it
/// says (several chunks, from a small chunk size).
#[test]
fn the_file_passes_every_check_of_the_mcap_readers() {
    use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
    use std::collections::BTreeMap;

    let scenario = Scenario::builtin("book-4.3").unwrap();
    let run = scenario.run().unwrap();
    for threaded in [false, true] {
        let settings = RecordSettings {
            chunk_size: 64 << 10,
            writer_thread: threaded,
            ..RecordSettings::default()
        };
        let out = if threaded {
            let mut recorder =
                Recorder::new_threaded(Cursor::new(Vec::new()), &scenario, settings).unwrap();
            for s in &run.samples {
                recorder.sample(s).unwrap();
            }
            recorder
                .finish_into_inner(&Outcome::of_run(&run, None))
                .unwrap()
                .1
        } else {
            auv_record::write_run_to(Cursor::new(Vec::new()), &scenario, &run, None, settings)
                .unwrap()
                .1
        };
        let bytes = out.into_inner();

        // Linear read with every validation on.
        let options = LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_check_finishes_after_end_magic(true);
        let mut reader = LinearReader::new_with_options(options);
        let mut fed = false;
        let mut counts: BTreeMap<u16, u64> = BTreeMap::new();
        let mut opcodes: BTreeMap<u8, usize> = BTreeMap::new();
        while let Some(event) = reader.next_event() {
            match event.unwrap() {
                LinearReadEvent::ReadRequest(_) => {
                    let n = if fed { 0 } else { bytes.len() };
                    if !fed {
                        reader.insert(n).copy_from_slice(&bytes);
                        fed = true;
                    }
                    reader.notify_read(n);
                }
                LinearReadEvent::Record { data, opcode } => {
                    *opcodes.entry(opcode).or_default() += 1;
                    if let mcap::records::Record::Message { header, .. } =
                        mcap::parse_record(opcode, data).unwrap()
                    {
                        *counts.entry(header.channel_id).or_default() += 1;
                    }
                }
            }
        }
        for opcode in [
            0x01, 0x02, 0x03, 0x04, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F,
        ] {
            assert!(
                opcodes.contains_key(&opcode),
                "no record of opcode {opcode:#x}"
            );
        }

        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let stats = summary.stats.as_ref().unwrap();
        assert_eq!(stats.channel_message_counts, counts);
        assert_eq!(stats.message_count, counts.values().sum::<u64>());
        assert_eq!(stats.channel_count as usize, topics::ALL.len());
        assert_eq!(stats.attachment_count, 1);
        assert_eq!(stats.metadata_count, 2);
        assert!(
            summary.chunk_indexes.len() > 3,
            "{} chunks",
            summary.chunk_indexes.len()
        );
        assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
        let mut in_chunks = 0;
        let mut previous_end = 0;
        for index in &summary.chunk_indexes {
            assert_eq!(index.compression, "zstd");
            assert!(index.message_start_time >= previous_end);
            previous_end = index.message_end_time;
            let messages: Vec<_> = summary
                .stream_chunk(&bytes, index)
                .unwrap()
                .map(Result::unwrap)
                .collect();
            in_chunks += messages.len();
            assert_eq!(messages.first().unwrap().log_time, index.message_start_time);
            assert_eq!(messages.last().unwrap().log_time, index.message_end_time);
            let indexes = summary.read_message_indexes(&bytes, index).unwrap();
            let indexed: usize = indexes.values().map(Vec::len).sum();
            assert_eq!(indexed, messages.len());
            for (channel, entries) in &indexes {
                for entry in entries.iter().step_by(97) {
                    let m = summary.seek_message(&bytes, index, entry).unwrap();
                    assert_eq!(m.channel.id, channel.id);
                    assert_eq!(m.log_time, entry.log_time);
                }
            }
        }
        assert_eq!(in_chunks as u64, stats.message_count);
        for a in &summary.attachment_indexes {
            let attachment = mcap::read::attachment(&bytes, a).unwrap();
            assert_eq!(attachment.data.as_ref(), scenario.to_toml().as_bytes());
        }
        for m in &summary.metadata_indexes {
            let metadata = mcap::read::metadata(&bytes, m).unwrap();
            assert_eq!(metadata.name, m.name);
        }
        let footer = mcap::read::footer(&bytes).unwrap();
        assert!(footer.summary_crc != 0 && footer.summary_start > 0);
    }
}

/// The summary and messages of `run` recorded with the default settings.
fn recorded(
    scenario: &Scenario,
    run: &ScenarioRun,
) -> (RecordSummary, Vec<(String, String, u64, Value)>) {
    let (summary, out) = auv_record::write_run_to(
        Cursor::new(Vec::new()),
        scenario,
        run,
        None,
        RecordSettings::default(),
    )
    .unwrap();
    (summary, messages(&out.into_inner()))
}

#[test]
fn actuated_runs_record_the_actuators_and_their_saturation() {
    let scenario = Scenario::builtin("remus100-actuated-4.3-weave").unwrap();
    let run = scenario.run().unwrap();
    let (summary, msgs) = recorded(&scenario, &run);
    let actuators: Vec<_> = msgs.iter().filter(|m| m.0 == topics::ACTUATORS).collect();
    assert_eq!(actuators.len(), run.samples.len());
    let mut saturated = 0.0;
    for (w, s) in run.samples.windows(2).zip(&actuators) {
        let a = w[0].dynamics.unwrap().actuators.unwrap();
        let json = &s.3;
        assert_eq!(s.1, schemas::ACTUATORS.name);
        assert_eq!(json["shaft_rpm"].as_f64(), Some(60.0 * a.shaft_speed));
        assert_eq!(
            json["fins_deg"]["port_stern_plane"].as_f64(),
            Some(a.fins[2].to_degrees())
        );
        assert_eq!(json["tau_wanted"]["n"].as_f64(), Some(a.tau_wanted[3]));
        assert_eq!(json["saturated"].as_bool(), Some(a.saturation.any()));
        if a.saturation.any() {
            saturated += w[1].t - w[0].t;
        }
    }
    assert!(saturated > 0.0);
    assert_eq!(summary.time_saturated, Some(saturated));
    // A kinematic run has the channel but no actuator messages, and no saturation time.
    let kinematic = Scenario::builtin("book-4.3").unwrap();
    let (summary, msgs) = recorded(&kinematic, &kinematic.run().unwrap());
    assert!(msgs.iter().all(|m| m.0 != topics::ACTUATORS));
    assert_eq!(summary.time_saturated, None);
}
