//! Trajectory tracking by dynamic feedback linearization (book §4.4.2, eqs. 4.20–4.32).

use nalgebra::{SVector, Vector2, Vector4, Vector6};

use super::SpeedBounds;
use super::{Controller, SingularSet, require_reference};
use crate::error::{SINGULARITY_TOL, SingularityError, SingularityKind};
use crate::reference::ReferencePoint;
use crate::{Error, Result};

/// PD gains `k_v`, `k_p` of the four output chains (eq. 4.30), validated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains {
    kv: [f64; 4],
    kp: [f64; 4],
}

impl PdGains {
    /// Gains per output `z = (x₁, x₃, x₅, x₆)`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless all are finite and positive (so every
    /// `s² + k_v s + k_p` is Hurwitz, eq. 4.31).
    pub fn new(kv: [f64; 4], kp: [f64; 4]) -> Result<Self> {
        for (name, gains) in [("kv", &kv), ("kp", &kp)] {
            for &value in gains {
                if !(value.is_finite() && value > 0.0) {
                    return Err(Error::InvalidParameter {
                        name,
                        value,
                        reason: "PD gains must be finite and positive (eq. 4.31)",
                    });
                }
            }
        }
        Ok(Self { kv, kp })
    }

    /// The same `k_v`, `k_p` on every chain; the book uses `k_v = k_p = 4` (§4.4.3), poles at −2.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn uniform(kv: f64, kp: f64) -> Result<Self> {
        Self::new([kv; 4], [kp; 4])
    }

    /// `k_v` per chain.
    #[must_use]
    pub const fn kv(&self) -> [f64; 4] {
        self.kv
    }

    /// `k_p` per chain.
    #[must_use]
    pub const fn kp(&self) -> [f64; 4] {
        self.kp
    }
}

/// Tracking by dynamic feedback linearization (eqs. 4.24–4.30).
///
/// Outputs `z = (x₁, x₃, x₅, x₆)`; two integrators on u₁ and u₄ (compensator
/// `ζ = (ζ₁, ζ₂) = (u₁, u₄)`) make the decoupling matrix of `z̈` nonsingular (determinant ζ₁²),
/// and the loop becomes four double integrators `z̈ = r`:
///
/// ```text
/// ż = (ζ₁, x₂ζ₁, x₄ζ₁, ζ₂)
/// rᵢ = z̈_dᵢ + k_vᵢ (ż_dᵢ − żᵢ) + k_pᵢ (z_dᵢ − zᵢ)
/// u = (ζ₁, (r₂ − x₂r₁)/ζ₁, (r₃ − x₄r₁)/ζ₁, ζ₂),   ζ̇ = (r₁, r₄)
/// ```
///
/// The compensator starts at `ζ(t₀) = (ż_d1(t₀), ż_d4(t₀))` (eq. 4.32). It is singular where
/// `ζ₁ = 0` ([`SingularityKind::Zeta1Zero`]).
///
/// With [`with_speed_bounds`](Self::with_speed_bounds), `ζ₁` (the commanded speed along x) starts
/// within the bounds ([`SpeedBounds::clamp`]) and stops integrating at them: conditional
/// integration against windup, see [`SpeedBounds`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicLinearization {
    gains: PdGains,
    speed_bounds: Option<SpeedBounds>,
}

impl DynamicLinearization {
    /// The controller with the given PD gains: the book's law, `ζ₁` unbounded.
    #[must_use]
    pub const fn new(gains: PdGains) -> Self {
        Self {
            gains,
            speed_bounds: None,
        }
    }

    /// The same law with `ζ₁` held within `bounds` (or unbounded, with `None`).
    #[must_use]
    pub const fn with_speed_bounds(mut self, bounds: Option<SpeedBounds>) -> Self {
        self.speed_bounds = bounds;
        self
    }

    /// The gains.
    #[must_use]
    pub const fn gains(&self) -> &PdGains {
        &self.gains
    }

    /// The bounds on `ζ₁`, if any.
    #[must_use]
    pub const fn speed_bounds(&self) -> Option<&SpeedBounds> {
        self.speed_bounds.as_ref()
    }
}

impl Controller<2> for DynamicLinearization {
    const NAME: &'static str = "dynamic-feedback-linearization";
    const TRACKS_REFERENCE: bool = true;
    const SINGULAR_SET: Option<SingularSet<2>> = Some(SingularSet::ZETA1_ZERO);

    fn initial_compensator(
        &self,
        t0: f64,
        x0: &Vector6<f64>,
        r0: Option<&ReferencePoint>,
    ) -> Result<SVector<f64, 2>> {
        let r0 = require_reference(r0)?;
        let mut zeta = Vector2::new(r0.flat.rate[0], r0.flat.rate[3]);
        if let Some(bounds) = &self.speed_bounds {
            zeta[0] = bounds.clamp(zeta[0]);
        }
        check_zeta1(t0, x0, &zeta)?;
        Ok(zeta)
    }

    // Inlined into the closed loop's right-hand side, which keeps its result in registers.
    #[inline(always)]
    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        zeta: &SVector<f64, 2>,
        r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, 2>)> {
        let r = require_reference(r)?;
        check_zeta1(t, x, zeta)?;
        let rr = self.hold(zeta[0], self.linearizing_input(x, zeta, r));
        Ok(Self::inputs(x, zeta, &rr))
    }
}

impl DynamicLinearization {
    /// The outputs `z = (x₁, x₃, x₅, x₆)` and their rates `ż = (ζ₁, x₂ζ₁, x₄ζ₁, ζ₂)` as the
    /// compensator models them.
    #[must_use]
    #[inline]
    pub fn outputs(x: &Vector6<f64>, zeta: &SVector<f64, 2>) -> (Vector4<f64>, Vector4<f64>) {
        let (z1, z4) = (zeta[0], zeta[1]);
        (
            Vector4::new(x[0], x[2], x[4], x[5]),
            Vector4::new(z1, x[1] * z1, x[3] * z1, z4),
        )
    }

    /// The linearizing input `rᵢ = z̈_dᵢ + k_vᵢ(ż_dᵢ − żᵢ) + k_pᵢ(z_dᵢ − zᵢ)` (eq. 4.30).
    #[must_use]
    #[inline]
    pub fn linearizing_input(
        &self,
        x: &Vector6<f64>,
        zeta: &SVector<f64, 2>,
        r: &ReferencePoint,
    ) -> Vector4<f64> {
        let (z, zdot) = Self::outputs(x, zeta);
        let (kv, kp) = (&self.gains.kv, &self.gains.kp);
        let f = &r.flat;
        Vector4::from_fn(|i, _| {
            f.accel[i] + kv[i] * (f.rate[i] - zdot[i]) + kp[i] * (f.value[i] - z[i])
        })
    }

    /// `rr` with `r₁` replaced by the held rate of [`SpeedBounds::held_rate`] (unchanged without
    /// bounds).
    #[must_use]
    #[inline]
    pub fn hold(&self, zeta1: f64, mut rr: Vector4<f64>) -> Vector4<f64> {
        if let Some(b) = &self.speed_bounds {
            rr[0] = b.held_rate(zeta1, rr[0]);
        }
        rr
    }

    /// The chained inputs and compensator rates that realize `z̈ = rr`:
    /// `u = (ζ₁, (r₂ − x₂r₁)/ζ₁, (r₃ − x₄r₁)/ζ₁, ζ₂)`, `ζ̇ = (r₁, r₄)` (ζ₁ ≠ 0 checked by the
    /// caller).
    #[must_use]
    #[inline]
    pub fn inputs(
        x: &Vector6<f64>,
        zeta: &SVector<f64, 2>,
        rr: &Vector4<f64>,
    ) -> (Vector4<f64>, SVector<f64, 2>) {
        let (z1, z4) = (zeta[0], zeta[1]);
        let u = Vector4::new(
            z1,
            (rr[1] - x[1] * rr[0]) / z1,
            (rr[2] - x[3] * rr[0]) / z1,
            z4,
        );
        (u, Vector2::new(rr[0], rr[3]))
    }
}

#[inline]
pub(crate) fn check_zeta1(t: f64, x: &Vector6<f64>, zeta: &SVector<f64, 2>) -> Result<()> {
    if zeta[0].abs() < SINGULARITY_TOL || !zeta[0].is_finite() {
        return Err(zeta1_zero(t, x, zeta));
    }
    Ok(())
}

/// The error of [`check_zeta1`], built out of line.
#[cold]
fn zeta1_zero(t: f64, x: &Vector6<f64>, zeta: &SVector<f64, 2>) -> Error {
    let state = [x.as_slice(), zeta.as_slice()].concat();
    SingularityError::new(SingularityKind::Zeta1Zero, "ζ₁", zeta[0], &state)
        .at_time(t)
        .into()
}
