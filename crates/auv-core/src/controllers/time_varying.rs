//! Smooth time-varying point stabilization in power form (book §4.5, eqs. 4.33–4.41).

use nalgebra::{SVector, Vector4, Vector6};

use super::saturation::Saturation;
use super::{Controller, power_form_control};
use crate::reference::ReferencePoint;
use crate::scalar::Real;
use crate::{Error, Result};

/// Which sign of the oscillating terms of (4.40) to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StabilizerForm {
    /// The law as printed, `u₂ = −y₂ + c₁σ(z₁)cos t`, `u₃ = −y₃ + c₂σ(z₂)cos t`. Averaging shows
    /// `ż₁ ≈ +(c₁/4)σ(ρ)σ(z₁)`: it pushes z away from the origin (see `docs/errata.md`).
    Printed,
    /// The corrected law, `u₂ = −y₂ − c₁σ(z₁)cos t`, `u₃ = −y₃ − c₂σ(z₂)cos t`, with averaged
    /// dynamics `ż₁ ≈ −(c₁/4)σ(ρ)σ(z₁)`, `ż₂ ≈ −(c₂/4)σ(ρ)σ(z₂)`: convergence to the origin.
    #[default]
    Corrected,
}

/// Parameters of the time-varying stabilizer, validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeVaryingStabilizerParams {
    /// Gain on the z₁ channel, `c₁ > 0`.
    pub c1: f64,
    /// Gain on the z₂ channel, `c₂ > 0`.
    pub c2: f64,
    /// The saturation σ (linear range ε, bound δ).
    pub saturation: Saturation,
    /// Printed or corrected sign (default: corrected).
    pub form: StabilizerForm,
}

impl TimeVaryingStabilizerParams {
    /// Validated parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `c₁, c₂` are finite and positive.
    pub fn new(c1: f64, c2: f64, saturation: Saturation, form: StabilizerForm) -> Result<Self> {
        for (name, value) in [("c1", c1), ("c2", c2)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    reason: "the gains must be finite and positive",
                });
            }
        }
        Ok(Self {
            c1,
            c2,
            saturation,
            form,
        })
    }
}

/// Smooth time-varying feedback stabilizing the origin (after Teel, Murray & Walsh), on the
/// power form `p = [y₁, y₂, y₃, y₄, z₁, z₂]` of eq. (4.38):
///
/// ```text
/// u₁ = −y₁ + σ(ρ)(cos t − sin t),        ρ = z₁² + z₂² + z₃²,  z₃ = y₄ = x₆
/// u₂ = −y₂ ∓ c₁σ(z₁) cos t
/// u₃ = −y₃ ∓ c₂σ(z₂) cos t
/// u₄ = −y₄
/// ```
///
/// (upper sign: [`StabilizerForm::Corrected`]; the book prints the lower one, eq. 4.40). The
/// `(cos t − sin t)` excitation makes `y₁ → σ(ρ) cos t`, and the averaged `z`-dynamics are
/// `ż₁ ≈ −(c₁/4)σ(ρ)σ(z₁)`, cubic near the origin: the convergence is algebraic
/// (|z| ~ t^{−1/2}), not exponential, as for any smooth time-varying stabilizer of a
/// nonholonomic system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeVaryingStabilizer {
    params: TimeVaryingStabilizerParams,
}

impl TimeVaryingStabilizer {
    /// The controller with the given parameters.
    #[must_use]
    pub const fn new(params: TimeVaryingStabilizerParams) -> Self {
        Self { params }
    }

    /// The parameters.
    #[must_use]
    pub const fn params(&self) -> &TimeVaryingStabilizerParams {
        &self.params
    }

    /// The power-form inputs `u = H(p, t)` at time `t` and power-form state `p`.
    #[must_use]
    pub fn law(&self, t: f64, p: &Vector6<f64>) -> Vector4<f64> {
        Vector4::from(self.law_generic(t, &p.data.0[0]))
    }

    /// [`law`](Self::law) over a generic scalar (time included), so that `∂H/∂p` and `∂H/∂t`
    /// are exact with dual numbers (backstepping, eq. 5.31, needs both).
    #[must_use]
    pub fn law_generic<T: Real>(&self, t: T, p: &[T; 6]) -> [T; 4] {
        let TimeVaryingStabilizerParams {
            c1,
            c2,
            saturation: sat,
            form,
        } = self.params;
        let (s, c) = t.sin_cos();
        let (y1, y2, y3, y4, z1, z2) = (p[0], p[1], p[2], p[3], p[4], p[5]);
        let rho = z1 * z1 + z2 * z2 + y4 * y4;
        let sign = match form {
            StabilizerForm::Printed => 1.0,
            StabilizerForm::Corrected => -1.0,
        };
        [
            -y1 + sat.eval_generic(rho) * (c - s),
            -y2 + sat.eval_generic(z1) * c * (sign * c1),
            -y3 + sat.eval_generic(z2) * c * (sign * c2),
            -y4,
        ]
    }
}

impl Controller<0> for TimeVaryingStabilizer {
    const NAME: &'static str = "time-varying-point-stabilization";
    const TRACKS_REFERENCE: bool = false;

    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        _zeta: &SVector<f64, 0>,
        _r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, 0>)> {
        power_form_control(x, |p| self.law(t, p))
    }
}
