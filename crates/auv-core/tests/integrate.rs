//! Behaviour of the Dormand–Prince integrator: accuracy on problems with known solutions,
//! dense output, events, failure paths, options validation and the streaming driver.
//! (Parity with scipy's step sequence is in `integrate_scipy_parity.rs`.)

use std::f64::consts::PI;

use auv_core::Error;
use auv_core::integrate::{
    DenseSegment, Direction, Event, IntegrationError, Observer, Rk45, SolveOptions, Status,
    StepStatus, infallible, solve_ivp, solve_ivp_observe, solve_ivp_streaming,
};
use nalgebra::{SMatrix, SVector, Vector1, Vector2, Vector4};
use proptest::prelude::*;

type R<const N: usize> = Result<SVector<f64, N>, Error>;

fn opts(rtol: f64, atol: f64) -> SolveOptions {
    SolveOptions::default().rtol(rtol).atol(atol)
}

fn oscillator(_t: f64, y: &Vector2<f64>) -> R<2> {
    Ok(Vector2::new(y[1], -y[0]))
}

const MU: f64 = 0.012277471;
#[allow(clippy::excessive_precision)]
const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];
#[allow(clippy::excessive_precision)]
const ARENSTORF_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;

fn arenstorf(_t: f64, y: &Vector4<f64>) -> R<4> {
    let (x, yy, vx, vy) = (y[0], y[1], y[2], y[3]);
    let mu1 = 1.0 - MU;
    let d1 = ((x + MU).powi(2) + yy.powi(2)).powf(1.5);
    let d2 = ((x - mu1).powi(2) + yy.powi(2)).powf(1.5);
    let ax = x + 2.0 * vy - mu1 * (x + MU) / d1 - MU * (x - mu1) / d2;
    let ay = yy - 2.0 * vx - mu1 * yy / d1 - MU * yy / d2;
    Ok(Vector4::new(vx, vy, ax, ay))
}

/// Largest ratio |y − exact| / (atol + rtol |exact|) over the output points.
fn worst_ratio<const N: usize>(
    t: &[f64],
    y: &[SVector<f64, N>],
    exact: impl Fn(f64) -> SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut worst = 0.0_f64;
    for (ti, yi) in t.iter().zip(y) {
        let e = exact(*ti);
        for k in 0..N {
            worst = worst.max((yi[k] - e[k]).abs() / (atol + rtol * e[k].abs()));
        }
    }
    worst
}

// ---------------------------------------------------------------------------------------------
// Problems with exact solutions

#[test]
fn exponential_decay_within_tolerance() {
    for (rtol, atol) in [(1e-3, 1e-6), (1e-6, 1e-9), (1e-9, 1e-12), (1e-12, 1e-14)] {
        let sol = solve_ivp(
            |_t, y: &Vector1<f64>| Ok(-y),
            (0.0, 10.0),
            Vector1::new(1.0),
            &opts(rtol, atol),
            &mut [],
        )
        .unwrap();
        let w = worst_ratio(&sol.t, &sol.y, |t| Vector1::new((-t).exp()), rtol, atol);
        println!(
            "decay rtol {rtol:e}: worst {w:.3}, steps {}",
            sol.stats.naccept
        );
        assert!(w < 5.0, "rtol {rtol:e}: error/tolerance = {w}");
    }
}

#[test]
fn stiffish_linear_problem_within_tolerance() {
    // y' = λ (y − cos t) − sin t, y(0) = 2: y = cos t + e^{λ t}, with λ = −50.
    let lambda = -50.0;
    let f = move |t: f64, y: &Vector1<f64>| Ok(Vector1::new(lambda * (y[0] - t.cos()) - t.sin()));
    for (rtol, atol) in [(1e-4, 1e-7), (1e-7, 1e-10), (1e-10, 1e-12)] {
        let sol = solve_ivp(f, (0.0, 5.0), Vector1::new(2.0), &opts(rtol, atol), &mut []).unwrap();
        let w = worst_ratio(
            &sol.t,
            &sol.y,
            |t| Vector1::new(t.cos() + (lambda * t).exp()),
            rtol,
            atol,
        );
        println!(
            "stiffish rtol {rtol:e}: worst {w:.3}, steps {}",
            sol.stats.naccept
        );
        assert!(w < 5.0, "rtol {rtol:e}: error/tolerance = {w}");
    }
}

#[test]
fn harmonic_oscillator_long_span() {
    // Global error of a non-dissipative problem grows linearly with time: over 100 time
    // units (16 periods) it stays within a modest multiple of the tolerance.
    for (rtol, atol) in [(1e-6, 1e-9), (1e-9, 1e-12), (1e-12, 1e-14)] {
        let sol = solve_ivp(
            oscillator,
            (0.0, 100.0),
            Vector2::new(1.0, 0.0),
            &opts(rtol, atol),
            &mut [],
        )
        .unwrap();
        let w = worst_ratio(
            &sol.t,
            &sol.y,
            |t| Vector2::new(t.cos(), -t.sin()),
            0.0, // error relative to the amplitude 1
            rtol,
        );
        println!(
            "oscillator rtol {rtol:e}: worst {w:.3}, steps {}",
            sol.stats.naccept
        );
        assert!(w < 30.0, "rtol {rtol:e}: error/rtol = {w}");
    }
}

#[test]
fn harmonic_oscillator_backwards() {
    let (rtol, atol) = (1e-9, 1e-12);
    let sol = solve_ivp(
        oscillator,
        (0.0, -30.0),
        Vector2::new(1.0, 0.0),
        &opts(rtol, atol),
        &mut [],
    )
    .unwrap();
    assert_eq!(sol.status, Status::Finished);
    assert_eq!(*sol.t.last().unwrap(), -30.0);
    assert!(sol.t.windows(2).all(|w| w[1] < w[0]), "times decrease");
    let w = worst_ratio(
        &sol.t,
        &sol.y,
        |t| Vector2::new(t.cos(), -t.sin()),
        0.0, // error relative to the amplitude 1
        rtol,
    );
    assert!(w < 30.0, "error/rtol = {w}");
}

#[test]
fn arenstorf_orbit_is_periodic() {
    let y0 = Vector4::from(ARENSTORF_Y0);
    for (rtol, atol, bound) in [(1e-10, 1e-12, 1e-5), (1e-12, 1e-14, 1e-7)] {
        let sol = solve_ivp(
            arenstorf,
            (0.0, ARENSTORF_T),
            y0,
            &opts(rtol, atol),
            &mut [],
        )
        .unwrap();
        let err = (sol.y.last().unwrap() - y0).amax();
        println!(
            "arenstorf rtol {rtol:e}: return error {err:e}, steps {}",
            sol.stats.naccept
        );
        assert!(err < bound, "rtol {rtol:e}: |y(T) − y0| = {err:e}");
    }
    // And a loose tolerance does not return: the test can tell.
    let sol = solve_ivp(
        arenstorf,
        (0.0, ARENSTORF_T),
        y0,
        &opts(1e-4, 1e-7),
        &mut [],
    )
    .unwrap();
    assert!((sol.y.last().unwrap() - y0).amax() > 1e-5);
}

#[test]
fn nfev_relation_holds() {
    let sol = solve_ivp(
        arenstorf,
        (0.0, ARENSTORF_T),
        Vector4::from(ARENSTORF_Y0),
        &opts(1e-6, 1e-9),
        &mut [],
    )
    .unwrap();
    let s = sol.stats;
    assert!(s.nreject > 0);
    assert_eq!(s.nfev, 2 + 6 * (s.naccept + s.nreject));
    let sol = solve_ivp(
        arenstorf,
        (0.0, ARENSTORF_T),
        Vector4::from(ARENSTORF_Y0),
        &opts(1e-6, 1e-9).first_step(1e-3),
        &mut [],
    )
    .unwrap();
    let s = sol.stats;
    assert_eq!(s.nfev, 1 + 6 * (s.naccept + s.nreject));
}

#[test]
fn max_step_is_respected() {
    let sol = solve_ivp(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &opts(1e-3, 1e-6).max_step(0.1),
        &mut [],
    )
    .unwrap();
    assert!(sol.t.windows(2).all(|w| w[1] - w[0] <= 0.1 + 1e-15));
    assert!(sol.stats.naccept >= 100);
}

#[test]
fn empty_span() {
    let sol = solve_ivp(
        oscillator,
        (1.0, 1.0),
        Vector2::new(1.0, 0.0),
        &SolveOptions::default(),
        &mut [],
    )
    .unwrap();
    assert_eq!(sol.status, Status::Finished);
    assert_eq!(sol.t, vec![1.0, 1.0]); // as scipy
    assert_eq!(sol.stats.nfev, 1);
    assert_eq!(sol.stats.naccept, 0);
}

#[test]
fn infallible_wrapper() {
    let sol = solve_ivp(
        infallible(|_t, y: &Vector1<f64>| -y),
        (0.0, 1.0),
        Vector1::new(1.0),
        &opts(1e-8, 1e-10),
        &mut [],
    )
    .unwrap();
    assert!((sol.y.last().unwrap()[0] - (-1.0f64).exp()).abs() < 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Dense output

#[test]
fn dense_output_matches_step_endpoints() {
    let o = opts(1e-6, 1e-9).dense_output(true);
    let sol = solve_ivp(
        arenstorf,
        (0.0, ARENSTORF_T),
        Vector4::from(ARENSTORF_Y0),
        &o,
        &mut [],
    )
    .unwrap();
    let dense = sol.sol.as_ref().unwrap();
    assert_eq!(dense.segments().len(), sol.t.len() - 1);
    assert_eq!(dense.ts(), &sol.t[..]);
    for (i, (t, y)) in sol.t.iter().zip(&sol.y).enumerate() {
        let d = (dense.evaluate(*t).unwrap() - y).amax();
        assert!(d <= 1e-14 * (1.0 + y.amax()), "point {i}: {d:e}");
        // Both adjacent interpolants agree at the breakpoint.
        if i > 0 {
            let d = (dense.segments()[i - 1].evaluate(*t) - y).amax();
            assert!(
                d <= 1e-14 * (1.0 + y.amax()),
                "end of segment {}: {d:e}",
                i - 1
            );
        }
    }
    assert!(dense.evaluate(ARENSTORF_T + 1.0).is_err());
    assert!(dense.evaluate(-1e-9).is_err());
}

#[test]
fn dense_output_is_fourth_order() {
    // One step of size h from the exact value of y' = y cos t; the interpolant's error at the
    // middle of the step is O(h⁵): halving h divides it by ~32.
    let f = |t: f64, y: &Vector1<f64>| Ok(Vector1::new(y[0] * t.cos()));
    let exact = |t: f64| (t.sin()).exp();
    let mut errs = Vec::new();
    for h in [0.4, 0.2, 0.1, 0.05] {
        let o = SolveOptions::default()
            .rtol(1.0)
            .atol(1.0)
            .first_step(h)
            .max_step(h);
        let mut s = Rk45::new(f, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
        assert_eq!(s.step().unwrap(), StepStatus::Running);
        assert_eq!(s.t(), h);
        let seg = s.dense_output().unwrap();
        let e = (seg.evaluate(0.5 * h)[0] - exact(0.5 * h)).abs();
        errs.push(e);
    }
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        println!("dense midpoint errors {w:?}: ratio {ratio:.2}");
        assert!((20.0..50.0).contains(&ratio), "ratio {ratio}");
    }
}

#[test]
fn dense_output_converges_between_steps() {
    // Global accuracy of the continuous solution at points between the steps.
    for (rtol, atol) in [(1e-6, 1e-9), (1e-10, 1e-12)] {
        let o = opts(rtol, atol).dense_output(true);
        let sol = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut []).unwrap();
        let dense = sol.sol.unwrap();
        let mut worst = 0.0_f64;
        for i in 0..=1000 {
            let t = 10.0 * f64::from(i) / 1000.0;
            let y = dense.evaluate(t).unwrap();
            worst = worst.max((y[0] - t.cos()).abs().max((y[1] + t.sin()).abs()));
        }
        println!("dense oscillator rtol {rtol:e}: worst {worst:e}");
        assert!(worst < 50.0 * rtol, "rtol {rtol:e}: {worst:e}");
    }
}

#[test]
fn dense_output_backwards_and_with_t_eval() {
    let t_eval: Vec<f64> = (0..=20).map(|i| -f64::from(i) * 0.25).collect();
    let o = opts(1e-9, 1e-12).dense_output(true).t_eval(t_eval.clone());
    let sol = solve_ivp(oscillator, (0.0, -5.0), Vector2::new(1.0, 0.0), &o, &mut []).unwrap();
    assert_eq!(sol.t, t_eval);
    let dense = sol.sol.unwrap();
    assert_eq!((dense.t_min(), dense.t_max()), (-5.0, 0.0));
    for (t, y) in sol.t.iter().zip(&sol.y) {
        assert!((dense.evaluate(*t).unwrap() - y).amax() < 1e-14);
        assert!((y[0] - t.cos()).abs() < 1e-8);
    }
}

// ---------------------------------------------------------------------------------------------
// Events

#[test]
fn falling_ball_hits_the_ground() {
    let g = 9.81;
    let h0 = 10.0;
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0])
        .terminal()
        .direction(Direction::Decreasing)];
    let rhs = move |_t: f64, y: &Vector2<f64>| Ok(Vector2::new(y[1], -g));
    let sol = solve_ivp(
        rhs,
        (0.0, 10.0),
        Vector2::new(h0, 0.0),
        &SolveOptions::default(),
        &mut ev,
    )
    .unwrap();
    let t_hit = (2.0 * h0 / g).sqrt();
    assert_eq!(sol.status, Status::TerminalEvent);
    assert_eq!(sol.message, "A termination event occurred.");
    assert_eq!(sol.t_events[0].len(), 1);
    assert!(
        (sol.t_events[0][0] - t_hit).abs() < 1e-12,
        "{}",
        sol.t_events[0][0] - t_hit
    );
    assert_eq!(*sol.t.last().unwrap(), sol.t_events[0][0]);
    let y_end = sol.y.last().unwrap();
    assert_eq!(*y_end, sol.y_events[0][0]);
    assert!(y_end[0].abs() < 1e-12);
    assert!((y_end[1] + g * t_hit).abs() < 1e-10);
}

#[test]
fn oscillator_zero_crossings_and_directions() {
    let o = opts(1e-12, 1e-14);
    let mut ev = [
        Event::new(|_t, y: &Vector2<f64>| y[0]),
        Event::new(|_t, y: &Vector2<f64>| y[0]).direction(Direction::Increasing),
        Event::new(|_t, y: &Vector2<f64>| y[0]).direction(Direction::Decreasing),
    ];
    let sol = solve_ivp(oscillator, (0.0, 20.0), Vector2::new(1.0, 0.0), &o, &mut ev).unwrap();
    assert_eq!(sol.status, Status::Finished);
    // cos t = 0 at π/2 + kπ; decreasing at π/2 + 2kπ, increasing at 3π/2 + 2kπ.
    let all: Vec<f64> = (0..6).map(|k| PI / 2.0 + f64::from(k) * PI).collect();
    assert_eq!(sol.t_events[0].len(), all.len());
    for (t, e) in sol.t_events[0].iter().zip(&all) {
        assert!((t - e).abs() < 1e-10, "{t} vs {e}");
    }
    let up: Vec<f64> = all.iter().copied().skip(1).step_by(2).collect();
    let down: Vec<f64> = all.iter().copied().step_by(2).collect();
    assert_eq!(sol.t_events[1].len(), up.len());
    assert_eq!(sol.t_events[2].len(), down.len());
    for (t, e) in sol.t_events[1]
        .iter()
        .zip(&up)
        .chain(sol.t_events[2].iter().zip(&down))
    {
        assert!((t - e).abs() < 1e-10, "{t} vs {e}");
    }
    for (t, y) in sol.t_events[0].iter().zip(&sol.y_events[0]) {
        assert!(y[0].abs() < 1e-10 && (y[1] + t.sin()).abs() < 1e-10);
    }
}

#[test]
fn terminal_event_backwards_with_count() {
    let o = opts(1e-10, 1e-12);
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal_after(3)];
    let sol = solve_ivp(
        oscillator,
        (0.0, -20.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut ev,
    )
    .unwrap();
    assert_eq!(sol.status, Status::TerminalEvent);
    let expect = [-PI / 2.0, -1.5 * PI, -2.5 * PI];
    assert_eq!(sol.t_events[0].len(), 3);
    for (t, e) in sol.t_events[0].iter().zip(expect) {
        assert!((t - e).abs() < 1e-10, "{t} vs {e}");
    }
    assert_eq!(*sol.t.last().unwrap(), sol.t_events[0][2]);
}

#[test]
fn terminal_event_with_t_eval_stops_output() {
    let t_eval: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
    let o = opts(1e-8, 1e-10).t_eval(t_eval);
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal()];
    let sol = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut ev).unwrap();
    assert_eq!(sol.status, Status::TerminalEvent);
    // The output stops at the last t_eval point before π/2 (as scipy).
    assert_eq!(sol.t.len(), 16);
    assert!((sol.t[15] - 1.5).abs() < 1e-15);
}

#[test]
fn nan_event_function_is_an_error() {
    let mut ev = [Event::new(
        |t, _y: &Vector2<f64>| if t > 1.0 { f64::NAN } else { 1.0 },
    )];
    let err = solve_ivp(
        oscillator,
        (0.0, 5.0),
        Vector2::new(1.0, 0.0),
        &SolveOptions::default(),
        &mut ev,
    )
    .unwrap_err();
    assert!(matches!(
        err.error,
        Error::Integration(IntegrationError::NonFinite {
            what: "event function",
            component: 0,
            ..
        })
    ));
}

// ---------------------------------------------------------------------------------------------
// Failure paths

#[test]
fn nan_rhs_gives_non_finite_with_partial() {
    let rhs = |t: f64, y: &Vector1<f64>| Ok(Vector1::new(if t > 2.0 { f64::NAN } else { -y[0] }));
    let f = solve_ivp(
        rhs,
        (0.0, 5.0),
        Vector1::new(1.0),
        &opts(1e-6, 1e-9),
        &mut [],
    )
    .unwrap_err();
    match f.error {
        Error::Integration(IntegrationError::NonFinite { t, what, component }) => {
            assert!(t > 2.0);
            assert_eq!((what, component), ("derivative", 0));
        }
        e => panic!("unexpected {e:?}"),
    }
    let p = &f.partial;
    assert_eq!(p.status, Status::Failed);
    assert!(p.t.len() > 3);
    assert!(*p.t.last().unwrap() <= 2.0);
    assert!(p.y.iter().all(|y| y[0].is_finite()));
    assert_eq!(p.t.len(), p.stats.naccept + 1);
    assert_eq!(p.message, f.error.to_string());
    // Failed is an std error that displays as its cause.
    let as_dyn: &dyn std::error::Error = &f;
    assert_eq!(as_dyn.to_string(), f.error.to_string());
}

#[test]
fn rhs_error_gives_rhs_failure_with_partial() {
    let rhs = |t: f64, y: &Vector1<f64>| {
        if t > 1.0 {
            Err(Error::InvalidParameter {
                name: "test",
                value: t,
                reason: "refused",
            })
        } else {
            Ok(-y)
        }
    };
    let f = solve_ivp(
        rhs,
        (0.0, 5.0),
        Vector1::new(1.0),
        &opts(1e-6, 1e-9),
        &mut [],
    )
    .unwrap_err();
    match &f.error {
        Error::Integration(IntegrationError::Rhs { t, source }) => {
            assert!(*t > 1.0);
            assert!(matches!(
                **source,
                Error::InvalidParameter { name: "test", .. }
            ));
        }
        e => panic!("unexpected {e:?}"),
    }
    assert!(*f.partial.t.last().unwrap() <= 1.0 && f.partial.t.len() > 2);

    // An error at the very first evaluation still returns the initial point.
    let bad = |_t: f64, _y: &Vector1<f64>| {
        Err(Error::InvalidParameter {
            name: "x",
            value: 0.0,
            reason: "r",
        })
    };
    let f = solve_ivp(
        bad,
        (0.0, 5.0),
        Vector1::new(1.0),
        &SolveOptions::default(),
        &mut [],
    )
    .unwrap_err();
    assert!(matches!(
        f.error,
        Error::Integration(IntegrationError::Rhs { t: 0.0, .. })
    ));
    assert_eq!(f.partial.t, vec![0.0]);
    assert_eq!(f.partial.stats.nfev, 1);
}

#[test]
fn max_steps_gives_partial() {
    let o = opts(1e-8, 1e-10).max_steps(3);
    let f = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut []).unwrap_err();
    assert!(matches!(
        f.error,
        Error::Integration(IntegrationError::MaxSteps { steps: 3, .. })
    ));
    assert_eq!(f.partial.t.len(), 4);
    assert_eq!(f.partial.stats.naccept, 3);
    // Enough steps: no error.
    let n = solve_ivp(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &opts(1e-8, 1e-10),
        &mut [],
    )
    .unwrap()
    .stats
    .naccept;
    assert!(
        solve_ivp(
            oscillator,
            (0.0, 10.0),
            Vector2::new(1.0, 0.0),
            &opts(1e-8, 1e-10).max_steps(n),
            &mut []
        )
        .is_ok()
    );
}

#[test]
fn invalid_options_are_named() {
    let y0 = Vector2::new(1.0, 0.0);
    let cases: Vec<(SolveOptions, &str)> = vec![
        (SolveOptions::default().rtol(-1.0), "rtol"),
        (SolveOptions::default().atol(-1e-6), "atol"),
        (SolveOptions::default().atol(vec![1e-6; 3]), "atol"),
        (SolveOptions::default().max_step(-1.0), "max_step"),
        (SolveOptions::default().first_step(100.0), "first_step"),
        (
            SolveOptions::default().t_eval(vec![0.0, 2.0, 1.0]),
            "t_eval",
        ),
        (SolveOptions::default().t_eval(vec![-1.0]), "t_eval"),
    ];
    for (o, name) in cases {
        let f = solve_ivp(oscillator, (0.0, 10.0), y0, &o, &mut []).unwrap_err();
        match f.error {
            Error::InvalidParameter { name: n, .. } => assert_eq!(n, name),
            e => panic!("{name}: unexpected {e:?}"),
        }
        assert!(f.partial.t.is_empty());
        assert_eq!(f.partial.stats.nfev, 0);
    }
    let f = solve_ivp(
        oscillator,
        (0.0, 10.0),
        Vector2::new(f64::NAN, 0.0),
        &SolveOptions::default(),
        &mut [],
    )
    .unwrap_err();
    assert!(matches!(
        f.error,
        Error::InvalidParameter { name: "y0", .. }
    ));
    assert!(Rk45::new(oscillator, 0.0, y0, 1.0, &SolveOptions::default().rtol(0.0)).is_err());
}

#[test]
fn finite_time_blow_up_is_a_typed_failure() {
    // y' = y², y(0) = 1: y = 1/(1 − t) blows up at t = 1.
    for (rtol, atol) in [(1e-3, 1e-6), (1e-8, 1e-10)] {
        let rhs = |_t: f64, y: &Vector1<f64>| Ok(Vector1::new(y[0] * y[0]));
        let f = solve_ivp(
            rhs,
            (0.0, 2.0),
            Vector1::new(1.0),
            &opts(rtol, atol),
            &mut [],
        )
        .unwrap_err();
        match f.error {
            Error::Integration(
                IntegrationError::StepSizeTooSmall { t, .. }
                | IntegrationError::NonFinite { t, .. },
            ) => {
                // The numerical blow-up time is that of the numerical solution: near 1.
                assert!((t - 1.0).abs() < 1e-2, "t = {t}");
            }
            e => panic!("unexpected {e:?}"),
        }
        let t_last = *f.partial.t.last().unwrap();
        assert!((t_last - 1.0).abs() < 1e-2, "{t_last}");
        assert!(f.partial.y.iter().all(|y| y[0].is_finite()));
    }
}

// ---------------------------------------------------------------------------------------------
// Streaming and the stepper

#[test]
fn streaming_matches_collecting() {
    let o = opts(1e-8, 1e-10);
    let mut events = [Event::new(|_t, y: &Vector2<f64>| y[1])];
    let sol = solve_ivp(
        oscillator,
        (0.0, 30.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut events,
    )
    .unwrap();
    let mut points = Vec::new();
    let mut events = [Event::new(|_t, y: &Vector2<f64>| y[1])];
    let summary = solve_ivp_streaming(
        oscillator,
        (0.0, 30.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut events,
        |t, y| {
            points.push((t, *y));
        },
    )
    .unwrap();
    assert_eq!(points.len(), sol.t.len());
    for ((t, y), (ts, ys)) in points.iter().zip(sol.t.iter().zip(&sol.y)) {
        assert_eq!((t, y), (ts, ys));
    }
    assert_eq!(summary.stats, sol.stats);
    assert_eq!(summary.t_events, sol.t_events);
    assert_eq!(summary.t, 30.0);
    assert_eq!(summary.y, *sol.y.last().unwrap());
    assert_eq!(summary.status, Status::Finished);
}

#[test]
fn streaming_long_run_keeps_only_a_counter() {
    let mut n = 0_usize;
    let mut last = 0.0;
    let o = opts(1e-6, 1e-9);
    let s = solve_ivp_streaming(
        oscillator,
        (0.0, 2.0e4),
        Vector2::new(1.0, 0.0),
        &o,
        &mut [],
        |t, _y| {
            n += 1;
            last = t;
        },
    )
    .unwrap();
    assert_eq!(n, s.stats.naccept + 1);
    assert_eq!(last, 2.0e4);
    assert!(n > 10_000);
}

#[test]
fn observer_receives_segments_with_dense_output() {
    struct Probe {
        points: usize,
        segments: usize,
        max_gap: f64,
        last_end: f64,
    }
    impl Observer<nalgebra::U2> for Probe {
        fn point(&mut self, _t: f64, _y: &Vector2<f64>) {
            self.points += 1;
        }
        fn segment(&mut self, s: &DenseSegment<nalgebra::U2>, t_end: f64) {
            self.segments += 1;
            // Segments are contiguous.
            self.max_gap = self.max_gap.max((s.t_old() - self.last_end).abs());
            self.last_end = t_end;
        }
    }
    let mut p = Probe {
        points: 0,
        segments: 0,
        max_gap: 0.0,
        last_end: 0.0,
    };
    let o = opts(1e-6, 1e-9).dense_output(true);
    let s = solve_ivp_observe(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut [],
        &mut p,
    )
    .unwrap();
    assert_eq!(p.segments, s.stats.naccept);
    assert_eq!(p.points, s.stats.naccept + 1);
    assert_eq!(p.max_gap, 0.0);
    assert_eq!(p.last_end, 10.0);
    // Without dense_output no segment is handed out.
    let mut q = Probe {
        points: 0,
        segments: 0,
        max_gap: 0.0,
        last_end: 0.0,
    };
    solve_ivp_observe(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &opts(1e-6, 1e-9),
        &mut [],
        &mut q,
    )
    .unwrap();
    assert_eq!(q.segments, 0);
}

#[test]
fn dense_output_ends_at_a_terminal_event() {
    let o = opts(1e-9, 1e-12).dense_output(true);
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal()];
    let sol = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut ev).unwrap();
    let t_event = sol.t_events[0][0];
    let dense = sol.sol.as_ref().unwrap();
    assert_eq!(dense.t_max(), t_event);
    assert_eq!(*sol.t.last().unwrap(), t_event);
    assert!((dense.evaluate(t_event).unwrap() - sol.y_events[0][0]).amax() < 1e-15);
    assert!(dense.evaluate(t_event + 1e-3).is_err());
}

#[test]
fn stepper_by_hand() {
    let mut s = Rk45::new(
        oscillator,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &opts(1e-6, 1e-9),
    )
    .unwrap();
    assert!(s.dense_output().is_none());
    let mut n = 0;
    loop {
        let st = s.step().unwrap();
        n += 1;
        let seg = s.dense_output().unwrap();
        assert!((seg.evaluate(s.t()) - s.y()).amax() < 1e-15);
        assert_eq!(seg.t(), s.t());
        if st == StepStatus::Finished {
            break;
        }
    }
    assert_eq!(s.t(), 1.0);
    assert_eq!(s.stats().naccept, n);
    assert_eq!(s.step().unwrap(), StepStatus::Finished); // idempotent
    assert_eq!(s.stats().naccept, n);
}

// ---------------------------------------------------------------------------------------------
// Properties

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        -1e3..1e3_f64,
        -1.0..1.0_f64,
    ]
}

proptest! {
    // No regression files: they would land outside this test's directory.
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn validation_never_panics(
        rtol in any_f64(), atol in any_f64(), max_step in any_f64(),
        first_step in proptest::option::of(any_f64()),
        t_eval in proptest::option::of(proptest::collection::vec(any_f64(), 0..5)),
        t0 in any_f64(), tf in any_f64(), y in any_f64(), max_steps in 0usize..5,
    ) {
        let o = SolveOptions { rtol, atol: atol.into(), max_step, first_step, t_eval: t_eval.map(Into::into), dense_output: true, max_steps };
        let r = o.validate((t0, tf), &Vector1::new(y));
        if let Err(e) = &r {
            let typed = matches!(e, Error::InvalidParameter { .. });
            prop_assert!(typed);
        }
        // Integrating a trivial problem with these options never panics either, and succeeds
        // or fails with a typed error.
        let out = solve_ivp(|_t, y: &Vector1<f64>| Ok(-y), (t0, tf), Vector1::new(y), &o, &mut []);
        if r.is_err() {
            prop_assert!(out.is_err());
        }
    }

    #[test]
    fn linear_systems_match_the_matrix_exponential(
        m in proptest::array::uniform9(-1.0..1.0_f64),
        s in proptest::array::uniform3(-2.0..2.0_f64),
        y0 in proptest::array::uniform3(-1.0..1.0_f64),
    ) {
        // A = S − M Mᵀ − 0.1 I with S skew: every eigenvalue has real part ≤ −0.1.
        let mm = SMatrix::<f64, 3, 3>::from_row_slice(&m);
        let skew = SMatrix::<f64, 3, 3>::new(0.0, s[0], s[1], -s[0], 0.0, s[2], -s[1], -s[2], 0.0);
        let a = skew - mm * mm.transpose() - SMatrix::<f64, 3, 3>::identity() * 0.1;
        let y0 = SVector::<f64, 3>::from(y0);
        let (rtol, atol) = (1e-9, 1e-12);
        let sol = solve_ivp(move |_t, y: &SVector<f64, 3>| Ok(a * y), (0.0, 3.0), y0, &opts(rtol, atol), &mut []).unwrap();
        let exact = (a * 3.0).exp() * y0;
        let err = (sol.y.last().unwrap() - exact).amax();
        prop_assert!(err < 1e-7, "error {:e}", err);
    }
}

// ---------------------------------------------------------------------------------------------
// dynamic dimension: one implementation serves `Const<N>` and `Dyn`

#[test]
fn dynamic_dimension_takes_the_same_steps_bit_for_bit() {
    use nalgebra::DVector;
    let o = opts(1e-6, 1e-9).dense_output(true);
    let fixed = solve_ivp(
        arenstorf,
        (0.0, ARENSTORF_T),
        Vector4::from(ARENSTORF_Y0),
        &o,
        &mut [],
    )
    .unwrap();
    let dynamic_rhs = |t: f64, y: &DVector<f64>| -> Result<DVector<f64>, Error> {
        let y4 = Vector4::from_column_slice(y.as_slice());
        Ok(DVector::from_column_slice(arenstorf(t, &y4)?.as_slice()))
    };
    let mut events = [Event::new(|_t, y: &DVector<f64>| y[1]).direction(Direction::Increasing)];
    let dynamic = solve_ivp(
        dynamic_rhs,
        (0.0, ARENSTORF_T),
        DVector::from_column_slice(&ARENSTORF_Y0),
        &o,
        &mut events,
    )
    .unwrap();
    assert_eq!(dynamic.stats, fixed.stats);
    assert_eq!(dynamic.t, fixed.t);
    for (a, b) in dynamic.y.iter().zip(&fixed.y) {
        assert_eq!(a.as_slice(), b.as_slice());
    }
    assert!(!dynamic.t_events[0].is_empty());
    let (sd, sf) = (dynamic.sol.unwrap(), fixed.sol.unwrap());
    let t = 0.37 * ARENSTORF_T;
    assert_eq!(
        sd.evaluate(t).unwrap().as_slice(),
        sf.evaluate(t).unwrap().as_slice()
    );
}

#[test]
fn dynamic_dimension_checks_atol_length_and_handles_empty_state() {
    use nalgebra::DVector;
    let rhs = |_t: f64, y: &DVector<f64>| -> Result<DVector<f64>, Error> { Ok(-y) };
    let o = SolveOptions::default().atol(vec![1e-6, 1e-6]);
    let err = solve_ivp(rhs, (0.0, 1.0), DVector::from_element(3, 1.0), &o, &mut []).unwrap_err();
    assert!(matches!(
        err.error,
        Error::InvalidParameter { name: "atol", .. }
    ));
    let empty = solve_ivp(
        rhs,
        (0.0, 1.0),
        DVector::zeros(0),
        &SolveOptions::default(),
        &mut [],
    )
    .unwrap();
    assert_eq!(empty.status, Status::Finished);
    assert_eq!(*empty.t.last().unwrap(), 1.0);
}
