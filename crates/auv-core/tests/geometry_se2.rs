//! Tests of `auv_core::geometry::se2`: hat/vee, exp and log against the matrix exponential,
//! and the group operations against homogeneous matrices.

mod common;

use std::f64::consts::PI;

use auv_core::geometry::{MANIFOLD_TOLERANCE, Se2, se2};
use common::geometry::{is_domain, is_invalid_parameter, se2_element, vec3};
use nalgebra::{Matrix3, Point2, Vector3};
use proptest::prelude::*;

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
