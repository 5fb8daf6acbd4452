//! Accuracy of the Dormand–Prince integrator on problems with known solutions (decay, a stiffish
//! linear system, the oscillator both ways, the Arenstorf orbit, linear systems against the
//! matrix exponential), its work counters and step bound, and the same steps in a dynamic
//! dimension. (Parity with scipy's step sequence is in `integrate_scipy_parity.rs`.)

mod common;

use auv_core::Error;
use auv_core::integrate::{Direction, Event, SolveOptions, Status, infallible, solve_ivp};
use common::ode::{ARENSTORF_T, ARENSTORF_Y0, arenstorf, opts, oscillator};
use nalgebra::{SMatrix, SVector, Vector1, Vector2, Vector4};
use proptest::prelude::*;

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

proptest! {
    // No regression files: they would land outside this test's directory.
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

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

// One implementation serves `Const<N>` and `Dyn`.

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
