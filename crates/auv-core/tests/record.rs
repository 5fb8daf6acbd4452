//! The MCAP recorder as a library (what the Python binding calls): `write_run_to` of a
//! computed run, the streaming recorder, bounded paths, and the recorder's throughput.

#![cfg(feature = "mcap")]

use std::io::Cursor;

use auv_core::record::{self, Outcome, RecordSettings, Recorder, schemas, topics};
use auv_core::scenario::{Scenario, ScenarioSample};
use mcap::MessageStream;
use serde_json::Value;

fn messages(bytes: &[u8]) -> Vec<(String, String, u64, Value)> {
    MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            let schema = m
                .channel
                .schema
                .as_ref()
                .map(|s| s.name.clone())
                .unwrap_or_default();
            (
                m.channel.topic.clone(),
                schema,
                m.log_time,
                serde_json::from_slice(&m.data).unwrap(),
            )
        })
        .collect()
}

#[test]
fn write_run_to_records_a_computed_run() {
    let scenario = Scenario::builtin("book-4.4").unwrap();
    let run = scenario.run().unwrap();
    let (summary, out) = record::write_run_to(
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
    let scenario = Scenario::from_path(path).unwrap();
    let failed = scenario.run().unwrap_err();
    let (_, out) = record::write_run_to(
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
    let t_fail = record::failure_time(&failed.error).unwrap();
    assert_eq!(event.2, (t_fail * 1e9).round() as u64);
}

#[test]
fn write_run_reports_unwritable_paths() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let run = scenario.run().unwrap();
    let e = record::write_run(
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
    let e =
        record::write_run("/tmp", &scenario, &run, None, RecordSettings::default()).unwrap_err();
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
    let budget = record::PATH_POSES_PER_SAMPLE * n as f64 + 64.0 * 3.0;
    assert!(poses as f64 <= budget, "{poses} poses for {n} samples");
    let last = paths.last().unwrap().3["poses"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert_eq!(last["position"]["x"].as_f64(), Some((n - 1) as f64 * 0.01));
}

#[test]
fn compression_settings_change_the_chunks_not_the_messages() {
    let scenario = Scenario::builtin("book-4.4").unwrap();
    let run = scenario.run().unwrap();
    let record = |settings: RecordSettings| {
        let (_, out) =
            record::write_run_to(Cursor::new(Vec::new()), &scenario, &run, None, settings).unwrap();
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
