//! Analysis: Lie brackets (3.16), the Lie-algebra rank condition (3.15) and the linearization
//! about a trajectory (3.17–3.18).

mod common;

use auv_core::analysis::{
    Bracket, InputCombination, InputField, VectorField, controllability, jacobian,
    lie_algebra_rank, linearize,
};
use auv_core::models::{AuvKinematic, Car, DriftlessSystem, Unicycle};
use auv_core::transforms::{ChainedSystem, PowerSystem};
use auv_core::{Error, SingularityKind};
use common::{body_input, regular_state};
use nalgebra::{Rotation3, SMatrix, SVector, Vector3, Vector4, Vector6};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

/// Central-difference Jacobian, for cross-checking the exact one.
fn fd_jacobian<const N: usize, F: VectorField<N>>(
    f: &F,
    q: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for k in 0..N {
        let h = 1e-6 * (1.0 + q[k].abs());
        let mut qp = *q;
        let mut qm = *q;
        qp[k] += h;
        qm[k] -= h;
        j.set_column(k, &((f.at(&qp) - f.at(&qm)) / (2.0 * h)));
    }
    j
}

/// A state at which the bracket check once failed with an absolute tolerance of
/// 1e-13: θ = −1.505, cos θ = 0.066, where the two products of the formula cancel (1.1e-13
/// between the sides, products of norm > 100, a bracket of norm 1).
#[test]
fn bracket_formula_holds_near_the_pitch_limit() {
    let q = Vector6::new(0.0, 0.0, 0.0, 0.2533619355543138, -1.505028810167545, 0.0);
    let (gi, gj) = (
        InputField::new(&AuvKinematic, 3),
        InputField::new(&AuvKinematic, 2),
    );
    let b = Bracket(gi, gj).at(&q);
    let (pj, pi) = (jacobian(&gj, &q) * gi.at(&q), jacobian(&gi, &q) * gj.at(&q));
    let d = (b - (pj - pi)).norm();
    let scale = 1.0 + pj.norm() + pi.norm();
    assert!(scale > 100.0, "the products cancel here: {scale}");
    assert!(d < 1e-14 * scale, "{d} against {scale}");
}

proptest! {
    #[test]
    fn exact_jacobian_matches_central_differences(q in regular_state(), v in body_input()) {
        let f = InputCombination::new(&AuvKinematic, &v);
        let exact = jacobian(&f, &q);
        let fd = fd_jacobian(&f, &q);
        prop_assert!((exact - fd).norm() < 1e-6 * (1.0 + exact.norm()), "{exact} vs {fd}");
    }

    /// [g₁, g₃] = a and [g₁, g₄] = −s: the body z and −y axes (third and second columns of R),
    /// as printed after eq. (3.16).
    #[test]
    fn auv_brackets_are_body_axes(q in regular_state()) {
        let g = |i| InputField::new(&AuvKinematic, i);
        let r = Rotation3::from_euler_angles(q[3], q[4], q[5]);
        let m = r.matrix();
        let b13 = Bracket(g(0), g(2)).at(&q);
        let b14 = Bracket(g(0), g(3)).at(&q);
        let a = Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]);
        let s = Vector3::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]);
        prop_assert!((b13.fixed_rows::<3>(0) - a).norm() < 1e-14);
        prop_assert!((b14.fixed_rows::<3>(0) + s).norm() < 1e-14);
        prop_assert!(b13.fixed_rows::<3>(3).norm() < 1e-14 && b14.fixed_rows::<3>(3).norm() < 1e-14);
    }

    /// A bracket is antisymmetric, and the nested dual numbers agree with a finite-difference
    /// bracket built from exact Jacobians.
    #[test]
    fn brackets_are_antisymmetric_and_match_jacobian_formula(q in regular_state(), i in 0usize..4, j in 0usize..4) {
        let (gi, gj) = (InputField::new(&AuvKinematic, i), InputField::new(&AuvKinematic, j));
        let b = Bracket(gi, gj).at(&q);
        let b_rev = Bracket(gj, gi).at(&q);
        prop_assert!((b + b_rev).norm() < 1e-14);
        let (pj, pi) = (jacobian(&gj, &q) * gi.at(&q), jacobian(&gi, &q) * gj.at(&q));
        // Relative to the two products, not to their difference: near |θ| = π/2 − 0.05 they
        // reach 1/cos²θ ≈ 400 and cancel to a bracket of order 1, so the two sides (nested
        // duals, a product of Jacobians) differ by a few ulps of the products.
        let scale = 1.0 + pj.norm() + pi.norm();
        prop_assert!(
            (b - (pj - pi)).norm() < 1e-14 * scale,
            "{} against {scale}", (b - (pj - pi)).norm()
        );
        // A length-3 bracket against central differences of the exact length-2 bracket.
        let inner = Bracket(gi, gj);
        let outer = Bracket(InputField::new(&AuvKinematic, 0), inner).at(&q);
        let fd = fd_jacobian(&inner, &q) * AuvKinematic.input_matrix(&q).unwrap().column(0)
            - jacobian(&InputField::new(&AuvKinematic, 0), &q) * inner.at(&q);
        prop_assert!((outer - fd).norm() < 1e-6 * (1.0 + outer.norm()));
    }

    /// The LARC (3.15): rank 6 everywhere away from θ = ±π/2, with brackets of length two.
    #[test]
    fn auv_satisfies_the_lie_algebra_rank_condition(q in regular_state()) {
        let r = lie_algebra_rank(&AuvKinematic, &q, 2).unwrap();
        prop_assert!(r.is_full_rank());
        prop_assert_eq!(r.basis.clone(), vec!["g1", "g2", "g3", "g4", "[g1, g3]", "[g1, g4]"]);
        prop_assert!(r.basis_singular_values[5] > 1e-3, "{:?}", r.basis_singular_values);
        // Without brackets only the 4 input directions (the point linearization 3.14).
        prop_assert_eq!(lie_algebra_rank(&AuvKinematic, &q, 1).unwrap().rank, 4);
    }

    /// Along a straight-line reference (constant orientation, v_d = [v, 0, 0, 0]) the
    /// linearization (3.18) is controllable iff v ≠ 0.
    #[test]
    fn straight_line_linearization_is_controllable_when_moving(q in regular_state(), v in 0.05..3.0f64) {
        let lin = linearize(&AuvKinematic, &q, &Vector4::new(v, 0.0, 0.0, 0.0)).unwrap();
        prop_assert_eq!(lin.controllability().rank, 6);
        let stopped = linearize(&AuvKinematic, &q, &Vector4::zeros()).unwrap();
        prop_assert_eq!(stopped.controllability().rank, 4);
    }

    /// A(t) of (3.18), block by block, against the analytic derivatives of G(q)v.
    #[test]
    fn linearization_matches_analytic_blocks(q in regular_state(), v in body_input()) {
        let lin = linearize(&AuvKinematic, &q, &v).unwrap();
        let (sf, cf) = q[3].sin_cos();
        let (st, ct) = q[4].sin_cos();
        let (sp, cp) = q[5].sin_cos();
        let tt = st / ct;
        let (v1, v3, v4) = (v[0], v[2], v[3]);
        #[rustfmt::skip]
        let a1 = nalgebra::Matrix3::new(
            0.0, -cp * st * v1, -sp * ct * v1,
            0.0, -sp * st * v1,  cp * ct * v1,
            0.0, -ct * v1,       0.0,
        );
        #[rustfmt::skip]
        let a2 = nalgebra::Matrix3::new(
            cf * tt * v3 - sf * tt * v4, (sf * v3 + cf * v4) / (ct * ct), 0.0,
            -sf * v3 - cf * v4,           0.0,                              0.0,
            (cf * v3 - sf * v4) / ct,     (sf * v3 + cf * v4) * tt / ct,    0.0,
        );
        prop_assert!(lin.a.fixed_view::<6, 3>(0, 0).norm() == 0.0);
        prop_assert!((lin.a.fixed_view::<3, 3>(0, 3) - a1).norm() < 1e-13);
        prop_assert!((lin.a.fixed_view::<3, 3>(3, 3) - a2).norm() < 1e-12 * (1.0 + a2.norm()));
        prop_assert_eq!(lin.b, AuvKinematic.input_matrix(&q).unwrap());
    }
}

#[test]
fn unicycle_car_chained_and_power_forms_are_controllable() {
    let r = lie_algebra_rank(&Unicycle, &Vector3::new(1.0, 2.0, 0.7), 2).unwrap();
    assert_eq!(r.rank, 3);
    assert_eq!(r.basis, ["g1", "g2", "[g1, g2]"]);
    let car = Car::new(1.5).unwrap();
    let q = Vector4::new(0.0, 0.0, 0.3, -0.2);
    assert_eq!(lie_algebra_rank(&car, &q, 2).unwrap().rank, 3);
    let r = lie_algebra_rank(&car, &q, 3).unwrap();
    assert_eq!(r.rank, 4);
    assert_eq!(r.basis.last().map(String::as_str), Some("[g1, [g1, g2]]"));
    let x = Vector6::new(0.1, -0.2, 0.3, 0.4, -0.5, 0.6);
    assert!(
        lie_algebra_rank(&ChainedSystem, &x, 2)
            .unwrap()
            .is_full_rank()
    );
    assert!(
        lie_algebra_rank(&PowerSystem, &x, 2)
            .unwrap()
            .is_full_rank()
    );
}

#[test]
fn rank_condition_rejects_singular_states_and_bad_lengths() {
    let q = Vector6::new(0.0, 0.0, 0.0, 0.1, FRAC_PI_2, 0.0);
    match lie_algebra_rank(&AuvKinematic, &q, 2) {
        Err(Error::Singularity(e)) => assert_eq!(e.kind, SingularityKind::PitchGimbalLock),
        other => panic!("expected gimbal lock, got {other:?}"),
    }
    for bad in [0, 5] {
        assert!(matches!(
            lie_algebra_rank(&AuvKinematic, &Vector6::zeros(), bad),
            Err(Error::InvalidParameter {
                name: "max_length",
                ..
            })
        ));
    }
    assert!(
        linearize(
            &AuvKinematic,
            &Vector6::zeros(),
            &Vector4::new(f64::NAN, 0.0, 0.0, 0.0)
        )
        .is_err()
    );
}

#[test]
fn kalman_matrix_of_a_double_integrator() {
    let a = nalgebra::Matrix2::new(0.0, 1.0, 0.0, 0.0);
    let b = nalgebra::Vector2::new(0.0, 1.0);
    let r = controllability(&a, &b);
    assert_eq!(r.rank, 2);
    assert_eq!(
        r.matrix,
        nalgebra::DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0])
    );
    let r = controllability(&a, &nalgebra::Vector2::new(1.0, 0.0));
    assert_eq!(r.rank, 1);
}

#[test]
fn bracket_labels_and_index_checks() {
    let g1 = InputField::new(&AuvKinematic, 0);
    let g3 = InputField::new(&AuvKinematic, 2);
    assert_eq!(Bracket(g3, Bracket(g1, g3)).label(), "[g3, [g1, g3]]");
    assert!(InputField::<_, 4>::try_new::<6>(&AuvKinematic, 4).is_err());
    assert!(InputField::<_, 4>::try_new::<6>(&AuvKinematic, 3).is_ok());
}
