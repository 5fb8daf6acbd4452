//! Cost of the per-state maps on the hot path of a closed loop: the AUV kinematics G(q)v, the
//! chained form and its input maps, the power form, and the exact-derivative analysis tools.
//!
//! `cargo bench -p auv-core --bench kinematics`

use auv_core::analysis::lie_algebra_rank;
use auv_core::models::{AuvKinematic, DriftlessSystem};
use auv_core::transforms::chained_form::{from_chained_unchecked, to_chained_unchecked};
use auv_core::transforms::chained_input::{body_inputs_unchecked, input_matrix_unchecked};
use auv_core::transforms::{to_chained, to_power};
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
    g.bench_function("to_power", |b| b.iter(|| to_power(black_box(&x))));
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
