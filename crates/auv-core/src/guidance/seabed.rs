//! The seabed under a mission: a plane, for surveys flown at an altitude and for the altitude
//! an altimeter would read.
//!
//! The depth of the seabed below the surface at `(x, y)` (north, east) is
//!
//! ```text
//! d(x, y) = d₀ + g_N x + g_E y,
//! ```
//!
//! with `d₀` the depth at the origin and `(g_N, g_E)` its gradient (m of depth per m: positive
//! where the seabed deepens to the north or east). A vehicle at depth `z` is at the altitude
//! `a = d(x, y) − z` above it. On a plane a straight leg at a constant altitude is straight in
//! 3-D, so a survey at an altitude is a path of straight lines ([`Survey`](super::Survey)).
//! Terrain that is not planar is not modelled.

use nalgebra::{Vector2, Vector3};

use crate::{Error, Result};

/// A planar seabed (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seabed {
    depth: f64,
    gradient: Vector2<f64>,
}

impl Seabed {
    /// The seabed at `depth` (m, down) below the origin, deepening by `gradient` (north, east;
    /// m per m).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `depth` (positive and finite) or `gradient` (finite,
    /// a slope below 45°: `‖g‖ < 1`).
    pub fn new(depth: f64, gradient: Vector2<f64>) -> Result<Self> {
        if !(depth.is_finite() && depth > 0.0) {
            return Err(Error::InvalidParameter {
                name: "depth",
                value: depth,
                reason: "the seabed's depth must be positive and finite",
            });
        }
        let slope = gradient.norm();
        if !slope.is_finite() || slope >= 1.0 {
            return Err(Error::InvalidParameter {
                name: "gradient",
                value: slope,
                reason: "the seabed's slope must be finite and below 45° (|gradient| < 1)",
            });
        }
        Ok(Self { depth, gradient })
    }

    /// A flat seabed at `depth`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn flat(depth: f64) -> Result<Self> {
        Self::new(depth, Vector2::zeros())
    }

    /// The depth at the origin `d₀` (m).
    #[must_use]
    pub const fn depth(&self) -> f64 {
        self.depth
    }

    /// The gradient `(g_N, g_E)`.
    #[must_use]
    pub const fn gradient(&self) -> Vector2<f64> {
        self.gradient
    }

    /// The depth of the seabed at `(x, y)`, `d(x, y)`.
    #[must_use]
    pub fn depth_at(&self, xy: &Vector2<f64>) -> f64 {
        self.gradient.dot(xy) + self.depth
    }

    /// The altitude of the point `p` (north, east, down) above the seabed, `d(x, y) − z`:
    /// negative below it.
    #[must_use]
    pub fn altitude(&self, p: &Vector3<f64>) -> f64 {
        self.depth_at(&p.xy()) - p.z
    }
}

/// The error of a vehicle at `altitude` (≤ 0) above the seabed: a run or a step that reaches
/// it ends there.
pub(crate) fn grounded(altitude: f64) -> crate::Error {
    crate::DomainError {
        map: "the seabed",
        condition: "altitude > 0 (the vehicle above the seabed)",
        quantity: "altitude",
        value: altitude,
    }
    .into()
}
