//! `speed_bounds` of dynamic feedback linearization: as given, or on the actuated REMUS 100 by
//! default the vehicle's ([`SpeedBounds::for_vehicle`]).

use super::Scenario;
use super::build::BuiltController;
use super::build_remus100::Remus100Plant;
use super::error::ScenarioError;
use crate::Error;
use crate::controllers::{SpeedBounds, TrackingRedesign};
use crate::reference::FlatTrajectory;

impl Scenario {
    /// `[controller] speed_bounds`, validated; an error names the key and the value.
    pub(super) fn build_speed_bounds(
        &self,
        bounds: Option<[f64; 2]>,
    ) -> Result<Option<SpeedBounds>, ScenarioError> {
        bounds
            .map(|[lo, hi]| {
                SpeedBounds::new(lo, hi).map_err(|e| match e {
                    Error::InvalidParameter { value, reason, .. } => self.key_error(
                        "controller.speed_bounds",
                        format!("{value} is invalid: {reason}"),
                    ),
                    other => self.core_error("controller.speed_bounds", other),
                })
            })
            .transpose()
    }

    /// `controller` with the actuated vehicle's speed bounds ([`SpeedBounds::for_vehicle`],
    /// on the allocation's design craft) when it is dynamic feedback linearization without
    /// `speed_bounds` of its own; any other controller or plant as it is.
    pub(super) fn default_speed_bounds(
        &self,
        controller: BuiltController,
        plant: Option<&Remus100Plant>,
        reference: Option<&dyn FlatTrajectory>,
        t_span: (f64, f64),
    ) -> Result<BuiltController, ScenarioError> {
        let (Some(Remus100Plant::Actuated { allocator, .. }), Some(reference)) = (plant, reference)
        else {
            return Ok(controller);
        };
        let bounds = || {
            SpeedBounds::for_vehicle(allocator.design().top_speed(), reference, t_span)
                .map(Some)
                .map_err(|e| self.core_error("controller", e))
        };
        Ok(match controller {
            BuiltController::Dynamic(c) if c.speed_bounds().is_none() => {
                BuiltController::Dynamic(c.with_speed_bounds(bounds()?))
            }
            BuiltController::TrackingRedesign(c) if c.nominal().speed_bounds().is_none() => {
                let nominal = c.nominal().with_speed_bounds(bounds()?);
                BuiltController::TrackingRedesign(
                    TrackingRedesign::new(nominal, *c.bound())
                        .map_err(|e| self.core_error("controller.redesign", e))?,
                )
            }
            other => other,
        })
    }
}
