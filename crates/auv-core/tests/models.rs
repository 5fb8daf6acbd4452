//! Models: the unicycle (2.17), the car (2.19) and the AUV kinematics (3.6–3.13).

mod common;

use auv_core::models::{AuvKinematic, Car, DriftlessSystem, Pfaffian, Unicycle};
use auv_core::scalar::Dual;
use auv_core::{Error, SingularityKind};
use common::{body_input, regular_state, rotation_zyx};
use nalgebra::{Matrix3, Rotation3, Vector2, Vector3, Vector4, Vector6};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

proptest! {
    #[test]
    fn unicycle_constraint_annihilates_inputs(th in -7.0..7.0f64, x in -5.0..5.0f64) {
        let q = Vector3::new(x, -x, th);
        let ag = Unicycle.constraint_matrix(&q).unwrap() * Unicycle.input_matrix(&q).unwrap();
        prop_assert!(ag.norm() < 1e-15, "A·G = {ag}");
    }

    #[test]
    fn car_constraints_annihilate_inputs(th in -7.0..7.0f64, phi in -1.5..1.5f64, l in 0.1..5.0f64) {
        let car = Car::new(l).unwrap();
        let q = Vector4::new(1.0, 2.0, th, phi);
        let ag = car.constraint_matrix(&q).unwrap() * car.input_matrix(&q).unwrap();
        prop_assert!(ag.norm() < 1e-13, "A·G = {ag}");
    }

    #[test]
    fn auv_constraints_annihilate_inputs(q in regular_state()) {
        let ag = AuvKinematic.constraint_matrix(&q).unwrap() * AuvKinematic.input_matrix(&q).unwrap();
        prop_assert!(ag.norm() < 1e-14, "A·G = {ag}");
    }

    /// The constraint rows are unit vectors (columns s, a of R) orthogonal to the velocity
    /// direction: A has full row rank 2, so the null space of A is exactly span G (dim 4).
    #[test]
    fn auv_constraint_matrix_has_rank_two(q in regular_state()) {
        let a = AuvKinematic.constraint_matrix(&q).unwrap();
        let gram = a * a.transpose();
        prop_assert!((gram - nalgebra::Matrix2::identity()).norm() < 1e-14);
        let g = AuvKinematic.input_matrix(&q).unwrap();
        prop_assert_eq!(g.rank(1e-12), 4);
    }

    /// The translational part is ṗ = R·[v_x, 0, 0] (eq. 3.3) with R = Rz(ψ)Ry(θ)Rx(φ).
    #[test]
    fn auv_translation_is_rotated_surge(q in regular_state(), v in body_input()) {
        let qdot = AuvKinematic.velocity(&q, &v).unwrap();
        let r = Rotation3::from_euler_angles(q[3], q[4], q[5]);
        let pdot = r * Vector3::new(v[0], 0.0, 0.0);
        prop_assert!((qdot.fixed_rows::<3>(0) - pdot).norm() < 1e-14);
    }

    /// The rotational part is Ṙ = R·S(ω) (eq. 3.4): differentiating R(η(t)) along η̇ = J₂(η)ω
    /// with dual numbers reproduces R·S(ω) exactly.
    #[test]
    fn auv_euler_rates_reproduce_body_rotation(q in regular_state(), v in body_input()) {
        let qdot = AuvKinematic.velocity(&q, &v).unwrap();
        let d = |i: usize| Dual::new(q[i], qdot[i]);
        let r = rotation_zyx(d(3), d(4), d(5));
        let rdot = Matrix3::from_fn(|i, j| r[i][j].eps);
        let rm = Matrix3::from_fn(|i, j| r[i][j].re);
        let s = Vector3::new(v[1], v[2], v[3]).cross_matrix();
        prop_assert!((rdot - rm * s).norm() < 1e-12, "Ṙ − R S(ω) = {}", rdot - rm * s);
    }

    /// Near θ = ±π/2 the model returns the typed gimbal-lock error, never NaN or a panic.
    #[test]
    fn auv_gimbal_lock_is_a_typed_error(off in -5e-10..5e-10f64, sign in prop::bool::ANY, phi in -3.0..3.0f64) {
        let th = if sign { FRAC_PI_2 } else { -FRAC_PI_2 } + off;
        let q = Vector6::new(0.0, 0.0, 0.0, phi, th, 0.3);
        match AuvKinematic.input_matrix(&q) {
            Err(Error::Singularity(e)) => {
                prop_assert_eq!(e.kind, SingularityKind::PitchGimbalLock);
                prop_assert!(e.value.abs() < 1e-9);
            }
            other => prop_assert!(false, "expected gimbal lock, got {other:?}"),
        }
        prop_assert!(AuvKinematic.velocity(&q, &Vector4::new(1.0, 0.0, 1.0, 0.0)).is_err());
    }
}

#[test]
fn auv_input_fields_match_equation_3_12_at_a_sample_state() {
    let (phi, th, psi) = (0.3f64, -0.7f64, 2.1f64);
    let q = Vector6::new(1.0, 2.0, 3.0, phi, th, psi);
    let g = AuvKinematic.input_matrix(&q).unwrap();
    let expect = [
        [
            th.cos() * psi.cos(),
            th.cos() * psi.sin(),
            -th.sin(),
            0.0,
            0.0,
            0.0,
        ],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [
            0.0,
            0.0,
            0.0,
            phi.sin() * th.tan(),
            phi.cos(),
            phi.sin() / th.cos(),
        ],
        [
            0.0,
            0.0,
            0.0,
            phi.cos() * th.tan(),
            -phi.sin(),
            phi.cos() / th.cos(),
        ],
    ];
    for (j, col) in expect.iter().enumerate() {
        for (i, e) in col.iter().enumerate() {
            assert!(
                (g[(i, j)] - e).abs() < 1e-15,
                "G[{i},{j}] = {} ≠ {e}",
                g[(i, j)]
            );
        }
    }
    // The generic (dual-number capable) fields and the hand-written f64 matrix agree.
    let generic = AuvKinematic.input_fields(&q.data.0[0]);
    for j in 0..4 {
        for i in 0..6 {
            assert_eq!(generic[j][i], g[(i, j)]);
        }
    }
}

#[test]
fn unicycle_and_car_velocities() {
    let v = Unicycle
        .velocity(&Vector3::new(0.0, 0.0, FRAC_PI_2), &Vector2::new(2.0, -1.0))
        .unwrap();
    assert!((v - Vector3::new(0.0, 2.0, -1.0)).norm() < 1e-15);
    let car = Car::new(2.0).unwrap();
    let v = car
        .velocity(&Vector4::new(0.0, 0.0, 0.0, 0.5), &Vector2::new(1.0, 0.2))
        .unwrap();
    assert!((v - Vector4::new(1.0, 0.0, 0.5f64.tan() / 2.0, 0.2)).norm() < 1e-15);
}

#[test]
fn invalid_inputs_are_typed_errors() {
    for l in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Car::new(l),
            Err(Error::InvalidParameter {
                name: "wheelbase",
                ..
            })
        ));
    }
    let car = Car::new(1.0).unwrap();
    match car.input_matrix(&Vector4::new(0.0, 0.0, 0.0, FRAC_PI_2)) {
        Err(Error::Singularity(e)) => assert_eq!(e.kind, SingularityKind::SteeringJammed),
        other => panic!("expected a jammed car, got {other:?}"),
    }
    let nan_q = Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        AuvKinematic.input_matrix(&nan_q),
        Err(Error::InvalidParameter { name: "q", .. })
    ));
    let q = Vector6::zeros();
    let bad_v = Vector4::new(1.0, f64::INFINITY, 0.0, 0.0);
    assert!(matches!(
        AuvKinematic.velocity(&q, &bad_v),
        Err(Error::InvalidParameter { name: "v", .. })
    ));
    assert!(AuvKinematic.constraint_matrix(&nan_q).is_err());
    let msg = AuvKinematic
        .input_matrix(&Vector6::new(0.0, 0.0, 0.0, 0.0, FRAC_PI_2, 0.0))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("gimbal lock") && msg.contains("cos θ"),
        "{msg}"
    );
}
