//! The rotation group SO(2) of the plane (book §1.3.2.1–§1.3.2.4) and its Lie algebra so(2).
//!
//! A rotation by the angle `θ` (counter-clockwise) is
//!
//! ```text
//! R_θ = exp(θ·Ĵ) = [cos θ  −sin θ]      Ĵ = hat(1) = [0  −1]
//!                  [sin θ   cos θ]                   [1   0]
//! ```
//!
//! so(2) is one-dimensional: `hat(ω) = [[0, −ω], [ω, 0]]` and `vee` reads `ω` back.

use nalgebra::{Matrix2, Rotation2};

use super::check::{finite, principal, tolerance, within};
use crate::Result;

/// SO(2), as nalgebra's rotation matrix.
pub type So2 = Rotation2<f64>;

/// Wraps an angle to the principal range (−π, π].
///
/// Exact for angles already in range; NaN and infinities pass through (they are rejected
/// where angles are validated).
///
/// # Example
/// ```
/// use auv_core::geometry::so2::wrap_angle;
/// use std::f64::consts::PI;
/// assert_eq!(wrap_angle(0.5), 0.5);
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    let w = a - TAU * ((a + PI) / TAU).floor();
    if w <= -PI { w + TAU } else { w }
}

/// The rotation by `angle` radians (counter-clockwise), `R_θ` of §1.3.2.1.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if `angle` is not finite.
///
/// # Example
/// ```
/// use auv_core::geometry::so2;
/// let r = so2::rotation(0.7)?;
/// assert!((so2::angle(&r)? - 0.7).abs() < 1e-15);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn rotation(angle: f64) -> Result<So2> {
    finite("angle", &[angle])?;
    Ok(Rotation2::new(angle))
}

/// The angle of a rotation, `atan2(r₂₁, r₁₁)`, in the principal range `(−π, π]`.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if an entry is not finite.
pub fn angle(r: &So2) -> Result<f64> {
    let m = r.matrix();
    finite("SO(2) entry", m.as_slice())?;
    Ok(principal(m[(1, 0)].atan2(m[(0, 0)])))
}

/// The exponential map so(2) → SO(2); the same as [`rotation`].
///
/// # Errors
/// As [`rotation`].
pub fn exp(omega: f64) -> Result<So2> {
    rotation(omega)
}

/// The logarithm SO(2) → so(2) (as the scalar ω ∈ (−π, π]); the same as [`angle`].
///
/// # Errors
/// As [`angle`].
pub fn log(r: &So2) -> Result<f64> {
    angle(r)
}

/// `hat(ω) = [[0, −ω], [ω, 0]]`, the so(2) element of the rate ω. Linear; does not validate.
#[must_use]
pub fn hat(omega: f64) -> Matrix2<f64> {
    Matrix2::new(0.0, -omega, omega, 0.0)
}

/// The inverse of [`hat`] on skew matrices: `(m₂₁ − m₁₂)/2` (the skew part of any matrix).
/// Linear; does not validate — see [`try_vee`].
#[must_use]
pub fn vee(m: &Matrix2<f64>) -> f64 {
    0.5 * (m[(1, 0)] - m[(0, 1)])
}

/// [`vee`], after checking that `m` is skew within `tol` (max-abs entry of `m + mᵀ`).
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `m` is not skew within `tol`.
pub fn try_vee(m: &Matrix2<f64>, tol: f64) -> Result<f64> {
    tolerance(tol)?;
    finite("so(2) entry", m.as_slice())?;
    let asym = (m + m.transpose()).amax();
    within("so(2) vee", "M + Mᵀ = 0", "max |M + Mᵀ|", asym, tol)?;
    Ok(vee(m))
}

/// A rotation from a 2×2 matrix, after checking orthonormality (max-abs entry of `MᵀM − I`)
/// and `det M = +1`, both within `tol`.
///
/// The matrix is returned as given (not re-orthonormalized).
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `M` is not orthonormal or has determinant `−1` (a reflection).
///
/// # Example
/// ```
/// use auv_core::geometry::{so2, MANIFOLD_TOLERANCE};
/// let r = so2::rotation(-2.0)?;
/// let back = so2::from_matrix(r.matrix(), MANIFOLD_TOLERANCE)?;
/// assert_eq!(back, r);
/// let reflection = nalgebra::Matrix2::new(1.0, 0.0, 0.0, -1.0);
/// assert!(so2::from_matrix(&reflection, MANIFOLD_TOLERANCE).is_err());
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn from_matrix(m: &Matrix2<f64>, tol: f64) -> Result<So2> {
    tolerance(tol)?;
    finite("SO(2) entry", m.as_slice())?;
    let ortho = (m.transpose() * m - Matrix2::identity()).amax();
    within("SO(2) from_matrix", "MᵀM = I", "max |MᵀM − I|", ortho, tol)?;
    let det = m.determinant();
    within(
        "SO(2) from_matrix",
        "det M = +1",
        "|det M − 1|",
        (det - 1.0).abs(),
        tol,
    )?;
    Ok(Rotation2::from_matrix_unchecked(*m))
}
