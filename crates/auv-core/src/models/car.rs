//! The car-like robot with rear-wheel drive, book eq. (2.18)–(2.19).

use nalgebra::{SMatrix, SVector};

use super::system::{DriftlessSystem, Pfaffian, check_finite};
use crate::error::{SINGULARITY_TOL, SingularityError, SingularityKind};
use crate::scalar::{Real, cst};
use crate::{Error, Result};

/// The car-like robot with rear-wheel drive (book §2.7, eq. 2.19).
///
/// State `q = [x, y, θ, φ]` (rear-axle position, heading, steering angle), inputs
/// `v = [v₁, v₂]` (rear driving speed, steering rate), wheelbase `l`:
///
/// ```text
/// ẋ = cos θ · v₁,   ẏ = sin θ · v₁,   θ̇ = tan φ / l · v₁,   φ̇ = v₂
/// ```
///
/// Two Pfaffian constraints (eq. 2.18), one per wheel:
/// `ẋ sin(θ+φ) − ẏ cos(θ+φ) − θ̇ l cos φ = 0` and `ẋ sin θ − ẏ cos θ = 0`.
/// The model is singular at φ = ±π/2 (the car is "jammed").
///
/// # Example
/// ```
/// use auv_core::models::{Car, DriftlessSystem};
/// use nalgebra::{Vector2, Vector4};
/// let car = Car::new(2.0)?;
/// let qdot = car.velocity(&Vector4::new(0.0, 0.0, 0.0, 0.0), &Vector2::new(1.0, 0.3))?;
/// assert_eq!(qdot, Vector4::new(1.0, 0.0, 0.0, 0.3));
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    wheelbase: f64,
}

impl Car {
    /// A car with wheelbase `l` (distance between the axles, m).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `l` is not finite and positive.
    pub fn new(wheelbase: f64) -> Result<Self> {
        if !(wheelbase.is_finite() && wheelbase > 0.0) {
            return Err(Error::InvalidParameter {
                name: "wheelbase",
                value: wheelbase,
                reason: "the wheelbase must be finite and positive",
            });
        }
        Ok(Self { wheelbase })
    }

    /// The wheelbase `l`.
    #[must_use]
    pub const fn wheelbase(&self) -> f64 {
        self.wheelbase
    }
}

impl DriftlessSystem<4, 2> for Car {
    fn input_fields<T: Real>(&self, q: &[T; 4]) -> [[T; 4]; 2] {
        let (s, c) = q[2].sin_cos();
        let (zero, one) = (cst::<T>(0.0), cst::<T>(1.0));
        [
            [c, s, q[3].tan() / self.wheelbase, zero],
            [zero, zero, zero, one],
        ]
    }

    fn check_state(&self, q: &SVector<f64, 4>) -> Result<()> {
        check_finite("q", q.as_slice())?;
        let c = q[3].cos();
        if c.abs() < SINGULARITY_TOL {
            return Err(SingularityError::new(
                SingularityKind::SteeringJammed,
                "cos φ",
                c,
                q.as_slice(),
            )
            .into());
        }
        Ok(())
    }
}

impl Pfaffian<4, 2> for Car {
    fn constraint_matrix(&self, q: &SVector<f64, 4>) -> Result<SMatrix<f64, 2, 4>> {
        check_finite("q", q.as_slice())?;
        let (s, c) = q[2].sin_cos();
        let (sf, cf) = (q[2] + q[3]).sin_cos();
        Ok(SMatrix::<f64, 2, 4>::new(
            sf,
            -cf,
            -self.wheelbase * q[3].cos(),
            0.0,
            s,
            -c,
            0.0,
            0.0,
        ))
    }
}
