//! The book's scenarios on the nonlinear vehicle: a whole run, a run without the output grid,
//! one evaluation of the closed-loop right-hand side (the floor of a run is nfev × that cost)
//! and one recorded sample, for each of the three scenarios of `examples/scenarios/`.
//!
//! `cargo bench -p auv-core --bench closed_loop`
//!
//! Under `cargo bench` a plain wall-clock table follows the criterion figures: per scenario
//! the run time with and without the output grid, the floor nfev × (one RHS) and the
//! integrator's overhead over it. The RHS and sample costs are averaged over 64 states taken
//! along the scenario's own trajectory (so the branches are those of a real run), and the RHS
//! is evaluated as a run evaluates it (`ClosedLoop::rhs_fn`: one evaluation in six is at the
//! time of the one before it and reuses its reference). It is timed twice: on independent
//! states (the processor overlaps consecutive evaluations: their throughput) and as a
//! dependent chain, each state moved by `0 · f` of the evaluation before it (their latency: a
//! Runge–Kutta stage cannot start before the stage it is built from ends, so nfev × the
//! chained cost is the floor an explicit RK method can reach). Every figure
//! of that table is the best of 61 rounds: on a shared machine the minimum is the run least
//! disturbed by other processes, the same estimator is used for the run and for the floor it
//! is compared with, and a round measures every figure in turn, so that the bests come from
//! the same stretch of time.

use std::hint::black_box;
use std::time::{Duration, Instant};

use auv_core::controllers::{
    ApproxLinearization, ApproxLinearizationGains, Controller, DynamicLinearization, PdGains,
    Saturation, StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams,
};
use auv_core::reference::{FlatTrajectory, Sinusoid};
use auv_core::scenario::{RunOverrides, Scenario};
use auv_core::simulate::{ClosedLoop, SimulationOptions};
use auv_core::transforms::from_chained;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{SVector, Vector6};

const STATES: usize = 64;
/// Every `REPEAT + 1`-th state is evaluated at the time of the one before it.
const REPEAT: usize = 5;

/// One scenario: its closed loop and `STATES` points `(t, s)` along its trajectory.
struct Case<'a, C, const N: usize, const NC: usize> {
    name: &'static str,
    cl: ClosedLoop<'a, C, N, NC>,
    points: Vec<(f64, SVector<f64, N>)>,
}

impl<'a, C: Controller<NC>, const N: usize, const NC: usize> Case<'a, C, N, NC> {
    fn new(
        name: &'static str,
        controller: &'a C,
        reference: Option<&'a dyn FlatTrajectory>,
        chained0: [f64; 6],
        t_end: f64,
    ) -> Self {
        let cl = ClosedLoop::<C, N, NC>::new(controller, reference).expect("a valid loop");
        let q0 = from_chained(&Vector6::from(chained0)).expect("a finite state");
        let n = STATES;
        let t_eval: Vec<f64> = (0..n).map(|i| t_end * i as f64 / n as f64).collect();
        let mut options = SimulationOptions::default();
        options.solve = options.solve.rtol(1e-6).atol(1e-9).t_eval(t_eval);
        let run = cl
            .run((0.0, t_end), &q0, &options)
            .expect("the scenario runs");
        let mut points: Vec<(f64, SVector<f64, N>)> = run
            .samples
            .iter()
            .map(|s| {
                let state = SVector::from_fn(|i, _| if i < 6 { s.q[i] } else { s.zeta[i - 6] });
                (s.t, state)
            })
            .collect();
        // As in a run, one evaluation in six is at the time of the one before it (the sixth
        // and seventh stages of a step, both at t + h), where `ClosedLoop::rhs_fn` reuses the
        // reference: the floor is the RHS as the run evaluates it.
        for k in (REPEAT..points.len()).step_by(REPEAT + 1) {
            points[k].0 = points[k - 1].0;
        }
        Self { name, cl, points }
    }

    fn rhs_all(&self) -> f64 {
        let mut rhs = self.cl.rhs_fn();
        let mut acc = 0.0;
        for (t, s) in &self.points {
            if let Ok(f) = rhs(black_box(*t), black_box(s)) {
                acc += f[0];
            }
        }
        acc
    }

    /// The same evaluations as a dependent chain: each state is moved by `0 · f` of the
    /// evaluation before it, as a Runge–Kutta stage depends on the stage before it, so that
    /// the processor cannot overlap one evaluation with the next (the latency, not the
    /// throughput, of one RHS).
    fn rhs_chain(&self) -> f64 {
        let mut rhs = self.cl.rhs_fn();
        let zero = black_box(0.0);
        let mut carry = SVector::<f64, N>::zeros();
        for (t, s) in &self.points {
            let state = s + carry;
            if let Ok(f) = rhs(black_box(*t), &state) {
                carry = f * zero;
            }
        }
        carry[0]
    }

    fn sample_all(&self) -> f64 {
        let mut acc = 0.0;
        for (t, s) in &self.points {
            if let Ok(x) = self.cl.sample(black_box(*t), black_box(s)) {
                acc += x.v[0];
            }
        }
        acc
    }

    fn bench(&self, c: &mut Criterion) {
        let mut g = c.benchmark_group("closed_loop_rhs");
        g.throughput(Throughput::Elements(STATES as u64));
        g.bench_function(format!("{}/rhs_x64", self.name), |b| {
            b.iter(|| self.rhs_all())
        });
        g.bench_function(format!("{}/rhs_chained_x64", self.name), |b| {
            b.iter(|| self.rhs_chain())
        });
        g.bench_function(format!("{}/sample_x64", self.name), |b| {
            b.iter(|| self.sample_all())
        });
        g.finish();
    }

    /// One measurement (s) of one RHS evaluation (independent, then chained) and one sample,
    /// each averaged over 200 passes over the states.
    fn plain_once(&self) -> [f64; 3] {
        let per = |f: &dyn Fn() -> f64| {
            let start = Instant::now();
            for _ in 0..200 {
                black_box(f());
            }
            start.elapsed().as_secs_f64() / (200 * STATES) as f64
        };
        [
            per(&|| self.rhs_all()),
            per(&|| self.rhs_chain()),
            per(&|| self.sample_all()),
        ]
    }
}

const NAMES: [&str; 3] = [
    "book-4.3-approximate-linearization",
    "book-4.4-dynamic-feedback",
    "book-4.5-point-stabilization",
];

/// Wall time (s) of one call of `f`.
fn time_once(f: impl FnOnce()) -> f64 {
    let start = Instant::now();
    f();
    start.elapsed().as_secs_f64()
}

fn bench(c: &mut Criterion) {
    let scenarios: Vec<Scenario> = NAMES
        .iter()
        .map(|n| Scenario::builtin(n).expect("a built-in scenario"))
        .collect();
    let mut g = c.benchmark_group("scenario_run");
    for (name, scenario) in NAMES.iter().zip(&scenarios) {
        let stats = scenario.run().expect("the scenario runs").stats;
        eprintln!(
            "{name}: nfev = {}, {} accepted / {} rejected steps",
            stats.nfev, stats.naccept, stats.nreject
        );
        g.bench_function(*name, |b| {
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

    // The same runs with only the two end points as output: RHS + integrator + events.
    let ends: Vec<[f64; 2]> = scenarios
        .iter()
        .map(|s| [s.spec().time.start, s.spec().time.end])
        .collect();
    let mut g = c.benchmark_group("scenario_run_endpoints");
    for ((name, scenario), ends) in NAMES.iter().zip(&scenarios).zip(&ends) {
        let o = RunOverrides {
            t_eval: Some(ends),
            ..RunOverrides::default()
        };
        g.bench_function(*name, |b| {
            b.iter(|| {
                scenario
                    .run_streaming_with(&o, |s| {
                        black_box(s);
                    })
                    .map(|s| s.stats.nfev)
                    .map_err(|f| f.partial.stats.nfev)
            })
        });
    }
    g.finish();

    let approx =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let dynamic = DynamicLinearization::new(PdGains::uniform(4.0, 4.0).unwrap());
    let params = TimeVaryingStabilizerParams::new(
        2.0,
        2.0,
        Saturation::new(0.25, 0.5).unwrap(),
        StabilizerForm::Corrected,
    )
    .unwrap();
    let stabilizer = TimeVaryingStabilizer::new(params);
    let sinusoid = Sinusoid::book();
    let pi = std::f64::consts::PI;
    let a = Case::<_, 6, 0>::new(
        "A",
        &approx,
        Some(&sinusoid),
        [1.0, pi, 2.0, 0.0, 3.0, 0.0],
        10.0,
    );
    let b = Case::<_, 8, 2>::new(
        "B",
        &dynamic,
        Some(&sinusoid),
        [1.0, 1.0, 2.0, 0.0, -3.0, -2.0],
        10.0,
    );
    let cc = Case::<_, 6, 0>::new(
        "C",
        &stabilizer,
        None,
        // The book's power-form start [−5, −2, −7, −5, 0.5, 0.1] (eq. 4.37).
        [-5.0, -2.0, 10.0 - 0.5, -7.0, 35.0 - 0.1, -5.0],
        120.0,
    );
    a.bench(c);
    b.bench(c);
    cc.bench(c);

    // Only under `cargo bench`, not in criterion's test mode.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let plains: [&dyn Fn() -> [f64; 3]; 3] =
        [&|| a.plain_once(), &|| b.plain_once(), &|| cc.plain_once()];
    println!(
        "\n| scenario | nfev | samples | run | run, end points only | one RHS, independent / \
         chained | floor nfev × RHS, independent / chained | overhead over the floor, independent \
         / chained | one sample |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (i, scenario) in scenarios.iter().enumerate() {
        let run = scenario.run().expect("the scenario runs");
        let ends = RunOverrides {
            t_eval: Some(&ends[i]),
            ..RunOverrides::default()
        };
        let timed = |o: &RunOverrides<'_>| {
            time_once(|| {
                let _ = black_box(scenario.run_streaming_with(o, |s| {
                    black_box(s);
                }));
            })
        };
        // Every figure is the best of 61 rounds, and a round measures all of them in turn, so
        // the floor and the run it is compared with are bests of the same stretch of time (on
        // a host whose speed varies from one minute to the next, bests taken a minute apart
        // are not of the same machine).
        let mut best = [f64::INFINITY; 5];
        for _ in 0..61 {
            let [rhs, chained, sample] = plains[i]();
            let round = [
                timed(&RunOverrides::default()),
                timed(&ends),
                rhs,
                chained,
                sample,
            ];
            for (b, r) in best.iter_mut().zip(round) {
                *b = b.min(r);
            }
        }
        let [full, bare, rhs, rhs_chain, sample] = best;
        let floor = run.stats.nfev as f64 * rhs;
        let floor_chained = run.stats.nfev as f64 * rhs_chain;
        println!(
            "| {} | {} | {} | {:.0} µs | {:.0} µs | {:.0} / {:.0} ns | {:.0} / {:.0} µs | {:+.0} / {:+.0} % | {:.0} ns |",
            NAMES[i],
            run.stats.nfev,
            run.samples.len(),
            full * 1e6,
            bare * 1e6,
            rhs * 1e9,
            rhs_chain * 1e9,
            floor * 1e6,
            floor_chained * 1e6,
            100.0 * (bare - floor) / floor,
            100.0 * (bare - floor_chained) / floor_chained,
            sample * 1e9,
        );
    }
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
