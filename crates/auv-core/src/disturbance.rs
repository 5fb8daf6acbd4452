//! Disturbances acting on the closed loop.

use nalgebra::Vector4;

use crate::Result;
use crate::models::check_finite;

/// An additive disturbance on the body inputs, `v_applied = v + d(t)` with
/// `d(t) = bias + amplitude ⊙ sin(ω t + phase)` per channel `[v_x, ω_x, ω_y, ω_z]`.
///
/// It models actuator bias and periodic (e.g. wave-induced) errors of the inner velocity loops
/// that the kinematic model assumes perfect. Chapter 6 (issue #6) adds state-dependent and
/// random input uncertainty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputDisturbance {
    bias: Vector4<f64>,
    amplitude: Vector4<f64>,
    omega: f64,
    phase: Vector4<f64>,
}

impl InputDisturbance {
    /// A validated disturbance.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a non-finite value.
    pub fn new(
        bias: Vector4<f64>,
        amplitude: Vector4<f64>,
        omega: f64,
        phase: Vector4<f64>,
    ) -> Result<Self> {
        check_finite("disturbance.bias", bias.as_slice())?;
        check_finite("disturbance.amplitude", amplitude.as_slice())?;
        check_finite("disturbance.omega", &[omega])?;
        check_finite("disturbance.phase", phase.as_slice())?;
        Ok(Self {
            bias,
            amplitude,
            omega,
            phase,
        })
    }

    /// `d(t)`.
    #[must_use]
    pub fn at(&self, t: f64) -> Vector4<f64> {
        Vector4::from_fn(|i, _| {
            self.bias[i] + self.amplitude[i] * (self.omega * t + self.phase[i]).sin()
        })
    }
}
