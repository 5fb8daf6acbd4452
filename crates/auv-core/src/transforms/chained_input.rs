//! The input map of the chained form: `u = F(q)·v` (book eq. 3.25) and its inverse
//! `v = F(q)⁻¹·u`.
//!
//! `u = d/dt T(q)` along `q̇ = G(q)v` with the chained map `T` of
//! [`chained_form`](super::chained_form), so `F(q) = ∂T/∂q · G(q)`. Closed forms
//! (`v = [v_x, ω_x, ω_y, ω_z]`, `a = tan(ψ/2)`, `b = tan(θ/2)`, `w = 1 + a²b²`, `k = 1 + x₆²`,
//! and the Euler rates `θ̇ = cφ ω_y − sφ ω_z`, `cθ ψ̇ = sφ ω_y + cφ ω_z`, `φ̇ = ω_x + sθ ψ̇`):
//!
//! ```text
//! u₁ = cψ cθ · v_x
//! u₂ = ψ̇ / cψ²                     = (sφ ω_y + cφ ω_z) / (cψ² cθ)
//! u₃ = −(θ̇/cθ² + tθ tψ ψ̇) / cψ      = [−(cψ cφ + sψ sθ sφ) ω_y + (cψ sφ − sψ sθ cφ) ω_z] / (cψ² cθ²)
//! u₄ = k · (φ̇/2 − (½(1+a²) b ψ̇ + ½ a (1+b²) θ̇) / w)
//! ```
//!
//! and the inverse, solved in the order ψ̇, θ̇, then the rates:
//!
//! ```text
//! v_x = u₁ / (cψ cθ),  ψ̇ = cψ² u₂,  θ̇ = −cθ² cψ u₃ − cθ sθ sψ cψ u₂
//! ω_y = cφ θ̇ + sφ cθ ψ̇,  ω_z = −sφ θ̇ + cφ cθ ψ̇
//! φ̇ = 2 (u₄/k + (½(1+a²) b ψ̇ + ½ a (1+b²) θ̇) / w),  ω_x = φ̇ − sθ ψ̇
//! ```
//!
//! The printed (3.25) has three misprints (the sign of `cψ sφ` in u₃, the u₄ row, and the sign of
//! the u₃ term of ω_z); see `docs/errata.md`.

use nalgebra::{Matrix4, Vector4, Vector6};

use super::chained_form::{HalfAngles, checked, checked_half_angles};
use crate::Result;
use crate::models::{check_finite, check_result};

/// Trigonometric quantities shared by F and F⁻¹ at one state.
///
/// With `a = tan(ψ/2)`, `b = tan(θ/2)` and `w = 1 + a²b²`, the coefficients of −β̇ are
/// `p_ψ = ½(1+a²)b/w` and `p_θ = ½a(1+b²)/w`. Multiplied through by `cos²(ψ/2) cos²(θ/2)`
/// they need no tangent: `p_ψ = ½ sin(θ/2) cos(θ/2) / D`, `p_θ = ½ sin(ψ/2) cos(ψ/2) / D` with
/// `D = cos²(ψ/2) cos²(θ/2) + sin²(ψ/2) sin²(θ/2)`, which is `q₀² + q₁²` of the quaternion; and
/// `k = 1 + x₆² = D/q₀²`. So F⁻¹ takes one division for all three where the tangent form took
/// five (`a`, `b`, two by `w`, one by `k`).
struct Trig {
    sphi: f64,
    cphi: f64,
    sth: f64,
    cth: f64,
    spsi: f64,
    cpsi: f64,
    /// `k = 1 + x₆²`
    k: f64,
    /// `1/k = q₀²/D`
    inv_k: f64,
    /// `½(1+a²) b / w`: coefficient of ψ̇ in −β̇
    p_psi: f64,
    /// `½ a (1+b²) / w`: coefficient of θ̇ in −β̇
    p_th: f64,
}

impl Trig {
    #[inline(always)]
    fn new(h: &HalfAngles) -> Self {
        let (sphi, cphi) = h.phi();
        let (sth, cth) = h.theta();
        let (spsi, cpsi) = h.psi();
        let ((sp2, cp2), (st2, ct2)) = (h.psi, h.th);
        let (a0, a1) = (cp2 * ct2, sp2 * st2);
        let inv_d = 1.0 / (a0 * a0 + a1 * a1);
        let x6 = h.x6();
        let q0 = h.quaternion_w();
        Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
            k: 1.0 + x6 * x6,
            inv_k: q0 * q0 * inv_d,
            p_psi: 0.5 * st2 * ct2 * inv_d,
            p_th: 0.5 * sp2 * cp2 * inv_d,
        }
    }
}

/// The input matrix `F(q)` with `u = F(q)·v` (eq. 3.25, corrected).
///
/// # Errors
/// Outside the domain of the chained form; see
/// [`check_domain`](super::chained_form::check_domain).
pub fn input_matrix(q: &Vector6<f64>) -> Result<Matrix4<f64>> {
    let h = checked_half_angles(q)?;
    check_result("q", input_matrix_with(&h))
}

/// [`input_matrix`] without the domain check.
#[must_use]
pub fn input_matrix_unchecked(q: &Vector6<f64>) -> Matrix4<f64> {
    input_matrix_with(&HalfAngles::new(q))
}

/// `F(q)` from the half angles of `q`.
#[inline(always)] // see `chained_form::checked`
pub(crate) fn input_matrix_with(h: &HalfAngles) -> Matrix4<f64> {
    let t = Trig::new(h);
    let c2psi = t.cpsi * t.cpsi;
    let c2th = t.cth * t.cth;
    let tth = t.sth / t.cth;
    // u₄ = k [½ ω_x + (½ tθ − p_ψ/cθ)(sφ ω_y + cφ ω_z) − p_θ (cφ ω_y − sφ ω_z)]
    let m = 0.5 * tth - t.p_psi / t.cth;
    #[rustfmt::skip]
    let f = Matrix4::new(
        t.cpsi * t.cth, 0.0, 0.0, 0.0,
        0.0, 0.0, t.sphi / (c2psi * t.cth), t.cphi / (c2psi * t.cth),
        0.0, 0.0,
        -(t.cpsi * t.cphi + t.spsi * t.sth * t.sphi) / (c2psi * c2th),
        (t.cpsi * t.sphi - t.spsi * t.sth * t.cphi) / (c2psi * c2th),
        0.0, 0.5 * t.k,
        t.k * (m * t.sphi - t.p_th * t.cphi),
        t.k * (m * t.cphi + t.p_th * t.sphi),
    );
    f
}

/// The chained inputs `u = F(q)·v` for body inputs `v = [v_x, ω_x, ω_y, ω_z]`.
///
/// # Errors
/// Outside the domain of the chained form, or a non-finite `v`.
#[inline]
pub fn chained_inputs(q: &Vector6<f64>, v: &Vector4<f64>) -> Result<Vector4<f64>> {
    chained_inputs_given(q, v, HalfAngles::new(q))
}

/// [`chained_inputs`] given the half angles of `q` (see [`checked`]).
#[inline(always)] // see `checked`
pub(crate) fn chained_inputs_given(
    q: &Vector6<f64>,
    v: &Vector4<f64>,
    h: HalfAngles,
) -> Result<Vector4<f64>> {
    check_finite("v", v.as_slice())?;
    let h = checked(q, h)?;
    let f = check_result("q", input_matrix_with(&h))?;
    check_result("v", f * v)
}

/// The body inputs `v = F(q)⁻¹·u` that produce chained inputs `u` (the inverse of eq. 3.25).
///
/// # Errors
/// Outside the domain of the chained form, or a non-finite `u`.
///
/// # Example
/// ```
/// use auv_core::transforms::{body_inputs, chained_inputs};
/// use nalgebra::{Vector4, Vector6};
/// let q = Vector6::new(0.0, 0.0, 0.0, 0.2, -0.3, 0.4);
/// let v = Vector4::new(1.0, 0.1, -0.2, 0.3);
/// let u = chained_inputs(&q, &v)?;
/// assert!((body_inputs(&q, &u)? - v).norm() < 1e-14);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[inline]
pub fn body_inputs(q: &Vector6<f64>, u: &Vector4<f64>) -> Result<Vector4<f64>> {
    body_inputs_given(q, u, HalfAngles::new(q))
}

/// [`body_inputs`] given the half angles of `q` (see [`checked`]).
#[inline(always)] // see `checked`
pub(crate) fn body_inputs_given(
    q: &Vector6<f64>,
    u: &Vector4<f64>,
    h: HalfAngles,
) -> Result<Vector4<f64>> {
    let h = checked(q, h)?;
    check_finite("u", u.as_slice())?;
    check_result("u", body_inputs_with(&h, u))
}

/// [`body_inputs`] without the checks (hot path of the closed loop).
#[must_use]
pub fn body_inputs_unchecked(q: &Vector6<f64>, u: &Vector4<f64>) -> Vector4<f64> {
    body_inputs_with(&HalfAngles::new(q), u)
}

/// `F(q)⁻¹u` from the half angles of `q` (shared with the chained form at the same state).
#[inline(always)]
pub(crate) fn body_inputs_with(h: &HalfAngles, u: &Vector4<f64>) -> Vector4<f64> {
    let t = Trig::new(h);
    let vx = u[0] / (t.cpsi * t.cth);
    let (phi_dot, th_dot, psi_dot) = euler_rates(&t, u);
    let wy = t.cphi * th_dot + t.sphi * t.cth * psi_dot;
    let wz = -t.sphi * th_dot + t.cphi * t.cth * psi_dot;
    let wx = phi_dot - t.sth * psi_dot;
    Vector4::new(vx, wx, wy, wz)
}

/// The Euler-angle rates `(φ̇, θ̇, ψ̇)` that the chained inputs `u` ask for (the first steps of
/// `F⁻¹`, see the [module documentation](self)).
#[inline(always)]
fn euler_rates(t: &Trig, u: &Vector4<f64>) -> (f64, f64, f64) {
    let psi_dot = t.cpsi * t.cpsi * u[1];
    let th_dot = -t.cth * t.cth * t.cpsi * u[2] - t.cth * t.sth * t.spsi * t.cpsi * u[1];
    let phi_dot = 2.0 * (u[3] * t.inv_k + t.p_psi * psi_dot + t.p_th * th_dot);
    (phi_dot, th_dot, psi_dot)
}

/// `q̇ = G(q)F(q)⁻¹u`, the vehicle's rate under the chained inputs `u` (eqs. 3.13 and 3.25),
/// without going through the body inputs: the positions are the chained coordinates
/// `x₁, x₃, x₅`, so their rates are those of the chained system (3.24), `u₁, x₂u₁, x₄u₁`, and
/// the angles' rates are the Euler rates of `F⁻¹` before they are turned into body rates (which
/// `G` would turn back). `h` are the half angles of `q` and `x = T(q)`. Equal to `G(q)·F(q)⁻¹u`
/// to rounding (tested).
#[inline(always)]
pub(crate) fn configuration_rate_with(
    h: &HalfAngles,
    x: &Vector6<f64>,
    u: &Vector4<f64>,
) -> Vector6<f64> {
    let (phi_dot, th_dot, psi_dot) = euler_rates(&Trig::new(h), u);
    Vector6::new(u[0], x[1] * u[0], x[3] * u[0], phi_dot, th_dot, psi_dot)
}

/// The inverse input matrix `F(q)⁻¹` (so `v = F(q)⁻¹·u`).
///
/// # Errors
/// Outside the domain of the chained form.
pub fn inverse_input_matrix(q: &Vector6<f64>) -> Result<Matrix4<f64>> {
    let h = checked_half_angles(q)?;
    let mut inv = Matrix4::zeros();
    for j in 0..4 {
        inv.set_column(j, &body_inputs_with(&h, &Vector4::ith(j, 1.0)));
    }
    check_result("q", inv)
}
