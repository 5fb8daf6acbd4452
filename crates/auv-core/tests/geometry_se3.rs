//! Tests of `auv_core::geometry::se3`: hat/vee, exp and log against the matrix exponential,
//! and the group operations against homogeneous matrices.

mod common;

use std::f64::consts::PI;

use auv_core::geometry::{MANIFOLD_TOLERANCE, Se3, se3};
use common::geometry::{is_domain, is_invalid_parameter, rotvec_below, se3_element, vec3, vec6};
use nalgebra::{Isometry3, Matrix4, Point3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;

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
