//! The entries of `docs/errata.md` for chapters 5 and 6 that rest on no other direct test: the
//! printed expression next to the corrected one, and the crate's.

use auv_core::controllers::{
    Backstepping, PointStabilizerRedesign, RedesignBound, Saturation, StabilizerForm,
    TimeVaryingStabilizer, TimeVaryingStabilizerParams,
};
use auv_core::geometry::euler::kinematics_6dof;
use auv_core::models::{AuvKinematic, DriftlessSystem, ReducedDynamics};
use auv_core::transforms::power_dynamics;
use nalgebra::{Matrix4, Vector3, Vector4, Vector6};

fn stabilizer() -> TimeVaryingStabilizer {
    let sat = Saturation::new(0.25, 0.5).unwrap();
    TimeVaryingStabilizer::new(
        TimeVaryingStabilizerParams::new(2.0, 2.0, sat, StabilizerForm::Corrected).unwrap(),
    )
}

/// A symmetric positive definite inertia with couplings.
fn mass() -> Matrix4<f64> {
    Matrix4::new(
        2.0, 0.1, 0.0, 0.0, 0.1, 1.5, 0.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.2, 0.0, 1.2,
    )
}

const Y: [f64; 6] = [0.3, -0.2, 0.1, 0.05, 0.2, -0.15];
const U: [f64; 4] = [0.4, -0.3, 0.2, 0.1];

/// `(l̇, u_n)` along the backstepping loop at `(t, y, u)`, with `u̇` from `force` through `accel`:
/// `l = u − H(y, t)`, `l̇ = u̇ − Ḣ`, and the law's `u_n = −g(y)ᵀy − k l` (5.35).
fn l_dot_and_u_n(
    bs: &Backstepping,
    t: f64,
    accel: impl Fn(&Vector4<f64>) -> Vector4<f64>,
) -> (Vector4<f64>, Vector4<f64>) {
    let (y, u) = (Vector6::from(Y), Vector4::from(U));
    let u_dot = accel(&bs.force(t, &y, &u));
    let (h, h_dot) = bs.conceptual(t, &y, &u);
    let u_n = -PointStabilizerRedesign::w(&y) - (u - h) * bs.gain();
    (u_dot - h_dot, u_n)
}

/// (5.30) and (5.38) treat M as a scalar: `l̇ = ū/M − Ḣ`, `ū/M = u_n + Ḣ`. M is the 4×4
/// inertia of the reduced model `M u̇ = ū` (5.12): `l̇ = M⁻¹ū − Ḣ` and `ū = M(u_n + Ḣ)`. With
/// that ū the error obeys `l̇ = u_n` exactly; reading M as a scalar (its first entry, or its
/// mean diagonal) it does not.
#[test]
fn erratum_eq_5_30_the_inertia_is_a_matrix() {
    let m = mass();
    let dynamics = ReducedDynamics::new(m).unwrap();
    let bs = Backstepping::new(stabilizer(), 1.0, dynamics).unwrap();
    for t in [0.3, 1.7, 4.0] {
        let (l_dot, u_n) = l_dot_and_u_n(&bs, t, |u_bar| dynamics.acceleration(u_bar));
        assert!(
            (l_dot - u_n).norm() < 1e-12,
            "t = {t}: l̇ = {l_dot}, u_n = {u_n}"
        );
        for scalar in [m[(0, 0)], m.trace() / 4.0] {
            let (l_dot, u_n) = l_dot_and_u_n(&bs, t, |u_bar| u_bar / scalar);
            assert!(
                (l_dot - u_n).norm() > 1e-2,
                "scalar M = {scalar} at t = {t}"
            );
        }
    }
}

/// (5.37) expands (5.35) as `u_n = −∂V/∂y g(y) − kl = Σᵢ ∂V/∂yᵢ g(y) − kl = Σᵢ yᵢ g(y) − kl`,
/// dropping the minus sign (and the transpose): it is `u_n = −g(y)ᵀy − kl`. With the printed
/// sign, `V̇_a = yᵀgH + 2yᵀg l − k lᵀl`: the cross term the law was to cancel doubles. The crate's
/// force gives `l̇ = −gᵀy − kl`, and `V̇_a = yᵀgH − k lᵀl` along the loop.
#[test]
fn erratum_eq_5_37_the_sign_of_the_cross_term() {
    let dynamics = ReducedDynamics::new(mass()).unwrap();
    let k = 0.5;
    let bs = Backstepping::new(stabilizer(), k, dynamics).unwrap();
    let (y, u) = (Vector6::from(Y), Vector4::from(U));
    let gty = PointStabilizerRedesign::w(&y);
    for t in [0.3, 1.7, 4.0] {
        let (l_dot, _) = l_dot_and_u_n(&bs, t, |u_bar| dynamics.acceleration(u_bar));
        let (h, _) = bs.conceptual(t, &y, &u);
        let l = u - h;
        let corrected = -gty - l * k;
        let printed = gty - l * k;
        assert!((l_dot - corrected).norm() < 1e-12);
        assert!((l_dot - printed).norm() > 0.1, "t = {t}");
        // V̇_a = yᵀẏ + lᵀl̇ with ẏ = g(y)u = g(y)(H + l), against the two claims.
        let ydot = power_dynamics(&y, &u);
        let v_dot = y.dot(&ydot) + l.dot(&l_dot);
        let y_g_h = y.dot(&power_dynamics(&y, &h));
        assert!((v_dot - (y_g_h - k * l.norm_squared())).abs() < 1e-12);
        let printed_v_dot = y.dot(&ydot) + l.dot(&printed);
        let doubled = y_g_h + 2.0 * gty.dot(&l) - k * l.norm_squared();
        assert!((printed_v_dot - doubled).abs() < 1e-12);
    }
}

/// (5.4)–(5.6) close the 6-DOF dynamics of the six body velocities `v = [v_x, v_y, v_z, ω_x,
/// ω_y, ω_z]` (5.1) with the kinematic model `q̇ = G(q)v` of (3.13), but G(q) is 6×4 and takes
/// only `[v_x, ω_x, ω_y, ω_z]`: with six velocities the kinematics is `q̇ = J(q)ν`,
/// `J = diag(R, J₂)`, which reduces to G only where sway and heave vanish. With `v_y, v_z ≠ 0`,
/// `J(q)ν − G(q)[v_x, ω] = [R(0, v_y, v_z); 0]`.
#[test]
fn erratum_eq_5_4_the_kinematics_of_six_velocities() {
    let q = Vector6::new(1.0, -2.0, 0.5, 0.3, -0.4, 0.5);
    let eta = Vector3::new(q[3], q[4], q[5]);
    let j = kinematics_6dof(&eta).unwrap();
    for nu in [
        Vector6::new(1.2, 0.0, 0.0, 0.1, -0.2, 0.3),
        Vector6::new(1.2, 0.25, -0.15, 0.1, -0.2, 0.3),
    ] {
        let full = j * nu;
        let actuated = Vector4::new(nu[0], nu[3], nu[4], nu[5]);
        let g = AuvKinematic.velocity(&q, &actuated).unwrap();
        let r = j.fixed_view::<3, 3>(0, 0).into_owned();
        let lateral = r * Vector3::new(0.0, nu[1], nu[2]);
        let diff = full - g;
        assert!((diff.fixed_rows::<3>(0) - lateral).norm() < 1e-14);
        assert!(diff.fixed_rows::<3>(3).norm() < 1e-14);
        if nu[1] != 0.0 {
            assert!(lateral.norm() > 0.2, "G(q) misses the sway and heave");
        }
    }
}

/// (6.12)–(6.15) derive the bound on θ from `θ = g(y)v`, with `κ(y, t) = y₁²`, and (6.23) takes
/// `v = −η/(1 − κ)·w`. For |y₁| > 1, `1 − κ < 0`: the "redesign" then points along +w and adds
/// `η‖w‖²/(κ − 1) > 0` to V̇ (at |y₁| = 1 it is infinite). The bound is an assumption on the
/// unknown θ with a constant `0 ≤ κ₀ < 1`; the crate's term always points against w.
#[test]
fn erratum_eq_6_15_kappa_is_a_constant_below_one() {
    let eta = 0.7;
    let y = Vector6::new(2.0, -0.3, 0.4, 0.1, 0.5, -0.2);
    let w = PointStabilizerRedesign::w(&y);
    let kappa = y[0] * y[0];
    let printed = -(eta / (1.0 - kappa)) * w;
    assert!(
        w.dot(&printed) > 0.1,
        "the printed v raises V̇: {}",
        w.dot(&printed)
    );
    let unit = Vector6::new(1.0, -0.3, 0.4, 0.1, 0.5, -0.2);
    let at_one = -(eta / (1.0 - unit[0] * unit[0])) * PointStabilizerRedesign::w(&unit);
    assert!(
        !at_one.iter().all(|v| v.is_finite()),
        "κ = 1: division by zero"
    );
    for kappa0 in [0.0, 0.5, 0.9] {
        let bound = RedesignBound::new(eta, kappa0, 0.1).unwrap();
        let v = Vector4::from(bound.term(eta, &w.data.0[0]));
        assert!(w.dot(&v) < 0.0, "κ₀ = {kappa0}");
    }
    assert!(RedesignBound::new(eta, 1.0, 0.1).is_err());
    assert!(RedesignBound::new(eta, kappa, 0.1).is_err());
}
