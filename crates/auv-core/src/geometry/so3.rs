//! The rotation group SO(3) and its Lie algebra so(3) (book ch. 1 and eq. 3.4).
//!
//! * `hat(ω) = S(ω) = [ω×]` is the skew matrix of eq. (3.4) and of §1.3.2.4,
//!
//!   ```text
//!   S(ω) = [  0   −ω_z   ω_y ]
//!          [ ω_z    0   −ω_x ]        S(a)·b = a × b,   S(ω)ᵀ = −S(ω)
//!          [−ω_y   ω_x    0  ]
//!   ```
//!
//! * `exp(ω) = I + (sin θ/θ)·S + ((1 − cos θ)/θ²)·S²` (Rodrigues), θ = |ω|, S = S(ω);
//! * `log R = θ·n` with θ ∈ [0, π] the angle and n the axis;
//! * the left Jacobian `J(ω) = I + ((1 − cos θ)/θ²)·S + ((θ − sin θ)/θ³)·S²` (it is also the
//!   `V` matrix of the SE(3) exponential) and its inverse
//!   `J⁻¹(ω) = I − S/2 + (1/θ²)(1 − (θ/2)·cot(θ/2))·S²`.
//!
//! Every coefficient is evaluated by its Taylor series for small θ, where the closed form
//! cancels catastrophically.

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

use super::check::{finite, no_overflow, tolerance, within};
use crate::{DomainError, Result};

/// SO(3), as nalgebra's rotation matrix.
pub type So3 = Rotation3<f64>;

/// Below this angle, `sin θ/θ`, `θ/sin θ` and `sin(θ/2)/θ` use their Taylor series.
const SERIES_SMALL: f64 = 1e-4;
/// Below this angle, the cancelling coefficients `(θ − sin θ)/θ³` and
/// `(1 − (θ/2)cot(θ/2))/θ²` use their Taylor series (to θ⁴; the first neglected term is
/// below 1e-16 relative there).
const SERIES_CANCEL: f64 = 1e-2;

/// `sin θ / θ`.
pub(crate) fn sinc(t: f64) -> f64 {
    if t < SERIES_SMALL {
        let t2 = t * t;
        1.0 - t2 / 6.0 * (1.0 - t2 / 20.0)
    } else {
        t.sin() / t
    }
}

/// `(1 − cos θ)/θ²`, computed as `2 sin²(θ/2)/θ²` (no cancellation).
pub(crate) fn one_minus_cos_over_t2(t: f64) -> f64 {
    let h = sinc(0.5 * t);
    0.5 * h * h
}

/// `(θ − sin θ)/θ³`.
fn t_minus_sin_over_t3(t: f64) -> f64 {
    if t < SERIES_CANCEL {
        let t2 = t * t;
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    } else {
        (t - t.sin()) / (t * t * t)
    }
}

/// `(1 − (θ/2)·cot(θ/2))/θ²`, the S² coefficient of `J⁻¹`.
fn jinv_coefficient(t: f64) -> f64 {
    if t < SERIES_CANCEL {
        let t2 = t * t;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let h = 0.5 * t;
        (1.0 - h * h.cos() / h.sin()) / (t * t)
    }
}

/// The skew matrix `S(ω) = [ω×]` of eq. (3.4): `hat(a)·b = a × b`. Linear; does not validate.
///
/// # Example
/// ```
/// use auv_core::geometry::so3;
/// use nalgebra::Vector3;
/// let a = Vector3::new(1.0, 2.0, 3.0);
/// let b = Vector3::new(-4.0, 0.5, 2.0);
/// assert_eq!(so3::hat(&a) * b, a.cross(&b));
/// assert_eq!(so3::vee(&so3::hat(&a)), a);
/// ```
#[must_use]
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The book's name for [`hat`]: `S(ω)` of eq. (3.4).
#[must_use]
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    hat(w)
}

/// The inverse of [`hat`]: the vector of the skew part `(M − Mᵀ)/2` of `m`, i.e.
/// `[m₃₂ − m₂₃, m₁₃ − m₃₁, m₂₁ − m₁₂]/2`. Linear; does not validate — see [`try_vee`].
#[must_use]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// [`vee`], after checking that `m` is skew within `tol` (max-abs entry of `M + Mᵀ`).
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `m` is not skew within `tol`.
pub fn try_vee(m: &Matrix3<f64>, tol: f64) -> Result<Vector3<f64>> {
    tolerance(tol)?;
    finite("so(3) entry", m.as_slice())?;
    let asym = (m + m.transpose()).amax();
    within("so(3) vee", "M + Mᵀ = 0", "max |M + Mᵀ|", asym, tol)?;
    Ok(vee(m))
}

/// Rodrigues' formula without validation.
pub(crate) fn exp_unchecked(w: &Vector3<f64>) -> So3 {
    let t = w.norm();
    let s = hat(w);
    let m = Matrix3::identity() + s * sinc(t) + s * s * one_minus_cos_over_t2(t);
    Rotation3::from_matrix_unchecked(m)
}

/// The exponential so(3) → SO(3) by Rodrigues' formula
/// `exp(ω) = I + (sin θ/θ)·S(ω) + ((1 − cos θ)/θ²)·S(ω)²`, θ = |ω|, with Taylor series for the
/// coefficients at small θ (so `exp` is accurate to rounding for every ω, including ω = 0).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if a component is not finite.
///
/// # Example
/// ```
/// use auv_core::geometry::so3;
/// use nalgebra::Vector3;
/// let w = Vector3::new(0.3, -1.2, 2.0);
/// let r = so3::exp(&w)?;
/// assert!((so3::log(&r)? - w).norm() < 1e-14);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn exp(w: &Vector3<f64>) -> Result<So3> {
    finite("so(3) component", w.as_slice())?;
    let r = exp_unchecked(w);
    no_overflow("so(3) component", w.amax(), r.matrix().as_slice())?;
    Ok(r)
}

/// The exponential as a unit quaternion `(cos(θ/2), (sin(θ/2)/θ)·ω)`, without validation.
pub(crate) fn exp_quaternion_unchecked(w: &Vector3<f64>) -> UnitQuaternion<f64> {
    let t = w.norm();
    let k = 0.5 * sinc(0.5 * t);
    UnitQuaternion::new_unchecked(Quaternion::new((0.5 * t).cos(), k * w.x, k * w.y, k * w.z))
}

/// The exponential so(3) → SO(3) as a unit quaternion `(cos(θ/2), (sin(θ/2)/θ)·ω)`; the same
/// rotation as [`exp`] (this form is what the Lie-group integrators use, since a unit
/// quaternion is cheap to renormalize).
///
/// # Errors
/// As [`exp`].
pub fn exp_quaternion(w: &Vector3<f64>) -> Result<UnitQuaternion<f64>> {
    finite("so(3) component", w.as_slice())?;
    let q = exp_quaternion_unchecked(w);
    no_overflow("so(3) component", w.amax(), q.coords.as_slice())?;
    Ok(q)
}

/// The logarithm without validation (`m` is assumed orthonormal with det +1).
pub(crate) fn log_unchecked(m: &Matrix3<f64>) -> Vector3<f64> {
    let a = vee(m); // = sin θ · n
    let s = a.norm();
    let c = 0.5 * (m.trace() - 1.0);
    let t = s.atan2(c);
    if c >= 0.0 {
        // θ ≤ π/2: the skew part determines the axis well.
        let f = if t < SERIES_SMALL {
            let t2 = t * t;
            1.0 + t2 / 6.0 * (1.0 + 7.0 * t2 / 60.0)
        } else {
            t / s
        };
        a * f
    } else {
        // θ > π/2: sin θ → 0 near π, so take the axis from the symmetric part
        // (M + Mᵀ)/2 − cos θ·I = (1 − cos θ)·n nᵀ, and its sign from the skew part.
        let b = 0.5 * (m + m.transpose()) - Matrix3::identity() * c;
        let d = b.diagonal();
        let k = d.imax();
        let mut n = b.column(k).normalize();
        if n.dot(&a) < 0.0 {
            n = -n;
        }
        n * t
    }
}

/// The logarithm SO(3) → so(3): `log R = θ·n`, θ ∈ [0, π], with `exp(log R) = R`.
///
/// θ is `atan2(|vee(R)|, (tr R − 1)/2)` (`vee(R) = sin θ·n` is the skew part; this is
/// accurate over the whole range). For θ ≤ π/2 the
/// axis comes from the skew part (`θ/sin θ` by its series at small θ); for θ > π/2 from the
/// symmetric part `(R + Rᵀ)/2 − cos θ·I = (1 − cos θ)·n nᵀ`, which stays well conditioned
/// at θ = π where the skew part vanishes. At θ = π exactly, `n` and `−n` are both logarithms;
/// the one returned is the normalized column of largest diagonal entry.
///
/// The input is assumed to be a rotation (its type promises it; use [`from_matrix`] to
/// validate a raw matrix).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if an entry is not finite.
pub fn log(r: &So3) -> Result<Vector3<f64>> {
    finite("SO(3) entry", r.matrix().as_slice())?;
    Ok(log_unchecked(r.matrix()))
}

/// The left Jacobian without validation.
pub(crate) fn left_jacobian_unchecked(w: &Vector3<f64>) -> Matrix3<f64> {
    let t = w.norm();
    let s = hat(w);
    Matrix3::identity() + s * one_minus_cos_over_t2(t) + s * s * t_minus_sin_over_t3(t)
}

/// The left Jacobian of SO(3),
/// `J(ω) = I + ((1 − cos θ)/θ²)·S(ω) + ((θ − sin θ)/θ³)·S(ω)²`, θ = |ω|. It is
/// `∫₀¹ exp(s·S(ω)) ds`, the `V` matrix of the SE(3) exponential, and satisfies
/// `d/dε exp(ω + ε δ) = S(J(ω)·δ)·exp(ω)` at ε = 0.
///
/// # Errors
/// As [`exp`].
pub fn left_jacobian(w: &Vector3<f64>) -> Result<Matrix3<f64>> {
    finite("so(3) component", w.as_slice())?;
    let j = left_jacobian_unchecked(w);
    no_overflow("so(3) component", w.amax(), j.as_slice())?;
    Ok(j)
}

/// The inverse left Jacobian without validation (θ < 2π assumed).
pub(crate) fn left_jacobian_inverse_unchecked(w: &Vector3<f64>) -> Matrix3<f64> {
    let t = w.norm();
    let s = hat(w);
    Matrix3::identity() - s * 0.5 + s * s * jinv_coefficient(t)
}

/// The inverse of [`left_jacobian`],
/// `J⁻¹(ω) = I − S(ω)/2 + (1/θ²)(1 − (θ/2)·cot(θ/2))·S(ω)²`.
///
/// # Errors
/// `InvalidParameter` for a non-finite component; [`Error::Domain`](crate::Error::Domain) if
/// θ = |ω| ≥ 2π, where `J` is singular (at θ = 2π) — logarithms have θ ≤ π, so this never
/// happens for `ω = log R`.
pub fn left_jacobian_inverse(w: &Vector3<f64>) -> Result<Matrix3<f64>> {
    finite("so(3) component", w.as_slice())?;
    let t = w.norm();
    if t >= 2.0 * core::f64::consts::PI {
        return Err(DomainError {
            map: "SO(3) inverse left Jacobian",
            condition: "|ω| < 2π",
            quantity: "|ω|",
            value: t,
        }
        .into());
    }
    Ok(left_jacobian_inverse_unchecked(w))
}

/// A rotation from a 3×3 matrix, after checking orthonormality (max-abs entry of `MᵀM − I`)
/// and `det M = +1`, both within `tol` (see [`MANIFOLD_TOLERANCE`](super::MANIFOLD_TOLERANCE)).
/// The matrix is returned as given (not re-orthonormalized).
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `M` is not orthonormal or is a reflection (det −1).
///
/// # Example
/// ```
/// use auv_core::geometry::{so3, MANIFOLD_TOLERANCE};
/// use nalgebra::{Matrix3, Vector3};
/// let r = so3::exp(&Vector3::new(0.1, 0.2, 0.3))?;
/// assert_eq!(so3::from_matrix(r.matrix(), MANIFOLD_TOLERANCE)?, r);
/// assert!(so3::from_matrix(&(-Matrix3::identity()), MANIFOLD_TOLERANCE).is_err());
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn from_matrix(m: &Matrix3<f64>, tol: f64) -> Result<So3> {
    tolerance(tol)?;
    finite("SO(3) entry", m.as_slice())?;
    let ortho = (m.transpose() * m - Matrix3::identity()).amax();
    within("SO(3) from_matrix", "MᵀM = I", "max |MᵀM − I|", ortho, tol)?;
    let det = m.determinant();
    within(
        "SO(3) from_matrix",
        "det M = +1",
        "|det M − 1|",
        (det - 1.0).abs(),
        tol,
    )?;
    Ok(Rotation3::from_matrix_unchecked(*m))
}
