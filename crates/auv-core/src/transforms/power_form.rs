//! The power form of the AUV kinematics (book §4.5.2, eqs. 4.35–4.38).
//!
//! From the chained coordinates `x` (eq. 3.23), the power-form coordinates are (eq. 4.37)
//!
//! ```text
//! y₁ = x₁,  y₂ = x₂,  y₃ = x₄,  y₄ = x₆,  z₁ = x₁x₂ − x₃,  z₂ = x₁x₄ − x₅
//! ```
//!
//! stored as `p = [y₁, y₂, y₃, y₄, z₁, z₂]` (the book's `z₃ = x₆` repeats `y₄` and is not
//! stored). With the same inputs `u` as the chained form, the power form is (eq. 4.38)
//!
//! ```text
//! ẏⱼ = uⱼ (j = 1…4),   ż₁ = y₁u₂,   ż₂ = y₁u₃
//! ```
//!
//! and the inverse map is `x = [y₁, y₂, y₁y₂ − z₁, y₃, y₁y₃ − z₂, y₄]`. Both maps are global
//! polynomial diffeomorphisms of ℝ⁶.

use nalgebra::{SVector, Vector6};

use crate::Result;
use crate::models::{DriftlessSystem, check_finite, check_result};
use crate::scalar::{Real, cst};

/// The power-form coordinates `p` of chained coordinates `x` (eq. 4.37).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for a non-finite component.
///
/// # Example
/// ```
/// use auv_core::transforms::{from_power, to_power};
/// use nalgebra::Vector6;
/// let x = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
/// let p = to_power(&x)?;
/// assert_eq!(p, Vector6::new(1.0, 2.0, 4.0, 6.0, 1.0 * 2.0 - 3.0, 1.0 * 4.0 - 5.0));
/// assert_eq!(from_power(&p)?, x);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[inline]
pub fn to_power(x: &Vector6<f64>) -> Result<Vector6<f64>> {
    check_finite("x", x.as_slice())?;
    check_result("x", Vector6::from(to_power_generic(&x.data.0[0])))
}

/// [`to_power`] over a generic scalar (for exact differentiation), unchecked.
#[must_use]
pub fn to_power_generic<T: Real>(x: &[T; 6]) -> [T; 6] {
    [
        x[0],
        x[1],
        x[3],
        x[5],
        x[0] * x[1] - x[2],
        x[0] * x[3] - x[4],
    ]
}

/// The chained coordinates `x` of power-form coordinates `p` (the inverse of eq. 4.37).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for a non-finite component.
#[inline]
pub fn from_power(p: &Vector6<f64>) -> Result<Vector6<f64>> {
    check_finite("p", p.as_slice())?;
    check_result(
        "p",
        Vector6::new(
            p[0],
            p[1],
            p[0] * p[1] - p[4],
            p[2],
            p[0] * p[2] - p[5],
            p[3],
        ),
    )
}

/// The power-form system (4.38) as a [`DriftlessSystem`]: fields `g₁ = e₁`,
/// `g₂ = e₂ + y₁e₅`, `g₃ = e₃ + y₁e₆`, `g₄ = e₄` on `p = [y₁, y₂, y₃, y₄, z₁, z₂]`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PowerSystem;

impl DriftlessSystem<6, 4> for PowerSystem {
    fn input_fields<T: Real>(&self, p: &[T; 6]) -> [[T; 6]; 4] {
        let (o, l) = (cst::<T>(0.0), cst::<T>(1.0));
        [
            [l, o, o, o, o, o],
            [o, l, o, o, p[0], o],
            [o, o, l, o, o, p[0]],
            [o, o, o, l, o, o],
        ]
    }
}

/// The power-form dynamics `ṗ` of (4.38) for inputs `u`.
#[must_use]
pub fn power_dynamics(p: &SVector<f64, 6>, u: &SVector<f64, 4>) -> SVector<f64, 6> {
    Vector6::new(u[0], u[1], u[2], u[3], p[0] * u[1], p[0] * u[2])
}
