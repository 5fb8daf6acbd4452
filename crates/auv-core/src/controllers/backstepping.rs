//! Backstepping on the reduced dynamic model (book §5.2.4, eqs. 5.23–5.39).

use nalgebra::{SVector, Vector4, Vector6};

use super::Controller;
use super::time_varying::TimeVaryingStabilizer;
use crate::models::ReducedDynamics;
use crate::reference::ReferencePoint;
use crate::scalar::Dual;
use crate::transforms::power_form::{power_dynamics, to_power};
use crate::{Error, Result};

/// Backstepping from the kinematic stabilizer `H(y, t)` (eq. 4.40, corrected sign) to the
/// reduced dynamics `M u̇ = ū` (eq. 5.12):
///
/// ```text
/// l = u − H(y, t)                                 (error to the conceptual control, 5.27)
/// u_n = −(∂V/∂y · g(y))ᵀ − k·l = −g(y)ᵀy − k·l    (V = ½yᵀy, eq. 5.35/5.37)
/// ū = M·(u_n + Ḣ),  Ḣ = ∂H/∂t + ∂H/∂y · g(y)u     (eq. 5.38)
/// ```
///
/// The book's eq. (5.31) drops `∂H/∂t`, but H is time-varying (cos t, sin t), so without it `l`
/// does not obey `l̇ = u_n`; here Ḣ is exact, from one dual-number evaluation of H along
/// `(ṫ, ẏ) = (1, g(y)u)`. Then `l̇ = u_n` holds exactly and the augmented function
/// `V_a = ½yᵀy + ½lᵀl` satisfies `V̇_a = yᵀg(y)H − k lᵀl`.
///
/// As a [`Controller`], the compensator is the power-form input `u` itself (4 states): the
/// closed loop integrates the vehicle configuration q together with the dynamic state u, and
/// drives the kinematics with u.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Backstepping {
    kinematic: TimeVaryingStabilizer,
    gain: f64,
    dynamics: ReducedDynamics,
    initial_inputs: Vector4<f64>,
}

impl Backstepping {
    /// Backstepping with gain `k > 0` on the error `l`, the vehicle starting at rest (u(0) = 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `k` is finite and positive.
    pub fn new(
        kinematic: TimeVaryingStabilizer,
        gain: f64,
        dynamics: ReducedDynamics,
    ) -> Result<Self> {
        if !(gain.is_finite() && gain > 0.0) {
            return Err(Error::InvalidParameter {
                name: "k",
                value: gain,
                reason: "the backstepping gain must be finite and positive",
            });
        }
        Ok(Self {
            kinematic,
            gain,
            dynamics,
            initial_inputs: Vector4::zeros(),
        })
    }

    /// The same controller with the vehicle starting with power-form inputs `u0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-finite `u0`.
    pub fn with_initial_inputs(mut self, u0: Vector4<f64>) -> Result<Self> {
        crate::models::check_finite("u0", u0.as_slice())?;
        self.initial_inputs = u0;
        Ok(self)
    }

    /// The conceptual control `H(y, t)` and its exact total derivative `Ḣ` along the motion
    /// with inputs `u`.
    #[must_use]
    pub fn conceptual(
        &self,
        t: f64,
        y: &Vector6<f64>,
        u: &Vector4<f64>,
    ) -> (Vector4<f64>, Vector4<f64>) {
        let ydot = power_dynamics(y, u);
        let td = Dual::new(t, 1.0);
        let yd: [Dual<f64>; 6] = std::array::from_fn(|i| Dual::new(y[i], ydot[i]));
        let h = self.kinematic.law_generic(td, &yd);
        (
            Vector4::from_fn(|i, _| h[i].re),
            Vector4::from_fn(|i, _| h[i].eps),
        )
    }

    /// The generalized force `ū` (eq. 5.38) at time `t`, power-form state `y`, inputs `u`.
    #[must_use]
    pub fn force(&self, t: f64, y: &Vector6<f64>, u: &Vector4<f64>) -> Vector4<f64> {
        let (h, h_dot) = self.conceptual(t, y, u);
        let l = u - h;
        // g(y)ᵀy with g₁ = e₁, g₂ = e₂ + y₁e₅, g₃ = e₃ + y₁e₆, g₄ = e₄ (eq. 4.38).
        let gty = Vector4::new(y[0], y[1] + y[0] * y[4], y[2] + y[0] * y[5], y[3]);
        let u_n = -gty - l * self.gain;
        self.dynamics.mass() * (u_n + h_dot)
    }

    /// The augmented Lyapunov function `V_a = ½yᵀy + ½lᵀl` (eq. 5.32).
    #[must_use]
    pub fn lyapunov(&self, t: f64, y: &Vector6<f64>, u: &Vector4<f64>) -> f64 {
        let (h, _) = self.conceptual(t, y, u);
        0.5 * (y.norm_squared() + (u - h).norm_squared())
    }
}

impl Controller<4> for Backstepping {
    fn name(&self) -> &'static str {
        "backstepping"
    }

    fn tracks_reference(&self) -> bool {
        false
    }

    fn initial_compensator(
        &self,
        _t0: f64,
        _x0: &Vector6<f64>,
        _r0: Option<&ReferencePoint>,
    ) -> Result<SVector<f64, 4>> {
        Ok(self.initial_inputs)
    }

    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        u: &SVector<f64, 4>,
        _r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, 4>)> {
        let y = to_power(x)?;
        let u_bar = self.force(t, &y, u);
        Ok((*u, self.dynamics.acceleration(&u_bar)))
    }
}
