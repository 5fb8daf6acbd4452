//! The entries of `docs/errata.md` for chapter 4 (references, controllers, simulations and
//! MATLAB listings) that no other test file holds: each puts the printed expression next to
//! the corrected one and shows which the crate implements.

mod common;

use auv_core::controllers::Saturation;
use auv_core::reference::{FlatTrajectory, Sinusoid, StraightLine};
use auv_core::scenario::Scenario;
use auv_core::transforms::{body_inputs, to_chained, to_power};
use common::rotation_zyx;
use nalgebra::{Vector3, Vector4, Vector6};

/// States with θ ≠ 0 (the listings' formulas differ from the maps only there).
const STATES: [[f64; 6]; 3] = [
    [0.0, 0.0, 0.0, 0.3, -0.4, 0.5],
    [1.0, -2.0, 0.5, -0.6, 0.8, -0.3],
    [0.0, 0.0, 0.0, 0.9, 0.6, -0.7],
];

const U: [f64; 4] = [1.0, 0.4, -0.3, 0.2];

/// (4.5): `v_d1 = √(ẋ_d² + ẏ_d² + ż_d²) = u_d1/r_d11`. The two are not equal: with ψ_d =
/// atan(ẏ/ẋ) and θ_d = −atan(ż cos ψ_d/ẋ) (the chained form needs |ψ|, |θ| < π/2),
/// `cos ψ_d cos θ_d = |ẋ_d|/√(…)`, so `u_d1/r_d11 = sgn(ẋ_d)·√(…)`. For a reference moving in −x
/// the vehicle faces +x and backs up: v_d1 < 0, and the printed √ drives it the other way.
#[test]
fn erratum_eq_4_5_forward_speed_has_the_sign_of_x_dot() {
    let backwards = StraightLine::new(Vector3::zeros(), Vector3::new(-1.0, 0.3, 0.2)).unwrap();
    let reverse = Sinusoid::new(1.0, 1.3, -1.0, Vector3::new(0.0, 0.0, 1.0)).unwrap();
    for (r, t) in [(&backwards as &dyn FlatTrajectory, 0.7), (&reverse, 0.2)] {
        let f = r.flat_outputs(t).unwrap();
        let p = r.reference_point(t).unwrap();
        let rate = f.rate.fixed_rows::<3>(0).into_owned();
        let printed = rate.norm();
        assert!(
            (p.v[0] + printed).abs() < 1e-13,
            "v_d1 = {} = −√(…)",
            p.v[0]
        );
        // The body x axis times v_d1 is the reference's velocity with the crate's sign only.
        let m = rotation_zyx(p.q[3], p.q[4], p.q[5]);
        let e1 = Vector3::new(m[0][0], m[1][0], m[2][0]);
        assert!((e1 * p.v[0] - rate).norm() < 1e-13);
        assert!((e1 * printed + rate).norm() < 1e-13, "printed: backwards");
    }
}

/// (4.32): `x₂(t₀) = ż_d2(t₀)/ż_d1(t₀) = y_d(t₀)/ẋ_d(t₀)`; the last member lacks a dot:
/// `ẏ_d(t₀)/ẋ_d(t₀)`. For the book's sinusoid the printed form gives x₂(0) = 0 instead of aω = π,
/// a start off the trajectory the section says it reproduces.
#[test]
fn erratum_eq_4_32_initial_x2_is_y_dot_over_x_dot() {
    let sinusoid = Sinusoid::book();
    let f = sinusoid.flat_outputs(0.0).unwrap();
    let x_d = sinusoid.reference_point(0.0).unwrap().x;
    let corrected = f.rate[1] / f.rate[0];
    let printed = f.value[1] / f.rate[0];
    assert!((x_d[1] - corrected).abs() < 1e-15);
    assert!((x_d[1] - std::f64::consts::PI).abs() < 1e-12);
    assert!(printed.abs() < 1e-15 && (x_d[1] - printed).abs() > 3.0);
}

/// §4.3.1 lists "x_d1(0) = 1, x_d2(0) = aω, x_d3(0) = 2, x_d4(0) = 0, x_d5(0) = 3, x_d6(0) = 0"
/// as the reference's initial values; the reference starts at x_d(0) = [0, aω, 0, 0, 1, 0]. Read
/// as the vehicle's chained start (an off-trajectory start), they are the scenario's. The
/// listing instead adds its initial error `xe0 = [1; aω; 2; 0; −3; −2]` to x_d(0), a start
/// with x₆ off too: the second scenario.
#[test]
fn erratum_sec_4_3_1_initial_conditions() {
    let pi = std::f64::consts::PI;
    let printed = Vector6::new(1.0, pi, 2.0, 0.0, 3.0, 0.0);
    let x_d0 = Sinusoid::book().reference_point(0.0).unwrap().x;
    assert!((x_d0 - Vector6::new(0.0, pi, 0.0, 0.0, 1.0, 0.0)).norm() < 1e-12);
    assert!(
        (x_d0 - printed).norm() > 2.0,
        "the printed values are not x_d(0)"
    );
    let start = |name: &str| {
        let q0 = Scenario::builtin(name)
            .unwrap()
            .initial_configuration()
            .unwrap();
        to_chained(&q0).unwrap()
    };
    assert!((start("book-4.3-approximate-linearization") - printed).norm() < 1e-12);
    let xe0 = Vector6::new(1.0, pi, 2.0, 0.0, -3.0, -2.0);
    let listing = start("book-listing-4.3.2-approximate-linearization");
    assert!((listing - (x_d0 + xe0)).norm() < 1e-12, "{listing}");
    assert!(
        (listing[5] - x_d0[5] + 2.0).abs() < 1e-12,
        "x₆ starts off the reference"
    );
}

/// §4.5.4: "the saturation functions σ(ρ(z)), σ(z₁) and σ(z₂) are 0.26, 0.5 and 0.1". The
/// listing shows what they are: it sets `x3 = y1.*y2 − 0.5` and `x5 = y1.*y3 − 0.1`, i.e. the
/// power-form start z(0) = (0.5, 0.1), and uses 0.26 = z₁² + z₂², 0.5 and 0.1 as constants. Read
/// as values of a saturation with δ = 0.5, σ(z₁) = z₁ = 0.5 would need ε ≥ 0.5 = δ, which the
/// book's 0 < ε < δ excludes: they are z(0), not σ. The scenario starts there (ε stays ours).
#[test]
fn erratum_sec_4_5_4_saturation_values_are_the_initial_z() {
    let y = [-5.0, -2.0, -7.0, -5.0];
    let listing = Vector6::new(y[0], y[1], y[0] * y[1] - 0.5, y[2], y[0] * y[2] - 0.1, y[3]);
    let p = to_power(&listing).unwrap();
    assert!(
        (p[4] - 0.5).abs() < 1e-14 && (p[5] - 0.1).abs() < 1e-14,
        "{p}"
    );
    assert!((p[4] * p[4] + p[5] * p[5] - 0.26).abs() < 1e-15);
    for name in [
        "book-4.5-point-stabilization",
        "book-4.5-point-stabilization-as-printed",
    ] {
        let q0 = Scenario::builtin(name)
            .unwrap()
            .initial_configuration()
            .unwrap();
        assert!(
            (to_chained(&q0).unwrap() - listing).norm() < 1e-12,
            "{name}"
        );
        assert!(
            (q0.norm() - 36.651).abs() < 1e-3,
            "{name}: ‖q(0)‖ = {}",
            q0.norm()
        );
    }
    // No admissible saturation (ε < δ = 0.5) has σ(0.5) = 0.5.
    assert!(Saturation::new(0.5, 0.5).is_err());
    for eps in [0.1, 0.25, 0.4, 0.49] {
        assert!(
            Saturation::new(eps, 0.5).unwrap().eval(0.5) < 0.5,
            "ε = {eps}"
        );
    }
}

/// The listings' r₁₃ (§4.3.2, §4.4.4, §4.5.5): `r13=sin(PSI).*sin(theta).*cos(phi)+sin(PSI).*sin(phi)`;
/// it is `cos(PSI).*sin(theta).*cos(phi)+sin(PSI).*sin(phi)` (the slip of eq. 3.2, entry 1). The
/// listings' ω_x, `v2=r11n.*(R1.*u4-r12.*v3-r13.*v4)`, is then wrong wherever θ ≠ 0; with r₁₃
/// fixed it is the crate's.
#[test]
fn erratum_listings_r13() {
    for q in STATES {
        let (sf, cf) = q[3].sin_cos();
        let (st, ct) = q[4].sin_cos();
        let (sp, cp) = q[5].sin_cos();
        let r11 = cp * ct;
        let r12 = cp * st * sf - sp * cf;
        let r22 = sp * st * sf + cp * cf;
        let r23 = sp * st * cf - cp * sf;
        let r32 = sf * ct;
        let r33 = ct * cf;
        let (u2, u3, u4) = (U[1], U[2], U[3]);
        let v3 = r11 * (-r23 * u2 - r33 * u3);
        let v4 = r11 * (r22 * u2 + r32 * u3);
        let v2 =
            |r13: f64| (1.0 / (1.0 + r11)) * ((1.0 + r11 + r22 + r33) * u4 - r12 * v3 - r13 * v4);
        let printed = v2(sp * st * cf + sp * sf);
        let fixed = v2(cp * st * cf + sp * sf);
        let v = body_inputs(&Vector6::from(q), &Vector4::from(U)).unwrap();
        assert!((v[2] - v3).abs() < 1e-13 && (v[3] - v4).abs() < 1e-13);
        assert!((v[1] - fixed).abs() < 1e-13, "{q:?}");
        assert!((v[1] - printed).abs() > 1e-2, "printed r₁₃ at {q:?}");
    }
}

/// The listings' forward speed: `v1=u1./cos(PSI).*cos(theta)`. MATLAB evaluates `./` and `.*`
/// left to right, so this is `(u₁/cos ψ)·cos θ`; the inverse of u₁ = cos ψ cos θ v_x is
/// `u1./(cos(PSI).*cos(theta))`. They agree only where θ = 0.
#[test]
fn erratum_listings_forward_speed_precedence() {
    for q in STATES {
        let (psi, theta) = (q[5], q[4]);
        let printed = U[0] / psi.cos() * theta.cos();
        let fixed = U[0] / (psi.cos() * theta.cos());
        let v = body_inputs(&Vector6::from(q), &Vector4::from(U)).unwrap();
        assert!((v[0] - fixed).abs() < 1e-14);
        assert!((v[0] - printed).abs() > 1e-2, "{q:?}");
    }
    let level = Vector6::new(0.0, 0.0, 0.0, 0.3, 0.0, 0.5);
    let v = body_inputs(&level, &Vector4::from(U)).unwrap();
    assert!((v[0] - U[0] / 0.5_f64.cos()).abs() < 1e-14);
}

/// §4.4.4's listing plots `u4=s(:,1)`, where `s = [x₆, ẋ₆]` is the state of its x₆ chain (F4)
/// and u₄ = ẋ₆ = ζ₂ (eq. 4.26): it should be `s(:,2)`. On the vehicle, from the book's start
/// (x₆(0) = −2, ζ₂(0) = 0 by 4.32, k_v = k_p = 4), u₄ is the double integrator's rate
/// `8t·e^{−2t}`; the printed line gives x₆ = `−2(1 + 2t)e^{−2t}`, −2 at the start where u₄ = 0.
#[test]
fn erratum_listing_4_4_4_u4_is_the_rate() {
    let run = Scenario::builtin("book-4.4-dynamic-feedback")
        .unwrap()
        .run()
        .unwrap();
    for t in [0.0, 0.5, 1.0, 2.0, 4.0] {
        let s = run.sample_near(t).unwrap();
        assert!((s.t - t).abs() < 1e-12);
        let rate = 8.0 * t * (-2.0 * t).exp();
        let value = -2.0 * (1.0 + 2.0 * t) * (-2.0 * t).exp();
        assert!(
            (s.u[3] - rate).abs() < 1e-5,
            "t = {t}: u₄ = {}, {rate}",
            s.u[3]
        );
        assert!((s.x[5] - value).abs() < 1e-5, "t = {t}: x₆ = {}", s.x[5]);
        if t < 1.0 {
            assert!((s.u[3] - value).abs() > 0.5, "the printed u₄ at t = {t}");
        }
    }
}
