//! Line-of-sight guidance laws: lookahead-based LOS, integral LOS and adaptive LOS.
//!
//! Each law turns a track error `e` (the cross-track error `e_y` in the horizontal plane, or
//! `−e_z` in the vertical one) and the angle of the path there (course `χ_p`, or flight-path
//! angle `γ_p`) into a desired angle, with the lookahead distance `Δ > 0`:
//!
//! * **LOS** (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed.,
//!   2021, eq. 12.77): `χ_d = χ_p − atan(e/Δ)`. A constant current makes the vehicle crab:
//!   its course exceeds its heading by the crab angle `β_c` (`sin β_c = V_⊥ / U` for a
//!   current `V_⊥` across the path, to starboard positive, and the speed `U` through the
//!   water), and with the heading commanded to `χ_d` the vehicle settles at the cross-track
//!   offset `e = Δ tan β_c`.
//! * **ILOS** (E. Børhaug, A. Pavlov, K. Y. Pettersen, "Integral LOS control for path following
//!   of underactuated marine surface vessels in the presence of constant ocean currents",
//!   *47th IEEE CDC*, 2008, eqs. 21–22):
//!   `χ_d = χ_p − atan((e + σ e_i)/Δ)`, `ė_i = Δ e / ((e + σ e_i)² + Δ²)`, `σ > 0`: the
//!   integral state settles where the cross-track error is zero, `σ e_i = Δ tan β_c`.
//! * **ALOS** (T. I. Fossen, A. M. Lekkas, "Direct and indirect adaptive integral line-of-sight
//!   path-following controllers for marine craft exposed to ocean currents", *Int. J. Adapt.
//!   Control Signal Process.* 31(4), 2017; Fossen 2021, eqs. 12.108–12.109):
//!   `χ_d = χ_p − β̂ − atan(e/Δ)`, `dβ̂/dt = γ Δ e / √(Δ² + e²)`, `γ > 0`: `β̂` estimates
//!   the crab angle and the cross-track error goes to zero.
//!
//! The vertical laws are the same with the flight-path angle: `θ_d = γ_p − (…)` on the error
//! `e = −e_z` (a vehicle below the path, `e_z > 0`, is commanded to climb).

use crate::{Error, Result};

/// Which LOS law, with its gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LosLaw {
    /// Lookahead-based LOS (no state).
    Plain,
    /// Integral LOS with the integral gain `σ` (m/s, > 0).
    Integral {
        /// The integral gain `σ`.
        sigma: f64,
    },
    /// Adaptive LOS with the adaptation gain `γ` (1/s, > 0).
    Adaptive {
        /// The adaptation gain `γ`.
        gamma: f64,
    },
}

/// A line-of-sight law with its lookahead distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfSight {
    lookahead: f64,
    law: LosLaw,
}

impl LineOfSight {
    /// A law with the lookahead distance `lookahead` (m).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `lookahead` (not positive and finite), `sigma` or
    /// `gamma` (not positive and finite).
    pub fn new(lookahead: f64, law: LosLaw) -> Result<Self> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be positive and finite",
                })
            }
        };
        positive("lookahead", lookahead)?;
        match law {
            LosLaw::Plain => {}
            LosLaw::Integral { sigma } => positive("sigma", sigma)?,
            LosLaw::Adaptive { gamma } => positive("gamma", gamma)?,
        }
        Ok(Self { lookahead, law })
    }

    /// The lookahead distance `Δ`.
    #[must_use]
    pub const fn lookahead(&self) -> f64 {
        self.lookahead
    }

    /// The law.
    #[must_use]
    pub const fn law(&self) -> LosLaw {
        self.law
    }

    /// Whether the law has a state (the integral `e_i`, or the estimate `β̂`).
    #[must_use]
    pub const fn has_state(&self) -> bool {
        !matches!(self.law, LosLaw::Plain)
    }

    /// The desired angle and the rate of the law's state, for the path angle `path_angle`,
    /// the track error `error` and the law's state `state` (ignored by plain LOS, whose rate
    /// is 0); see the [module docs](self). The angle is not wrapped.
    #[must_use]
    pub fn command(&self, path_angle: f64, error: f64, state: f64) -> (f64, f64) {
        let d = self.lookahead;
        match self.law {
            LosLaw::Plain => (path_angle - (error / d).atan(), 0.0),
            LosLaw::Integral { sigma } => {
                let e = error + sigma * state;
                (path_angle - (e / d).atan(), d * error / e.mul_add(e, d * d))
            }
            LosLaw::Adaptive { gamma } => (
                path_angle - state - (error / d).atan(),
                gamma * d * error / d.hypot(error),
            ),
        }
    }
}
