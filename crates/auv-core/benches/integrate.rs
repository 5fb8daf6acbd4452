//! Cost of the Dormand–Prince integrator on the Arenstorf orbit (one period, rtol = 1e-9,
//! atol = 1e-12): time per accepted step and per evaluation of the right-hand side.
//!
//! Run with `cargo bench -p auv-core --bench integrate` (about 15 s after the build).
//! Criterion reports the throughput in steps/s (`per_step`) and evaluations/s
//! (`per_rhs_eval`); the bench also prints ns/step and ns/evaluation directly, and the cost of
//! the right-hand side alone, so the integrator's own overhead can be read off. `cargo test`
//! runs this target once in criterion's test mode (a single iteration of each benchmark).

use std::hint::black_box;
use std::time::{Duration, Instant};

use auv_core::integrate::{SolveOptions, Stats, solve_ivp, solve_ivp_streaming};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector4;

const MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)]
const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
#[allow(clippy::excessive_precision)]
const T: f64 = 17.065_216_560_157_962_558_891_720_624_9;

fn arenstorf(_t: f64, y: &Vector4<f64>) -> Result<Vector4<f64>, auv_core::Error> {
    let (x, yy, vx, vy) = (y[0], y[1], y[2], y[3]);
    let mu1 = 1.0 - MU;
    let d1 = ((x + MU).powi(2) + yy.powi(2)).powf(1.5);
    let d2 = ((x - mu1).powi(2) + yy.powi(2)).powf(1.5);
    let ax = x + 2.0 * vy - mu1 * (x + MU) / d1 - MU * (x - mu1) / d2;
    let ay = yy - 2.0 * vx - mu1 * yy / d1 - MU * yy / d2;
    Ok(Vector4::new(vx, vy, ax, ay))
}

fn options() -> SolveOptions {
    SolveOptions::default().rtol(1e-9).atol(1e-12)
}

/// One streaming solve of the orbit; returns the final time.
fn solve_streaming(o: &SolveOptions, y0: Vector4<f64>) -> Option<f64> {
    solve_ivp_streaming(arenstorf, (0.0, T), y0, o, &mut [], |t, y| {
        black_box((t, y));
    })
    .map(|s| s.t)
    .ok()
}

/// Plain wall-clock timing, printed as µs/solve, ns/step, ns/evaluation.
fn plain_timing(o: &SolveOptions, y0: Vector4<f64>, stats: Stats) {
    let runs = 200;
    let start = Instant::now();
    for _ in 0..runs {
        black_box(solve_streaming(o, black_box(y0)));
    }
    let per_run = start.elapsed().as_secs_f64() / f64::from(runs);

    let n_rhs = 1_000_000;
    let start = Instant::now();
    let mut acc = Vector4::zeros();
    for i in 0..n_rhs {
        let y = black_box(y0 + Vector4::repeat(f64::from(i) * 1e-12));
        if let Ok(f) = arenstorf(0.0, &y) {
            acc += f;
        }
    }
    black_box(acc);
    let per_rhs = start.elapsed().as_secs_f64() / f64::from(n_rhs);

    println!(
        "arenstorf rtol 1e-9 atol 1e-12: {} steps ({} rejected), nfev {}; {:.1} µs/solve, \
         {:.1} ns/step, {:.1} ns/rhs-eval (rhs alone {:.1} ns)",
        stats.naccept,
        stats.nreject,
        stats.nfev,
        per_run * 1e6,
        per_run * 1e9 / stats.naccept as f64,
        per_run * 1e9 / stats.nfev as f64,
        per_rhs * 1e9,
    );
}

fn bench(c: &mut Criterion) {
    let o = options();
    let y0 = Vector4::from(Y0);
    let Ok(reference) = solve_ivp(arenstorf, (0.0, T), y0, &o, &mut []) else {
        panic!("the Arenstorf orbit integrates");
    };
    let stats = reference.stats;

    // Only under `cargo bench`, not in criterion's test mode.
    if std::env::args().any(|a| a == "--bench") {
        plain_timing(&o, y0, stats);
    }

    let mut g = c.benchmark_group("arenstorf_rk45");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.throughput(Throughput::Elements(stats.naccept as u64));
    g.bench_function("per_step/collect", |b| {
        b.iter(|| {
            solve_ivp(arenstorf, (0.0, T), black_box(y0), &o, &mut [])
                .map(|s| s.t.len())
                .ok()
        })
    });
    g.bench_function("per_step/stream", |b| {
        b.iter(|| solve_streaming(&o, black_box(y0)))
    });
    g.throughput(Throughput::Elements(stats.nfev as u64));
    g.bench_function("per_rhs_eval/stream", |b| {
        b.iter(|| solve_streaming(&o, black_box(y0)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
