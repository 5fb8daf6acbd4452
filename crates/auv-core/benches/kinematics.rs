//! Cost of the per-state maps on the hot path of a closed loop: the AUV kinematics G(q)v, the
//! chained form and its input maps, the power form, `sin_cos` and `atan` (the crate's against
//! the platform's, one at a time and by the slice), the batch transforms, and the
//! exact-derivative analysis tools.
//!
//! `cargo bench -p auv-core --bench kinematics`

use auv_core::analysis::lie_algebra_rank;
use auv_core::integrate::{SolveOptions, infallible, solve_ivp_streaming};
use auv_core::models::{AuvKinematic, DriftlessSystem};
use auv_core::transforms::chained_form::{from_chained_unchecked, to_chained_unchecked};
use auv_core::transforms::chained_input::{body_inputs_unchecked, input_matrix_unchecked};
use auv_core::transforms::{
    body_inputs, chained_inputs, from_chained as from_chained_checked, from_power, rows,
    to_chained, to_power,
};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector4, Vector6};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let q = Vector6::new(1.0, -2.0, 3.0, 0.3, -0.4, 0.5);
    let v = Vector4::new(1.0, 0.1, -0.2, 0.3);
    let x = to_chained(&q).unwrap();
    let mut g = c.benchmark_group("per_state");
    g.bench_function("auv_velocity_G(q)v", |b| {
        b.iter(|| AuvKinematic.input_matrix_unchecked(black_box(&q)) * black_box(v))
    });
    g.bench_function("to_chained", |b| {
        b.iter(|| to_chained_unchecked(black_box(&q)))
    });
    g.bench_function("to_chained_checked", |b| {
        b.iter(|| to_chained(black_box(&q)))
    });
    g.bench_function("from_chained", |b| {
        b.iter(|| from_chained_unchecked(black_box(&x)))
    });
    g.bench_function("input_matrix_F(q)", |b| {
        b.iter(|| input_matrix_unchecked(black_box(&q)))
    });
    g.bench_function("body_inputs_F_inv(q)u", |b| {
        b.iter(|| body_inputs_unchecked(black_box(&q), black_box(&v)))
    });
    g.bench_function("from_chained_checked", |b| {
        b.iter(|| from_chained_checked(black_box(&x)))
    });
    g.bench_function("chained_inputs_checked", |b| {
        b.iter(|| chained_inputs(black_box(&q), black_box(&v)))
    });
    g.bench_function("body_inputs_checked", |b| {
        b.iter(|| body_inputs(black_box(&q), black_box(&v)))
    });
    g.bench_function("to_power", |b| b.iter(|| to_power(black_box(&x))));
    g.bench_function("from_power", |b| b.iter(|| from_power(black_box(&x))));
    g.finish();
    // RK45 on the AUV kinematics driven through the chained form, open loop:
    // q̇ = G(q)·F(q)⁻¹·u(t) over 10 s (the integrator's per-step and per-evaluation cost on
    // this model; divide by the printed counts).
    let u = |t: f64| {
        Vector4::new(
            1.0 + 0.3 * t.sin(),
            0.4 * (0.7 * t).cos(),
            -0.3 * (1.3 * t).sin(),
            0.5 * t.cos(),
        )
    };
    let rhs = |t: f64, q: &Vector6<f64>| {
        AuvKinematic.input_matrix_unchecked(q) * body_inputs_unchecked(q, &u(t))
    };
    let opts = SolveOptions::default().rtol(1e-9).atol(1e-12);
    let q0 = Vector6::new(0.5, -1.0, 2.0, 0.3, -0.2, 0.4);
    let stats = solve_ivp_streaming(infallible(rhs), (0.0, 10.0), q0, &opts, &mut [], |_, _| {})
        .unwrap()
        .stats;
    eprintln!(
        "rk45_auv_open_loop_10s: {} accepted, {} rejected steps, nfev = {}",
        stats.naccept, stats.nreject, stats.nfev
    );
    let mut g = c.benchmark_group("rk45");
    g.bench_function("auv_open_loop_10s_rtol1e-9", |b| {
        b.iter(|| {
            solve_ivp_streaming(
                infallible(rhs),
                (0.0, 10.0),
                black_box(q0),
                &opts,
                &mut [],
                |_, _| {},
            )
            .map(|s| s.stats.nfev)
            .map_err(|f| f.partial.stats.nfev)
        })
    });
    g.bench_function("auv_rhs", |b| {
        b.iter(|| rhs(black_box(1.3), black_box(&q0)))
    });
    g.finish();

    // sin_cos of 64 angles spread over a few turns: the crate's (trig) against the platform's.
    let angles: Vec<f64> = (0..64).map(|k| -7.0 + 0.22 * f64::from(k)).collect();
    let mut g = c.benchmark_group("sin_cos_x64");
    g.bench_function("auv_core::trig", |b| {
        b.iter(|| {
            black_box(&angles)
                .iter()
                .map(|&a| {
                    let (s, c) = auv_core::trig::sin_cos(a);
                    s + c
                })
                .sum::<f64>()
        })
    });
    g.bench_function("std", |b| {
        b.iter(|| {
            black_box(&angles)
                .iter()
                .map(|&a| {
                    let (s, c) = a.sin_cos();
                    s + c
                })
                .sum::<f64>()
        })
    });
    let (mut sin, mut cos) = (vec![0.0; angles.len()], vec![0.0; angles.len()]);
    g.bench_function("auv_core::trig::sin_cos_slice", |b| {
        b.iter(|| {
            auv_core::trig::sin_cos_slice(black_box(&angles), &mut sin, &mut cos);
            sin.iter().zip(&cos).map(|(s, c)| s + c).sum::<f64>()
        })
    });
    g.finish();

    // atan of the same 64 arguments: the crate's, the platform's, and the batch form.
    let mut g = c.benchmark_group("atan_x64");
    g.bench_function("auv_core::trig", |b| {
        b.iter(|| {
            black_box(&angles)
                .iter()
                .map(|&a| auv_core::trig::atan(a))
                .sum::<f64>()
        })
    });
    g.bench_function("std", |b| {
        b.iter(|| black_box(&angles).iter().map(|&a| a.atan()).sum::<f64>())
    });
    let mut out = vec![0.0; angles.len()];
    g.bench_function("auv_core::trig::atan_slice", |b| {
        b.iter(|| {
            auv_core::trig::atan_slice(black_box(&angles), &mut out);
            out.iter().sum::<f64>()
        })
    });
    g.finish();

    // The batch transforms (`transforms::rows`, blocks of 64 rows) over 1024 states in the
    // domain, with roll half angles partly beyond π/4: their trigonometry is `sin_cos_slice`
    // and `atan_slice`.
    let n = 1024u32;
    let rows_q: Vec<f64> = (0..n)
        .flat_map(|k| {
            let k = f64::from(k);
            [
                k,
                -0.5 * k,
                0.1 * k,
                2.5 * (0.37 * k).sin(),
                1.2 * (0.23 * k).sin(),
                1.4 * (0.11 * k).sin(),
            ]
        })
        .collect();
    let w: Vec<f64> = (0..n)
        .flat_map(|k| [1.0, 0.1, -0.2, 0.3 * (0.05 * f64::from(k)).cos()])
        .collect();
    let rows_x: Vec<f64> = rows_q
        .chunks_exact(6)
        .flat_map(|q| {
            let x = to_chained(&Vector6::from_column_slice(q)).unwrap();
            x.iter().copied().collect::<Vec<_>>()
        })
        .collect();
    let (mut out6, mut out4) = (vec![0.0; rows_q.len()], vec![0.0; w.len()]);
    // Every row is in the domain: each map runs its vectorized passes over every block.
    assert!(rows::to_chained_into(&rows_q, &mut out6).is_ok());
    assert!(rows::from_chained_into(&rows_x, &mut out6).is_ok());
    assert!(rows::chained_inputs_into(&rows_q, &w, &mut out4).is_ok());
    assert!(rows::body_inputs_into(&rows_q, &w, &mut out4).is_ok());
    let mut g = c.benchmark_group("rows_x1024");
    g.bench_function("to_chained_into", |b| {
        b.iter(|| rows::to_chained_into(black_box(&rows_q), &mut out6))
    });
    g.bench_function("from_chained_into", |b| {
        b.iter(|| rows::from_chained_into(black_box(&rows_x), &mut out6))
    });
    g.bench_function("chained_inputs_into", |b| {
        b.iter(|| rows::chained_inputs_into(black_box(&rows_q), black_box(&w), &mut out4))
    });
    g.bench_function("body_inputs_into", |b| {
        b.iter(|| rows::body_inputs_into(black_box(&rows_q), black_box(&w), &mut out4))
    });
    g.finish();

    let mut g = c.benchmark_group("analysis");
    g.bench_function("lie_algebra_rank_auv_length2", |b| {
        b.iter(|| lie_algebra_rank(&AuvKinematic, black_box(&q), 2))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(30);
    targets = bench
}
criterion_main!(benches);
