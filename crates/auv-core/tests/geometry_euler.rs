//! Tests of `auv_core::geometry::euler`: R = Rz(ψ)Ry(θ)Rx(φ) and the Euler-rate map J₂(η) of
//! eqs. (3.1)–(3.5), gimbal lock, and the misprint in the book's eq. (3.2).

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use auv_core::geometry::{euler, lie_group, se3, so3};
use auv_core::{Error, SingularityKind};
use common::geometry::{
    is_invalid_parameter, omega_of, orthonormality_defect, rot3_of, unit_quaternion, vec3,
};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Euler angles away from gimbal lock: |θ| ≤ π/2 − margin.
fn eta_away(margin: f64) -> impl Strategy<Value = Vector3<f64>> {
    (
        -PI..PI,
        -(FRAC_PI_2 - margin)..(FRAC_PI_2 - margin),
        -PI..PI,
    )
        .prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn is_gimbal_lock(e: &Error) -> bool {
    matches!(e, Error::Singularity(s) if s.kind == SingularityKind::PitchGimbalLock && s.value.is_finite())
}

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
