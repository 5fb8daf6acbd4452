//! The chained form of the AUV kinematics: state map q → x (book eq. 3.23), its exact inverse,
//! and the chained system (3.24) itself.
//!
//! # The map
//!
//! ```text
//! x₁ = x,  x₂ = tan ψ,  x₃ = y,  x₄ = −tan θ / cos ψ,  x₅ = z,  x₆ = (r₃₂ − r₂₃)/(1 + tr R)
//! ```
//!
//! With `R = Rz(ψ)Ry(θ)Rx(φ)` and its unit quaternion `(q₀, q₁, q₂, q₃)`, `r₃₂ − r₂₃ = 4q₀q₁` and
//! `1 + tr R = 4q₀²`, so `x₆ = q₁/q₀` is the first component of the Gibbs (Rodrigues) vector
//! `tan(α/2)·n` of the rotation. Writing the quaternion as `qz(ψ)⊗qy(θ)⊗qx(φ)` gives the closed
//! form used here:
//!
//! ```text
//! x₆ = tan(φ/2 + β),   β = −atan(tan(ψ/2)·tan(θ/2))
//! ```
//!
//! and hence the exact inverse `φ = 2·atan(x₆) − 2β` (wrapped to (−π, π]), `ψ = atan x₂`,
//! `θ = atan(−x₄ cos ψ)`. The inverse is defined on all of ℝ⁶.
//!
//! # Domain
//!
//! The map is a diffeomorphism onto ℝ⁶ from `|θ| < π/2, |ψ| < π/2, 1 + tr R > 0` (for the roll
//! angle only φ ≠ π − 2β mod 2π is excluded). Angles are taken modulo 2π: the check is on
//! `cos θ > 0` and `cos ψ > 0`, so ψ = 2π + 0.1 is accepted as ψ = 0.1, and the inverse returns
//! the principal values. Outside it [`to_chained`] returns a typed error
//! naming the violated condition and the value.

use nalgebra::{SVector, Vector6};

use crate::Result;
use crate::error::{DomainError, SINGULARITY_TOL, SingularityError, SingularityKind};
use crate::geometry::so2::wrap_angle;
use crate::models::{DriftlessSystem, check_finite, check_result};
use crate::scalar::{Real, cst};
use crate::trig::{atan, sin_cos4};

const MAP: &str = "chained form (3.23)";

/// Checks that `q = [x, y, z, φ, θ, ψ]` lies in the domain of the chained form.
///
/// # Errors
/// In this order: [`crate::Error::InvalidParameter`] for a non-finite component;
/// [`SingularityKind::PitchGimbalLock`] when |cos θ| < [`SINGULARITY_TOL`];
/// [`SingularityKind::CosPsiCosThetaZero`] when |cos ψ cos θ| < tol;
/// [`DomainError`] when |θ| ≥ π/2 or |ψ| ≥ π/2 (cos θ < 0 or cos ψ < 0);
/// [`SingularityKind::RotationByPi`] when (1 + tr R)/4 < tol.
pub fn check_domain(q: &Vector6<f64>) -> Result<()> {
    checked_half_angles(q).map(|_| ())
}

/// [`check_domain`], returning the half angles of `q` it computed (so that a checked map
/// evaluates its three `sin_cos` once).
#[inline]
pub(crate) fn checked_half_angles(q: &Vector6<f64>) -> Result<HalfAngles> {
    checked(q, HalfAngles::new(q))
}

/// [`check_domain`] of `q` given its half angles `h` (computed before `q` is known to be
/// finite: a non-finite angle only gives NaN there); returns `h`.
// Always inlined: called once per row in the batch forms, where an out-of-line call returning
// the half angles through memory made each row wait for the last (twice the cost per row).
#[inline(always)]
pub(crate) fn checked(q: &Vector6<f64>, h: HalfAngles) -> Result<HalfAngles> {
    check_finite("q", q.as_slice())?;
    check_domain_with(q, &h)?;
    Ok(h)
}

/// [`check_domain`] for a finite `q` whose half angles are already known.
#[inline(always)]
fn check_domain_with(q: &Vector6<f64>, h: &HalfAngles) -> Result<()> {
    let (_, cth) = h.theta();
    let (_, cpsi) = h.psi();
    if cth.abs() < SINGULARITY_TOL {
        return Err(singular(SingularityKind::PitchGimbalLock, "cos θ", cth, q));
    }
    if (cpsi * cth).abs() < SINGULARITY_TOL {
        return Err(singular(
            SingularityKind::CosPsiCosThetaZero,
            "cos ψ cos θ",
            cpsi * cth,
            q,
        ));
    }
    if cth < 0.0 {
        return Err(outside("|θ| < π/2 (cos θ > 0)", "θ", q[4]));
    }
    if cpsi < 0.0 {
        return Err(outside("|ψ| < π/2 (cos ψ > 0)", "ψ", q[5]));
    }
    let q0 = h.quaternion_w();
    if q0 * q0 < SINGULARITY_TOL {
        return Err(singular(
            SingularityKind::RotationByPi,
            "(1 + tr R)/4",
            q0 * q0,
            q,
        ));
    }
    Ok(())
}

#[cold]
fn singular(
    kind: SingularityKind,
    quantity: &'static str,
    value: f64,
    q: &Vector6<f64>,
) -> crate::Error {
    SingularityError::new(kind, quantity, value, q.as_slice()).into()
}

#[cold]
fn outside(condition: &'static str, quantity: &'static str, value: f64) -> crate::Error {
    DomainError {
        map: MAP,
        condition,
        quantity,
        value,
    }
    .into()
}

/// The chained coordinates `x = T(q)` of eq. (3.23), generic over the scalar (so the map can be
/// differentiated exactly) and unchecked: the caller guarantees `q` is in the domain
/// (see [`check_domain`]).
#[must_use]
pub fn to_chained_generic<T: Real>(q: &[T; 6]) -> [T; 6] {
    let half = cst::<T>(0.5);
    let psi = q[5];
    let th = q[4];
    let beta = -((psi * half).tan() * (th * half).tan()).atan();
    [
        q[0],
        psi.tan(),
        q[1],
        -th.tan() / psi.cos(),
        q[2],
        (q[3] * half + beta).tan(),
    ]
}

/// The chained coordinates `x = T(q)` of `q = [x, y, z, φ, θ, ψ]` (book eq. 3.23, with `x₆` in
/// the closed form of the module documentation).
///
/// # Errors
/// See [`check_domain`].
///
/// # Example
/// ```
/// use auv_core::transforms::{from_chained, to_chained};
/// use nalgebra::Vector6;
/// let q = Vector6::new(1.0, -2.0, 3.0, 0.3, -0.4, 0.5);
/// let x = to_chained(&q)?;
/// assert!((x[1] - 0.5f64.tan()).abs() < 1e-15);
/// assert!((from_chained(&x)? - q).norm() < 1e-14);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[inline]
pub fn to_chained(q: &Vector6<f64>) -> Result<Vector6<f64>> {
    to_chained_with_half_angles(q).map(|(x, _)| x)
}

/// [`to_chained`], also returning the half angles of `q` (for the input map at the same state).
#[inline]
pub(crate) fn to_chained_with_half_angles(q: &Vector6<f64>) -> Result<(Vector6<f64>, HalfAngles)> {
    to_chained_given(q, HalfAngles::new(q))
}

/// [`to_chained_with_half_angles`] given the half angles of `q` (see [`checked`]).
#[inline(always)] // see `checked`
pub(crate) fn to_chained_given(
    q: &Vector6<f64>,
    h: HalfAngles,
) -> Result<(Vector6<f64>, HalfAngles)> {
    let h = checked(q, h)?;
    Ok((check_result("q", h.chained(q))?, h))
}

/// `(1 + tr R)/4 = q₀²` for the attitude `(φ, θ, ψ)` of `q` (zero on the rotation-by-π set,
/// where the chained coordinate x₆ is undefined).
#[must_use]
pub fn rotation_by_pi_indicator(q: &Vector6<f64>) -> f64 {
    let w = HalfAngles::new(q).quaternion_w();
    w * w
}

/// [`to_chained`] without the domain check (hot path; the caller guarantees the domain).
///
/// Evaluated from the three half-angle `sin_cos` only (x₆ = q₁/q₀ from the quaternion of R);
/// it agrees with [`to_chained_generic`] to rounding (tested).
#[must_use]
pub fn to_chained_unchecked(q: &Vector6<f64>) -> Vector6<f64> {
    HalfAngles::new(q).chained(q)
}

/// Sines and cosines of the half Euler angles, from which the chained form and its input map
/// are evaluated with three `sin_cos` calls.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HalfAngles {
    /// `(sin φ/2, cos φ/2)`
    pub(crate) phi: (f64, f64),
    /// `(sin θ/2, cos θ/2)`
    pub(crate) th: (f64, f64),
    /// `(sin ψ/2, cos ψ/2)`
    pub(crate) psi: (f64, f64),
}

impl HalfAngles {
    /// The half angles of `q`, in one call of [`sin_cos4`]: on AVX2 the three angles (and
    /// a zero) take one pass of the four-lane kernel, which skips the argument reduction when
    /// all are below π/4 (θ/2 and ψ/2 always are in the domain). The same bits as three
    /// `sin_cos` calls.
    ///
    /// The lanes are `[θ/2, ψ/2, φ/2, 0]`: θ and ψ, the last two components of `q`, are read
    /// as one 16-byte pair, which lines up with the integrator's paired stores of a stage
    /// state, so the load is forwarded from them.
    #[inline]
    pub(crate) fn new(q: &Vector6<f64>) -> Self {
        let (s, c) = sin_cos4(0.5 * q[4], 0.5 * q[5], 0.5 * q[3], 0.0);
        Self {
            phi: (s[2], c[2]),
            th: (s[0], c[0]),
            psi: (s[1], c[1]),
        }
    }

    #[inline(always)]
    fn double((s, c): (f64, f64)) -> (f64, f64) {
        (2.0 * s * c, (c - s) * (c + s))
    }

    /// `(sin φ, cos φ)`
    #[inline(always)]
    pub(crate) fn phi(&self) -> (f64, f64) {
        Self::double(self.phi)
    }

    /// `(sin θ, cos θ)`
    #[inline(always)]
    pub(crate) fn theta(&self) -> (f64, f64) {
        Self::double(self.th)
    }

    /// `(sin ψ, cos ψ)`
    #[inline(always)]
    pub(crate) fn psi(&self) -> (f64, f64) {
        Self::double(self.psi)
    }

    /// `(q₀, q₁)` of the unit quaternion `qz(ψ)⊗qy(θ)⊗qx(φ)` of R.
    #[inline(always)]
    fn quaternion_w_x(&self) -> (f64, f64) {
        let (sf, cf) = self.phi;
        let a0 = self.psi.1 * self.th.1;
        let a1 = -self.psi.0 * self.th.0;
        (a0 * cf - a1 * sf, a0 * sf + a1 * cf)
    }

    /// `q₀ = cos(α/2)` of R; `1 + tr R = 4q₀²`.
    #[inline(always)]
    pub(crate) fn quaternion_w(&self) -> f64 {
        self.quaternion_w_x().0
    }

    /// `x₆ = q₁/q₀`.
    #[inline(always)]
    pub(crate) fn x6(&self) -> f64 {
        let (w, x) = self.quaternion_w_x();
        x / w
    }

    /// The chained coordinates of `q` (whose half angles these are).
    #[inline]
    pub(crate) fn chained(&self, q: &Vector6<f64>) -> Vector6<f64> {
        let [x2, x4, x6] = self.chained_tangents();
        Vector6::new(q[0], x2, q[1], x4, q[2], x6)
    }

    /// The three angular chained coordinates `[x₂, x₄, x₆]` (the others are positions).
    #[inline(always)]
    pub(crate) fn chained_tangents(&self) -> [f64; 3] {
        let (spsi, cpsi) = self.psi();
        let (sth, cth) = self.theta();
        [
            spsi / cpsi,
            0.0 - sth / (cth * cpsi), // 0 − …: +0.0 rather than −0.0 at θ = 0
            self.x6(),
        ]
    }

    /// Whether the attitude of these half angles passes every check of [`check_domain`]
    /// (false for NaN): `cos θ ≥ tol`, `cos ψ cos θ ≥ tol`, `q₀² ≥ tol`, which for finite
    /// values is exactly the conjunction of its conditions. Branch free, for loops over many
    /// rows; the errors themselves come from [`checked`].
    #[inline(always)]
    pub(crate) fn regular(&self) -> bool {
        let (_, cth) = self.theta();
        let (_, cpsi) = self.psi();
        let q0 = self.quaternion_w();
        (cth >= SINGULARITY_TOL) & (cpsi * cth >= SINGULARITY_TOL) & (q0 * q0 >= SINGULARITY_TOL)
    }
}

/// The exact inverse `q = T⁻¹(x)` of the chained form, with φ ∈ (−π, π], θ, ψ ∈ (−π/2, π/2).
///
/// Defined for every finite `x`:
/// `ψ = atan x₂`, `θ = atan(−x₄ cos ψ)`, `φ = 2 atan x₆ + 2 atan(tan(ψ/2) tan(θ/2))`, the last
/// evaluated as one arctangent, `φ = 2 atan((x₆ + p)/(1 − x₆p))` with `p = tan(ψ/2) tan(θ/2)`
/// (the addition formula; φ/2 ∈ (−π/2, π/2] needs no quadrant).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for a non-finite component.
#[inline]
pub fn from_chained(x: &Vector6<f64>) -> Result<Vector6<f64>> {
    check_finite("x", x.as_slice())?;
    check_result("x", from_chained_unchecked(x))
}

/// [`from_chained`] without the finiteness check.
#[must_use]
pub fn from_chained_unchecked(x: &Vector6<f64>) -> Vector6<f64> {
    if let Some(t) = moderate_tangents(x) {
        return from_atans(x, t.map(atan));
    }
    // The angle form, for extreme (or non-finite) coordinates.
    let psi = atan(x[1]);
    let th = atan(-x[3] * psi.cos());
    let minus_beta = atan((0.5 * psi).tan() * (0.5 * th).tan());
    let phi = wrap_angle(2.0 * (atan(x[5]) + minus_beta));
    Vector6::new(x[0], x[2], x[4], phi, th, psi)
}

/// Below this size the squares and products of [`moderate_tangents`] cannot overflow.
const MODERATE: f64 = 1e100;

/// The inverse chained map without cos and tan: for ψ = atan x₂ ∈ (−π/2, π/2),
/// r = √(1 + x₂²) = 1/cos ψ and tan(ψ/2) = x₂/(1 + r); then tan θ = m = −x₄/r and, with
/// R = √(1 + x₂² + x₄²) = r√(1 + m²), tan(θ/2) = m/(1 + √(1 + m²)) = −x₄/(r + R) (the two
/// square roots wait neither for each other nor for a division); and φ/2 = atan x₆ + atan p
/// with p = tan(ψ/2)·tan(θ/2) = N/D, N = −x₂x₄, D = (1 + r)(r + R). By the addition formula
/// φ/2 = atan t with t = (x₆ + p)/(1 − x₆p) = (x₆D + N)/(D − x₆N), modulo π: and since
/// φ ∈ (−π, π], φ/2 ∈ (−π/2, π/2] is atan t itself (t = ±∞ where x₆p = 1, φ = π). One
/// arctangent and one division instead of two of each (the batch `from_chained` spends
/// about half its time in the arctangents); the error stays a few ulp of π (tested against
/// the angle form).
/// Returns the three tangents `[x₂, m, t]` whose arctangents give ψ, θ and φ/2 (see
/// [`from_atans`]), or `None` when a coordinate is too large for the algebra (or not finite).
#[inline(always)]
pub(crate) fn moderate_tangents(x: &Vector6<f64>) -> Option<[f64; 3]> {
    is_moderate(x[1], x[3], x[5]).then(|| tangents(x[1], x[3], x[5]))
}

/// Whether the coordinates `x₂, x₄, x₆` are small enough for [`tangents`] (false for NaN).
#[inline(always)]
pub(crate) fn is_moderate(x2: f64, x4: f64, x6: f64) -> bool {
    (x2.abs() < MODERATE) & (x4.abs() < MODERATE) & (x6.abs() < MODERATE)
}

/// The three tangents of [`moderate_tangents`] from `x₂, x₄, x₆`, without the size check.
#[inline(always)]
pub(crate) fn tangents(x2: f64, x4: f64, x6: f64) -> [f64; 3] {
    tangents_and_cosines(x2, x4, x6).0
}

/// [`tangents`] and `(r, R) = (1/cos ψ, r/cos θ)`.
#[inline(always)]
pub(crate) fn tangents_and_cosines(x2: f64, x4: f64, x6: f64) -> ([f64; 3], (f64, f64)) {
    let r2 = 1.0 + x2 * x2;
    let (r, big_r) = (r2.sqrt(), (r2 + x4 * x4).sqrt());
    let m = -x4 / r;
    let (n, d) = (-x2 * x4, (1.0 + r) * (r + big_r));
    let t = (x6 * d + n) / (d - x6 * n);
    ([x2, m, t], (r, big_r))
}

/// [`from_chained`], and the half angles of the `q` it returns, for the input map at `q`
/// ([`body_inputs_given`](super::chained_input)): from the tangents of the inverse map instead
/// of three more `sin_cos`. With `r = 1/cos ψ` and `R = r/cos θ` of the inverse map,
/// `cos(ψ/2) = √((r + 1)/(2r))`, `cos(θ/2) = √((R + r)/(2R))` (the half-angle formula, from
/// the square roots the map has anyway, not after its divisions) and `sin(α/2) = tan(α/2)
/// cos(α/2)`; and `φ/2 = atan x₆ + atan p`, so with
/// `n = 1/√((1 + x₆²)(1 + p²))`, `cos(φ/2) = (1 − x₆p) n` and `sin(φ/2) = (x₆ + p) n`, both
/// negated when the cosine is negative (the half angle of φ wrapped to (−π, π]). Equal to
/// `HalfAngles::new(q)` to rounding (tested); for coordinates too large for the algebra, that
/// is what it returns.
///
/// # Errors
/// As [`from_chained`].
#[inline]
pub(crate) fn from_chained_with_half_angles(
    x: &Vector6<f64>,
) -> Result<(Vector6<f64>, HalfAngles)> {
    check_finite("x", x.as_slice())?;
    if !is_moderate(x[1], x[3], x[5]) {
        let q = check_result("x", from_chained_unchecked(x))?;
        return Ok((q, HalfAngles::new(&q)));
    }
    let (t, cosines) = tangents_and_cosines(x[1], x[3], x[5]);
    let q = check_result("x", from_atans(x, t.map(atan)))?;
    Ok((q, moderate_half_angles(x, cosines)))
}

/// The half angles of `T⁻¹(x)` for moderate coordinates `x`, from the cosines `(r, R)` of
/// their [`tangents_and_cosines`] (see [`from_chained_with_half_angles`]); without branches,
/// for the batches of reference points.
#[inline(always)]
pub(crate) fn moderate_half_angles(x: &Vector6<f64>, (r, big_r): (f64, f64)) -> HalfAngles {
    let (half_psi, half_th) = (x[1] / (1.0 + r), -x[3] / (r + big_r));
    // cos(α/2) = √((1 + cos α)/2) with cos ψ = 1/r and cos θ = r/R, both positive.
    let psi = {
        let c = ((r + 1.0) / (2.0 * r)).sqrt();
        (half_psi * c, c)
    };
    let th = {
        let c = ((big_r + r) / (2.0 * big_r)).sqrt();
        (half_th * c, c)
    };
    let (a, b) = (x[5], half_psi * half_th);
    let n = 1.0 / ((1.0 + a * a) * (1.0 + b * b)).sqrt();
    let (s, c) = ((a + b) * n, (1.0 - a * b) * n);
    let phi = if c < 0.0 { (-s, -c) } else { (s, c) };
    HalfAngles { phi, th, psi }
}

/// `q = T⁻¹(x)` from the arctangents `a` of [`moderate_tangents`]`(x)`: see
/// [`angles_from_atans`].
#[inline(always)]
pub(crate) fn from_atans(x: &Vector6<f64>, a: [f64; 3]) -> Vector6<f64> {
    let [phi, th, psi] = angles_from_atans(a);
    Vector6::new(x[0], x[2], x[4], phi, th, psi)
}

/// `[φ, θ, ψ]` from the arctangents `a` of [`moderate_tangents`]: ψ = a₀, θ = a₁, φ = 2a₂.
/// An arctangent lies within ±fl(π/2), so 2a₂ ∈ [−π, π] and the wrap to (−π, π] only takes
/// −π (at t = −∞) to π: [`wrap_angle`] on this range, without its branch (so that the batch
/// vectorizes).
#[inline(always)]
pub(crate) fn angles_from_atans(a: [f64; 3]) -> [f64; 3] {
    use std::f64::consts::{PI, TAU};
    let phi = 2.0 * a[2];
    let phi = if phi <= -PI { phi + TAU } else { phi };
    [phi, a[1], a[0]]
}

/// The chained system (3.24) with one generator and three chains:
///
/// ```text
/// ẋ₁ = u₁,  ẋ₂ = u₂,  ẋ₃ = x₂u₁,  ẋ₄ = u₃,  ẋ₅ = x₄u₁,  ẋ₆ = u₄
/// ```
///
/// as a [`DriftlessSystem`] with fields `g₁ = [1, 0, x₂, 0, x₄, 0]ᵀ`, `g₂ = e₂`, `g₃ = e₄`,
/// `g₄ = e₆`. It has no singular set.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ChainedSystem;

impl DriftlessSystem<6, 4> for ChainedSystem {
    fn input_fields<T: Real>(&self, x: &[T; 6]) -> [[T; 6]; 4] {
        let (o, l) = (cst::<T>(0.0), cst::<T>(1.0));
        [
            [l, o, x[1], o, x[3], o],
            [o, l, o, o, o, o],
            [o, o, o, l, o, o],
            [o, o, o, o, o, l],
        ]
    }
}

/// The chained dynamics `ẋ` of (3.24) for chained inputs `u`.
#[must_use]
pub fn chained_dynamics(x: &SVector<f64, 6>, u: &SVector<f64, 4>) -> SVector<f64, 6> {
    Vector6::new(u[0], u[1], x[1] * u[0], u[2], x[3] * u[0], u[3])
}

#[cfg(test)]
#[path = "chained_form_tests.rs"]
mod tests;
