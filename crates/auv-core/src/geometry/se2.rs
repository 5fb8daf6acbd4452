//! The group SE(2) of rigid motions of the plane (book §1.3.2.5) and its Lie algebra se(2).
//!
//! An element is `g = (R, p)` with homogeneous matrix `[[R, p], [0, 1]]` acting on points by
//! `x ↦ R x + p`; nalgebra's [`Isometry2`] is exactly this (composition `a * b`, inverse
//! `g.inverse()`, action `g * point`).
//!
//! A twist is `ξ = [v_x, v_y, ω]` with
//!
//! ```text
//!        [ 0  −ω  v_x ]
//! ξ^  =  [ ω   0  v_y ]      exp(ξ^) = [ R(ω)  V(ω)·v ]     V(ω) = [ sin ω/ω       −(1 − cos ω)/ω ]
//!        [ 0   0   0  ]                [  0       1   ]            [ (1 − cos ω)/ω   sin ω/ω      ]
//! ```
//!
//! (V = I at ω = 0; the coefficients use Taylor series at small |ω|.)

use nalgebra::{Isometry2, Matrix2, Matrix3, Translation2, UnitComplex, Vector2, Vector3};

use super::check::{finite, no_overflow, tolerance, within};
use super::so2;
use super::so3::{one_minus_cos_over_t2, sinc};
use crate::Result;

/// SE(2), as nalgebra's isometry (rotation stored as a unit complex number).
pub type Se2 = Isometry2<f64>;

/// The hat map se(2) → 3×3 matrices, `[v_x, v_y, ω] ↦ [[0, −ω, v_x], [ω, 0, v_y], [0, 0, 0]]`.
/// Linear; does not validate.
#[must_use]
pub fn hat(xi: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -xi.z, xi.x, xi.z, 0.0, xi.y, 0.0, 0.0, 0.0)
}

/// The inverse of [`hat`]: `[m₁₃, m₂₃, (m₂₁ − m₁₂)/2]` (ignores the last row). Linear; does not
/// validate — see [`try_vee`].
#[must_use]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(0, 2)], m[(1, 2)], 0.5 * (m[(1, 0)] - m[(0, 1)]))
}

/// [`vee`], after checking that `m` is in se(2) within `tol`: skew upper-left block, zero
/// diagonal and zero last row.
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `m` is not in se(2).
pub fn try_vee(m: &Matrix3<f64>, tol: f64) -> Result<Vector3<f64>> {
    tolerance(tol)?;
    finite("se(2) entry", m.as_slice())?;
    let dev = (m - hat(&vee(m))).amax();
    within(
        "se(2) vee",
        "M = [[S, v], [0, 0]], S skew",
        "max |M − hat(vee M)|",
        dev,
        tol,
    )?;
    Ok(vee(m))
}

/// `V(ω)` of the exponential (see the module doc).
fn v_matrix(w: f64) -> Matrix2<f64> {
    let a = sinc(w.abs());
    let b = w * one_minus_cos_over_t2(w.abs());
    Matrix2::new(a, -b, b, a)
}

pub(crate) fn exp_unchecked(xi: &Vector3<f64>) -> Se2 {
    let p = v_matrix(xi.z) * Vector2::new(xi.x, xi.y);
    Isometry2::from_parts(Translation2::from(p), UnitComplex::new(xi.z))
}

/// The exponential se(2) → SE(2), `exp(ξ^) = (R(ω), V(ω)·v)` (module doc).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if a component is not finite
/// (reason [`NOT_FINITE`](super::NOT_FINITE)) or the result overflows (reason
/// [`OVERFLOW`](super::OVERFLOW)).
///
/// # Example
/// ```
/// use auv_core::geometry::se2;
/// use nalgebra::Vector3;
/// let xi = Vector3::new(1.0, -0.5, 2.5);
/// let g = se2::exp(&xi)?;
/// assert!((se2::log(&g)? - xi).norm() < 1e-14);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn exp(xi: &Vector3<f64>) -> Result<Se2> {
    finite("se(2) component", xi.as_slice())?;
    let g = exp_unchecked(xi);
    no_overflow("se(2) component", xi.amax(), g.to_homogeneous().as_slice())?;
    Ok(g)
}

/// The logarithm SE(2) → se(2): `ω = angle(R) ∈ (−π, π]`, `v = V(ω)⁻¹ p` with
/// `V⁻¹ = [[a, b], [−b, a]]/(a² + b²)`, `a = sin ω/ω`, `b = (1 − cos ω)/ω`
/// (`a² + b² = (sin(ω/2)/(ω/2))² ≥ 4/π²` on the principal range, so this is always defined).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if a component is not finite.
pub fn log(g: &Se2) -> Result<Vector3<f64>> {
    let c = g.rotation.complex();
    finite(
        "SE(2) component",
        &[c.re, c.im, g.translation.x, g.translation.y],
    )?;
    let w = principal_angle(c.re, c.im);
    let v = v_matrix(w);
    let det = v[(0, 0)] * v[(0, 0)] + v[(1, 0)] * v[(1, 0)];
    let inv = Matrix2::new(v[(0, 0)], v[(1, 0)], -v[(1, 0)], v[(0, 0)]) / det;
    let u = inv * g.translation.vector;
    Ok(Vector3::new(u.x, u.y, w))
}

fn principal_angle(re: f64, im: f64) -> f64 {
    let a = im.atan2(re);
    if a <= -core::f64::consts::PI {
        a + 2.0 * core::f64::consts::PI
    } else {
        a
    }
}

/// The homogeneous 3×3 matrix `[[R, p], [0, 1]]` of `g`.
#[must_use]
pub fn to_matrix(g: &Se2) -> Matrix3<f64> {
    g.to_homogeneous()
}

/// An SE(2) element from a homogeneous 3×3 matrix, after checking the last row `[0, 0, 1]`
/// and the rotation block (as [`so2::from_matrix`]) within `tol`.
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if the last row is not `[0, 0, 1]` or the block is not a rotation.
///
/// # Example
/// ```
/// use auv_core::geometry::{se2, MANIFOLD_TOLERANCE};
/// use nalgebra::Vector3;
/// let g = se2::exp(&Vector3::new(0.3, 2.0, -1.0))?;
/// let back = se2::from_matrix(&se2::to_matrix(&g), MANIFOLD_TOLERANCE)?;
/// assert!((se2::to_matrix(&back) - se2::to_matrix(&g)).amax() < 1e-15);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn from_matrix(m: &Matrix3<f64>, tol: f64) -> Result<Se2> {
    tolerance(tol)?;
    finite("SE(2) entry", m.as_slice())?;
    let row = (m[(2, 0)].abs())
        .max(m[(2, 1)].abs())
        .max((m[(2, 2)] - 1.0).abs());
    within(
        "SE(2) from_matrix",
        "last row = [0, 0, 1]",
        "max |last row − [0, 0, 1]|",
        row,
        tol,
    )?;
    let r = so2::from_matrix(&m.fixed_view::<2, 2>(0, 0).into_owned(), tol)?;
    let rot = UnitComplex::from_rotation_matrix(&r);
    Ok(Isometry2::from_parts(
        Translation2::new(m[(0, 2)], m[(1, 2)]),
        rot,
    ))
}
