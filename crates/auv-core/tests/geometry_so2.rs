//! Tests of `auv_core::geometry::so2`: planar rotations R(θ) (§1.2), their validation and the
//! principal angle.

mod common;

use std::f64::consts::PI;

use auv_core::geometry::{MANIFOLD_TOLERANCE, so2};
use common::geometry::{is_domain, is_invalid_parameter};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;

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
