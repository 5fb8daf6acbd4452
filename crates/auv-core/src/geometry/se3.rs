//! The group SE(3) of rigid motions of space (book §1.4.1) and its Lie algebra se(3).
//!
//! An element is `g = (R, p)` with homogeneous matrix `[[R, p], [0, 1]]` acting on points by
//! `x ↦ R x + p`; nalgebra's [`Isometry3`] is exactly this (composition `a * b`, inverse
//! `g.inverse()`, action `g * point`).
//!
//! A twist is `ξ = [v; ω]` — **linear part first**: `[v_x, v_y, v_z, ω_x, ω_y, ω_z]` — with
//!
//! ```text
//! ξ^ = [ S(ω)  v ]        exp(ξ^) = [ exp(S(ω))  J(ω)·v ]
//!      [  0    0 ]                  [    0         1    ]
//! ```
//!
//! where `S` is [`so3::hat`] and `J(ω) = I + ((1 − cos θ)/θ²)S + ((θ − sin θ)/θ³)S²` is the
//! left Jacobian of SO(3) ([`so3::left_jacobian`]), the "V matrix". The logarithm inverts it
//! with `v = J(ω)⁻¹ p`, `ω = log R` (θ ≤ π, so `J` is invertible).

use nalgebra::{Isometry3, Matrix3, Matrix4, Translation3, UnitQuaternion, Vector3, Vector6};

use super::check::{finite, no_overflow, tolerance, within};
use super::so3;
use crate::Result;

/// SE(3), as nalgebra's isometry (rotation stored as a unit quaternion).
pub type Se3 = Isometry3<f64>;

/// The angular part `ω = ξ[3..6]` of a twist.
#[must_use]
pub fn angular(xi: &Vector6<f64>) -> Vector3<f64> {
    xi.fixed_rows::<3>(3).into_owned()
}

/// The linear part `v = ξ[0..3]` of a twist.
#[must_use]
pub fn linear(xi: &Vector6<f64>) -> Vector3<f64> {
    xi.fixed_rows::<3>(0).into_owned()
}

/// The twist `[v; ω]`.
#[must_use]
pub fn twist(v: &Vector3<f64>, w: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// The hat map se(3) → 4×4 matrices, `[v; ω] ↦ [[S(ω), v], [0, 0]]`. Linear; does not validate.
#[must_use]
pub fn hat(xi: &Vector6<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&so3::hat(&angular(xi)));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&linear(xi));
    m
}

/// The inverse of [`hat`]: `[m₁₄, m₂₄, m₃₄; vee(upper-left block)]` (ignores the last row and
/// the symmetric part of the block). Linear; does not validate — see [`try_vee`].
#[must_use]
pub fn vee(m: &Matrix4<f64>) -> Vector6<f64> {
    let w = so3::vee(&m.fixed_view::<3, 3>(0, 0).into_owned());
    Vector6::new(m[(0, 3)], m[(1, 3)], m[(2, 3)], w.x, w.y, w.z)
}

/// [`vee`], after checking that `m` is in se(3) within `tol` (skew block, zero last row).
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `m` is not in se(3).
pub fn try_vee(m: &Matrix4<f64>, tol: f64) -> Result<Vector6<f64>> {
    tolerance(tol)?;
    finite("se(3) entry", m.as_slice())?;
    let dev = (m - hat(&vee(m))).amax();
    within(
        "se(3) vee",
        "M = [[S, v], [0, 0]], S skew",
        "max |M − hat(vee M)|",
        dev,
        tol,
    )?;
    Ok(vee(m))
}

pub(crate) fn exp_unchecked(xi: &Vector6<f64>) -> Se3 {
    let w = angular(xi);
    let p = so3::left_jacobian_unchecked(&w) * linear(xi);
    Isometry3::from_parts(Translation3::from(p), so3::exp_quaternion_unchecked(&w))
}

/// The exponential se(3) → SE(3), `exp([v; ω]^) = (exp(S(ω)), J(ω)·v)` (module doc), accurate
/// at small |ω| (series coefficients).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if a component is not finite
/// (reason [`NOT_FINITE`](super::NOT_FINITE)) or the result overflows (reason
/// [`OVERFLOW`](super::OVERFLOW)).
///
/// # Example
/// ```
/// use auv_core::geometry::se3;
/// use nalgebra::Vector6;
/// let xi = Vector6::new(1.0, -2.0, 0.5, 0.4, -0.3, 1.1);
/// let g = se3::exp(&xi)?;
/// assert!((se3::log(&g)? - xi).norm() < 1e-13);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn exp(xi: &Vector6<f64>) -> Result<Se3> {
    finite("se(3) component", xi.as_slice())?;
    let g = exp_unchecked(xi);
    no_overflow("se(3) component", xi.amax(), g.to_homogeneous().as_slice())?;
    Ok(g)
}

/// The logarithm SE(3) → se(3): `ω = so3::log(R)` (|ω| ≤ π), `v = J(ω)⁻¹·p`.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if a component is not finite.
pub fn log(g: &Se3) -> Result<Vector6<f64>> {
    finite("SE(3) quaternion", g.rotation.coords.as_slice())?;
    finite("SE(3) translation", g.translation.vector.as_slice())?;
    let r = g.rotation.to_rotation_matrix();
    let w = so3::log_unchecked(r.matrix());
    let v = so3::left_jacobian_inverse_unchecked(&w) * g.translation.vector;
    Ok(twist(&v, &w))
}

/// The homogeneous 4×4 matrix `[[R, p], [0, 1]]` of `g`.
#[must_use]
pub fn to_matrix(g: &Se3) -> Matrix4<f64> {
    g.to_homogeneous()
}

/// An SE(3) element from a homogeneous 4×4 matrix, after checking the last row
/// `[0, 0, 0, 1]` and the rotation block (as [`so3::from_matrix`]) within `tol`.
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if the last row is wrong or the block is not a rotation.
///
/// # Example
/// ```
/// use auv_core::geometry::{se3, MANIFOLD_TOLERANCE};
/// use nalgebra::Vector6;
/// let g = se3::exp(&Vector6::new(0.3, 2.0, -1.0, 0.5, 0.1, -0.2))?;
/// let back = se3::from_matrix(&se3::to_matrix(&g), MANIFOLD_TOLERANCE)?;
/// assert!((se3::to_matrix(&back) - se3::to_matrix(&g)).amax() < 1e-15);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn from_matrix(m: &Matrix4<f64>, tol: f64) -> Result<Se3> {
    tolerance(tol)?;
    finite("SE(3) entry", m.as_slice())?;
    let row = m[(3, 0)]
        .abs()
        .max(m[(3, 1)].abs())
        .max(m[(3, 2)].abs())
        .max((m[(3, 3)] - 1.0).abs());
    within(
        "SE(3) from_matrix",
        "last row = [0, 0, 0, 1]",
        "max |last row − [0, 0, 0, 1]|",
        row,
        tol,
    )?;
    let block: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let r = so3::from_matrix(&block, tol)?;
    Ok(Isometry3::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&r),
    ))
}
