//! Paths from waypoints (straight legs joined by circular fillets), circles and helices.
//!
//! At an interior waypoint `P_i` where the course turns by `Δχ_i` (signed, to starboard
//! positive), a fillet of radius `R` tangent to both legs replaces the corner: it starts and
//! ends at the tangent distance `T_i = R tan(|Δχ_i|/2)` from `P_i` along the two legs, so the
//! course is continuous along the path and the curvature is 0 or `±1/R` (Dubins-like). The two
//! fillets on one leg must fit on it, `T_i + T_{i+1} ≤` its horizontal length: otherwise the
//! turn is tighter than the radius allows.
//!
//! Depth varies linearly with the horizontal distance along each leg of the waypoint polyline;
//! a fillet descends linearly between the depths of its two ends. Every segment's flight-path
//! angle is checked against the largest dive angle.

use std::f64::consts::PI;

use nalgebra::{Vector2, Vector3};

use super::path::{Path, Segment};
use crate::geometry::so2::wrap_angle;
use crate::{Error, Result};

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason,
    }
}

/// The limits a path must respect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathLimits {
    /// The smallest turn radius (m, ≥ 0; 0 leaves sharp corners at the waypoints).
    pub turn_radius: f64,
    /// The largest dive or climb angle `|γ|` (rad, in `(0, π/2]`).
    pub max_dive_angle: f64,
}

impl PathLimits {
    /// Limits of `turn_radius` (m) and `max_dive_angle` (rad).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `turn_radius` (negative or not finite) or
    /// `max_dive_angle` (outside `(0, π/2]`).
    pub fn new(turn_radius: f64, max_dive_angle: f64) -> Result<Self> {
        if !(turn_radius.is_finite() && turn_radius >= 0.0) {
            return Err(invalid(
                "turn_radius",
                turn_radius,
                "must be finite and ≥ 0",
            ));
        }
        if !(max_dive_angle > 0.0 && max_dive_angle <= PI / 2.0) {
            return Err(invalid(
                "max_dive_angle",
                max_dive_angle,
                "must lie in (0, π/2] (rad)",
            ));
        }
        Ok(Self {
            turn_radius,
            max_dive_angle,
        })
    }
}

/// Checks a segment's dive angle against the limit (`index`: the waypoint it starts from).
fn check_dive(seg: &Segment, limits: &PathLimits, index: usize) -> Result<()> {
    if seg.flight_path_angle().abs() > limits.max_dive_angle + 1e-12 {
        return Err(invalid(
            "waypoints",
            index as f64,
            "the leg after this waypoint dives or climbs more steeply than max_dive_angle",
        ));
    }
    Ok(())
}

impl Path {
    /// The path through `waypoints` (north, east, down) with fillets of radius
    /// `limits.turn_radius` at the interior waypoints (see the [module docs](self)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `waypoints` (value: the index of the waypoint) for
    /// fewer than two waypoints, a non-finite coordinate, a waypoint repeated or directly above
    /// or below the previous one, a turn back on the same leg (`|Δχ| = π`), a turn tighter than
    /// the radius allows, or a leg steeper than `limits.max_dive_angle`.
    pub fn from_waypoints(waypoints: &[Vector3<f64>], limits: &PathLimits) -> Result<Self> {
        let n = waypoints.len();
        if n < 2 {
            return Err(invalid(
                "waypoints",
                n as f64,
                "a path needs two waypoints or more",
            ));
        }
        if let Some(i) = waypoints
            .iter()
            .position(|p| !p.iter().all(|v| v.is_finite()))
        {
            return Err(invalid("waypoints", i as f64, "coordinates must be finite"));
        }
        let mut courses = Vec::with_capacity(n - 1);
        let mut lengths = Vec::with_capacity(n - 1);
        for i in 1..n {
            let d = (waypoints[i] - waypoints[i - 1]).xy();
            let l = d.norm();
            if l < 1e-9 {
                return Err(invalid(
                    "waypoints",
                    i as f64,
                    "repeats the previous waypoint's horizontal position",
                ));
            }
            courses.push(d.y.atan2(d.x));
            lengths.push(l);
        }
        // Tangent distance of the fillet at each waypoint (0 at the ends).
        let r = limits.turn_radius;
        let mut turn = vec![0.0; n];
        let mut tangent = vec![0.0; n];
        for i in 1..n - 1 {
            turn[i] = wrap_angle(courses[i] - courses[i - 1]);
            if r > 0.0 && turn[i].abs() > 1e-12 {
                if (PI - turn[i].abs()) < 1e-9 {
                    return Err(invalid(
                        "waypoints",
                        i as f64,
                        "the path turns back on its leg",
                    ));
                }
                tangent[i] = r * (turn[i].abs() / 2.0).tan();
            }
        }
        for i in 1..n {
            if tangent[i - 1] + tangent[i] > lengths[i - 1] * (1.0 + 1e-12) {
                let at = if tangent[i] > 0.0 { i } else { i - 1 };
                return Err(invalid(
                    "waypoints",
                    at as f64,
                    "the turn at this waypoint is tighter than turn_radius allows \
                     (the fillets do not fit on the legs)",
                ));
            }
        }
        // A point at horizontal distance `d` from waypoint `i − 1` along leg `i`.
        let on_leg = |leg: usize, d: f64| -> Vector3<f64> {
            let (a, b) = (waypoints[leg - 1], waypoints[leg]);
            a + (b - a) * (d / lengths[leg - 1])
        };
        let mut segments = Vec::with_capacity(2 * n);
        let mut from = waypoints[0];
        for i in 1..n {
            let leg_end = if i < n - 1 {
                on_leg(i, lengths[i - 1] - tangent[i])
            } else {
                waypoints[i]
            };
            if (leg_end - from).xy().norm() > 1e-9 {
                let line = Segment::Line {
                    start: from,
                    end: leg_end,
                };
                check_dive(&line, limits, i - 1)?;
                segments.push(line);
            }
            from = leg_end;
            if i < n - 1 && tangent[i] > 0.0 {
                let chi = courses[i - 1];
                let side = turn[i].signum();
                let starboard = Vector2::new(-chi.sin(), chi.cos());
                let center = from.xy() + starboard * (side * r);
                let arm = from.xy() - center;
                let to = on_leg(i + 1, tangent[i]);
                let arc = Segment::Arc {
                    center,
                    radius: r,
                    start_angle: arm.y.atan2(arm.x),
                    sweep: turn[i],
                    z_start: from.z,
                    z_end: to.z,
                };
                check_dive(&arc, limits, i)?;
                segments.push(arc);
                from = arc.end();
            }
        }
        Self::new(segments)
    }

    /// A full circle of `radius` about `center` (north, east) at `depth`, starting at polar
    /// angle `start_angle` and turning to starboard (`starboard = true`, clockwise from
    /// above) or to port.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius` (not positive and finite) or `center`,
    /// `depth`, `start_angle` (not finite).
    pub fn circle(
        center: Vector2<f64>,
        radius: f64,
        depth: f64,
        start_angle: f64,
        starboard: bool,
    ) -> Result<Self> {
        Self::helix(center, radius, depth, depth, 1.0, start_angle, starboard)
    }

    /// A helix of `turns` turns (> 0, any real number) of `radius` about `center`, from depth
    /// `z_start` to `z_end`, starting at polar angle `start_angle`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radius`, `turns` (not positive and finite), or
    /// `center`, `z_start`, `z_end`, `start_angle` (not finite).
    pub fn helix(
        center: Vector2<f64>,
        radius: f64,
        z_start: f64,
        z_end: f64,
        turns: f64,
        start_angle: f64,
        starboard: bool,
    ) -> Result<Self> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(invalid("radius", radius, "must be positive and finite"));
        }
        if !(turns.is_finite() && turns > 0.0) {
            return Err(invalid("turns", turns, "must be positive and finite"));
        }
        for (name, v) in [
            ("center", center.x),
            ("center", center.y),
            ("z_start", z_start),
            ("z_end", z_end),
            ("start_angle", start_angle),
        ] {
            if !v.is_finite() {
                return Err(invalid(name, v, "must be finite"));
            }
        }
        let sweep = 2.0 * PI * turns * if starboard { 1.0 } else { -1.0 };
        Self::new(vec![Segment::Arc {
            center,
            radius,
            start_angle,
            sweep,
            z_start,
            z_end,
        }])
    }
}
