//! ZYX Euler angles η = [φ, θ, ψ] (roll, pitch, yaw) and the kinematic maps of eqs. (3.1)–(3.5).
//!
//! The rotation from body to world (NED) coordinates is
//! `R(η) = Rz(ψ)·Ry(θ)·Rx(φ)`, with entries (c = cos, s = sin):
//!
//! ```text
//! r₁₁ = cψ cθ    r₁₂ = cψ sθ sφ − sψ cφ    r₁₃ = cψ sθ cφ + sψ sφ
//! r₂₁ = sψ cθ    r₂₂ = sψ sθ sφ + cψ cφ    r₂₃ = sψ sθ cφ − cψ sφ
//! r₃₁ = −sθ      r₃₂ = cθ sφ               r₃₃ = cθ cφ
//! ```
//!
//! This is eq. (3.2) **corrected**: the book prints `r₁₃ = sin θ cos φ cos ψ`, dropping the term
//! `+ sin ψ sin φ` (with the book's r₁₃ the first row is not a unit vector).
//!
//! The kinematics of eq. (3.3)–(3.5): `ṗ = R(η)·v` (`J₁(η) = R(η)`; with `v = [v_x, 0, 0]` only
//! the first column `r₁ = [cψ cθ, sψ cθ, −sθ]` matters, which is the book's `J₁`), and
//! `Ṙ = R·S(ω)` (eq. 3.4) is equivalent to `η̇ = J₂(η)·ω` with
//!
//! ```text
//!          [ 1   sφ tθ    cφ tθ  ]                [ 1    0     −sθ   ]
//! J₂(η) =  [ 0    cφ       −sφ   ]     J₂(η)⁻¹ =  [ 0    cφ    sφ cθ ]
//!          [ 0   sφ/cθ    cφ/cθ  ]                [ 0   −sφ    cφ cθ ]
//! ```
//!
//! `J₂` is singular at θ = ±π/2 (gimbal lock); `J₂⁻¹` (ω from Euler rates) is defined
//! everywhere. Angles are returned in the principal ranges φ, ψ ∈ (−π, π], θ ∈ [−π/2, π/2].
//!
//! The gimbal-lock test is `|cos θ| < tol` with default [`GIMBAL_LOCK_TOLERANCE`]; near it
//! the angles recovered from a rotation lose accuracy like `ε/|cos θ|` (ε ≈ 1.1e-16).

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3};

use super::check::{finite, principal, tolerance};
use super::so3::So3;
use crate::{Result, SingularityError, SingularityKind};

/// Default gimbal-lock tolerance on `|cos θ|`: states with `|cos θ| < 1e-9` (|θ ∓ π/2| below
/// about 1e-9 rad) are reported as [`SingularityKind::PitchGimbalLock`].
pub const GIMBAL_LOCK_TOLERANCE: f64 = 1e-9;

fn check_eta(eta: &Vector3<f64>) -> Result<()> {
    finite("Euler angle", eta.as_slice())
}

fn gimbal(eta: &[f64], cos_theta: f64, tol: f64) -> Result<()> {
    if cos_theta.abs() < tol {
        Err(SingularityError::new(SingularityKind::PitchGimbalLock, "cos θ", cos_theta, eta).into())
    } else {
        Ok(())
    }
}

/// The elementary rotation about x by φ, `Rx(φ) = [[1, 0, 0], [0, cφ, −sφ], [0, sφ, cφ]]`.
#[must_use]
pub fn rot_x(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// The elementary rotation about y by θ, `Ry(θ) = [[cθ, 0, sθ], [0, 1, 0], [−sθ, 0, cθ]]`.
#[must_use]
pub fn rot_y(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// The elementary rotation about z by ψ, `Rz(ψ) = [[cψ, −sψ, 0], [sψ, cψ, 0], [0, 0, 1]]`.
#[must_use]
pub fn rot_z(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R(η) = Rz(ψ)·Ry(θ)·Rx(φ)`, eqs. (3.1)–(3.2) (corrected r₁₃, see the module doc), for
/// `η = [φ, θ, ψ]`. Equal to nalgebra's `Rotation3::from_euler_angles(φ, θ, ψ)`.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if an angle is not finite.
///
/// # Example
/// ```
/// use auv_core::geometry::euler;
/// use nalgebra::Vector3;
/// let eta = Vector3::new(0.3, -1.0, 2.5);
/// let r = euler::rotation(&eta)?;
/// assert!((euler::from_rotation(&r)? - eta).amax() < 1e-14);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn rotation(eta: &Vector3<f64>) -> Result<So3> {
    check_eta(eta)?;
    let (sf, cf) = eta.x.sin_cos();
    let (st, ct) = eta.y.sin_cos();
    let (sp, cp) = eta.z.sin_cos();
    Ok(Rotation3::from_matrix_unchecked(Matrix3::new(
        cp * ct,
        cp * st * sf - sp * cf,
        cp * st * cf + sp * sf,
        sp * ct,
        sp * st * sf + cp * cf,
        sp * st * cf - cp * sf,
        -st,
        ct * sf,
        ct * cf,
    )))
}

/// The Euler angles `[φ, θ, ψ]` of a rotation, with the default [`GIMBAL_LOCK_TOLERANCE`];
/// see [`from_rotation_eps`].
///
/// # Errors
/// As [`from_rotation_eps`].
pub fn from_rotation(r: &So3) -> Result<Vector3<f64>> {
    from_rotation_eps(r, GIMBAL_LOCK_TOLERANCE)
}

/// The Euler angles `[φ, θ, ψ]` of a rotation: `cos θ = hypot(r₁₁, r₂₁) ≥ 0`,
/// `θ = atan2(−r₃₁, cos θ) ∈ [−π/2, π/2]`, `φ = atan2(r₃₂, r₃₃)`, `ψ = atan2(r₂₁, r₁₁)`, both in
/// `(−π, π]`.
///
/// Unlike nalgebra's `Rotation3::euler_angles` (which silently picks ψ = 0 there), a rotation
/// with `cos θ < tol` is an error: φ and ψ are not determined at gimbal lock.
///
/// # Errors
/// `InvalidParameter` for a non-finite entry or tolerance;
/// [`Error::Singularity`](crate::Error::Singularity) with kind
/// [`PitchGimbalLock`](SingularityKind::PitchGimbalLock) and value `cos θ` when `cos θ < tol`;
/// its `state` is the nine entries of `R`, row by row (φ and ψ are not defined there).
pub fn from_rotation_eps(r: &So3, tol: f64) -> Result<Vector3<f64>> {
    tolerance(tol)?;
    let m = r.matrix();
    finite("SO(3) entry", m.as_slice())?;
    let ct = m[(0, 0)].hypot(m[(1, 0)]);
    if ct < tol {
        let t = m.transpose();
        return Err(SingularityError::new(
            SingularityKind::PitchGimbalLock,
            "cos θ",
            ct,
            t.as_slice(),
        )
        .into());
    }
    let theta = (-m[(2, 0)]).atan2(ct);
    let phi = principal(m[(2, 1)].atan2(m[(2, 2)]));
    let psi = principal(m[(1, 0)].atan2(m[(0, 0)]));
    Ok(Vector3::new(phi, theta, psi))
}

/// `J₁(η) = R(η)`, the map from body linear velocity to `ṗ` (eq. 3.3).
///
/// # Errors
/// As [`rotation`].
pub fn linear_velocity_map(eta: &Vector3<f64>) -> Result<Matrix3<f64>> {
    Ok(rotation(eta)?.into_inner())
}

/// The first column `r₁ = [cψ cθ, sψ cθ, −sθ]` of `R(η)`: the book's `J₁(η)` of eq. (3.5),
/// `ṗ = r₁·v_x` for a vehicle moving along its body x axis only.
///
/// # Errors
/// As [`rotation`].
pub fn surge_direction(eta: &Vector3<f64>) -> Result<Vector3<f64>> {
    check_eta(eta)?;
    let (st, ct) = eta.y.sin_cos();
    let (sp, cp) = eta.z.sin_cos();
    Ok(Vector3::new(cp * ct, sp * ct, -st))
}

/// The Euler-rate map `J₂(η)` of eq. (3.5) (`η̇ = J₂(η)·ω`), with the default
/// [`GIMBAL_LOCK_TOLERANCE`]; see [`euler_rate_map_eps`].
///
/// # Errors
/// As [`euler_rate_map_eps`].
pub fn euler_rate_map(eta: &Vector3<f64>) -> Result<Matrix3<f64>> {
    euler_rate_map_eps(eta, GIMBAL_LOCK_TOLERANCE)
}

/// The Euler-rate map `J₂(η)` of eq. (3.5), `η̇ = J₂(η)·ω`, ω the body angular velocity
/// (matrix in the module doc).
///
/// # Errors
/// `InvalidParameter` for a non-finite angle or tolerance;
/// [`Error::Singularity`](crate::Error::Singularity) ([`PitchGimbalLock`](SingularityKind::PitchGimbalLock),
/// value `cos θ`, state η) when `|cos θ| < tol`.
pub fn euler_rate_map_eps(eta: &Vector3<f64>, tol: f64) -> Result<Matrix3<f64>> {
    tolerance(tol)?;
    check_eta(eta)?;
    let (sf, cf) = eta.x.sin_cos();
    let (st, ct) = eta.y.sin_cos();
    gimbal(eta.as_slice(), ct, tol)?;
    let tt = st / ct;
    Ok(Matrix3::new(
        1.0,
        sf * tt,
        cf * tt,
        0.0,
        cf,
        -sf,
        0.0,
        sf / ct,
        cf / ct,
    ))
}

/// The inverse Euler-rate map `J₂(η)⁻¹` (`ω = J₂(η)⁻¹·η̇`), defined for every η
/// (matrix in the module doc); its determinant is `cos θ`.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if an angle is not finite.
pub fn euler_rate_map_inverse(eta: &Vector3<f64>) -> Result<Matrix3<f64>> {
    check_eta(eta)?;
    let (sf, cf) = eta.x.sin_cos();
    let (st, ct) = eta.y.sin_cos();
    Ok(Matrix3::new(
        1.0,
        0.0,
        -st,
        0.0,
        cf,
        sf * ct,
        0.0,
        -sf,
        cf * ct,
    ))
}

/// The 6×6 kinematic map of Fossen, `J(η) = diag(R(η), J₂(η))`:
/// `[ṗ; η̇] = J(η)·[v; ω]` for body linear velocity v and angular velocity ω.
///
/// # Errors
/// As [`euler_rate_map`].
pub fn kinematics_6dof(eta: &Vector3<f64>) -> Result<Matrix6<f64>> {
    let j2 = euler_rate_map(eta)?;
    let r = rotation(eta)?;
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&j2);
    Ok(j)
}
