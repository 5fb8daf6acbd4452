//! Backstepping on the reduced dynamic model (book §5.2.4, eqs. 5.23–5.39).

use nalgebra::{Matrix4, SVector, Vector4, Vector6};

use super::Controller;
use super::lyapunov_redesign::{RedesignBound, power_form_w};
use super::time_varying::TimeVaryingStabilizer;
use crate::disturbance::InputDisturbance;
use crate::models::ReducedDynamics;
use crate::reference::ReferencePoint;
use crate::scalar::Dual;
use crate::scalar::Real;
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
///
/// # Robust backstepping (book §6.2)
///
/// The same controller takes the input uncertainties of chapter 6, each with its bound
/// ([`RedesignBound`]) and the smooth redesign term [`RedesignBound::term`]:
///
/// * unmatched, `ẏ = g(y)(u + θ₂)` (6.28–6.44, [`with_unmatched`](Self::with_unmatched)): the
///   conceptual law becomes `H̄ = H + v₂(g(y)ᵀy)` (6.30), and — what the book's (6.43) misses —
///   θ₂ also enters `l̇` through `∂H̄/∂y · g(y)θ₂`, which the term
///   `v_l = A·v(ρ₂, Aᵀl)`, `A = ∂H̄/∂y · g(y)`, dominates;
/// * matched, `M u̇ = ū + θ₁` (6.45–6.56, [`with_matched`](Self::with_matched)):
///   `ū = M(u_n + Ḣ̄) + v₁(ρ₁, M⁻¹l)`, with `w = M⁻¹l` (the book's `l/M`);
/// * both (6.57–6.64): both options.
///
/// Then, exactly, `V̇_a ≤ yᵀg(y)H − k‖l‖² + φ^{−5/2}(ε₁ + 2ε₂)` whatever θ₁, θ₂ within their
/// bounds: the uncertain loop obeys the nominal loop's inequality up to a constant.
///
/// The disturbances themselves are part of the plant, not of the controller: θ₁ is given by
/// [`with_force_disturbance`](Self::with_force_disturbance) (it enters the dynamic model that
/// this controller integrates as its compensator), θ₂ by wrapping the controller in
/// [`crate::disturbance::UncertainInputs`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Backstepping {
    kinematic: TimeVaryingStabilizer,
    gain: f64,
    dynamics: ReducedDynamics,
    initial_inputs: Vector4<f64>,
    matched: Option<RedesignBound>,
    unmatched: Option<RedesignBound>,
    force_disturbance: Option<InputDisturbance>,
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
            matched: None,
            unmatched: None,
            force_disturbance: None,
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

    /// The same controller, robust to a matched uncertainty `M u̇ = ū + θ₁`,
    /// `‖θ₁‖ ≤ ρ₁ + κ₀‖v₁‖` (eqs. 6.45–6.56).
    #[must_use]
    pub const fn with_matched(mut self, bound: Option<RedesignBound>) -> Self {
        self.matched = bound;
        self
    }

    /// The same controller, robust to an unmatched uncertainty `ẏ = g(y)(u + θ₂)`,
    /// `‖θ₂‖ ≤ ρ₂ + κ₀‖v₂‖` (eqs. 6.28–6.44).
    #[must_use]
    pub const fn with_unmatched(mut self, bound: Option<RedesignBound>) -> Self {
        self.unmatched = bound;
        self
    }

    /// The plant's force disturbance θ₁(t): the dynamic model integrated as the compensator
    /// becomes `M u̇ = ū + θ₁(t)` (6.45). The controller does not know θ₁.
    #[must_use]
    pub const fn with_force_disturbance(mut self, theta: Option<InputDisturbance>) -> Self {
        self.force_disturbance = theta;
        self
    }

    /// The matched redesign bound, if any.
    #[must_use]
    pub const fn matched(&self) -> Option<&RedesignBound> {
        self.matched.as_ref()
    }

    /// The unmatched redesign bound, if any.
    #[must_use]
    pub const fn unmatched(&self) -> Option<&RedesignBound> {
        self.unmatched.as_ref()
    }

    /// The dynamic model.
    #[must_use]
    pub const fn dynamics(&self) -> &ReducedDynamics {
        &self.dynamics
    }

    /// The gain `k`.
    #[must_use]
    pub const fn gain(&self) -> f64 {
        self.gain
    }

    /// The conceptual law `H̄(y, t) = H(y, t) [+ v₂(g(y)ᵀy)]` over a generic scalar.
    fn conceptual_generic<T: Real>(&self, t: T, y: &[T; 6]) -> [T; 4] {
        let mut h = self.kinematic.law_generic(t, y);
        if let Some(b) = &self.unmatched {
            let v = b.term(T::from(b.rho()), &power_form_w(y));
            for (hi, vi) in h.iter_mut().zip(v) {
                *hi += vi;
            }
        }
        h
    }

    /// The conceptual control `H̄(y, t)` (= `H` without the unmatched redesign) and its exact
    /// total derivative `Ḣ̄` along the nominal motion `ẏ = g(y)u`.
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
        let h = self.conceptual_generic(td, &yd);
        (
            Vector4::from_fn(|i, _| h[i].re),
            Vector4::from_fn(|i, _| h[i].eps),
        )
    }

    /// `A = ∂H̄/∂y · g(y)` (4×4), column j the derivative of H̄ along the input field gⱼ.
    fn input_sensitivity(&self, t: f64, y: &Vector6<f64>) -> Matrix4<f64> {
        let mut a = Matrix4::zeros();
        for j in 0..4 {
            let gj = power_dynamics(y, &Vector4::from_fn(|i, _| f64::from(u8::from(i == j))));
            let yd: [Dual<f64>; 6] = std::array::from_fn(|i| Dual::new(y[i], gj[i]));
            let h = self.conceptual_generic(Dual::from(t), &yd);
            for i in 0..4 {
                a[(i, j)] = h[i].eps;
            }
        }
        a
    }

    /// The generalized force `ū` (eq. 5.38, with the robust terms of §6.2 when configured) at
    /// time `t`, power-form state `y`, inputs `u`.
    #[must_use]
    pub fn force(&self, t: f64, y: &Vector6<f64>, u: &Vector4<f64>) -> Vector4<f64> {
        let (h, h_dot) = self.conceptual(t, y, u);
        let l = u - h;
        let gty = Vector4::from(power_form_w(&y.data.0[0]));
        let mut u_n = -gty - l * self.gain;
        if let Some(b) = &self.unmatched {
            let a = self.input_sensitivity(t, y);
            let wl = a.transpose() * l;
            u_n += a * Vector4::from(b.term(b.rho(), &wl.data.0[0]));
        }
        let mut u_bar = self.dynamics.mass() * (u_n + h_dot);
        if let Some(b) = &self.matched {
            let w = self.dynamics.acceleration(&l);
            u_bar += Vector4::from(b.term(b.rho(), &w.data.0[0]));
        }
        u_bar
    }

    /// The augmented Lyapunov function `V_a = ½yᵀy + ½lᵀl`, `l = u − H̄` (eq. 5.32).
    #[must_use]
    pub fn lyapunov(&self, t: f64, y: &Vector6<f64>, u: &Vector4<f64>) -> f64 {
        let (h, _) = self.conceptual(t, y, u);
        0.5 * (y.norm_squared() + (u - h).norm_squared())
    }

    /// The bound on `V̇_a − (yᵀg(y)H − k‖l‖²)` that the robust terms guarantee:
    /// `φ^{−5/2}(ε₁ + 2ε₂)` (0 for the nominal law without disturbance).
    #[must_use]
    pub fn lyapunov_residual(&self) -> f64 {
        self.matched.map_or(0.0, |b| b.residual())
            + self.unmatched.map_or(0.0, |b| 2.0 * b.residual())
    }
}

impl Controller<4> for Backstepping {
    const NAME: &'static str = "backstepping";
    const TRACKS_REFERENCE: bool = false;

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
        let mut u_bar = self.force(t, &y, u);
        if let Some(d) = &self.force_disturbance {
            u_bar += d.at(t);
        }
        Ok((*u, self.dynamics.acceleration(&u_bar)))
    }
}
