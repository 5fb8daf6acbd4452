//! Throughput of the MCAP recorder alone (no simulation): 360,000 synthetic samples, i.e.
//! 3600 s at 100 Hz. A measurement, not a test:
//!
//! `cargo bench -p auv-record --bench record_throughput`
//!
//! It prints the messages per second (wall clock), the CPU time of the process (user +
//! system, from `/proc/self/stat`, on Linux; on a shared machine it varies less than the
//! wall clock), the uncompressed message data (the sum of the chunks' uncompressed sizes)
//! per second, the file size, and the peak RSS while recording. `AUV_BENCH_SAMPLES` changes
//! the number of samples (to check that memory stays flat).
//!
//! `AUV_BENCH_PATH_MAX_POSES`, `AUV_BENCH_ZSTD_LEVEL`, `AUV_BENCH_ZSTD_THREADS`,
//! `AUV_BENCH_WRITER_THREAD` (0 or 1) and `AUV_BENCH_CHUNK_SIZE` (bytes) vary the settings.

use std::time::Instant;

use auv_core::scenario::{Scenario, ScenarioSample};
use auv_record::{Outcome, RecordSettings, Recorder};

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

/// Peak resident memory of this process so far (`VmHWM` in `/proc/self/status`), on Linux.
fn peak_rss() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .map(|l| l["VmHWM:".len()..].trim().to_owned())
        })
        .unwrap_or_else(|| "?".to_owned())
}

/// CPU time (user + system) of this process so far, in seconds, when `/proc` tells it
/// (assuming the usual 100 clock ticks per second).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses): state is field 3, utime 14.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn main() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let template = scenario.run().unwrap().samples[0];
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    // 3600 s at 100 Hz, unless AUV_BENCH_SAMPLES says otherwise.
    let n = env("AUV_BENCH_SAMPLES").map_or(360_000, |n| usize::try_from(n).unwrap());
    let dir = std::env::temp_dir().join(format!("auv-record-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bench.mcap");
    let mut settings = RecordSettings::default();
    if let Some(m) = env("AUV_BENCH_PATH_MAX_POSES") {
        settings.path_max_poses = usize::try_from(m).unwrap();
    }
    if let Some(l) = env("AUV_BENCH_ZSTD_LEVEL") {
        settings.compression_level = u32::try_from(l).unwrap();
    }
    if let Some(t) = env("AUV_BENCH_ZSTD_THREADS") {
        settings.compression_threads = u32::try_from(t).unwrap();
    }
    if let Some(w) = env("AUV_BENCH_WRITER_THREAD") {
        settings.writer_thread = w != 0;
    }
    if let Some(c) = env("AUV_BENCH_CHUNK_SIZE") {
        settings.chunk_size = c;
    }
    let cpu0 = cpu_seconds();
    let start = Instant::now();
    let mut rec = Recorder::create(&path, &scenario, settings.clone()).unwrap();
    for k in 0..n {
        rec.sample(&synthetic(k, &template)).unwrap();
    }
    let summary = rec.finish(&Outcome::Interrupted).unwrap();
    let secs = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds()
        .zip(cpu0)
        .map_or_else(|| "?".to_owned(), |(b, a)| format!("{:.2}", b - a));
    // Before the file is read back below.
    let rss = peak_rss();
    let bytes = std::fs::read(&path).unwrap();
    let uncompressed: u64 = mcap::Summary::read(&bytes)
        .unwrap()
        .unwrap()
        .chunk_indexes
        .iter()
        .map(|c| c.uncompressed_size)
        .sum();
    let (mb, file_mb) = (uncompressed as f64 / 1e6, bytes.len() as f64 / 1e6);
    println!(
        "recorder alone (writer thread {}, zstd level {}, {} worker threads, {} MiB chunks, paths of {} poses): {n} samples, {} messages in {secs:.3} s (CPU {cpu} s) = {:.0} messages/s; {mb:.0} MB of messages = {:.0} MB/s; file {file_mb:.1} MB = {:.1} MB/s; peak RSS {rss}",
        if settings.writer_thread { "on" } else { "off" },
        settings.compression_level,
        settings.compression_threads,
        settings.chunk_size as f64 / f64::from(1 << 20),
        settings.path_max_poses,
        summary.messages,
        summary.messages as f64 / secs,
        mb / secs,
        file_mb / secs,
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
