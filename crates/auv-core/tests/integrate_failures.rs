//! Failure paths of the Dormand–Prince integrator (a NaN or failing right-hand side, the step
//! limit, finite-time blow-up), each with its partial solution, and the validation of the
//! options.

mod common;

use auv_core::Error;
use auv_core::integrate::{IntegrationError, Rk45, SolveOptions, Status, solve_ivp};
use common::ode::{opts, oscillator};
use nalgebra::{Vector1, Vector2};
use proptest::prelude::*;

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
        (SolveOptions::default().rtol([1e-3, 0.0]), "rtol"),
        (SolveOptions::default().rtol(vec![1e-3; 3]), "rtol"),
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
    for span in [(f64::NAN, 1.0), (f64::INFINITY, 1.0), (0.0, f64::NAN)] {
        let f = solve_ivp(oscillator, span, y0, &SolveOptions::default(), &mut []).unwrap_err();
        assert!(matches!(
            f.error,
            Error::InvalidParameter { name: "t_span", .. }
        ));
    }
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
        let o = SolveOptions { rtol: rtol.into(), atol: atol.into(), max_step, first_step, t_eval: t_eval.map(Into::into), dense_output: true, max_steps };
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
}
