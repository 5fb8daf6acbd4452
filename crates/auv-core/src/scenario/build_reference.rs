//! `[reference]` of a scenario: the reference trajectory built from its spec, each value
//! validated and an invalid one reported with its key.

use nalgebra::Vector3;

use super::Scenario;
use super::error::ScenarioError;
use super::schema::ReferenceSpec;
use crate::Error;
use crate::guidance::{Path, PathLimits, PathReference, SpeedLimits};
use crate::reference::{FlatTrajectory, Helix, Sinusoid, StraightLine, Turn};

impl Scenario {
    /// `[reference]`: the trajectory a tracker follows, each value validated.
    pub(super) fn build_reference(
        &self,
        r: &ReferenceSpec,
    ) -> Result<Box<dyn FlatTrajectory>, ScenarioError> {
        let err = |e| self.core_error("reference", e);
        if let ReferenceSpec::Waypoints {
            waypoints,
            speed,
            turn_radius,
            max_turn_rate_deg,
            max_acceleration,
            max_dive_angle_deg,
        } = r
        {
            return self
                .build_waypoints(
                    waypoints,
                    *speed,
                    *turn_radius,
                    *max_turn_rate_deg,
                    *max_acceleration,
                    *max_dive_angle_deg,
                )
                .map(|p| Box::new(p) as Box<dyn FlatTrajectory>);
        }
        Ok(match *r {
            ReferenceSpec::Sinusoid {
                amplitude,
                omega,
                speed,
                origin,
            } => Box::new(
                Sinusoid::new(amplitude, omega, speed, Vector3::from(origin)).map_err(err)?,
            ),
            ReferenceSpec::Line { start, velocity } => Box::new(
                StraightLine::new(Vector3::from(start), Vector3::from(velocity)).map_err(err)?,
            ),
            ReferenceSpec::Helix {
                radius,
                omega,
                speed,
                origin,
            } => Box::new(Helix::new(radius, omega, speed, Vector3::from(origin)).map_err(err)?),
            ReferenceSpec::Weave {
                speed,
                amplitude,
                turn_radius,
                origin,
            } => Box::new(
                Sinusoid::weave(speed, amplitude, turn_radius, Vector3::from(origin))
                    .map_err(err)?,
            ),
            ReferenceSpec::DescendingHelix {
                speed,
                radius,
                dive_angle_deg,
                descent,
                origin,
            } => Box::new(
                Helix::descending(
                    speed,
                    radius,
                    dive_angle_deg.to_radians(),
                    descent,
                    Vector3::from(origin),
                )
                .map_err(|e| self.degrees_error("reference", e))?,
            ),
            ReferenceSpec::Turn {
                speed,
                heading_change_deg,
                turn_radius,
                turn_at,
                origin,
            } => Box::new(
                Turn::new(
                    speed,
                    heading_change_deg.to_radians(),
                    turn_radius,
                    turn_at,
                    Vector3::from(origin),
                )
                .map_err(|e| self.degrees_error("reference", e))?,
            ),
            ReferenceSpec::Waypoints { .. } => unreachable!("built above"),
        })
    }

    /// `[reference] kind = "waypoints"`: the path and its speed profile.
    fn build_waypoints(
        &self,
        waypoints: &[[f64; 3]],
        speed: f64,
        turn_radius: f64,
        max_turn_rate_deg: Option<f64>,
        max_acceleration: f64,
        max_dive_angle_deg: f64,
    ) -> Result<PathReference, ScenarioError> {
        let err = |e: Error| match e {
            Error::InvalidParameter {
                name: "waypoints",
                value,
                reason,
            } => self.key_error(
                "reference.waypoints",
                format!("waypoint {value} (counting from 0): {reason}"),
            ),
            Error::InvalidParameter {
                name: "max_turn_rate",
                value,
                reason,
            } => self.key_error(
                "reference.max_turn_rate_deg",
                format!("{} is invalid: {reason}", value.to_degrees()),
            ),
            e => self.degrees_error("reference", e),
        };
        let limits = PathLimits::new(turn_radius, max_dive_angle_deg.to_radians()).map_err(err)?;
        let points: Vec<Vector3<f64>> = waypoints.iter().map(|&p| Vector3::from(p)).collect();
        let path = Path::from_waypoints(&points, &limits).map_err(err)?;
        let max_turn_rate = max_turn_rate_deg.map_or(speed / turn_radius, f64::to_radians);
        let speeds = SpeedLimits {
            speed,
            // No turn-rate limit of its own for sharp corners (R = 0) without one given.
            max_turn_rate: if max_turn_rate.is_infinite() {
                f64::MAX
            } else {
                max_turn_rate
            },
            max_acceleration,
        };
        PathReference::new(path, &speeds).map_err(err)
    }
}
