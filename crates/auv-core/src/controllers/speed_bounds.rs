//! Bounds on the compensator of dynamic feedback linearization against windup: conditional
//! integration of the commanded speed along x.

use crate::reference::FlatTrajectory;
use crate::{Error, Result};

/// Bounds `[ζ_min, ζ_max]` on the compensator `ζ₁ = ẋ₁`, the speed along x that dynamic feedback
/// linearization commands: conditional integration against windup.
///
/// When the vehicle cannot make the speed the along-track chain asks for (its propeller at the
/// shaft limit), `r₁ = z̈_d1 + k_v1(ż_d1 − ζ₁) + k_p1(z_d1 − x₁)` stays positive and `ζ₁` would
/// climb past anything the vehicle can fly. With bounds, `ζ̇₁ = r₁` is replaced by the held rate
///
/// ```text
/// r̃₁ = 0   where ζ₁ ≥ ζ_max and r₁ > 0, or ζ₁ ≤ ζ_min and r₁ < 0;   r̃₁ = r₁ elsewhere,
/// ```
///
/// and the lateral inputs are computed with the same rate, `u₂ = (r₂ − x₂r̃₁)/ζ₁`,
/// `u₃ = (r₃ − x₄r̃₁)/ζ₁`, so that `z̈₂ = r₂`, `z̈₃ = r₃`, `z̈₄ = r₄` stay exact: only the
/// along-track chain is cut, and only while it pushes past a bound. The bound is on `ζ₁` itself,
/// not on the surge command `ζ₁/(cos ψ cos θ)`: bounding that would pull `ζ₁` down whenever the
/// heading swings, and the lateral gains grow as `1/ζ₁`. The floor keeps `ζ₁` off the singular
/// set `ζ₁ = 0`. While a bound holds, the along-track chain is not the linear chain of eq. 4.31,
/// and the ultimate bound of [`TrackingRedesign`](super::TrackingRedesign) does not cover it.
///
/// # Example
/// ```
/// use auv_core::controllers::SpeedBounds;
/// let bounds = SpeedBounds::new(0.5, 1.5)?;
/// assert_eq!(bounds.held_rate(1.5, 0.2), 0.0); // at the ceiling, pushing up: held
/// assert_eq!(bounds.held_rate(1.5, -0.2), -0.2); // coming back: free
/// assert_eq!(bounds.held_rate(1.0, 0.2), 0.2);
/// assert!(SpeedBounds::new(1.0, 0.5).is_err());
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedBounds {
    min: f64,
    max: f64,
}

impl SpeedBounds {
    /// Bounds `0 ≤ min < max` (m/s); a floor of 0 leaves the singular set `ζ₁ = 0` reachable.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`speed_bounds.min`, `speed_bounds.max`) unless both are
    /// finite and `0 ≤ min < max`.
    pub fn new(min: f64, max: f64) -> Result<Self> {
        if !(min.is_finite() && min >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "speed_bounds.min",
                value: min,
                reason: "the floor of ζ₁ must be finite and nonnegative",
            });
        }
        if !(max.is_finite() && max > min) {
            return Err(Error::InvalidParameter {
                name: "speed_bounds.max",
                value: max,
                reason: "the ceiling of ζ₁ must be finite and above the floor",
            });
        }
        Ok(Self { min, max })
    }

    /// The bounds for a vehicle whose fastest speed along x over the ground is `ceiling` (m/s)
    /// flying `reference` over `t_span`: that ceiling, and the floor half the slowest along-x
    /// speed `ż_d1` of the reference (sampled every 0.1 s, at most 10⁶ times), at most
    /// `ceiling/2`. For a craft in a current the ceiling is its top speed through the water plus
    /// the current's x component.
    ///
    /// A floor above the reference's along-x speed would keep the vehicle ahead of it; at half
    /// that speed the law can still slow the vehicle to wait for its reference, and `ζ₁` stays
    /// away from 0. A reference that stops or turns back somewhere (`ż_d1 ≤ 0`) gets no bounds
    /// (`None`): it crosses the law's singular set `ζ₁ = 0` itself, and a floor would hold `ζ₁`
    /// on the wrong side of it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`speed_bounds.max`) unless `ceiling` is finite and positive;
    /// the reference's own errors.
    ///
    /// # Example
    /// ```
    /// use auv_core::controllers::SpeedBounds;
    /// use auv_core::reference::StraightLine;
    /// use nalgebra::Vector3;
    /// // At 1.2 m/s, 60° off the x axis: 0.6 m/s along x.
    /// let heading = 60_f64.to_radians();
    /// let velocity = Vector3::new(1.2 * heading.cos(), 1.2 * heading.sin(), 0.0);
    /// let line = StraightLine::new(Vector3::zeros(), velocity)?;
    /// let bounds = SpeedBounds::for_vehicle(1.57, &line, (0.0, 100.0))?.unwrap();
    /// assert!((bounds.min() - 0.3).abs() < 1e-12 && bounds.max() == 1.57);
    /// // Flown backwards along x: no bounds.
    /// let back = StraightLine::new(Vector3::zeros(), -velocity)?;
    /// assert!(SpeedBounds::for_vehicle(1.57, &back, (0.0, 100.0))?.is_none());
    /// # Ok::<(), auv_core::Error>(())
    /// ```
    pub fn for_vehicle(
        ceiling: f64,
        reference: &dyn FlatTrajectory,
        t_span: (f64, f64),
    ) -> Result<Option<Self>> {
        if !(ceiling.is_finite() && ceiling > 0.0) {
            return Err(Error::InvalidParameter {
                name: "speed_bounds.max",
                value: ceiling,
                reason: "the vehicle's fastest speed along x must be finite and positive",
            });
        }
        let (t0, t1) = t_span;
        let samples = ((t1 - t0) / 0.1).ceil().clamp(1.0, 1e6);
        let mut slowest = f64::INFINITY;
        for i in 0..=samples as usize {
            let t = t0 + (t1 - t0) * (i as f64 / samples);
            slowest = slowest.min(reference.forward_speed(t)?);
        }
        if slowest <= 0.0 {
            return Ok(None);
        }
        Self::new(0.5 * slowest.min(ceiling), ceiling).map(Some)
    }

    /// `ζ₁` brought within the bounds: where the compensator starts when the reference's
    /// along-x speed at `t₀` (eq. 4.32) lies outside them.
    #[must_use]
    pub fn clamp(&self, zeta1: f64) -> f64 {
        zeta1.clamp(self.min, self.max)
    }

    /// The floor `ζ_min` (m/s).
    #[must_use]
    pub const fn min(&self) -> f64 {
        self.min
    }

    /// The ceiling `ζ_max` (m/s).
    #[must_use]
    pub const fn max(&self) -> f64 {
        self.max
    }

    /// The rate `r̃₁` at which `ζ₁` integrates when the law asks for `r₁`.
    #[must_use]
    #[inline]
    pub fn held_rate(&self, zeta1: f64, r1: f64) -> f64 {
        if (zeta1 >= self.max && r1 > 0.0) || (zeta1 <= self.min && r1 < 0.0) {
            0.0
        } else {
            r1
        }
    }
}
