//! Unit tests of `solver.rs`.

use super::*;
use nalgebra::Vector1;

fn growth(_t: f64, y: &Vector1<f64>) -> Result<Vector1<f64>, Error> {
    Ok(*y)
}

#[test]
fn error_estimate_bounds_the_true_error() {
    // As scipy's test_rk.py::test_error_estimation: y' = y, one step of 0.2.
    let h = 0.2;
    let o = SolveOptions::default().first_step(h);
    let mut s = Rk45::new(growth, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
    s.step().unwrap();
    assert_eq!(s.t(), h);
    let mut est = 0.0;
    for (k, e) in s.k[s.accepted].iter().zip(Dp::E) {
        est += k[0] * e * h;
    }
    let error = s.y()[0] - h.exp();
    assert!(error.abs() < est.abs(), "{error:e} vs estimate {est:e}");
    assert!(est.abs() < 1e-4);
}

#[test]
fn fsal_stage_is_the_derivative_at_the_new_point() {
    let o = SolveOptions::default().rtol(1e-6).atol(1e-9);
    let mut s = Rk45::new(growth, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
    assert_eq!(s.stats().nfev, 2);
    s.step().unwrap();
    // f is the last stage and equals f(t, y) at the accepted point, bit for bit.
    assert_eq!(*s.f(), s.k[s.accepted][6]);
    assert_eq!(*s.f(), growth(s.t(), s.y()).unwrap());
    let st = s.stats();
    assert_eq!(st.nfev, 2 + 6 * (st.naccept + st.nreject));
    // The next step starts from it: its first stage is the stored f.
    let f = *s.f();
    s.step().unwrap();
    assert_eq!(s.k[s.accepted][0], f);
}

/// What the right-hand side returns after the poisoned call.
#[derive(Clone, Copy, Debug)]
enum After {
    /// NaN in, NaN out.
    Propagates,
    /// Finite whatever the state (a saturation, or a field that ignores the component).
    Masks,
    /// An error.
    Fails,
}

/// A stage that is not finite is reported at once: its time, its component, the
/// evaluations counted up to it, whatever the right-hand side would do with non-finite
/// states after it (it is not called again).
#[test]
fn a_stage_that_is_not_finite_is_reported_at_once() {
    use nalgebra::Vector3;
    let h = 0.1;
    let o = SolveOptions::default().first_step(h);
    // Evaluation 1 is f(t0, y0); the first step's stages k₁…k₆ are evaluations 2…7.
    for poisoned in 2..=7 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for after in [After::Propagates, After::Masks, After::Fails] {
                let mut calls = 0;
                let f = |_t: f64, y: &Vector3<f64>| {
                    calls += 1;
                    if calls == poisoned {
                        return Ok(Vector3::new(-y[0], bad, 1.0));
                    }
                    if calls > poisoned {
                        match after {
                            After::Propagates => {}
                            After::Masks => return Ok(Vector3::new(0.0, 0.0, 1.0)),
                            After::Fails => {
                                return Err(Error::InvalidParameter {
                                    name: "y",
                                    value: f64::NAN,
                                    reason: "not finite",
                                });
                            }
                        }
                    }
                    Ok(Vector3::new(-y[0], 0.5 * y[1], 1.0))
                };
                let mut s = Rk45::new(f, 0.0, Vector3::new(1.0, 1.0, 0.0), 1.0, &o).unwrap();
                let e = s.step().unwrap_err();
                let stage = poisoned - 1;
                let t = if stage < Dp::N_STAGES {
                    Dp::C[stage] * h
                } else {
                    h
                };
                let case = format!("stage {stage}, {bad}, {after:?}");
                match e {
                    IntegrationError::NonFinite {
                        t: te,
                        what,
                        component,
                    } => {
                        assert_eq!((te, what, component), (t, "derivative", 1), "{case}");
                    }
                    e => panic!("{case}: {e:?}"),
                }
                assert_eq!(s.stats().nfev, poisoned, "{case}");
                assert_eq!(s.stats().naccept, 0, "{case}");
                assert_eq!(s.t(), 0.0, "{case}");
            }
        }
    }
}

/// A new state that overflows while every stage is finite is reported as the state, after
/// the five evaluations that precede it (before `k₆`); an error of the right-hand side is
/// reported as such.
#[test]
fn an_overflowing_state_and_a_failing_stage() {
    let h = 0.5;
    let o = SolveOptions::default().first_step(h);
    let mut calls = 0;
    let f = |_t: f64, _y: &Vector1<f64>| {
        calls += 1;
        Ok(Vector1::new(if calls == 1 { 0.0 } else { f64::MAX }))
    };
    let mut s = Rk45::new(f, 0.0, Vector1::new(0.0), 1.0, &o).unwrap();
    let e = s.step().unwrap_err();
    assert!(
        matches!(e, IntegrationError::NonFinite { t, what: "state", component: 0 } if t == h),
        "{e:?}"
    );
    assert_eq!(s.stats().nfev, 6);

    let mut calls = 0;
    let f = |_t: f64, y: &Vector1<f64>| {
        calls += 1;
        if calls == 4 {
            Err(Error::InvalidParameter {
                name: "y",
                value: y[0],
                reason: "refused",
            })
        } else {
            Ok(-y)
        }
    };
    let mut s = Rk45::new(f, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
    let e = s.step().unwrap_err();
    assert!(
        matches!(e, IntegrationError::Rhs { t, .. } if t == Dp::C[3] * h),
        "{e:?}"
    );
    assert_eq!(s.stats().nfev, 4);
}

#[test]
fn a_failed_step_leaves_the_last_accepted_step_and_its_interpolant() {
    // The derivative turns NaN past t = 0.5: some trial stage of the step across it fails.
    let f = |t: f64, y: &Vector1<f64>| Ok(if t < 0.5 { -y } else { Vector1::new(f64::NAN) });
    let o = SolveOptions::default().rtol(1e-6).atol(1e-9);
    let mut s = Rk45::new(f, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
    let e = loop {
        if let Err(e) = s.step() {
            break e;
        }
    };
    assert!(
        matches!(
            e,
            IntegrationError::NonFinite {
                what: "derivative",
                ..
            }
        ),
        "{e:?}"
    );
    // The stages kept are those of the last accepted step: its interpolant runs from y_old
    // to y, and the FSAL stage is f there.
    let (t_old, t) = (s.t_old().unwrap(), s.t());
    assert!(t < 0.5 && t_old < t);
    let d = s.dense_output().unwrap();
    assert!((d.evaluate(t)[0] - s.y()[0]).abs() < 1e-15);
    assert!((d.evaluate(t_old)[0] - (-t_old).exp()).abs() < 1e-6);
    assert_eq!(s.k[s.accepted][6], *s.f());
    assert_eq!(*s.f(), -s.y());
}

#[test]
fn no_growth_right_after_a_rejection() {
    // A first step far too large is rejected; the accepted retry may not grow the step.
    let o = SolveOptions::default()
        .rtol(1e-10)
        .atol(1e-12)
        .first_step(0.9);
    let mut s = Rk45::new(growth, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
    s.step().unwrap();
    assert!(s.stats().nreject > 0);
    let taken = s.t();
    assert!(
        s.h_abs() <= taken * (1.0 + 1e-15),
        "{} vs {taken}",
        s.h_abs()
    );
}

#[test]
fn step_size_too_small_is_reported() {
    // A derivative jumping from 0 to 1e300 at t = 0.5, with a tolerance the controller cannot
    // meet across the jump.
    let f = |t: f64, _y: &Vector1<f64>| {
        Ok(Vector1::new(if t < 0.5 {
            0.0
        } else {
            1e300 * (t - 0.5).signum()
        }))
    };
    let o = SolveOptions::default().rtol(1e-12).atol(1e-300);
    let mut s = Rk45::new(f, 0.0, Vector1::new(0.0), 1.0, &o).unwrap();
    let r = loop {
        match s.step() {
            Ok(StepStatus::Running) => {}
            other => break other,
        }
    };
    match r {
        Err(IntegrationError::StepSizeTooSmall { t, h }) => {
            assert!((t - 0.5).abs() < 1e-10 && h > 0.0, "t = {t}, h = {h}");
        }
        other => panic!("unexpected {other:?}"),
    }
    // The stepper stays failed.
    assert!(s.step().is_err());
}
