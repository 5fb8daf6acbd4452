//! Tests of `auv_core::geometry::lie_group`: the book's Lie-group systems (aircraft, unicycle,
//! §1.3.1), brackets, and the RKMK4 integrator (order four, staying on the group); and the
//! book's misprinted Jacobi identity (§1.4.2).

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use auv_core::Error;
use auv_core::geometry::{LieGroup, Se2, Se3, euler, frenet, lie_group, se2, se3, so3};
use common::geometry::{
    book_aircraft, is_invalid_parameter, omega_of, orthonormality_defect, rot3_of, se2_element,
    se3_element, vec6,
};
use nalgebra::{
    Isometry2, Isometry3, Matrix2, Matrix3, Matrix4, Point2, UnitQuaternion, Vector2, Vector3,
    Vector6,
};
use proptest::prelude::*;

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
