//! References from flat outputs (book §4.2, eqs. 4.1–4.10).

mod common;

use auv_core::models::{AuvKinematic, DriftlessSystem};
use auv_core::reference::{FlatFn, FlatOutputs, FlatTrajectory, Helix, Sinusoid, StraightLine};
use auv_core::transforms::{chained_dynamics, to_chained};
use auv_core::{Error, SingularityKind};
use common::{rel_diff, rotation_zyx};
use nalgebra::{Vector3, Vector4, Vector6};
use proptest::prelude::*;
use std::f64::consts::PI;

fn trajectories() -> Vec<(&'static str, Box<dyn FlatTrajectory>)> {
    vec![
        ("book sinusoid", Box::new(Sinusoid::book())),
        (
            "sinusoid",
            Box::new(Sinusoid::new(0.7, 1.3, -0.8, Vector3::new(1.0, -2.0, 3.0)).unwrap()),
        ),
        (
            "line",
            Box::new(
                StraightLine::new(Vector3::new(0.0, 1.0, 2.0), Vector3::new(1.5, -0.4, 0.3))
                    .unwrap(),
            ),
        ),
        (
            "helix",
            Box::new(Helix::new(2.0, 0.8, 1.2, Vector3::new(0.0, 0.0, 5.0)).unwrap()),
        ),
    ]
}

/// Eqs. (4.8)–(4.9): the book's sinusoid gives x_d = [t, aω cos ωt, a sin ωt, 0, 1, 0] and
/// u_d = [1, −aω² sin ωt, 0, 0].
#[test]
fn book_sinusoid_reference_is_equation_4_8_and_4_9() {
    let (a, w) = (1.0f64, PI);
    for t in [0.0, 0.3, 1.7, 4.2, 9.9] {
        let r = Sinusoid::book().reference_point(t).unwrap();
        let x = Vector6::new(t, a * w * (w * t).cos(), a * (w * t).sin(), 0.0, 1.0, 0.0);
        let u = Vector4::new(1.0, -a * w * w * (w * t).sin(), 0.0, 0.0);
        assert!(
            (r.x - x).norm() < 1e-14 && (r.u - u).norm() < 1e-14,
            "t = {t}: {r:?}"
        );
    }
}

proptest! {
    /// The chained reference satisfies the chained system (4.1): ẋ_d = f(x_d, u_d), by a central
    /// difference in time; and the original reference satisfies the vehicle kinematics
    /// q̇_d = G(q_d) v_d.
    #[test]
    fn references_are_feasible(t in 0.0..10.0f64, k in 0usize..4) {
        let (name, traj) = &trajectories()[k];
        let h = 1e-5;
        let r = traj.reference_point(t).unwrap();
        let rp = traj.reference_point(t + h).unwrap();
        let rm = traj.reference_point(t - h).unwrap();
        let xdot = (rp.x - rm.x) / (2.0 * h);
        prop_assert!(rel_diff(xdot.as_slice(), chained_dynamics(&r.x, &r.u).as_slice()) < 1e-8, "{name}");
        let qdot = (rp.q - rm.q) / (2.0 * h);
        let g = AuvKinematic.velocity(&r.q, &r.v).unwrap();
        prop_assert!(rel_diff(qdot.as_slice(), g.as_slice()) < 1e-8, "{name}: {qdot} vs {g}");
        // q_d and x_d are the same point in the two coordinate systems.
        prop_assert!(rel_diff(to_chained(&r.q).unwrap().as_slice(), r.x.as_slice()) < 1e-13);
    }
}

/// Eq. (4.4) prints φ_d = cot⁻¹(cot θ_d / sin ψ_d + tan ψ_d / sin θ_d). From x₆ = tan(φ/2 + β),
/// the roll is φ_d = 2 atan(x_d6) + 2 atan(tan(ψ_d/2) tan(θ_d/2)); the printed expression, which
/// does not even depend on x_d6, gives x₆(q_d) ≠ x_d6: for x_d6 = 0 on a helix (θ_d ≠ 0), and for
/// any x_d6 ≠ 0, even on the book's planar sinusoid (θ_d = 0, where it evaluates to 0). ψ_d and
/// θ_d of (4.4) are right.
#[test]
fn erratum_eq_4_4_roll_reference() {
    let helix = Helix::new(2.0, 0.8, 1.2, Vector3::zeros()).unwrap();
    for t in [0.4, 1.1, 2.5, 3.3] {
        let f = helix.flat_outputs(t).unwrap();
        let r = f.reference_point(t).unwrap();
        let (th, psi) = (r.q[4], r.q[5]);
        assert!((psi - (f.rate[1] / f.rate[0]).atan()).abs() < 1e-14);
        assert!((th + (f.rate[2] * psi.cos() / f.rate[0]).atan()).abs() < 1e-14);
        let ours = 2.0 * ((psi / 2.0).tan() * (th / 2.0).tan()).atan();
        assert!((r.q[3] - ours).abs() < 1e-14);
        let x6 = |phi: f64| {
            let m = rotation_zyx(phi, th, psi);
            (m[2][1] - m[1][2]) / (1.0 + m[0][0] + m[1][1] + m[2][2])
        };
        assert!(x6(ours).abs() < 1e-14);
        let printed = (1.0 / (1.0 / th.tan() / psi.sin() + psi.tan() / th.sin())).atan();
        assert!(
            x6(printed).abs() > 1e-2,
            "printed φ_d should miss x₆ = 0 at t = {t}"
        );
    }
    // A rolling reference: the book's sinusoid with x_d6 = 0.3 sin t.
    let rolling = FlatFn::new(|t: f64| {
        let pi = std::f64::consts::PI;
        FlatOutputs::new(
            Vector4::new(t, (pi * t).sin(), 1.0, 0.3 * t.sin()),
            Vector4::new(1.0, pi * (pi * t).cos(), 0.0, 0.3 * t.cos()),
            Vector4::new(0.0, -pi * pi * (pi * t).sin(), 0.0, -0.3 * t.sin()),
        )
    });
    for t in [0.4, 1.1, 2.5] {
        let r = rolling.reference_point(t).unwrap();
        let (phi, th, psi) = (r.q[3], r.q[4], r.q[5]);
        let x6 = |phi: f64| {
            let m = rotation_zyx(phi, th, psi);
            (m[2][1] - m[1][2]) / (1.0 + m[0][0] + m[1][1] + m[2][2])
        };
        let x_d6 = 0.3 * t.sin();
        let ours = 2.0 * x_d6.atan() + 2.0 * ((psi / 2.0).tan() * (th / 2.0).tan()).atan();
        assert!((phi - ours).abs() < 1e-14 && (x6(phi) - x_d6).abs() < 1e-14);
        let printed = (1.0 / (1.0 / th.tan() / psi.sin() + psi.tan() / th.sin())).atan();
        assert!(printed.abs() < 1e-15, "θ_d = 0: the printed roll is 0");
        assert!(
            (x6(printed) - x_d6).abs() > 0.1,
            "printed φ_d misses x_d6 at t = {t}"
        );
    }
}

/// Eq. (4.5): v_d1 = u_d1/r₁₁ (= √(ẋ² + ẏ² + ż²) for ẋ_d > 0 only: the sign is ẋ_d's,
/// `errata_chapter4.rs`), v_d3 = −r₁₁(r₂₃u_d2 + r₃₃u_d3) and v_d4 = r₁₁(r₂₂u_d2 + r₃₂u_d3) are
/// right (unlike the inverse printed after 3.25).
#[test]
fn equation_4_5_speeds_and_rates() {
    let helix = Helix::new(2.0, 0.8, 1.2, Vector3::zeros()).unwrap();
    for t in [0.4, 1.1, 2.5] {
        let f = helix.flat_outputs(t).unwrap();
        let r = f.reference_point(t).unwrap();
        let m = rotation_zyx(r.q[3], r.q[4], r.q[5]);
        assert!((r.v[0] - f.rate.fixed_rows::<3>(0).norm()).abs() < 1e-13);
        assert!((r.v[2] + m[0][0] * (m[1][2] * r.u[1] + m[2][2] * r.u[2])).abs() < 1e-13);
        assert!((r.v[3] - m[0][0] * (m[1][1] * r.u[1] + m[2][1] * r.u[2])).abs() < 1e-13);
    }
}

#[test]
fn stopped_reference_is_a_typed_error_with_time() {
    // Stops at t = 1: x = t − t²/2, ẋ = 1 − t.
    let stop = FlatFn::new(|t: f64| {
        FlatOutputs::new(
            Vector4::new(t - t * t / 2.0, 0.0, 0.0, 0.0),
            Vector4::new(1.0 - t, 0.0, 0.0, 0.0),
            Vector4::new(-1.0, 0.0, 0.0, 0.0),
        )
    });
    assert!(stop.reference_point(0.5).is_ok());
    match stop.reference_point(1.0) {
        Err(Error::Singularity(e)) => {
            assert_eq!(e.kind, SingularityKind::StoppedReference);
            assert_eq!(e.t, Some(1.0));
            assert!(e.to_string().contains("u_d1"), "{e}");
        }
        other => panic!("expected a stopped reference, got {other:?}"),
    }
    let nan = FlatFn::new(|_| {
        FlatOutputs::new(
            Vector4::repeat(f64::NAN),
            Vector4::zeros(),
            Vector4::zeros(),
        )
    });
    assert!(matches!(
        nan.reference_point(0.0),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn trajectory_parameters_are_validated() {
    assert!(matches!(
        Sinusoid::new(1.0, PI, 0.0, Vector3::zeros()),
        Err(Error::InvalidParameter { name: "speed", .. })
    ));
    assert!(matches!(
        Sinusoid::new(f64::NAN, PI, 1.0, Vector3::zeros()),
        Err(Error::InvalidParameter {
            name: "amplitude",
            ..
        })
    ));
    assert!(StraightLine::new(Vector3::zeros(), Vector3::new(0.0, 1.0, 0.0)).is_err());
    assert!(matches!(
        Helix::new(-1.0, 1.0, 1.0, Vector3::zeros()),
        Err(Error::InvalidParameter { name: "radius", .. })
    ));
    assert!(Helix::new(1.0, 1.0, 1.0, Vector3::new(0.0, f64::INFINITY, 0.0)).is_err());
}

/// Eq. (4.5), v_d2 (parenthesised as `[(1 + tr R)u_d4 − r₁₂v_d3 − r₁₃v_d4]/(1 + r₁₁)`) is right,
/// including a rolling reference (ẋ_d6 ≠ 0): it is the inverse of the corrected u₄.
#[test]
fn equation_4_5_roll_rate() {
    let rolling = FlatFn::new(|t: f64| {
        FlatOutputs::new(
            Vector4::new(
                1.1 * t,
                0.5 * t.sin(),
                0.3 * (0.7 * t).cos(),
                0.4 * (0.9 * t).sin(),
            ),
            Vector4::new(
                1.1,
                0.5 * t.cos(),
                -0.21 * (0.7 * t).sin(),
                0.36 * (0.9 * t).cos(),
            ),
            Vector4::new(
                0.0,
                -0.5 * t.sin(),
                -0.147 * (0.7 * t).cos(),
                -0.324 * (0.9 * t).sin(),
            ),
        )
    });
    for t in [0.4, 1.1, 2.5, 5.0] {
        let r = rolling.reference_point(t).unwrap();
        assert!(r.u[3].abs() > 0.05);
        let m = rotation_zyx(r.q[3], r.q[4], r.q[5]);
        let trace = m[0][0] + m[1][1] + m[2][2];
        let printed =
            ((1.0 + trace) * r.u[3] - m[0][1] * r.v[2] - m[0][2] * r.v[3]) / (1.0 + m[0][0]);
        assert!(
            (r.v[1] - printed).abs() < 1e-12,
            "t = {t}: {} vs {printed}",
            r.v[1]
        );
    }
}

/// Feeding v_d(t) through the vehicle kinematics from q_d(0) reproduces q_d(t) to integration
/// tolerance (the reference is feasible for the real vehicle, not only for the chained form).
#[test]
fn reference_inputs_reproduce_the_reference_states() {
    use auv_core::integrate::{SolveOptions, solve_ivp};
    for (name, traj) in trajectories() {
        let q0 = traj.reference_point(0.0).unwrap().q;
        let t_eval: Vec<f64> = (0..=50).map(|i| 0.2 * i as f64).collect();
        let opts = SolveOptions::default()
            .rtol(1e-10)
            .atol(1e-12)
            .t_eval(t_eval);
        let rhs = |t: f64, q: &Vector6<f64>| {
            let v = traj.reference_point(t)?.v;
            AuvKinematic.velocity(q, &v)
        };
        let sol = solve_ivp(rhs, (0.0, 10.0), q0, &opts, &mut []).unwrap();
        for (t, q) in sol.t.iter().zip(&sol.y) {
            let qd = traj.reference_point(*t).unwrap().q;
            let mut e = q - qd;
            for i in 3..6 {
                e[i] = auv_core::geometry::so2::wrap_angle(e[i]);
            }
            assert!(e.norm() < 1e-7, "{name}, t = {t}: |q − q_d| = {}", e.norm());
        }
    }
}

/// `forward_speed` (read by the stopped-reference event at every accepted step) is the rate of
/// the first flat output, bit for bit, for every built-in trajectory and for the trait's
/// default (a closure reference).
#[test]
fn forward_speed_is_the_first_flat_rate() {
    let mut all = trajectories();
    all.push((
        "closure",
        Box::new(FlatFn::new(|t: f64| {
            FlatOutputs::new(
                Vector4::new(t * t, 0.0, 0.0, 0.0),
                Vector4::new(2.0 * t + 0.5, 0.0, 0.0, 0.0),
                Vector4::new(2.0, 0.0, 0.0, 0.0),
            )
        })),
    ));
    for (name, r) in &all {
        for i in 0..2000 {
            let t = -50.0 + 0.0731 * f64::from(i);
            let rate = r.flat_outputs(t).unwrap().rate[0];
            let speed = r.forward_speed(t).unwrap();
            assert_eq!(speed.to_bits(), rate.to_bits(), "{name} at t = {t}");
        }
    }
}

proptest! {
    /// `q − q_d` with the angle errors wrapped: positions subtract plainly, each angle error
    /// lies in (−π, π] and differs from the plain difference by a whole number of turns.
    #[test]
    fn configuration_error_wraps_the_angles(
        q in proptest::array::uniform6(-20.0f64..20.0),
        qd in proptest::array::uniform6(-20.0f64..20.0),
        t in 0.0f64..10.0,
    ) {
        let (q, qd) = (Vector6::from(q), Vector6::from(qd));
        let flat = FlatOutputs::new(Vector4::new(t, 0.0, 0.0, 0.0), Vector4::new(1.0, 0.0, 0.0, 0.0), Vector4::zeros());
        let mut r = flat.reference_point(t).unwrap();
        r.q = qd;
        let e = r.q_error(&q);
        for i in 0..3 {
            prop_assert_eq!(e[i], q[i] - qd[i]);
        }
        for i in 3..6 {
            prop_assert!(e[i] > -PI && e[i] <= PI, "e[{}] = {}", i, e[i]);
            let turns = (q[i] - qd[i] - e[i]) / (2.0 * PI);
            prop_assert!((turns - turns.round()).abs() < 1e-9, "{} turns", turns);
        }
        // Chained errors subtract plainly (any 6-vector stands in for x).
        prop_assert_eq!(r.x_error(&q), q - r.x);
    }
}
