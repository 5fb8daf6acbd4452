//! The latency of one run of book-4.3 as a caller sees it, sequential and with
//! [`parallel_samples`](auv_core::simulate::SimulationOptions::parallel_samples): the samples
//! collected into a `Vec` (what `Scenario::run` and the Python `Result` do with them), with the
//! scenario's 1001 output times and with only the two end points, back to back and after a
//! busy gap of 1 or 20 ms (a caller's own work between two runs, during which the pool's worker
//! falls asleep). Minimum, median, 99th percentile and the number of runs over 2 ms (a scheduler
//! tick lost: see `integrate_beside` in `simulate.rs`).
//!
//! The Python side of the same table is `python bench/bench.py --only edge`; the difference
//! is the cost of the Python edge (issue #4: "the Rust run plus ~20 µs").
//!
//! `cargo bench -p auv-core --bench call_latency` (a plain main, not criterion).

use std::hint::black_box;
use std::time::{Duration, Instant};

use auv_core::scenario::{RunOverrides, Scenario, ScenarioSample};

/// What runs before each measured run, spinning (the caller's own work between two runs), and
/// how many runs are measured after it.
const GAPS: [(&str, Duration, usize); 3] = [
    ("nothing", Duration::ZERO, 1000),
    ("1 ms busy", Duration::from_millis(1), 300),
    ("20 ms busy", Duration::from_millis(20), 100),
];

/// `(min, median, p99, runs over 2 ms)` in µs of `reps` calls of `f`, each after `gap`.
fn latency(reps: usize, gap: Duration, mut f: impl FnMut()) -> (f64, f64, f64, usize) {
    let mut times: Vec<f64> = (0..reps)
        .map(|_| {
            let busy = Instant::now();
            while busy.elapsed() < gap {
                std::hint::spin_loop();
            }
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let slow = times.iter().filter(|&&t| t > 2000.0).count();
    (times[0], times[reps / 2], times[reps * 99 / 100], slow)
}

fn main() {
    // `cargo test` runs benches with `--test`-like arguments: nothing to do then.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let scenario =
        Scenario::builtin("book-4.3-approximate-linearization").expect("a built-in scenario");
    let ends = [scenario.spec().time.start, scenario.spec().time.end];
    println!(
        "\n| book-4.3 in Rust, samples collected | output | between runs | runs | min | median | \
         p99 | over 2 ms |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for parallel in [false, true] {
        for (output, t_eval) in [("1001 samples", None), ("2 end points", Some(&ends[..]))] {
            for (between, gap, reps) in GAPS {
                let o = RunOverrides {
                    t_eval,
                    parallel_samples: parallel,
                    ..RunOverrides::default()
                };
                let (min, med, p99, slow) = latency(reps, gap, || {
                    let mut samples: Vec<ScenarioSample> = Vec::with_capacity(1001);
                    let end = scenario.run_streaming_with(&o, |s| samples.push(*s));
                    black_box((end.is_ok(), samples));
                });
                println!(
                    "| {} | {output} | {between} | {reps} | {min:.0} µs | {med:.0} µs | {p99:.0} µs | {slow} |",
                    if parallel {
                        "parallel samples"
                    } else {
                        "sequential"
                    },
                );
            }
        }
    }
}
