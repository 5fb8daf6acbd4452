//! Throughput of the MCAP recorder alone (no simulation): 360,000 synthetic samples, i.e.
//! 3600 s at 100 Hz. A measurement, not a test:
//!
//! `cargo bench -p auv-core --bench record_throughput`
//!
//! `AUV_BENCH_PATH_MAX_POSES` and `AUV_BENCH_ZSTD_LEVEL` vary the settings.

use std::time::Instant;

use auv_core::record::{Outcome, RecordSettings, Recorder};
use auv_core::scenario::{Scenario, ScenarioSample};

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

fn main() {
    let scenario = Scenario::builtin("book-4.3").unwrap();
    let template = scenario.run().unwrap().samples[0];
    let n = 360_000; // 3600 s at 100 Hz
    let dir = std::env::temp_dir().join(format!("auv-record-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bench.mcap");
    let start = Instant::now();
    // AUV_BENCH_PATH_MAX_POSES and AUV_BENCH_ZSTD_LEVEL vary the settings.
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    let mut settings = RecordSettings::default();
    if let Some(m) = env("AUV_BENCH_PATH_MAX_POSES") {
        settings.path_max_poses = usize::try_from(m).unwrap();
    }
    if let Some(l) = env("AUV_BENCH_ZSTD_LEVEL") {
        settings.compression_level = u32::try_from(l).unwrap();
    }
    let mut rec = Recorder::create(&path, &scenario, settings).unwrap();
    for k in 0..n {
        rec.sample(&synthetic(k, &template)).unwrap();
    }
    let summary = rec.finish(&Outcome::Interrupted).unwrap();
    let secs = start.elapsed().as_secs_f64();
    let size = std::fs::metadata(&path).unwrap().len();
    println!(
        "recorder alone: {n} samples, {} messages in {secs:.3} s = {:.0} messages/s ({:.0} samples/s), {:.1} MB",
        summary.messages,
        summary.messages as f64 / secs,
        n as f64 / secs,
        size as f64 / 1e6
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
