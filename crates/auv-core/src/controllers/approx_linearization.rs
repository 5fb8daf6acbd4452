//! Trajectory tracking by approximate linearization of the chained form (book §4.3,
//! eqs. 4.11–4.19).

use nalgebra::{SVector, Vector4, Vector6};

use super::place::{Pole, place_chained};
use super::{Controller, require_reference};
use crate::error::{SINGULARITY_TOL, SingularityError, SingularityKind};
use crate::reference::ReferencePoint;
use crate::{Error, Result};

/// The six gains `k₁ … k₆` of the approximate-linearization law (4.17), validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApproxLinearizationGains {
    k: [f64; 6],
}

impl ApproxLinearizationGains {
    /// Gains given directly.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless every gain is finite and positive (k₁, k₆ > 0 and
    /// `s² + k₂s + k₃`, `s² + k₄s + k₅` Hurwitz).
    pub fn new(k: [f64; 6]) -> Result<Self> {
        const NAMES: [&str; 6] = ["k1", "k2", "k3", "k4", "k5", "k6"];
        for (name, &value) in NAMES.iter().zip(&k) {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    reason: "the gains must be finite and positive (Hurwitz chains)",
                });
            }
        }
        Ok(Self { k })
    }

    /// Gains placing all six closed-loop poles at `p` (real, negative): the book's choice
    /// `p = −2` gives `k₁ = k₆ = 2`, `k₂ … k₅ = 4` (§4.3.1).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `p` is finite and negative.
    pub fn from_repeated_pole(p: f64) -> Result<Self> {
        Self::new(place_chained(
            p,
            &[Pole::Real(p); 2],
            &[Pole::Real(p); 2],
            p,
        )?)
    }

    /// The gains `[k₁, …, k₆]`.
    #[must_use]
    pub const fn k(&self) -> [f64; 6] {
        self.k
    }
}

/// Tracking by approximate linearization (eqs. 4.16–4.17): in chained coordinates, with the
/// error `xₑ = x − x_d`,
///
/// ```text
/// u₁ = u_d1 − k₁xₑ₁
/// u₂ = u_d2 − k₂xₑ₂ − (k₃/u_d1)·xₑ₃
/// u₃ = u_d3 − k₄xₑ₄ − (k₅/u_d1)·xₑ₅
/// u₄ = u_d4 − k₆xₑ₆
/// ```
///
/// The linearized closed loop `ẋₑ = (A − BK)xₑ` has the characteristic polynomial
/// `(s + k₁)(s² + k₂s + k₃)(s² + k₄s + k₅)(s + k₆)` for any `u_d1 ≠ 0`; the printed closed-loop
/// matrix (4.19) has the wrong signs (see `docs/errata.md`). Locally exponentially stable; the
/// closed loop here is the nonlinear vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApproxLinearization {
    gains: ApproxLinearizationGains,
}

impl ApproxLinearization {
    /// The controller with the given gains.
    #[must_use]
    pub const fn new(gains: ApproxLinearizationGains) -> Self {
        Self { gains }
    }

    /// The gains.
    #[must_use]
    pub const fn gains(&self) -> &ApproxLinearizationGains {
        &self.gains
    }

    /// The feedback matrix `K(t)` of (4.18) for the reference input `u_d1`.
    ///
    /// # Errors
    /// [`SingularityKind::StoppedReference`] when `|u_d1| <` [`SINGULARITY_TOL`].
    pub fn feedback_matrix(&self, u_d1: f64) -> Result<nalgebra::Matrix4x6<f64>> {
        check_ud1(u_d1, None)?;
        let k = self.gains.k;
        #[rustfmt::skip]
        let m = nalgebra::Matrix4x6::new(
            k[0], 0.0,  0.0,          0.0,  0.0,          0.0,
            0.0,  k[1], k[2] / u_d1,  0.0,  0.0,          0.0,
            0.0,  0.0,  0.0,          k[3], k[4] / u_d1,  0.0,
            0.0,  0.0,  0.0,          0.0,  0.0,          k[5],
        );
        Ok(m)
    }
}

/// Rejects a stopped (or non-finite) reference speed `u_d1`: the gains divide by it.
// Inlined into every right-hand side; the error is built out of line.
#[inline]
fn check_ud1(u_d1: f64, r: Option<&ReferencePoint>) -> Result<()> {
    if u_d1.abs() < SINGULARITY_TOL || !u_d1.is_finite() {
        return Err(stopped_reference(u_d1, r));
    }
    Ok(())
}

#[cold]
fn stopped_reference(u_d1: f64, r: Option<&ReferencePoint>) -> crate::Error {
    let (state, t) = r.map_or((vec![u_d1], None), |r| (r.x.as_slice().to_vec(), Some(r.t)));
    let mut e = SingularityError::new(SingularityKind::StoppedReference, "u_d1", u_d1, &state);
    e.t = t;
    e.into()
}

impl Controller<0> for ApproxLinearization {
    const NAME: &'static str = "approximate-linearization";
    const TRACKS_REFERENCE: bool = true;

    // Inlined into the closed loop's right-hand side, which keeps its result in registers.
    #[inline(always)]
    fn control(
        &self,
        _t: f64,
        x: &Vector6<f64>,
        _zeta: &SVector<f64, 0>,
        r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, 0>)> {
        let r = require_reference(r)?;
        let ud1 = r.u[0];
        check_ud1(ud1, Some(r))?;
        let e = x - r.x;
        let k = &self.gains.k;
        let u = Vector4::new(
            r.u[0] - k[0] * e[0],
            r.u[1] - k[1] * e[1] - k[2] / ud1 * e[2],
            r.u[2] - k[3] * e[3] - k[4] / ud1 * e[4],
            r.u[3] - k[5] * e[5],
        );
        Ok((u, SVector::zeros()))
    }
}
