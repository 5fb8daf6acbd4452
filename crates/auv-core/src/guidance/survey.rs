//! The lawnmower survey: parallel lines over a rectangle at one depth, or at one altitude over
//! a planar seabed, joined by U-turns.

use nalgebra::{Vector2, Vector3};

use super::path::Path;
use super::seabed::Seabed;
use super::waypoints::PathLimits;
use crate::{Error, Result};

/// The level a survey is flown at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Level {
    /// A depth (m, down).
    Depth(f64),
    /// An altitude (m) above a planar seabed: each line end at the depth `d(x, y) − altitude`,
    /// so the lines, straight on the plane, keep the altitude all along. The U-turns' quarter
    /// circles descend linearly in their angle between their ends, which departs from the
    /// plane by at most `0.3 ‖g‖ R` (`R` the turn radius, `g` the gradient: the largest gap
    /// between `cos α` or `sin α` and its linear interpolation over a quarter turn is 0.211).
    Altitude {
        /// The altitude (m, > 0).
        altitude: f64,
        /// The seabed.
        seabed: Seabed,
    },
}

/// A lawnmower survey over a rectangle: `lines` parallel legs of `length` along `course`,
/// spaced `spacing` apart, the first from `origin`, the next ones offset to starboard
/// (`starboard = true`) or to port, flown alternately out and back at `level`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Survey {
    /// The start of the first leg (north, east).
    pub origin: Vector2<f64>,
    /// The course of the first leg (rad, from north towards east).
    pub course: f64,
    /// The length of each leg (m).
    pub length: f64,
    /// The width covered, across the legs (m): `⌊width / spacing⌋ + 1` legs.
    pub width: f64,
    /// The distance between neighbouring legs (m).
    pub spacing: f64,
    /// The depth, or the altitude above the seabed, of the lines.
    pub level: Level,
    /// Whether the legs step to starboard of the first one.
    pub starboard: bool,
}

impl Survey {
    /// The number of legs, `⌊width / spacing⌋ + 1`.
    #[must_use]
    pub fn lines(&self) -> usize {
        (self.width / self.spacing + 1e-9).floor() as usize + 1
    }

    /// The waypoints: the two ends of each leg, in the order flown.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `length` or `spacing` (not positive and finite),
    /// `width` (negative or not finite), `origin`, `course` or `depth` (not finite), `altitude`
    /// (not positive and finite, or putting a waypoint above the surface), or a survey of more
    /// than 10,000 legs (`width`).
    pub fn waypoints(&self) -> Result<Vec<Vector3<f64>>> {
        let bad = |name: &'static str, value: f64, reason: &'static str| Error::InvalidParameter {
            name,
            value,
            reason,
        };
        for (name, v) in [("length", self.length), ("spacing", self.spacing)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, v, "must be positive and finite"));
            }
        }
        if !(self.width.is_finite() && self.width >= 0.0) {
            return Err(bad("width", self.width, "must be finite and ≥ 0"));
        }
        for (name, v) in [
            ("origin", self.origin.x),
            ("origin", self.origin.y),
            ("course", self.course),
        ] {
            if !v.is_finite() {
                return Err(bad(name, v, "must be finite"));
            }
        }
        if let Level::Depth(d) = self.level
            && !d.is_finite()
        {
            return Err(bad("depth", d, "must be finite"));
        }
        if let Level::Altitude { altitude, .. } = self.level
            && !(altitude.is_finite() && altitude > 0.0)
        {
            return Err(bad("altitude", altitude, "must be positive and finite"));
        }
        let lines = self.lines();
        if lines > 10_000 {
            return Err(bad("width", self.width, "more than 10,000 survey lines"));
        }
        let along = Vector2::new(self.course.cos(), self.course.sin());
        let side = if self.starboard { 1.0 } else { -1.0 };
        let across = Vector2::new(-along.y, along.x) * side;
        let mut points = Vec::with_capacity(2 * lines);
        for k in 0..lines {
            let start = self.origin + across * (self.spacing * k as f64);
            let (a, b) = if k % 2 == 0 {
                (start, start + along * self.length)
            } else {
                (start + along * self.length, start)
            };
            points.push(Vector3::new(a.x, a.y, self.depth_at(&a)));
            points.push(Vector3::new(b.x, b.y, self.depth_at(&b)));
        }
        if let Level::Altitude { altitude, .. } = self.level
            && points.iter().any(|p| p.z < 0.0)
        {
            return Err(bad(
                "altitude",
                altitude,
                "puts a survey line above the surface: the seabed is shallower than the altitude",
            ));
        }
        Ok(points)
    }

    /// The depth of the lines at `(x, y)`.
    fn depth_at(&self, xy: &Vector2<f64>) -> f64 {
        match self.level {
            Level::Depth(d) => d,
            Level::Altitude { altitude, seabed } => seabed.depth_at(xy) - altitude,
        }
    }

    /// The survey as a path with fillets of `limits.turn_radius`: each U-turn is two quarter
    /// turns, so it needs `spacing ≥ 2 R` and `length ≥ 2 R`.
    ///
    /// # Errors
    /// As [`waypoints`](Self::waypoints), and [`Path::from_waypoints`]'s (a turn tighter than
    /// the radius allows when the spacing or the length is below `2 R`).
    pub fn path(&self, limits: &PathLimits) -> Result<Path> {
        Path::from_waypoints(&self.waypoints()?, limits)
    }
}
