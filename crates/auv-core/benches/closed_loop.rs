//! The book's scenarios on the nonlinear vehicle: a whole run, and one evaluation of the
//! closed-loop right-hand side (the floor of a run is nfev × that cost).
//!
//! `cargo bench -p auv-core --bench closed_loop`

use auv_core::controllers::{ApproxLinearization, ApproxLinearizationGains};
use auv_core::reference::Sinusoid;
use auv_core::scenario::Scenario;
use auv_core::simulate::ClosedLoop;
use auv_core::transforms::from_chained;
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector6;
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("scenario_run");
    for name in [
        "book-4.3-approximate-linearization",
        "book-4.4-dynamic-feedback",
        "book-4.5-point-stabilization",
    ] {
        let scenario = Scenario::builtin(name).unwrap();
        let stats = scenario.run().unwrap().stats;
        eprintln!(
            "{name}: nfev = {}, {} accepted / {} rejected steps",
            stats.nfev, stats.naccept, stats.nreject
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                scenario
                    .run_streaming(|s| {
                        black_box(s);
                    })
                    .map(|s| s.samples)
                    .map_err(|f| f.partial.samples)
            })
        });
    }
    g.finish();

    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let reference = Sinusoid::book();
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&reference)).unwrap();
    let q = from_chained(&Vector6::new(1.0, 3.0, 2.0, 0.0, 3.0, 0.0)).unwrap();
    let mut g = c.benchmark_group("closed_loop_rhs");
    g.bench_function("book-4.3_rhs", |b| {
        b.iter(|| cl.rhs(black_box(1.3), black_box(&q)))
    });
    g.bench_function("book-4.3_sample", |b| {
        b.iter(|| cl.sample(black_box(1.3), black_box(&q)))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20);
    targets = bench
}
criterion_main!(benches);
