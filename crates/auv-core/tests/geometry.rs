//! Tests of `auv_core::geometry`: SO(2), SO(3), SE(2), SE(3), Euler angles (eqs. 3.1–3.5),
//! the RKMK4 Lie-group integrator and the Frenet–Serret frame (§1.3.1), including the checks
//! that expose the book's misprints.

#![allow(clippy::many_single_char_names, clippy::unreadable_literal)]

use std::f64::consts::{FRAC_PI_2, PI};

use auv_core::geometry::{
    LieGroup, MANIFOLD_TOLERANCE, NOT_FINITE, Se2, Se3, euler, frenet, lie_group, se2, se3, so2,
    so3,
};
use auv_core::{Error, SingularityKind};
use nalgebra::{
    Isometry2, Isometry3, Matrix2, Matrix3, Matrix4, Point2, Point3, Quaternion, Rotation3,
    Translation2, Translation3, UnitComplex, UnitQuaternion, Vector2, Vector3, Vector6,
};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// strategies and helpers (kept local to this file)

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn vec6(r: f64) -> impl Strategy<Value = Vector6<f64>> {
    (vec3(r), vec3(r)).prop_map(|(a, b)| se3::twist(&a, &b))
}

/// A rotation vector with |ω| < `max` (and not too close to 0 in direction).
fn rotvec_below(max: f64) -> impl Strategy<Value = Vector3<f64>> {
    (vec3(1.0), 0.0..max).prop_filter_map("zero axis", |(a, t)| {
        let n = a.norm();
        (n > 1e-3).then(|| a * (t / n))
    })
}

fn unit_quaternion() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_filter_map(
        "small",
        |(w, x, y, z)| {
            let q = Quaternion::new(w, x, y, z);
            (q.norm() > 1e-2).then(|| UnitQuaternion::from_quaternion(q))
        },
    )
}

fn se3_element() -> impl Strategy<Value = Se3> {
    (unit_quaternion(), vec3(10.0))
        .prop_map(|(q, p)| Isometry3::from_parts(Translation3::from(p), q))
}

fn se2_element() -> impl Strategy<Value = Se2> {
    (-PI..PI, -10.0..10.0f64, -10.0..10.0f64)
        .prop_map(|(a, x, y)| Isometry2::from_parts(Translation2::new(x, y), UnitComplex::new(a)))
}

/// Euler angles away from gimbal lock: |θ| ≤ π/2 − margin.
fn eta_away(margin: f64) -> impl Strategy<Value = Vector3<f64>> {
    (
        -PI..PI,
        -(FRAC_PI_2 - margin)..(FRAC_PI_2 - margin),
        -PI..PI,
    )
        .prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn orthonormality_defect(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).amax()
}

fn is_invalid_parameter(e: &Error) -> bool {
    matches!(e, Error::InvalidParameter { reason, .. } if *reason == NOT_FINITE)
}

fn is_domain(e: &Error) -> bool {
    matches!(e, Error::Domain(_))
}

fn is_gimbal_lock(e: &Error) -> bool {
    matches!(e, Error::Singularity(s) if s.kind == SingularityKind::PitchGimbalLock && s.value.is_finite())
}

fn rot3_of(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    q.to_rotation_matrix().into_inner()
}

// ---------------------------------------------------------------------------------------------
// SO(2)

#[test]
fn so2_rotation_is_books_r_theta() {
    for &a in &[0.0, 0.3, -1.2, 2.9, PI] {
        let r = so2::rotation(a).unwrap();
        let book = Matrix2::new(a.cos(), -a.sin(), a.sin(), a.cos());
        assert!((r.matrix() - book).amax() < 1e-16);
        // rotates the x axis to (cos, sin) and the y axis to (−sin, cos) (§1.3.2.1)
        assert!((r * Vector2::x() - Vector2::new(a.cos(), a.sin())).norm() < 1e-16);
        assert!((r * Vector2::y() - Vector2::new(-a.sin(), a.cos())).norm() < 1e-16);
    }
}

#[test]
fn so2_angle_principal_range_at_pi() {
    assert_eq!(so2::angle(&so2::rotation(PI).unwrap()).unwrap(), PI);
    assert_eq!(so2::angle(&so2::rotation(-PI).unwrap()).unwrap(), PI);
    let r = nalgebra::Rotation2::from_matrix_unchecked(Matrix2::new(-1.0, 0.0, -0.0, -1.0));
    assert_eq!(so2::angle(&r).unwrap(), PI);
}

#[test]
fn so2_validation() {
    let refl = Matrix2::new(1.0, 0.0, 0.0, -1.0);
    assert!(is_domain(
        &so2::from_matrix(&refl, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(is_domain(
        &so2::from_matrix(&(Matrix2::identity() * 1.001), MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let nan = Matrix2::new(f64::NAN, 0.0, 0.0, 1.0);
    assert!(is_invalid_parameter(
        &so2::from_matrix(&nan, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(so2::from_matrix(&Matrix2::identity(), f64::NAN).is_err());
    assert!(so2::from_matrix(&Matrix2::identity(), -1.0).is_err());
    assert!(is_invalid_parameter(
        &so2::rotation(f64::INFINITY).unwrap_err()
    ));
    assert!(is_domain(
        &so2::try_vee(&Matrix2::new(0.0, 1.0, 1.0, 0.0), 1e-9).unwrap_err()
    ));
    assert!(is_domain(
        &so2::try_vee(&Matrix2::new(1e-6, -1.0, 1.0, 0.0), 1e-9).unwrap_err()
    ));
    assert_eq!(so2::try_vee(&so2::hat(0.25), 0.0).unwrap(), 0.25);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn so2_angle_roundtrip(a in -PI..PI) {
        let a = if a == -PI { PI } else { a };
        let r = so2::exp(a).unwrap();
        prop_assert!((so2::log(&r).unwrap() - a).abs() < 1e-15);
        prop_assert_eq!(so2::vee(&so2::hat(a)), a);
        prop_assert!((so2::from_matrix(r.matrix(), MANIFOLD_TOLERANCE).unwrap().matrix() - r.matrix()).amax() == 0.0);
    }

    #[test]
    fn so2_angle_of_any_angle_is_principal(a in -100.0..100.0f64) {
        let r = so2::rotation(a).unwrap();
        let b = so2::angle(&r).unwrap();
        prop_assert!(b > -PI && b <= PI);
        prop_assert!((so2::rotation(b).unwrap().matrix() - r.matrix()).amax() < 1e-13);
        // hat is the generator: exp(hat(a)) = R(a)
        prop_assert!((so2::hat(a / 8.0).exp() - so2::rotation(a / 8.0).unwrap().matrix()).amax() < 1e-13);
    }
}

// ---------------------------------------------------------------------------------------------
// SO(3)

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

// ---------------------------------------------------------------------------------------------
// SE(2)

#[test]
fn se2_validation_and_special_values() {
    assert_eq!(se2::exp(&Vector3::zeros()).unwrap(), Se2::identity());
    assert!(is_invalid_parameter(
        &se2::exp(&Vector3::new(0.0, f64::NAN, 0.0)).unwrap_err()
    ));
    let mut m = Matrix3::identity();
    m[(2, 0)] = 1e-3;
    assert!(is_domain(
        &se2::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let mut m = Matrix3::identity();
    m[(2, 2)] = 2.0;
    assert!(is_domain(
        &se2::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let mut m = Matrix3::identity();
    m[(1, 1)] = -1.0;
    assert!(is_domain(
        &se2::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let mut m = Matrix3::identity();
    m[(0, 2)] = f64::INFINITY;
    assert!(is_invalid_parameter(
        &se2::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(is_domain(
        &se2::try_vee(&Matrix3::identity(), 1e-9).unwrap_err()
    ));
    let mut x = se2::hat(&Vector3::new(1.0, 2.0, 3.0));
    x[(2, 1)] = 1e-3;
    assert!(is_domain(&se2::try_vee(&x, 1e-9).unwrap_err()));
    // log at ω = π: V(π)⁻¹ is finite
    let g = se2::exp(&Vector3::new(1.0, 2.0, PI)).unwrap();
    assert!((se2::log(&g).unwrap() - Vector3::new(1.0, 2.0, PI)).norm() < 1e-14);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn se2_hat_vee(xi in vec3(10.0)) {
        prop_assert_eq!(se2::vee(&se2::hat(&xi)), xi);
        prop_assert_eq!(se2::try_vee(&se2::hat(&xi), 0.0).unwrap(), xi);
    }

    #[test]
    fn se2_exp_matches_matrix_exponential(xi in vec3(5.0), scale in -10.0..0.5f64) {
        let xi = xi * 10f64.powf(scale);
        let g = se2::exp(&xi).unwrap();
        let m = se2::hat(&xi).exp();
        prop_assert!((se2::to_matrix(&g) - m).amax() < 1e-12 * (1.0 + xi.norm()));
    }

    #[test]
    fn se2_log_exp(v in vec3(10.0), w in -PI..PI) {
        let xi = Vector3::new(v.x, v.y, w);
        let l = se2::log(&se2::exp(&xi).unwrap()).unwrap();
        prop_assert!((l - xi).norm() < 1e-13, "{:?} vs {:?}", l, xi);
    }

    #[test]
    fn se2_exp_log(g in se2_element()) {
        let l = se2::log(&g).unwrap();
        prop_assert!(l.z > -PI && l.z <= PI);
        let back = se2::exp(&l).unwrap();
        prop_assert!((se2::to_matrix(&back) - se2::to_matrix(&g)).amax() < 1e-13);
    }

    #[test]
    fn se2_group_operations_match_homogeneous_matrices(a in se2_element(), b in se2_element(), p in (-5.0..5.0f64, -5.0..5.0f64)) {
        let (ma, mb) = (se2::to_matrix(&a), se2::to_matrix(&b));
        prop_assert!((se2::to_matrix(&(a * b)) - ma * mb).amax() < 1e-13);
        prop_assert!((se2::to_matrix(&a.inverse()) - ma.try_inverse().unwrap()).amax() < 1e-12);
        let pt = Point2::new(p.0, p.1);
        let image = ma * nalgebra::Vector3::new(p.0, p.1, 1.0);
        let q = a * pt;
        prop_assert!((q.coords - image.xy()).norm() < 1e-13);
        // v = R v₀ + ℓ (§1.3.2.5)
        prop_assert!((q.coords - (a.rotation * pt.coords + a.translation.vector)).norm() < 1e-13);
        let back = se2::from_matrix(&ma, MANIFOLD_TOLERANCE).unwrap();
        prop_assert!((se2::to_matrix(&back) - ma).amax() < 1e-15);
    }
}

// ---------------------------------------------------------------------------------------------
// SE(3)

#[test]
fn se3_validation_and_special_values() {
    assert_eq!(se3::exp(&Vector6::zeros()).unwrap(), Se3::identity());
    // pure translation
    let g = se3::exp(&Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 0.0)).unwrap();
    assert_eq!(g.translation.vector, Vector3::new(1.0, 2.0, 3.0));
    assert!(is_invalid_parameter(
        &se3::exp(&Vector6::new(0.0, 0.0, 0.0, f64::NAN, 0.0, 0.0)).unwrap_err()
    ));
    let mut m = Matrix4::identity();
    m[(3, 1)] = 0.1;
    assert!(is_domain(
        &se3::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let mut m = Matrix4::identity();
    m[(0, 0)] = -1.0;
    assert!(is_domain(
        &se3::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    let mut m = Matrix4::identity();
    m[(1, 3)] = f64::NAN;
    assert!(is_invalid_parameter(
        &se3::from_matrix(&m, MANIFOLD_TOLERANCE).unwrap_err()
    ));
    assert!(is_domain(
        &se3::try_vee(&Matrix4::identity(), 1e-9).unwrap_err()
    ));
    let bad = Isometry3::from_parts(
        Translation3::new(f64::NAN, 0.0, 0.0),
        UnitQuaternion::identity(),
    );
    assert!(is_invalid_parameter(&se3::log(&bad).unwrap_err()));
    // log at rotation angle π
    let xi = Vector6::new(1.0, -1.0, 2.0, 0.0, PI, 0.0);
    let l = se3::log(&se3::exp(&xi).unwrap()).unwrap();
    let back = se3::exp(&l).unwrap();
    assert!((se3::to_matrix(&back) - se3::to_matrix(&se3::exp(&xi).unwrap())).amax() < 1e-14);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn se3_hat_vee(xi in vec6(10.0)) {
        prop_assert_eq!(se3::vee(&se3::hat(&xi)), xi);
        prop_assert_eq!(se3::try_vee(&se3::hat(&xi), 0.0).unwrap(), xi);
        // ordering [v; ω]: the translation column is the first three coordinates
        let m = se3::hat(&xi);
        prop_assert_eq!(Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]), se3::linear(&xi));
    }

    #[test]
    fn se3_exp_matches_matrix_exponential(xi in vec6(3.0), scale in -10.0..0.3f64) {
        let xi = xi * 10f64.powf(scale);
        let g = se3::exp(&xi).unwrap();
        let m = se3::hat(&xi).exp();
        prop_assert!((se3::to_matrix(&g) - m).amax() < 1e-12 * (1.0 + xi.norm()));
    }

    #[test]
    fn se3_log_exp(v in vec3(10.0), w in rotvec_below(PI - 1e-6)) {
        let xi = se3::twist(&v, &w);
        let l = se3::log(&se3::exp(&xi).unwrap()).unwrap();
        // J(ω)⁻¹ is bounded for |ω| ≤ π, so the accuracy is uniform
        prop_assert!((l - xi).norm() < 1e-12, "{:?} vs {:?}", l, xi);
    }

    #[test]
    fn se3_exp_log(g in se3_element()) {
        let l = se3::log(&g).unwrap();
        prop_assert!(se3::angular(&l).norm() <= PI + 1e-15);
        let back = se3::exp(&l).unwrap();
        prop_assert!((se3::to_matrix(&back) - se3::to_matrix(&g)).amax() < 1e-13);
    }

    #[test]
    fn se3_group_operations_match_homogeneous_matrices(a in se3_element(), b in se3_element(), p in vec3(5.0)) {
        let (ma, mb) = (se3::to_matrix(&a), se3::to_matrix(&b));
        prop_assert!((se3::to_matrix(&(a * b)) - ma * mb).amax() < 1e-12);
        prop_assert!((se3::to_matrix(&a.inverse()) - ma.try_inverse().unwrap()).amax() < 1e-12);
        let image = ma * nalgebra::Vector4::new(p.x, p.y, p.z, 1.0);
        let q = a * Point3::from(p);
        prop_assert!((q.coords - image.xyz()).norm() < 1e-12);
        let back = se3::from_matrix(&ma, MANIFOLD_TOLERANCE).unwrap();
        prop_assert!((se3::to_matrix(&back) - ma).amax() < 1e-15);
    }
}

// ---------------------------------------------------------------------------------------------
// Euler angles, eqs. (3.1)–(3.5)

/// Entries of R = Rz(ψ)Ry(θ)Rx(φ) as stated in the `euler` module doc (row major).
fn documented_entries(f: f64, t: f64, p: f64) -> [f64; 9] {
    let (sf, cf, st, ct, sp, cp) = (f.sin(), f.cos(), t.sin(), t.cos(), p.sin(), p.cos());
    [
        cp * ct,
        cp * st * sf - sp * cf,
        cp * st * cf + sp * sf,
        sp * ct,
        sp * st * sf + cp * cf,
        sp * st * cf - cp * sf,
        -st,
        ct * sf,
        ct * cf,
    ]
}

/// eq. (3.2) exactly as printed in the book.
fn book_entries(f: f64, t: f64, p: f64) -> [f64; 9] {
    let (sf, cf, st, ct, sp, cp) = (f.sin(), f.cos(), t.sin(), t.cos(), p.sin(), p.cos());
    [
        ct * cp,
        st * sf * cp - cf * sp,
        st * cf * cp, // misprint: + sψ sφ missing
        ct * sp,
        st * sf * sp + cf * cp,
        st * cf * sp - sf * cp,
        -st,
        sf * ct,
        cf * ct,
    ]
}

#[test]
fn euler_eq_3_2_r13_is_misprinted() {
    let (f, t, p) = (0.4, 0.3, 1.1);
    let r = euler::rotation(&Vector3::new(f, t, p)).unwrap();
    let book = book_entries(f, t, p);
    let m = r.matrix();
    for i in 0..3 {
        for j in 0..3 {
            let diff = (m[(i, j)] - book[3 * i + j]).abs();
            if (i, j) == (0, 2) {
                assert!(
                    (diff - (p.sin() * f.sin()).abs()).abs() < 1e-15,
                    "r13 differs by sψ sφ"
                );
            } else {
                assert!(diff < 1e-15, "book entry r{}{} is right", i + 1, j + 1);
            }
        }
    }
    // the expanded second constraint after eq. (3.9) prints the ẋ coefficient as
    // sψ sθ cφ − sψ sφ; it must be r13 = cψ sθ cφ + sψ sφ (the ẏ, ż coefficients are right)
    let printed_x_coeff = p.sin() * t.sin() * f.cos() - p.sin() * f.sin();
    assert!((printed_x_coeff - m[(0, 2)]).abs() > 1e-2);
    let printed_y_coeff = p.sin() * t.sin() * f.cos() - p.cos() * f.sin();
    assert!((printed_y_coeff - m[(1, 2)]).abs() < 1e-15);
    assert!((t.cos() * f.cos() - m[(2, 2)]).abs() < 1e-15);
    // with the printed r13 the first row is not a unit vector
    let row = Vector3::new(book[0], book[1], book[2]);
    assert!((row.norm() - 1.0).abs() > 1e-2);
}

#[test]
fn euler_rate_map_matches_book_eq_3_5() {
    let eta: Vector3<f64> = Vector3::new(0.4, -0.7, 2.0);
    let (f, t) = (eta.x, eta.y);
    let book = Matrix3::new(
        1.0,
        f.sin() * t.tan(),
        f.cos() * t.tan(),
        0.0,
        f.cos(),
        -f.sin(),
        0.0,
        f.sin() / t.cos(),
        f.cos() / t.cos(),
    );
    assert!((euler::euler_rate_map(&eta).unwrap() - book).amax() < 1e-15);
    // book J₁ of eq. (3.5)
    let p = eta.z;
    let j1 = Vector3::new(t.cos() * p.cos(), t.cos() * p.sin(), -t.sin());
    assert!((euler::surge_direction(&eta).unwrap() - j1).norm() < 1e-16);
}

#[test]
fn euler_gimbal_lock_exact() {
    for &t in &[FRAC_PI_2, -FRAC_PI_2] {
        let eta = Vector3::new(0.3, t, -0.2);
        let e = euler::euler_rate_map(&eta).unwrap_err();
        assert!(is_gimbal_lock(&e), "{e:?}");
        if let Error::Singularity(s) = &e {
            assert_eq!(s.state, vec![0.3, t, -0.2]);
            assert_eq!(s.quantity, "cos θ");
        }
        let r = euler::rotation(&eta).unwrap();
        assert!(is_gimbal_lock(&euler::from_rotation(&r).unwrap_err()));
        // nalgebra silently returns angles there
        let (_, pitch, _) = r.euler_angles();
        assert!((pitch.abs() - FRAC_PI_2).abs() < 1e-7);
        assert!(is_gimbal_lock(&euler::kinematics_6dof(&eta).unwrap_err()));
        // the inverse map is defined and singular (det = cos θ ≈ 0)
        let ji = euler::euler_rate_map_inverse(&eta).unwrap();
        assert!(ji.determinant().abs() < 1e-15);
    }
}

#[test]
fn euler_invalid_inputs() {
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    assert!(is_invalid_parameter(&euler::rotation(&nan).unwrap_err()));
    assert!(is_invalid_parameter(
        &euler::euler_rate_map(&nan).unwrap_err()
    ));
    assert!(is_invalid_parameter(
        &euler::euler_rate_map_inverse(&nan).unwrap_err()
    ));
    assert!(is_invalid_parameter(
        &euler::surge_direction(&nan).unwrap_err()
    ));
    assert!(is_invalid_parameter(
        &euler::linear_velocity_map(&nan).unwrap_err()
    ));
    assert!(is_invalid_parameter(
        &euler::kinematics_6dof(&nan).unwrap_err()
    ));
    let bad = Rotation3::from_matrix_unchecked(Matrix3::from_element(f64::INFINITY));
    assert!(is_invalid_parameter(
        &euler::from_rotation(&bad).unwrap_err()
    ));
    assert!(euler::euler_rate_map_eps(&Vector3::zeros(), f64::NAN).is_err());
    assert!(euler::from_rotation_eps(&Rotation3::identity(), -1.0).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn euler_rotation_entries(f in -7.0..7.0f64, t in -7.0..7.0f64, p in -7.0..7.0f64) {
        let r = euler::rotation(&Vector3::new(f, t, p)).unwrap();
        let product = euler::rot_z(p) * euler::rot_y(t) * euler::rot_x(f);
        let na = Rotation3::from_euler_angles(f, t, p);
        let doc = documented_entries(f, t, p);
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((r.matrix()[(i, j)] - product[(i, j)]).abs() < 1e-15);
                prop_assert!((r.matrix()[(i, j)] - na.matrix()[(i, j)]).abs() < 1e-15);
                prop_assert!((r.matrix()[(i, j)] - doc[3 * i + j]).abs() < 1e-16);
            }
        }
        prop_assert!(orthonormality_defect(r.matrix()) < 1e-15);
        prop_assert!((r.matrix().determinant() - 1.0).abs() < 1e-15);
        // elementary rotations are exponentials about the axes
        prop_assert!((euler::rot_x(f) - so3::exp(&(Vector3::x() * f)).unwrap().into_inner()).amax() < 1e-14);
        prop_assert!((euler::rot_y(t) - so3::exp(&(Vector3::y() * t)).unwrap().into_inner()).amax() < 1e-14);
        prop_assert!((euler::rot_z(p) - so3::exp(&(Vector3::z() * p)).unwrap().into_inner()).amax() < 1e-14);
        // J₁ = R, and its first column is the book's J₁
        prop_assert_eq!(euler::linear_velocity_map(&Vector3::new(f, t, p)).unwrap(), r.into_inner());
        let r1 = euler::surge_direction(&Vector3::new(f, t, p)).unwrap();
        prop_assert!((r1 - r.matrix().column(0)).norm() < 1e-16);
    }

    #[test]
    fn euler_roundtrip(eta in eta_away(1e-3)) {
        let back = euler::from_rotation(&euler::rotation(&eta).unwrap()).unwrap();
        prop_assert!((back - eta).amax() < 1e-12, "{:?} vs {:?}", back, eta);
    }

    #[test]
    fn euler_from_any_rotation_is_principal(q in unit_quaternion()) {
        let r = q.to_rotation_matrix();
        if let Ok(eta) = euler::from_rotation(&r) {
            prop_assert!(eta.x > -PI && eta.x <= PI);
            prop_assert!(eta.z > -PI && eta.z <= PI);
            prop_assert!(eta.y >= -FRAC_PI_2 && eta.y <= FRAC_PI_2);
            let r2 = euler::rotation(&eta).unwrap();
            prop_assert!((r2.matrix() - r.matrix()).amax() < 1e-12);
        }
    }

    #[test]
    fn euler_gimbal_lock_is_typed_error_never_nan(
        f in -PI..PI, p in -PI..PI, d in -0.99e-9..0.99e-9f64, sign in prop::bool::ANY,
    ) {
        let t = if sign { FRAC_PI_2 + d } else { -FRAC_PI_2 + d };
        let eta = Vector3::new(f, t, p);
        let e = euler::euler_rate_map(&eta).unwrap_err();
        prop_assert!(is_gimbal_lock(&e), "{:?}", e);
        prop_assert!(is_gimbal_lock(&euler::kinematics_6dof(&eta).unwrap_err()));
        let r = euler::rotation(&eta).unwrap();
        let e = euler::from_rotation(&r).unwrap_err();
        prop_assert!(is_gimbal_lock(&e), "{:?}", e);
        // J₂⁻¹ stays finite
        prop_assert!(euler::euler_rate_map_inverse(&eta).unwrap().iter().all(|x| x.is_finite()));
    }

    #[test]
    fn euler_near_gimbal_lock_outside_tolerance_is_finite(
        f in -PI..PI, p in -PI..PI, d in 1e-8..1e-3f64, sign in prop::bool::ANY,
    ) {
        let t = if sign { FRAC_PI_2 - d } else { -FRAC_PI_2 + d };
        let eta = Vector3::new(f, t, p);
        let j2 = euler::euler_rate_map(&eta).unwrap();
        prop_assert!(j2.iter().all(|x| x.is_finite()));
        let back = euler::from_rotation(&euler::rotation(&eta).unwrap()).unwrap();
        // accuracy degrades like ε/cos θ
        prop_assert!((back - eta).amax() < 1e-15 / d * 10.0 + 1e-14, "{:?} vs {:?}", back, eta);
    }

    #[test]
    fn euler_rate_map_inverse_and_6dof(eta in eta_away(1e-2), v in vec3(2.0), w in vec3(2.0)) {
        let j2 = euler::euler_rate_map(&eta).unwrap();
        let ji = euler::euler_rate_map_inverse(&eta).unwrap();
        prop_assert!((j2 * ji - Matrix3::identity()).amax() < 1e-10);
        prop_assert!((ji.determinant() - eta.y.cos()).abs() < 1e-14);
        let j = euler::kinematics_6dof(&eta).unwrap();
        let out = j * se3::twist(&v, &w);
        let r = euler::rotation(&eta).unwrap();
        prop_assert!((se3::linear(&out) - r * v).norm() < 1e-14);
        prop_assert!((se3::angular(&out) - j2 * w).norm() < 1e-10);
        prop_assert!(j.fixed_view::<3, 3>(0, 3).amax() == 0.0 && j.fixed_view::<3, 3>(3, 0).amax() == 0.0);
    }

    /// d/dt R(η) = R·S(ω) with ω = J₂⁻¹ η̇, checked by central differences of R(η(t)) along
    /// a random smooth η(t).
    #[test]
    fn euler_rate_map_differentiates_rotation(eta in eta_away(0.2), rate in vec3(1.0), w in vec3(3.0)) {
        let eta_at = |t: f64| eta + rate * t.sin() + Vector3::new(0.1, -0.05, 0.2) * (w.x * t).cos();
        let t0 = 0.37;
        let h = 1e-5;
        let r = |t: f64| euler::rotation(&eta_at(t)).unwrap().into_inner();
        let rdot = (r(t0 + h) - r(t0 - h)) / (2.0 * h);
        let etadot = (eta_at(t0 + h) - eta_at(t0 - h)) / (2.0 * h);
        let omega = euler::euler_rate_map_inverse(&eta_at(t0)).unwrap() * etadot;
        prop_assert!((rdot - r(t0) * so3::hat(&omega)).amax() < 1e-8);
        // and the forward map gives back the Euler rates
        prop_assert!((euler::euler_rate_map(&eta_at(t0)).unwrap() * omega - etadot).amax() < 1e-8);
    }
}

/// A smooth "random" body angular velocity ω(t).
fn omega_of(c: &[f64; 9], t: f64) -> Vector3<f64> {
    Vector3::new(
        c[0] + c[1] * (c[2] * t).sin(),
        c[3] + c[4] * (c[5] * t).cos(),
        c[6] + c[7] * (c[8] * t + 0.3).sin(),
    )
}

fn coeffs() -> impl Strategy<Value = [f64; 9]> {
    prop::array::uniform9(-0.5..0.5f64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Integrate Ṙ = R·S(ω(t)) on the group, extract η along it, and compare the
    /// finite-difference derivative of η with J₂(η)·ω (eq. 3.5).
    #[test]
    fn euler_rate_map_along_group_trajectory(c in coeffs(), eta0 in eta_away(0.5)) {
        let q0 = UnitQuaternion::from_rotation_matrix(&euler::rotation(&eta0).unwrap());
        let (t1, n) = (2.0, 2000u32);
        let traj = lie_group::trajectory(&q0, |t| omega_of(&c, t), 0.0, t1, n as usize).unwrap();
        let h = t1 / f64::from(n);
        let eta: Vec<Option<Vector3<f64>>> = traj.iter().map(|(_, q)| euler::from_rotation(&q.to_rotation_matrix()).ok()).collect();
        let mut checked = 0;
        for k in 1..n as usize {
            let (Some(a), Some(m), Some(b)) = (eta[k - 1], eta[k], eta[k + 1]) else { continue };
            if m.y.abs() > 1.3 || (b - a).amax() > 1.0 { continue; } // near lock or wrapped
            let fd = (b - a) / (2.0 * h);
            let j2w = euler::euler_rate_map(&m).unwrap() * omega_of(&c, traj[k].0);
            prop_assert!((fd - j2w).amax() < 1e-5 * (1.0 + j2w.amax()), "k = {}: {:?} vs {:?}", k, fd, j2w);
            checked += 1;
        }
        prop_assert!(checked > 100);
    }

    /// The same identity integrated: η̇ = J₂(η)·ω by classical RK4 in ℝ³ gives R(η(T)) equal to
    /// the group solution of Ṙ = R·S(ω).
    #[test]
    fn euler_rates_integrate_to_group_solution(c in coeffs(), eta0 in eta_away(0.6)) {
        let q0 = UnitQuaternion::from_rotation_matrix(&euler::rotation(&eta0).unwrap());
        let (t1, n) = (1.0, 400u32);
        let h = t1 / f64::from(n);
        // the Euler ODE is stiff near gimbal lock: only compare paths that keep cos θ > 0.3
        let path = lie_group::trajectory(&q0, |t| omega_of(&c, t), 0.0, t1, n as usize).unwrap();
        prop_assume!(path.iter().all(|(_, q)| {
            euler::from_rotation(&q.to_rotation_matrix()).is_ok_and(|e| e.y.cos() > 0.3)
        }));
        let f = |t: f64, e: &Vector3<f64>| euler::euler_rate_map(e).map(|j| j * omega_of(&c, t));
        let mut e = eta0;
        for k in 0..n {
            let t = f64::from(k) * h;
            let (Ok(k1), Ok(k2), Ok(k3), Ok(k4)) = ({
                let k1 = f(t, &e);
                let k1v = *k1.as_ref().unwrap_or(&Vector3::zeros());
                let k2 = f(t + h / 2.0, &(e + k1v * (h / 2.0)));
                let k2v = *k2.as_ref().unwrap_or(&Vector3::zeros());
                let k3 = f(t + h / 2.0, &(e + k2v * (h / 2.0)));
                let k3v = *k3.as_ref().unwrap_or(&Vector3::zeros());
                let k4 = f(t + h, &(e + k3v * h));
                (k1, k2, k3, k4)
            }) else { return Ok(()); }; // passed near gimbal lock: nothing to compare
            e += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        }
        let q = lie_group::integrate(&q0, |t| omega_of(&c, t), 0.0, t1, n as usize).unwrap();
        let diff = (euler::rotation(&e).unwrap().into_inner() - rot3_of(&q)).amax();
        prop_assert!(diff < 1e-9, "diff = {}", diff);
    }
}

// ---------------------------------------------------------------------------------------------
// Lie-group systems and the RKMK4 integrator

#[test]
fn book_aircraft_and_unicycle_matrices() {
    let (u1, u2, u3, u4) = (0.3, -0.8, 1.7, 2.5);
    // §1.3.1, aircraft, as printed
    let book = Matrix4::new(
        0.0, -u3, u2, u4, u3, 0.0, -u1, 0.0, -u2, u1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    );
    assert_eq!(se3::hat(&lie_group::aircraft_twist(u1, u2, u3, u4)), book);
    // unicycle, as printed (unit forward speed)
    let book = Matrix3::new(0.0, -u2, 1.0, u2, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(se2::hat(&lie_group::unicycle_twist(1.0, u2)), book);
    // X(u) = Σ uᵢ Xᵢ with the basis
    let b = lie_group::se3_basis();
    let x: Matrix4<f64> = [u4, 0.0, 0.0, u1, u2, u3]
        .iter()
        .zip(b.iter())
        .map(|(u, e)| se3::hat(e) * *u)
        .sum();
    assert_eq!(x, book_aircraft(u1, u2, u3, u4));
    let b2 = lie_group::se2_basis();
    assert_eq!(
        se2::hat(&b2[0]) * 2.0 + se2::hat(&b2[2]) * u2,
        se2::hat(&lie_group::unicycle_twist(2.0, u2))
    );
}

fn book_aircraft(u1: f64, u2: f64, u3: f64, u4: f64) -> Matrix4<f64> {
    Matrix4::new(
        0.0, -u3, u2, u4, u3, 0.0, -u1, 0.0, -u2, u1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    )
}

#[test]
fn aircraft_body_velocity_semantics() {
    // flying forward with yaw rate: in the world frame it turns left (counter-clockwise) in
    // the x–y plane, roll rate rotates about the body x axis
    let g = lie_group::integrate(
        &Se3::identity(),
        |_| lie_group::aircraft_twist(0.0, 0.0, 1.0, 1.0),
        0.0,
        FRAC_PI_2,
        50,
    )
    .unwrap();
    assert!((g.translation.vector - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-13);
    assert!((g.rotation * Vector3::x() - Vector3::y()).norm() < 1e-14);
    let g = lie_group::integrate(
        &Se3::identity(),
        |_| lie_group::aircraft_twist(1.0, 0.0, 0.0, 0.0),
        0.0,
        0.5,
        5,
    )
    .unwrap();
    assert!((rot3_of(&g.rotation) - euler::rot_x(0.5)).amax() < 1e-15);
}

#[test]
fn integrator_errors() {
    let g0 = Se3::identity();
    let e = lie_group::integrate(&g0, |_| Vector6::zeros(), 0.0, 1.0, 0).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { name: "steps", .. }));
    let e = lie_group::integrate(&g0, |_| Vector6::zeros(), f64::NAN, 1.0, 3).unwrap_err();
    assert!(is_invalid_parameter(&e));
    let e = lie_group::integrate(
        &g0,
        |t| {
            if t > 0.5 {
                Vector6::repeat(f64::NAN)
            } else {
                Vector6::zeros()
            }
        },
        0.0,
        1.0,
        4,
    )
    .unwrap_err();
    assert!(is_invalid_parameter(&e));
    let e = frenet::integrate(&g0, |_| f64::INFINITY, |_| 0.0, 0.0, 1.0, 4).unwrap_err();
    assert!(is_invalid_parameter(&e));
    assert_eq!(
        lie_group::trajectory(&g0, |_| Vector6::zeros(), 0.0, 1.0, 7)
            .unwrap()
            .len(),
        8
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn brackets_are_matrix_commutators(a in vec6(3.0), b in vec6(3.0)) {
        let (ha, hb) = (se3::hat(&a), se3::hat(&b));
        let c = <Isometry3<f64> as LieGroup>::bracket(&a, &b);
        prop_assert!((se3::hat(&c) - (ha * hb - hb * ha)).amax() < 1e-12);
        let (a2, b2) = (Vector3::new(a[0], a[1], a[3]), Vector3::new(b[0], b[1], b[3]));
        let (ha, hb) = (se2::hat(&a2), se2::hat(&b2));
        let c = <Isometry2<f64> as LieGroup>::bracket(&a2, &b2);
        prop_assert!((se2::hat(&c) - (ha * hb - hb * ha)).amax() < 1e-12);
        let (wa, wb) = (se3::angular(&a), se3::angular(&b));
        let c = <UnitQuaternion<f64> as LieGroup>::bracket(&wa, &wb);
        prop_assert!((so3::hat(&c) - (so3::hat(&wa) * so3::hat(&wb) - so3::hat(&wb) * so3::hat(&wa))).amax() < 1e-12);
    }

    /// Constant X: g(t) = g₀·exp(tX) exactly (to rounding), even with few steps.
    #[test]
    fn constant_input_is_exact(g0 in se3_element(), xi in vec6(2.0), steps in 1usize..20) {
        let g = lie_group::integrate(&g0, |_| xi, 0.0, 1.5, steps).unwrap();
        let exact = g0 * se3::exp(&(xi * 1.5)).unwrap();
        prop_assert!((se3::to_matrix(&g) - se3::to_matrix(&exact)).amax() < 1e-12);
    }

    /// Unicycle with constant speed v and turn rate ω: a circle of radius v/ω about
    /// g₀·(0, v/ω), closed after 2π/ω.
    #[test]
    fn unicycle_circle(g0 in se2_element(), v in 0.1..3.0f64, w in prop_oneof![-2.0..-0.1f64, 0.1..2.0f64]) {
        let period = 2.0 * PI / w.abs();
        let traj = lie_group::trajectory(&g0, |_| lie_group::unicycle_twist(v, w), 0.0, period, 97).unwrap();
        let center = g0 * Point2::new(0.0, v / w);
        for (t, g) in &traj {
            let p = Point2::from(g.translation.vector);
            prop_assert!(((p - center).norm() - v / w.abs()).abs() < 1e-12);
            let exact = g0 * Point2::new((w * t).sin() * v / w, (1.0 - (w * t).cos()) * v / w);
            prop_assert!((p - exact).norm() < 1e-11);
            prop_assert!((g.rotation.angle() - (g0.rotation.angle() + w * t)).sin().abs() < 1e-12);
        }
        let (_, end) = traj.last().unwrap();
        prop_assert!((se2::to_matrix(end) - se2::to_matrix(&g0)).amax() < 1e-11);
    }
}

/// Classical RK4 on the 4×4 matrix ODE ġ = g·hat(X(t)) (not on the group), fine step:
/// an independent reference solution.
fn matrix_rk4_reference(
    g0: &Matrix4<f64>,
    x: &dyn Fn(f64) -> Vector6<f64>,
    t1: f64,
    n: u32,
) -> Matrix4<f64> {
    let h = t1 / f64::from(n);
    let f = |t: f64, g: &Matrix4<f64>| g * se3::hat(&x(t));
    let mut g = *g0;
    for k in 0..n {
        let t = f64::from(k) * h;
        let k1 = f(t, &g);
        let k2 = f(t + h / 2.0, &(g + k1 * (h / 2.0)));
        let k3 = f(t + h / 2.0, &(g + k2 * (h / 2.0)));
        let k4 = f(t + h, &(g + k3 * h));
        g += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    }
    g
}

fn aircraft_inputs(t: f64) -> Vector6<f64> {
    lie_group::aircraft_twist(
        0.8 * (2.0 * t).sin(),
        0.5 + 0.6 * (3.0 * t).cos(),
        -0.7 + t,
        1.0 + 0.5 * t.sin(),
    )
}

#[test]
fn rkmk4_converges_with_order_four() {
    let g0 = se3::exp(&Vector6::new(0.1, 0.2, -0.3, 0.4, -0.5, 0.6)).unwrap();
    let t1 = 2.0;
    let reference = matrix_rk4_reference(&se3::to_matrix(&g0), &aircraft_inputs, t1, 40_000);
    let errors: Vec<f64> = [10usize, 20, 40, 80]
        .iter()
        .map(|&n| {
            let g = lie_group::integrate(&g0, aircraft_inputs, 0.0, t1, n).unwrap();
            (se3::to_matrix(&g) - reference).amax()
        })
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (3.6..4.6).contains(&order),
            "errors {errors:?}, order {order}"
        );
    }
    assert!(errors[3] < 1e-6, "{errors:?}");
}

#[test]
fn rkmk4_so3_converges_with_order_four() {
    let c = [0.3, 0.9, 2.0, -0.2, 1.1, 3.0, 0.5, -0.8, 1.5];
    let q0 = UnitQuaternion::from_euler_angles(0.2, -0.4, 1.0);
    let fine = lie_group::integrate(&q0, |t| omega_of(&c, t), 0.0, 3.0, 20_000).unwrap();
    let errors: Vec<f64> = [15usize, 30, 60, 120]
        .iter()
        .map(|&n| {
            let q = lie_group::integrate(&q0, |t| omega_of(&c, t), 0.0, 3.0, n).unwrap();
            (rot3_of(&q) - rot3_of(&fine)).amax()
        })
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (3.6..4.6).contains(&order),
            "errors {errors:?}, order {order}"
        );
    }
}

/// Unicycle with turn rate 1 and speed cos t from the identity: θ = t,
/// p(t) = ∫₀ᵗ cos s·(cos s, sin s) ds = (t/2 + sin 2t/4, sin² t/2). Translations and rotations do
/// not commute, so the bracket terms of the method matter.
#[test]
fn rkmk4_se2_converges_with_order_four_to_exact_solution() {
    let t1: f64 = 3.0;
    let exact = Vector2::new(t1 / 2.0 + (2.0 * t1).sin() / 4.0, t1.sin().powi(2) / 2.0);
    let sys = lie_group::unicycle();
    let errors: Vec<f64> = [8usize, 16, 32, 64]
        .iter()
        .map(|&n| {
            let g = sys
                .integrate(&Se2::identity(), |t| [t.cos(), 1.0], 0.0, t1, n)
                .unwrap();
            assert!((g.rotation.angle() - t1).abs() < 1e-14);
            (g.translation.vector - exact).norm()
        })
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (3.6..4.6).contains(&order),
            "errors {errors:?}, order {order}"
        );
    }
}

#[test]
fn rkmk4_stays_on_se2_over_long_runs() {
    let g = lie_group::unicycle()
        .integrate(
            &Se2::identity(),
            |t| [1.0 + 0.5 * t.sin(), (0.3 * t).cos()],
            0.0,
            2.0e4,
            200_000,
        )
        .unwrap();
    assert!((g.rotation.complex().norm() - 1.0).abs() < 1e-14);
    let r = g.rotation.to_rotation_matrix().into_inner();
    assert!((r.transpose() * r - Matrix2::identity()).amax() < 1e-14);
}

#[test]
fn left_invariant_systems() {
    let (u1, u2, u3, u4) = (0.3, -0.8, 1.7, 2.5);
    let aircraft = lie_group::aircraft();
    assert_eq!(
        aircraft.twist(&[u1, u2, u3, u4]),
        lie_group::aircraft_twist(u1, u2, u3, u4)
    );
    assert_eq!(
        se3::hat(&aircraft.twist(&[u1, u2, u3, u4])),
        book_aircraft(u1, u2, u3, u4)
    );
    assert_eq!(
        lie_group::unicycle().twist(&[2.0, u2]),
        lie_group::unicycle_twist(2.0, u2)
    );
    let book = Matrix3::new(0.0, -u2, 1.0, u2, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(se2::hat(&lie_group::book_unicycle().twist(&[u2])), book);
    assert_eq!(
        frenet::system().twist(&[0.7, 0.3]),
        frenet::frenet_twist(0.7, 0.3)
    );
    // time-varying inputs through the system equal the raw integrator
    let u = |t: f64| {
        [
            0.8 * (2.0 * t).sin(),
            0.5 + 0.6 * (3.0 * t).cos(),
            -0.7 + t,
            1.0 + 0.5 * t.sin(),
        ]
    };
    let g0 = se3::exp(&Vector6::new(0.1, 0.2, -0.3, 0.4, -0.5, 0.6)).unwrap();
    let a = aircraft.integrate(&g0, u, 0.0, 2.0, 37).unwrap();
    let b = lie_group::integrate(&g0, aircraft_inputs, 0.0, 2.0, 37).unwrap();
    assert!((se3::to_matrix(&a) - se3::to_matrix(&b)).amax() < 1e-15);
    let traj = aircraft.trajectory(&g0, u, 0.0, 2.0, 37).unwrap();
    assert_eq!(traj.len(), 38);
    assert_eq!(traj[37].1, a);
}

#[test]
fn frenet_frame_constructor() {
    let g = frenet::frame(
        &Vector3::new(1.0, 2.0, 3.0),
        &Vector3::x(),
        &Vector3::y(),
        MANIFOLD_TOLERANCE,
    )
    .unwrap();
    let f = frenet::FrenetFrame::from_se3(&g);
    assert!((f.binormal - Vector3::z()).norm() < 1e-15);
    assert_eq!(f.position, Vector3::new(1.0, 2.0, 3.0));
    let e = frenet::frame(
        &Vector3::zeros(),
        &Vector3::x(),
        &Vector3::new(0.1, 1.0, 0.0),
        MANIFOLD_TOLERANCE,
    )
    .unwrap_err();
    assert!(is_domain(&e));
    let e = frenet::frame(
        &Vector3::zeros(),
        &(Vector3::x() * 2.0),
        &Vector3::y(),
        MANIFOLD_TOLERANCE,
    )
    .unwrap_err();
    assert!(is_domain(&e));
    let e = frenet::frame(
        &Vector3::repeat(f64::NAN),
        &Vector3::x(),
        &Vector3::y(),
        MANIFOLD_TOLERANCE,
    )
    .unwrap_err();
    assert!(is_invalid_parameter(&e));
}

#[test]
fn rkmk4_stays_on_se3_over_long_runs() {
    let g0 = Se3::identity();
    let n = 200_000;
    let mut worst: f64 = 0.0;
    let mut worst_det: f64 = 0.0;
    let mut k = 0;
    let g = lie_group::integrate_with(&g0, aircraft_inputs, 0.0, 2000.0, n, |_, g| {
        k += 1;
        if k % 1000 == 0 {
            let r = rot3_of(&g.rotation);
            worst = worst.max(orthonormality_defect(&r));
            worst_det = worst_det.max((r.determinant() - 1.0).abs());
        }
    })
    .unwrap();
    let r = rot3_of(&g.rotation);
    worst = worst.max(orthonormality_defect(&r));
    assert!(worst < 1e-12, "‖RᵀR − I‖ = {worst}");
    assert!(worst_det < 1e-12 && (r.determinant() - 1.0).abs() < 1e-12);
}

#[test]
fn rkmk4_stays_on_so3_over_a_million_steps() {
    let c = [0.3, 0.9, 2.0, -0.2, 1.1, 3.0, 0.5, -0.8, 1.5];
    let q = lie_group::integrate(
        &UnitQuaternion::identity(),
        |t| omega_of(&c, t),
        0.0,
        1.0e4,
        1_000_000,
    )
    .unwrap();
    let r = rot3_of(&q);
    assert!(orthonormality_defect(&r) < 1e-12);
    assert!((r.determinant() - 1.0).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Frenet–Serret (§1.3.1)

/// The closed-form helix of curvature κ and torsion τ: x(s) = (a cos cs, a sin cs, b cs),
/// c = √(κ² + τ²), a = κ/c², b = τ/c², with its Frenet frame.
fn helix_frame(kappa: f64, tau: f64, s: f64) -> Se3 {
    let c = kappa.hypot(tau);
    let (a, b) = (kappa / (c * c), tau / (c * c));
    let u = c * s;
    let x = Vector3::new(a * u.cos(), a * u.sin(), b * u);
    let t = Vector3::new(-a * u.sin(), a * u.cos(), b) * c;
    let n = Vector3::new(-u.cos(), -u.sin(), 0.0);
    let bn = Vector3::new(b * u.sin(), -b * u.cos(), a) * c;
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[t, n, bn]));
    Isometry3::from_parts(
        Translation3::from(x),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// The generator X exactly as printed in the book (τ entries with swapped signs).
fn book_frenet_generator(kappa: f64, tau: f64) -> Matrix4<f64> {
    Matrix4::new(
        0.0, -kappa, 0.0, 1.0, kappa, 0.0, tau, 0.0, 0.0, -tau, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    )
}

#[test]
fn frenet_generator_signs() {
    let (k, t) = (0.7, 0.3);
    let x = frenet::frenet_generator(k, t);
    // columns of g·X are (T', N', B', x') for g = [T N B x]: read them for g = I
    assert_eq!(x.column(0).xyz(), Vector3::new(0.0, k, 0.0)); // T' = κN
    assert_eq!(x.column(1).xyz(), Vector3::new(-k, 0.0, t)); // N' = −κT + τB
    assert_eq!(x.column(2).xyz(), Vector3::new(0.0, -t, 0.0)); // B' = −τN
    assert_eq!(x.column(3).xyz(), Vector3::new(1.0, 0.0, 0.0)); // x' = T
    // the printed matrix gives B' = +τN (the opposite of the book's own B' = −τN)
    let book = book_frenet_generator(k, t);
    assert_eq!(book.column(2).xyz(), Vector3::new(0.0, t, 0.0));
    assert_eq!(book, frenet::frenet_generator(k, -t));
    // it equals the book's "u" form with u₁ = κ, u₂ = +τ (not −τ as printed)
    let u_form = |u1: f64, u2: f64| {
        Matrix4::new(
            0.0, -u1, 0.0, 1.0, u1, 0.0, -u2, 0.0, 0.0, u2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        )
    };
    assert_eq!(u_form(k, t), x);
    assert_ne!(u_form(k, -t), x);
    // Frenet = aircraft with roll rate τ, yaw rate κ, unit speed
    assert_eq!(x, book_aircraft(t, 0.0, k, 1.0));
}

#[test]
fn frenet_helix_matches_closed_form() {
    for &(k, t) in &[(1.0, 0.0), (0.7, 0.3), (0.2, 1.5), (2.0, -0.5)] {
        let g0 = helix_frame(k, t, 0.0);
        let s1 = 20.0;
        let traj = frenet::trajectory(&g0, |_| k, |_| t, 0.0, s1, 400).unwrap();
        for (s, g) in &traj {
            let exact = helix_frame(k, t, *s);
            assert!(
                (se3::to_matrix(g) - se3::to_matrix(&exact)).amax() < 1e-12,
                "κ = {k}, τ = {t}, s = {s}"
            );
        }
        // radius and pitch of the helix
        let h = frenet::helix(k, t).unwrap();
        let c = k.hypot(t);
        let one_turn = 2.0 * PI / c;
        let end = frenet::integrate(&g0, |_| k, |_| t, 0.0, one_turn, 64).unwrap();
        let rise = end.translation.vector.z - g0.translation.vector.z;
        assert!((rise - h.pitch).abs() < 1e-12);
        for (_, g) in &traj {
            let p = g.translation.vector;
            assert!((p.x.hypot(p.y) - h.radius).abs() < 1e-12);
        }
        assert!((h.radius - k / (k * k + t * t)).abs() < 1e-16);
        assert!((h.pitch - 2.0 * PI * t / (k * k + t * t)).abs() < 1e-15);
    }
    assert!(is_domain(&frenet::helix(0.0, 0.0).unwrap_err()));
    assert!(is_invalid_parameter(
        &frenet::helix(f64::NAN, 1.0).unwrap_err()
    ));
}

#[test]
fn frenet_book_generator_gives_wrong_handedness() {
    // with the printed X a positive torsion produces a left-handed helix (z decreasing for the
    // frame of helix_frame), i.e. torsion −τ
    let (k, t) = (0.7, 0.3);
    let g0 = helix_frame(k, t, 0.0);
    let x_book = se3::vee(&book_frenet_generator(k, t));
    let g = lie_group::integrate(&g0, |_| x_book, 0.0, 10.0, 200).unwrap();
    let exact = helix_frame(k, t, 10.0);
    assert!((g.translation.vector - exact.translation.vector).norm() > 0.5);
    let g_right = frenet::integrate(&g0, |_| k, |_| t, 0.0, 10.0, 200).unwrap();
    assert!((g_right.translation.vector - exact.translation.vector).norm() < 1e-12);
}

#[test]
fn frenet_straight_line() {
    let g0 = se3::exp(&Vector6::new(1.0, -2.0, 0.5, 0.3, 0.2, -0.9)).unwrap();
    let traj = frenet::trajectory(&g0, |_| 0.0, |_| 0.0, 0.0, 7.0, 13).unwrap();
    let f0 = frenet::FrenetFrame::from_se3(&g0);
    for (s, g) in &traj {
        let f = frenet::FrenetFrame::from_se3(g);
        assert!((f.position - (f0.position + f0.tangent * *s)).norm() < 1e-14);
        assert!(
            (f.tangent - f0.tangent).norm() < 1e-15 && (f.binormal - f0.binormal).norm() < 1e-15
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Variable κ(s), τ(s): the integrated frame stays orthonormal and right-handed, and
    /// finite differences along it satisfy x' = T, T' = κN, N' = −κT + τB, B' = −τN — and not
    /// the book's N' = κT + τB.
    #[test]
    fn frenet_equations_hold_along_variable_curves(c in prop::array::uniform6(-1.0..1.0f64)) {
        let kappa = move |s: f64| 1.0 + 0.5 * c[0] + 0.4 * (c[1] * 3.0 * s).sin();
        let tau = move |s: f64| c[2] + 0.5 * (c[3] * 2.0 * s + c[4]).cos();
        let g0 = se3::exp(&Vector6::new(c[5], 0.0, 1.0, c[0], c[1], c[2])).unwrap();
        let (s1, n) = (6.0, 6000);
        let h = s1 / f64::from(n);
        let traj = frenet::trajectory(&g0, kappa, tau, 0.0, s1, n as usize).unwrap();
        let mut book_residual: f64 = 0.0;
        for k in (1..n as usize).step_by(37) {
            let (fa, fm, fb) = (
                frenet::FrenetFrame::from_se3(&traj[k - 1].1),
                frenet::FrenetFrame::from_se3(&traj[k].1),
                frenet::FrenetFrame::from_se3(&traj[k + 1].1),
            );
            let s = traj[k].0;
            let d = |a: Vector3<f64>, b: Vector3<f64>| (b - a) / (2.0 * h);
            let (kk, tt) = (kappa(s), tau(s));
            prop_assert!((d(fa.position, fb.position) - fm.tangent).norm() < 1e-5);
            prop_assert!((d(fa.tangent, fb.tangent) - fm.normal * kk).norm() < 1e-5);
            prop_assert!((d(fa.normal, fb.normal) - (fm.binormal * tt - fm.tangent * kk)).norm() < 1e-5);
            prop_assert!((d(fa.binormal, fb.binormal) + fm.normal * tt).norm() < 1e-5);
            book_residual = book_residual.max((d(fa.normal, fb.normal) - (fm.binormal * tt + fm.tangent * kk)).norm());
            let r = Matrix3::from_columns(&[fm.tangent, fm.normal, fm.binormal]);
            prop_assert!(orthonormality_defect(&r) < 1e-14);
            prop_assert!((fm.tangent.cross(&fm.normal) - fm.binormal).norm() < 1e-14);
        }
        prop_assert!(book_residual > 0.1, "book N' = κT + τB should fail: {}", book_residual);
    }
}

// ---------------------------------------------------------------------------------------------
// other chapter-1 statements

/// §1.4.2 prints the Jacobi identity as [A,[B,C]] + [B,[A,C]] + [C,[A,B]] = 0; the correct
/// (cyclic) form is [A,[B,C]] + [B,[C,A]] + [C,[A,B]] = 0. Checked on so(3) and se(3).
#[test]
fn jacobi_identity_book_form_is_misprinted() {
    let br = |a: &Matrix4<f64>, b: &Matrix4<f64>| a * b - b * a;
    let a = se3::hat(&Vector6::new(0.1, 0.2, 0.3, 1.0, -0.5, 0.2));
    let b = se3::hat(&Vector6::new(-0.4, 0.0, 1.0, 0.3, 0.8, -1.1));
    let c = se3::hat(&Vector6::new(0.7, -0.6, 0.2, -0.2, 0.4, 0.9));
    let cyclic = br(&a, &br(&b, &c)) + br(&b, &br(&c, &a)) + br(&c, &br(&a, &b));
    assert!(cyclic.amax() < 1e-15);
    let book = br(&a, &br(&b, &c)) + br(&b, &br(&a, &c)) + br(&c, &br(&a, &b));
    assert!(book.amax() > 0.1);
}
