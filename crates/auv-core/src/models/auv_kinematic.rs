//! The kinematic model of the AUV, book eqs. (3.6)–(3.13).

use nalgebra::{Rotation3, SMatrix, SVector};

use super::system::{DriftlessSystem, Pfaffian, check_finite};
use crate::Result;
use crate::error::{SINGULARITY_TOL, SingularityError, SingularityKind};
use crate::scalar::{Real, cst};

/// The kinematic model of an autonomous underwater vehicle (book §3.1, eqs. 3.6–3.13).
///
/// State `q = [x, y, z, φ, θ, ψ]` (NED position, roll, pitch, yaw), inputs
/// `v = [v_x, ω_x, ω_y, ω_z]` (forward speed along the body x axis and the body angular rates).
/// The vehicle cannot move sideways or vertically in its body frame, so
///
/// ```text
/// ṗ = v_x · R e₁ = v_x [cψ cθ, sψ cθ, −sθ]ᵀ              (3.3, 3.5)
/// η̇ = J₂(η) ω,  J₂ = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]]
/// ```
///
/// with input fields (eq. 3.12)
///
/// ```text
/// g₁ = [cθ cψ, cθ sψ, −sθ, 0, 0, 0]ᵀ       g₂ = [0, 0, 0, 1, 0, 0]ᵀ
/// g₃ = [0, 0, 0, sφ tθ, cφ, sφ/cθ]ᵀ       g₄ = [0, 0, 0, cφ tθ, −sφ, cφ/cθ]ᵀ
/// ```
///
/// The model is singular at θ = ±π/2 (gimbal lock of the Euler angles).
/// The two Pfaffian constraints `sᵀṗ = 0`, `aᵀṗ = 0` (eq. 3.9–3.10) say that the velocity has no
/// component along the body y axis `s` and z axis `a` (the second and third columns of R).
///
/// # Example
/// ```
/// use auv_core::models::{AuvKinematic, DriftlessSystem};
/// use nalgebra::{Vector4, Vector6};
/// // Pitched 30° nose-up and moving at 1 m/s: the vehicle rises (z decreases in NED).
/// let q = Vector6::new(0.0, 0.0, 0.0, 0.0, 30f64.to_radians(), 0.0);
/// let qdot = AuvKinematic.velocity(&q, &Vector4::new(1.0, 0.0, 0.0, 0.0))?;
/// assert!((qdot[2] + 0.5).abs() < 1e-15);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AuvKinematic;

impl DriftlessSystem<6, 4> for AuvKinematic {
    fn input_fields<T: Real>(&self, q: &[T; 6]) -> [[T; 6]; 4] {
        let (sphi, cphi) = q[3].sin_cos();
        let (sth, cth) = q[4].sin_cos();
        let (spsi, cpsi) = q[5].sin_cos();
        let tth = sth / cth;
        let (zero, one) = (cst::<T>(0.0), cst::<T>(1.0));
        [
            [cth * cpsi, cth * spsi, -sth, zero, zero, zero],
            [zero, zero, zero, one, zero, zero],
            [zero, zero, zero, sphi * tth, cphi, sphi / cth],
            [zero, zero, zero, cphi * tth, -sphi, cphi / cth],
        ]
    }

    fn check_state(&self, q: &SVector<f64, 6>) -> Result<()> {
        check_finite("q", q.as_slice())?;
        check_pitch(q)
    }

    fn input_matrix_unchecked(&self, q: &SVector<f64, 6>) -> SMatrix<f64, 6, 4> {
        let (sphi, cphi) = q[3].sin_cos();
        let (sth, cth) = q[4].sin_cos();
        let (spsi, cpsi) = q[5].sin_cos();
        let tth = sth / cth;
        #[rustfmt::skip]
        let g = SMatrix::<f64, 6, 4>::new(
            cth * cpsi, 0.0, 0.0,         0.0,
            cth * spsi, 0.0, 0.0,         0.0,
            -sth,       0.0, 0.0,         0.0,
            0.0,        1.0, sphi * tth,  cphi * tth,
            0.0,        0.0, cphi,        -sphi,
            0.0,        0.0, sphi / cth,  cphi / cth,
        );
        g
    }
}

impl Pfaffian<6, 2> for AuvKinematic {
    fn constraint_matrix(&self, q: &SVector<f64, 6>) -> Result<SMatrix<f64, 2, 6>> {
        check_finite("q", q.as_slice())?;
        let r = Rotation3::from_euler_angles(q[3], q[4], q[5]);
        let m = r.matrix();
        #[rustfmt::skip]
        let a = SMatrix::<f64, 2, 6>::new(
            m[(0, 1)], m[(1, 1)], m[(2, 1)], 0.0, 0.0, 0.0,
            m[(0, 2)], m[(1, 2)], m[(2, 2)], 0.0, 0.0, 0.0,
        );
        Ok(a)
    }
}

/// Rejects a pitch at gimbal lock, |cos θ| < [`SINGULARITY_TOL`].
fn check_pitch(q: &SVector<f64, 6>) -> Result<()> {
    let c = q[4].cos();
    if c.abs() < SINGULARITY_TOL {
        return Err(SingularityError::new(
            SingularityKind::PitchGimbalLock,
            "cos θ",
            c,
            q.as_slice(),
        )
        .into());
    }
    Ok(())
}
