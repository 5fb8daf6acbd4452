//! Tests of `auv_core::geometry::frenet`: the Frenet–Serret frame and equations (§1.3.1),
//! including the book's generator of the wrong handedness.

mod common;

use std::f64::consts::PI;

use auv_core::geometry::{MANIFOLD_TOLERANCE, Se3, frenet, lie_group, se3};
use common::geometry::{book_aircraft, is_domain, is_invalid_parameter, orthonormality_defect};
use nalgebra::{
    Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use proptest::prelude::*;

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
