//! The latency of one run of book-4.3 as a caller sees it: what the Python `Result` collects
//! (the times and states of a kinematic run, its other columns derived when read; every sample
//! of the others) collected into `Vec`s, with the scenario's 1001 output
//! times and with only the two end points, back to back and after a busy gap of 1 or 20 ms (a
//! caller's own work between two runs). Minimum, median, 99th percentile and the number of runs
//! over 2 ms.
//!
//! `cargo bench -p auv-core --bench call_latency` (a plain main, not criterion).
//!
//! With `-- --serve` it prints no table but answers requests on stdin, one per line,
//! `runs gap_seconds output(all|ends) [scenario]` (a built-in scenario, book-4.3 when left
//! out), with the latencies of those runs in seconds on one line of stdout:
//! `bench/bench.py --only edge` drives it so that the Rust runs and the `auv.simulate` calls
//! alternate in blocks and both sides see the same machine.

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

/// One run of `scenario` collected as the Python `Result` collects it: its times and states
/// when its samples follow from them, else its samples.
fn collect_run(scenario: &Scenario, o: &RunOverrides<'_>) {
    if scenario.samples_follow_from_states() {
        let (mut t, mut states) = (Vec::with_capacity(1001), Vec::with_capacity(1001 * 6));
        let end = scenario.run_states_with(o, |ti, s| {
            t.push(ti);
            states.extend_from_slice(s);
        });
        black_box((end.is_ok(), t, states));
    } else {
        let mut samples: Vec<ScenarioSample> = Vec::with_capacity(1001);
        let end = scenario.run_streaming_with(o, |s| samples.push(*s));
        black_box((end.is_ok(), samples));
    }
}

/// The `--serve` mode: answers `runs gap output [scenario]` requests until stdin closes.
fn serve(default: &Scenario) {
    use std::io::{BufRead, Write};
    let mut out = std::io::stdout().lock();
    for line in std::io::stdin().lock().lines() {
        let Ok(line) = line else { return };
        let words: Vec<&str> = line.split_whitespace().collect();
        let (&[runs, gap, output], name) = (&words[..words.len().min(3)], words.get(3)) else {
            eprintln!("call_latency --serve: expected `runs gap output [scenario]`, got {line:?}");
            return;
        };
        let (Ok(runs), Ok(gap)) = (runs.parse::<usize>(), gap.parse::<f64>()) else {
            eprintln!("call_latency --serve: bad numbers in {line:?}");
            return;
        };
        let named;
        let scenario = match name {
            None => default,
            Some(name) => match Scenario::builtin(name) {
                Ok(s) => {
                    named = s;
                    &named
                }
                Err(e) => {
                    eprintln!("call_latency --serve: {e}");
                    return;
                }
            },
        };
        let ends = [scenario.spec().time.start, scenario.spec().time.end];
        let o = RunOverrides {
            t_eval: (output == "ends").then_some(&ends[..]),
            ..RunOverrides::default()
        };
        let gap = Duration::from_secs_f64(gap);
        let times: Vec<String> = (0..runs)
            .map(|_| {
                let busy = Instant::now();
                while busy.elapsed() < gap {
                    std::hint::spin_loop();
                }
                let start = Instant::now();
                collect_run(scenario, &o);
                start.elapsed().as_secs_f64().to_string()
            })
            .collect();
        if writeln!(out, "{}", times.join(" "))
            .and_then(|()| out.flush())
            .is_err()
        {
            return;
        }
    }
}

fn main() {
    // `cargo test` runs benches with `--test`-like arguments: nothing to do then.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let scenario =
        Scenario::builtin("book-4.3-approximate-linearization").expect("a built-in scenario");
    let ends = [scenario.spec().time.start, scenario.spec().time.end];
    if std::env::args().any(|a| a == "--serve") {
        serve(&scenario);
        return;
    }
    println!(
        "\n| book-4.3 in Rust, output | between runs | runs | min | median | p99 | over 2 ms |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (output, t_eval) in [("1001 samples", None), ("2 end points", Some(&ends[..]))] {
        for (between, gap, reps) in GAPS {
            let o = RunOverrides {
                t_eval,
                ..RunOverrides::default()
            };
            let (min, med, p99, slow) = latency(reps, gap, || collect_run(&scenario, &o));
            println!(
                "| {output} | {between} | {reps} | {min:.0} µs | {med:.0} µs | {p99:.0} µs | {slow} |"
            );
        }
    }
}
