//! The closed loops of chapter 4 on the NONLINEAR vehicle kinematics.

mod common;

use auv_core::controllers::{
    ApproxLinearization, ApproxLinearizationGains, DynamicLinearization, PdGains, Saturation,
    SpeedBounds, StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams,
};
use auv_core::integrate::{IntegrationError, KEEP_GOING_EVERY, SolveOptions, Status};
use auv_core::reference::{FlatFn, FlatOutputs, FlatTrajectory, Sinusoid};
use auv_core::simulate::{ClosedLoop, Interrupt, Run, SimulationOptions};
use auv_core::transforms::{from_chained, to_power};
use auv_core::{Error, SingularityKind};
use nalgebra::{Vector4, Vector6};
use std::f64::consts::PI;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

fn grid(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
        .collect()
}

fn options(t1: f64, n: usize) -> SimulationOptions {
    SimulationOptions {
        solve: SolveOptions::default()
            .rtol(1e-10)
            .atol(1e-12)
            .t_eval(grid(0.0, t1, n)),
        ..SimulationOptions::default()
    }
}

/// The book's off-trajectory start of §4.3.1: chained x(0) = [1, aω, 2, 0, 3, 0] against the
/// reference x_d(0) = [0, aω, 0, 0, 1, 0].
fn book_start() -> Vector6<f64> {
    from_chained(&Vector6::new(1.0, PI, 2.0, 0.0, 3.0, 0.0)).unwrap()
}

#[test]
fn approximate_linearization_tracks_the_book_sinusoid() {
    let gains = ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap();
    assert_eq!(gains.k(), [2.0, 4.0, 4.0, 4.0, 4.0, 2.0]);
    let ctrl = ApproxLinearization::new(gains);
    let reference = Sinusoid::book();
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&reference)).unwrap();
    let q0 = book_start();
    let run = cl.run((0.0, 10.0), &q0, &options(10.0, 100)).unwrap();
    assert_eq!(run.status, Status::Finished);
    assert_eq!(run.samples.len(), 101);
    let e0 = run.samples[0].x_error().unwrap();
    let e_end = run.samples[100].x_error().unwrap();
    assert!(
        e_end.norm() < 1e-5 * e0.norm(),
        "|e(0)| = {}, |e(10)| = {}",
        e0.norm(),
        e_end.norm()
    );
    // The x₁ and x₆ channels are exactly linear: ėₑ₁ = −k₁eₑ₁, ėₑ₆ = −k₆eₑ₆.
    for s in &run.samples {
        let e = s.x_error().unwrap();
        assert!(
            (e[0] - e0[0] * (-2.0 * s.t).exp()).abs() < 1e-8,
            "t = {}: {}",
            s.t,
            e[0]
        );
        assert!((e[5] - e0[5] * (-2.0 * s.t).exp()).abs() < 1e-8);
        // The vehicle's own coordinates converge too, and stay in the domain.
        assert!(s.q[4].cos() > 0.1 && s.q[5].cos() > 0.1);
    }
    let qe = run.samples[100].q_error().unwrap();
    assert!(qe.norm() < 1e-4, "{qe}");
}

/// The errors `e = z − z_d` of the outputs `z = (x₁, x₃, x₅, x₆)` of a run of dynamic feedback
/// linearization at `k_v = k_p = 4`, with the solution `(e₀ + (ė₀ + 2e₀)t)e^{−2t}` of
/// `ë + 4ė + 4e = 0` from the first sample: `(t, e, exact)` at each sample.
fn chain_errors(run: &Run<2>) -> Vec<(f64, Vector4<f64>, Vector4<f64>)> {
    let z = |x: &Vector6<f64>| Vector4::new(x[0], x[2], x[4], x[5]);
    let zdot = |x: &Vector6<f64>, zeta: &nalgebra::Vector2<f64>| {
        Vector4::new(zeta[0], x[1] * zeta[0], x[3] * zeta[0], zeta[1])
    };
    let s0 = &run.samples[0];
    let r0 = s0.reference.unwrap();
    let e0 = z(&s0.x) - r0.flat.value;
    let edot0 = zdot(&s0.x, &s0.zeta) - r0.flat.rate;
    run.samples
        .iter()
        .map(|s| {
            let e = z(&s.x) - s.reference.unwrap().flat.value;
            let exact = (e0 + (edot0 + e0 * 2.0) * s.t) * (-2.0 * s.t).exp();
            (s.t, e, exact)
        })
        .collect()
}

#[test]
fn dynamic_feedback_linearization_gives_exact_double_integrator_errors() {
    let ctrl = DynamicLinearization::new(PdGains::uniform(4.0, 4.0).unwrap());
    let reference = Sinusoid::book();
    let cl = ClosedLoop::<_, 8, 2>::new(&ctrl, Some(&reference)).unwrap();
    let q0 = book_start();
    let run = cl.run((0.0, 10.0), &q0, &options(10.0, 100)).unwrap();
    assert_eq!(run.status, Status::Finished);
    for (t, e, exact) in chain_errors(&run) {
        assert!((e - exact).norm() < 1e-7, "t = {t}: {e} vs {exact}");
    }
    let e_end = run.samples[100].x_error().unwrap();
    assert!(e_end.norm() < 1e-5, "{e_end}");
}

/// With `ζ₁` held at a bound (the vehicle starting ahead of its reference, or behind it) the
/// along-track chain is cut, and the lateral chains keep their exact double-integrator errors:
/// the held rate enters their inputs as it enters `ζ̇₁`.
#[test]
fn held_speed_leaves_the_lateral_chains_exact() {
    let bounds = SpeedBounds::new(0.8, 1.2).unwrap();
    let ctrl = DynamicLinearization::new(PdGains::uniform(4.0, 4.0).unwrap())
        .with_speed_bounds(Some(bounds));
    let reference = Sinusoid::book();
    let cl = ClosedLoop::<_, 8, 2>::new(&ctrl, Some(&reference)).unwrap();
    // x₁ = ±1: ahead (ζ₁ falls to the floor) and behind (it rises to the ceiling).
    for (x1, bound) in [(1.0, bounds.min()), (-1.0, bounds.max())] {
        let q0 = from_chained(&Vector6::new(x1, PI, 2.0, 0.0, 3.0, 0.0)).unwrap();
        let run = cl.run((0.0, 10.0), &q0, &options(10.0, 1000)).unwrap();
        assert_eq!(run.status, Status::Finished);
        let held = run
            .samples
            .iter()
            .filter(|s| (s.zeta[0] - bound).abs() < 1e-3)
            .count();
        assert!(held > 50, "x₁ = {x1}: held for {held} samples");
        assert!(
            run.samples
                .iter()
                .all(|s| { (bounds.min() - 1e-6..=bounds.max() + 1e-6).contains(&s.zeta[0]) })
        );
        for (t, e, exact) in chain_errors(&run) {
            let lateral = (e - exact).remove_row(0);
            assert!(lateral.norm() < 1e-6, "x₁ = {x1}, t = {t}: {e} vs {exact}");
        }
        // The along-track chain catches up once released.
        assert!(run.samples[1000].x_error().unwrap().norm() < 1e-4);
    }
}

fn stabilizer(form: StabilizerForm) -> TimeVaryingStabilizer {
    let sat = Saturation::new(0.25, 0.5).unwrap();
    TimeVaryingStabilizer::new(TimeVaryingStabilizerParams::new(2.0, 2.0, sat, form).unwrap())
}

/// The book's y(0) = [−5, −2, −7, −5], with the vehicle at y = z = 0 (x₃ = x₅ = 0): |z(0)| = 36.4,
/// a start from which the averaged dynamics take over at once.
fn point_start() -> Vector6<f64> {
    let x = Vector6::new(-5.0, -2.0, 0.0, -7.0, 0.0, -5.0);
    from_chained(&x).unwrap()
}

/// §4.5.4 from the book's y(0): the corrected law drives z towards the origin (slowly: in
/// saturation the averaged rate is at most (c/4)·δ²), the printed law (4.40) drives it away.
#[test]
fn corrected_time_varying_law_stabilizes_and_printed_law_does_not() {
    let q0 = point_start();
    let z_norm = |x: &Vector6<f64>| {
        let p = to_power(x).unwrap();
        (p[4] * p[4] + p[5] * p[5]).sqrt()
    };
    let corrected = stabilizer(StabilizerForm::Corrected);
    let cl = ClosedLoop::<_, 6, 0>::new(&corrected, None).unwrap();
    let run = cl.run((0.0, 120.0), &q0, &options(120.0, 120)).unwrap();
    let z: Vec<f64> = run.samples.iter().map(|s| z_norm(&s.x)).collect();
    assert!(z[120] < 0.15 * z[0], "|z| {} → {}", z[0], z[120]);
    // After the transient of y, |z| decreases every 10 s.
    for k in 2..12 {
        assert!(
            z[10 * (k + 1)] < z[10 * k],
            "|z| at {} and {} s: {} {}",
            10 * k,
            10 * (k + 1),
            z[10 * k],
            z[10 * (k + 1)]
        );
    }
    for s in &run.samples {
        let p = to_power(&s.x).unwrap();
        assert!(
            p.fixed_rows::<4>(0).norm() < 10.5,
            "y bounded by its start, t = {}",
            s.t
        );
        assert!(s.q[4].cos() > 0.05 && s.q[5].cos() > 0.05);
    }
    let printed = stabilizer(StabilizerForm::Printed);
    let cl = ClosedLoop::<_, 6, 0>::new(&printed, None).unwrap();
    let run = cl.run((0.0, 120.0), &q0, &options(120.0, 120)).unwrap();
    let z: Vec<f64> = run.samples.iter().map(|s| z_norm(&s.x)).collect();
    assert!(
        z[120] > 1.5 * z[20] && z[120] > z[0],
        "printed law: |z| {} → {} → {}",
        z[0],
        z[20],
        z[120]
    );
}

/// Near the origin (no saturation) averaging gives ρ̇ = −(c/2)ρ², so
/// ρ(t) = ρ₀/(1 + (c/2)ρ₀t): algebraic, not exponential, convergence.
#[test]
fn time_varying_law_converges_at_the_averaged_algebraic_rate() {
    let x0 = Vector6::new(0.0, 0.0, -0.2, 0.0, 0.2, 0.0); // y = 0, z = (0.2, 0.2)
    let q0 = from_chained(&x0).unwrap();
    let corrected = stabilizer(StabilizerForm::Corrected);
    let cl = ClosedLoop::<_, 6, 0>::new(&corrected, None).unwrap();
    let t1 = 2000.0;
    let run = cl.run((0.0, t1), &q0, &options(t1, 200)).unwrap();
    let rho = |x: &Vector6<f64>| {
        let p = to_power(x).unwrap();
        p[4] * p[4] + p[5] * p[5] + p[3] * p[3]
    };
    let rho0 = rho(&run.samples[0].x);
    for s in run.samples.iter().skip(20) {
        let predicted = rho0 / (1.0 + rho0 * s.t);
        let ratio = rho(&s.x) / predicted;
        assert!(
            (0.97..1.03).contains(&ratio),
            "t = {}: ρ = {}, averaged {}",
            s.t,
            rho(&s.x),
            predicted
        );
    }
    // Far slower than any exponential: after 2000 s ρ has fallen by about 160×, not e^{-2000}.
    let last = rho(&run.samples[200].x);
    assert!(last > 1e-4 && last < 1e-3, "ρ(2000) = {last}");
}

#[test]
fn a_stopping_reference_ends_the_run_with_a_typed_error_and_keeps_the_data() {
    // (ẋ_d, ẏ_d) = (1, 0.2)·(1 − t/5): the heading stays, the speed falls to 0 at t = 5.
    let stop = FlatFn::new(|t: f64| {
        let (s, ds) = (t - t * t / 10.0, 1.0 - t / 5.0);
        FlatOutputs::new(
            Vector4::new(s, 0.2 * s, 1.0, 0.0),
            Vector4::new(ds, 0.2 * ds, 0.0, 0.0),
            Vector4::new(-0.2, -0.04, 0.0, 0.0),
        )
    });
    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&stop as &dyn FlatTrajectory)).unwrap();
    let q0 = stop.reference_point(0.0).unwrap().q;
    let failed = cl.run((0.0, 10.0), &q0, &options(10.0, 100)).unwrap_err();
    match &failed.error {
        Error::Singularity(e) => {
            assert_eq!(e.kind, SingularityKind::StoppedReference);
            let t = e.t.unwrap();
            assert!((t - 5.0).abs() < 1e-4, "stopped at {t}");
        }
        other => panic!("expected a stopped reference, got {other}"),
    }
    let samples = &failed.partial.samples;
    assert!(
        samples.len() >= 50 && samples.last().unwrap().t < 5.0,
        "{} samples",
        samples.len()
    );
    assert_eq!(failed.partial.status, Status::Failed);
}

/// The book's sinusoid as flat outputs, NaN where `bad(t)` holds (a user's reference that
/// breaks down part-way).
fn sinusoid_breaking_where(
    bad: impl Fn(f64) -> bool + Send + Sync,
) -> FlatFn<impl Fn(f64) -> FlatOutputs + Send + Sync> {
    FlatFn::new(move |t: f64| {
        let (s, c) = (PI * t).sin_cos();
        let y = if bad(t) { f64::NAN } else { s };
        FlatOutputs::new(
            Vector4::new(t, y, 1.0, 0.0),
            Vector4::new(1.0, PI * c, 0.0, 0.0),
            Vector4::new(0.0, -PI * PI * s, 0.0, 0.0),
        )
    })
}

/// The time and the source of a right-hand side's failure, or a panic naming what came instead.
fn rhs_failure(error: &Error) -> (f64, &Error) {
    match error {
        Error::Integration(IntegrationError::Rhs { t, source }) => (*t, source),
        other => panic!("expected the right-hand side's failure, got {other}"),
    }
}

#[test]
fn a_reference_that_turns_nan_ends_the_run_at_that_time_and_keeps_the_data() {
    // Non-finite flat outputs from t = 2 on: the run fails there with the time and the
    // invalid value as its source (not as a bad argument without a time), and every sample
    // before it is kept.
    let nan_after_2 = sinusoid_breaking_where(|t| t > 2.0);
    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&nan_after_2 as &dyn FlatTrajectory)).unwrap();
    let q0 = book_start();
    let failed = cl.run((0.0, 10.0), &q0, &options(10.0, 100)).unwrap_err();
    let (t, source) = rhs_failure(&failed.error);
    assert!(t > 2.0 && t < 2.2, "failed at t = {t}");
    assert!(
        matches!(
            source,
            Error::InvalidParameter {
                name: "flat outputs",
                ..
            }
        ),
        "{source}"
    );
    assert!(
        failed.error.to_string().contains("at t = 2."),
        "{}",
        failed.error
    );
    // The grid's samples in order up to the last accepted step, which ends before t = 2
    // (the step across it never is accepted).
    let samples = &failed.partial.samples;
    assert!(samples.len() >= 19, "{} samples", samples.len());
    let grid = grid(0.0, 10.0, 100);
    assert!(samples.iter().zip(&grid).all(|(s, &t)| s.t == t));
    assert!(samples.last().unwrap().t <= 2.0);
    assert!(samples.iter().all(|s| s.q.iter().all(|c| c.is_finite())));
    assert_eq!(failed.partial.status, Status::Failed);
}

#[test]
fn a_reference_that_fails_only_at_a_sample_time_ends_the_run_there() {
    // NaN at t = 5 exactly, which no stage of the integrator evaluates: the sample there
    // fails, with its time, and the samples before it are kept.
    let nan_at_5 = sinusoid_breaking_where(|t| t == 5.0);
    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&nan_at_5 as &dyn FlatTrajectory)).unwrap();
    let failed = cl
        .run((0.0, 10.0), &book_start(), &options(10.0, 100))
        .unwrap_err();
    // The sample's failure, not the right-hand side's: the right-hand side never met it.
    let Error::Integration(IntegrationError::Sample { t, source }) = &failed.error else {
        panic!("expected the sample's failure, got {}", failed.error);
    };
    assert_eq!(*t, 5.0);
    assert!(
        matches!(**source, Error::InvalidParameter { .. }),
        "{source}"
    );
    assert!(
        failed
            .error
            .to_string()
            .starts_with("the sample at t = 5 failed: "),
        "{}",
        failed.error
    );
    assert_eq!(failed.partial.samples.len(), 50, "the samples before t = 5");
}

#[test]
fn an_interrupt_ends_the_run_where_it_asked_and_keeps_the_samples_up_to_there() {
    // The interrupt is asked every `KEEP_GOING_EVERY` accepted steps; this one says yes on
    // its second question. The samples delivered are those of the uninterrupted run up to
    // that time.
    let reference = Sinusoid::book();
    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&reference as &dyn FlatTrajectory)).unwrap();
    let whole = cl
        .run((0.0, 60.0), &book_start(), &options(60.0, 600))
        .unwrap();
    assert!(
        whole.stats.naccept > 2 * KEEP_GOING_EVERY,
        "{} steps",
        whole.stats.naccept
    );
    let asked = Arc::new(AtomicUsize::new(0));
    let count = Arc::clone(&asked);
    let asks_twice = SimulationOptions {
        interrupt: Some(Interrupt::new(move || {
            count.fetch_add(1, Ordering::Relaxed) >= 1
        })),
        ..options(60.0, 600)
    };
    let failed = cl.run((0.0, 60.0), &book_start(), &asks_twice).unwrap_err();
    let t = match failed.error {
        Error::Integration(IntegrationError::Interrupted { t }) => t,
        other => panic!("expected an interruption, got {other}"),
    };
    assert!(t > 0.0 && t < 60.0, "interrupted at {t}");
    assert!(failed.error.to_string().contains("interrupted at t = "));
    // Asked after step 1024 (no), after step 2048 (yes).
    assert_eq!(asked.load(Ordering::Relaxed), 2);
    assert_eq!(failed.partial.stats.naccept, 2 * KEEP_GOING_EVERY);
    let samples = &failed.partial.samples;
    assert!(!samples.is_empty() && samples.len() < whole.samples.len());
    assert!(samples.last().unwrap().t <= t);
    assert_eq!(samples[..], whole.samples[..samples.len()]);
    assert_eq!(failed.partial.status, Status::Failed);
    // One that never asks to stop changes nothing.
    let never = SimulationOptions {
        interrupt: Some(Interrupt::new(|| false)),
        ..options(60.0, 600)
    };
    assert_eq!(cl.run((0.0, 60.0), &book_start(), &never).unwrap(), whole);
}

#[test]
fn turning_through_ninety_degrees_ends_the_run_at_a_named_singularity() {
    // ẋ_d = 1 − t/5 while ẏ_d = 0.2: the reference heading turns to 90° at t = 5.
    let turn = FlatFn::new(|t: f64| {
        FlatOutputs::new(
            Vector4::new(t - t * t / 10.0, 0.2 * t, 1.0, 0.0),
            Vector4::new(1.0 - t / 5.0, 0.2, 0.0, 0.0),
            Vector4::new(-0.2, 0.0, 0.0, 0.0),
        )
    });
    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let cl = ClosedLoop::<_, 6, 0>::new(&ctrl, Some(&turn as &dyn FlatTrajectory)).unwrap();
    let q0 = turn.reference_point(0.0).unwrap().q;
    let failed = cl.run((0.0, 10.0), &q0, &options(10.0, 100)).unwrap_err();
    match &failed.error {
        Error::Singularity(e) => {
            assert!(
                matches!(
                    e.kind,
                    SingularityKind::StoppedReference | SingularityKind::CosPsiCosThetaZero
                ),
                "{e}"
            );
            assert!(e.t.unwrap() < 5.0 + 1e-3, "{e}");
        }
        other => panic!("expected a singularity, got {other}"),
    }
    assert!(
        failed
            .partial
            .samples
            .iter()
            .all(|s| s.q.iter().all(|c| c.is_finite()))
    );
    assert!(failed.partial.samples.len() >= 40);
}
