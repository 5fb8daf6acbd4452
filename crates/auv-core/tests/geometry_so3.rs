//! Tests of `auv_core::geometry::so3`: the hat map S(ω), exp and log (at and near π), the left
//! Jacobian, validation, and typed errors for huge inputs.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use auv_core::Error;
use auv_core::geometry::{MANIFOLD_TOLERANCE, Se3, lie_group, se2, se3, so3};
use common::geometry::{
    is_domain, is_invalid_parameter, orthonormality_defect, rot3_of, rotvec_below, unit_quaternion,
    vec3,
};
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;

#[test]
fn so3_hat_is_books_s_omega() {
    // eq. (3.4) and §1.3.2.4, entry by entry
    let (wx, wy, wz) = (0.3, -1.7, 2.2);
    let s = so3::skew(&Vector3::new(wx, wy, wz));
    let book = Matrix3::new(0.0, -wz, wy, wz, 0.0, -wx, -wy, wx, 0.0);
    assert_eq!(s, book);
    assert_eq!(s.transpose(), -s);
}

#[test]
fn so3_exp_special_values() {
    assert_eq!(
        so3::exp(&Vector3::zeros()).unwrap().into_inner(),
        Matrix3::identity()
    );
    // rotation by π/2 about z maps x to y
    let r = so3::exp(&Vector3::new(0.0, 0.0, FRAC_PI_2)).unwrap();
    assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
    assert!(is_invalid_parameter(
        &so3::exp(&Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err()
    ));
    assert!(is_invalid_parameter(
        &so3::exp_quaternion(&Vector3::new(0.0, f64::INFINITY, 0.0)).unwrap_err()
    ));
    let bad = Rotation3::from_matrix_unchecked(Matrix3::from_element(f64::NAN));
    assert!(is_invalid_parameter(&so3::log(&bad).unwrap_err()));
}

#[test]
fn so3_exp_small_angles_match_series_to_rounding() {
    // for tiny θ, exp(ω) = I + S + S²/2 + S³/6 to far below rounding; check around the
    // series threshold 1e-4 and far below it
    for &t in &[1e-12, 1e-8, 9.9e-5, 1e-4, 1.01e-4, 1e-3] {
        let w = Vector3::new(1.0, -2.0, 0.5).normalize() * t;
        let s = so3::hat(&w);
        let series = Matrix3::identity() + s + s * s / 2.0 + s * s * s / 6.0 + s * s * s * s / 24.0;
        let r = so3::exp(&w).unwrap();
        assert!((r.matrix() - series).amax() < 2e-16, "t = {t}");
        assert!(
            (so3::log(&r).unwrap() - w).norm() < 1e-16 * (1.0 + t * 1e4),
            "t = {t}"
        );
    }
}

#[test]
fn so3_log_at_and_near_pi() {
    // exactly π about each axis: diag entries ±1
    for axis in [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, 1.0, 1.0).normalize(),
    ] {
        let w = axis * PI;
        let r = so3::exp(&w).unwrap();
        let l = so3::log(&r).unwrap();
        assert!((l.norm() - PI).abs() < 1e-14);
        assert!(
            (l - w).norm() < 1e-14 || (l + w).norm() < 1e-14,
            "{l:?} vs {w:?}"
        );
        assert!((so3::exp(&l).unwrap().matrix() - r.matrix()).amax() < 1e-15);
    }
    let r = Rotation3::from_matrix_unchecked(Matrix3::new(
        1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0,
    ));
    let l = so3::log(&r).unwrap();
    assert!((l.abs() - Vector3::new(PI, 0.0, 0.0)).norm() < 1e-15);
}

#[test]
fn huge_finite_inputs_are_typed_errors_not_nan() {
    use auv_core::geometry::OVERFLOW;
    let overflow =
        |e: &Error| matches!(e, Error::InvalidParameter { reason, .. } if *reason == OVERFLOW);
    let w = Vector3::repeat(1e200);
    assert!(overflow(&so3::exp(&w).unwrap_err()));
    assert!(overflow(&so3::exp_quaternion(&w).unwrap_err()));
    assert!(overflow(&so3::left_jacobian(&w).unwrap_err()));
    assert!(overflow(
        &se3::exp(&se3::twist(
            &Vector3::repeat(1.7e308),
            &Vector3::new(0.0, 0.0, 1.0)
        ))
        .unwrap_err()
    ));
    assert!(overflow(
        &se2::exp(&Vector3::new(1.7e308, 1.7e308, 1.0)).unwrap_err()
    ));
    let e = lie_group::integrate(
        &Se3::identity(),
        |_| se3::twist(&Vector3::zeros(), &w),
        0.0,
        1.0,
        2,
    )
    .unwrap_err();
    assert!(overflow(&e), "{e:?}");
    // large but representable rotation vectors are fine
    let r = so3::exp(&Vector3::repeat(1e10)).unwrap();
    assert!(orthonormality_defect(r.matrix()) < 1e-14);
}

#[test]
fn so3_left_jacobian_inverse_domain() {
    assert!(is_domain(
        &so3::left_jacobian_inverse(&Vector3::new(0.0, 0.0, 2.0 * PI)).unwrap_err()
    ));
    assert!(so3::left_jacobian_inverse(&Vector3::new(0.0, 0.0, PI)).is_ok());
    assert!(is_invalid_parameter(
        &so3::left_jacobian(&Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err()
    ));
}

#[test]
fn so3_from_matrix_validation() {
    let m = Matrix3::identity();
    assert!(so3::from_matrix(&m, MANIFOLD_TOLERANCE).is_ok());
    assert!(is_domain(
        &so3::from_matrix(&-m, MANIFOLD_TOLERANCE).unwrap_err()
    )); // det −1
    let refl = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
    assert!(is_domain(
        &so3::from_matrix(&refl, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(is_domain(
        &so3::from_matrix(&(m * 1.0001), MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let mut sheared = m;
    sheared[(0, 1)] = 1e-6;
    assert!(is_domain(
        &so3::from_matrix(&sheared, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(so3::from_matrix(&sheared, 1e-5).is_ok());
    let mut nan = m;
    nan[(2, 2)] = f64::NAN;
    assert!(is_invalid_parameter(
        &so3::from_matrix(&nan, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(is_invalid_parameter(&so3::try_vee(&nan, 1e-9).unwrap_err()));
    assert!(is_domain(&so3::try_vee(&m, 1e-9).unwrap_err()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn so3_hat_is_cross_product(a in vec3(10.0), b in vec3(10.0)) {
        prop_assert!((so3::hat(&a) * b - a.cross(&b)).norm() <= 1e-13);
        prop_assert_eq!(so3::vee(&so3::hat(&a)), a);
        prop_assert_eq!(so3::try_vee(&so3::hat(&a), 0.0).unwrap(), a);
        prop_assert_eq!(so3::hat(&a).transpose(), -so3::hat(&a));
    }

    #[test]
    fn so3_exp_is_orthonormal_and_matches_nalgebra(w in vec3(20.0), scale in -12.0..1.0f64) {
        let w = w * 10f64.powf(scale);
        let r = so3::exp(&w).unwrap();
        prop_assert!(orthonormality_defect(r.matrix()) < 1e-14);
        prop_assert!((r.matrix().determinant() - 1.0).abs() < 1e-14);
        let na = Rotation3::new(w);
        prop_assert!((r.matrix() - na.matrix()).amax() < 1e-14);
        let q = so3::exp_quaternion(&w).unwrap();
        prop_assert!((rot3_of(&q) - r.matrix()).amax() < 1e-14);
        // generic matrix exponential of the generator
        prop_assert!((so3::hat(&w).exp() - r.matrix()).amax() < 1e-12 * (1.0 + w.norm()));
    }

    #[test]
    fn so3_log_exp_identity(w in rotvec_below(PI - 1e-9)) {
        let l = so3::log(&so3::exp(&w).unwrap()).unwrap();
        // uniform accuracy up to π: near π the axis comes from the symmetric part
        prop_assert!((l - w).norm() < 1e-13, "{:?} vs {:?}", l, w);
    }

    #[test]
    fn so3_log_exp_near_pi(axis in vec3(1.0), delta in 1e-9..1e-3f64) {
        prop_assume!(axis.norm() > 1e-2);
        let w = axis.normalize() * (PI - delta);
        let l = so3::log(&so3::exp(&w).unwrap()).unwrap();
        prop_assert!((l - w).norm() < 1e-13, "{:?} vs {:?}", l, w);
    }

    #[test]
    fn so3_exp_log_identity(q in unit_quaternion()) {
        let r = q.to_rotation_matrix();
        let l = so3::log(&r).unwrap();
        prop_assert!(l.norm() <= PI + 1e-15);
        prop_assert!((so3::exp(&l).unwrap().matrix() - r.matrix()).amax() < 1e-14);
        let back = so3::from_matrix(r.matrix(), MANIFOLD_TOLERANCE).unwrap();
        prop_assert_eq!(back, r);
    }

    #[test]
    fn so3_left_jacobian(w in rotvec_below(3.0), d in vec3(1.0), scale in -8.0..0.0f64) {
        let w = w * 10f64.powf(scale);
        let j = so3::left_jacobian(&w).unwrap();
        let ji = so3::left_jacobian_inverse(&w).unwrap();
        prop_assert!((j * ji - Matrix3::identity()).amax() < 1e-13);
        // d/dε exp(ω + εδ)·exp(ω)ᵀ = S(J δ) (central difference, step 1e-5)
        let e = 1e-5;
        let rp = so3::exp(&(w + d * e)).unwrap().into_inner();
        let rm = so3::exp(&(w - d * e)).unwrap().into_inner();
        let r = so3::exp(&w).unwrap().into_inner();
        let deriv = (rp - rm) / (2.0 * e) * r.transpose();
        prop_assert!((deriv - so3::hat(&(j * d))).amax() < 1e-8);
        // J = ∫₀¹ exp(s S) ds (composite Simpson, 200 intervals)
        let n = 200;
        let mut integral = Matrix3::zeros();
        for k in 0..=n {
            let s = f64::from(k) / f64::from(n);
            let c = if k == 0 || k == n { 1.0 } else if k % 2 == 1 { 4.0 } else { 2.0 };
            integral += so3::exp(&(w * s)).unwrap().into_inner() * c;
        }
        integral /= 3.0 * f64::from(n);
        prop_assert!((integral - j).amax() < 1e-9);
    }
}
