//! The unicycle, book eq. (2.16)–(2.17).

use nalgebra::{SMatrix, SVector};

use super::system::{DriftlessSystem, Pfaffian, check_finite};
use crate::Result;
use crate::scalar::{Real, cst};

/// The unicycle: a wheel rolling without slipping on the plane (book §2.7, eq. 2.17).
///
/// State `q = [x, y, θ]` (position and heading), inputs `v = [v₁, v₂]` (forward speed, turn
/// rate):
///
/// ```text
/// ẋ = cos θ · v₁,   ẏ = sin θ · v₁,   θ̇ = v₂
/// ```
///
/// subject to the single Pfaffian constraint `ẋ sin θ − ẏ cos θ = 0` (eq. 2.16).
///
/// # Example
/// ```
/// use auv_core::models::{DriftlessSystem, Unicycle};
/// use nalgebra::{Vector2, Vector3};
/// let qdot = Unicycle.velocity(&Vector3::new(0.0, 0.0, 0.0), &Vector2::new(2.0, 0.5))?;
/// assert_eq!(qdot, Vector3::new(2.0, 0.0, 0.5));
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Unicycle;

impl DriftlessSystem<3, 2> for Unicycle {
    fn input_fields<T: Real>(&self, q: &[T; 3]) -> [[T; 3]; 2] {
        let (s, c) = q[2].sin_cos();
        let (zero, one) = (cst::<T>(0.0), cst::<T>(1.0));
        [[c, s, zero], [zero, zero, one]]
    }
}

impl Pfaffian<3, 1> for Unicycle {
    fn constraint_matrix(&self, q: &SVector<f64, 3>) -> Result<SMatrix<f64, 1, 3>> {
        check_finite("q", q.as_slice())?;
        let (s, c) = q[2].sin_cos();
        Ok(SMatrix::<f64, 1, 3>::new(s, -c, 0.0))
    }
}
