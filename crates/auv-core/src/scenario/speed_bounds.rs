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
    /// The bounds on the compensator `ζ₁` of dynamic feedback linearization that a run applies:
    /// `[controller] speed_bounds`, or on the actuated REMUS 100 the vehicle's by default;
    /// `None` for the book's unbounded law or another controller.
    ///
    /// # Example
    /// ```
    /// use auv_core::scenario::Scenario;
    /// let turn = Scenario::builtin("remus100-actuated-4.4-turn")?;
    /// let bounds = turn.speed_bounds()?.unwrap();
    /// // The top speed at the shaft limit, and half the reference's slowest speed along x: at
    /// // 1.2 m/s, turning by at most 60°, between 0.3 and 0.6 m/s.
    /// assert!((1.5..1.6).contains(&bounds.max()));
    /// assert!((0.3..=0.6).contains(&bounds.min()));
    /// assert!(Scenario::builtin("book-4.4")?.speed_bounds()?.is_none());
    /// # Ok::<(), auv_core::Error>(())
    /// ```
    ///
    /// # Errors
    /// Cannot occur for a validated scenario (kept typed for scenarios built in code).
    pub fn speed_bounds(&self) -> crate::Result<Option<SpeedBounds>> {
        let built = self.build().map_err(Error::Scenario)?;
        Ok(match &built.controller {
            BuiltController::Dynamic(c) => c.speed_bounds().copied(),
            BuiltController::TrackingRedesign(c) => c.nominal().speed_bounds().copied(),
            _ => None,
        })
    }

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

    /// `controller` with the actuated vehicle's speed bounds ([`SpeedBounds::for_vehicle`]) when
    /// it is dynamic feedback linearization without `speed_bounds` of its own: the ceiling the
    /// allocation's design craft's top speed plus the current's x component, none for a
    /// reference that does not keep moving forward along x. Any other controller or plant as it
    /// is.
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
            let design = allocator.design();
            let (top, current) = (design.top_speed(), design.hull().current()[0]);
            let sized = |ceiling| {
                SpeedBounds::for_vehicle(ceiling, reference, t_span)
                    .map_err(|e| self.core_error("reference", e))
            };
            if top + current > 0.0 {
                return sized(top + current);
            }
            // No headway along x: an error only for a reference that moves forward along x
            // (the ceiling given here only lets `for_vehicle` tell).
            if sized(top)?.is_none() {
                return Ok(None);
            }
            Err(self.key_error(
                "controller.speed_bounds",
                format!(
                    "has no default: the vehicle's top speed, {top:.3} m/s through the \
                     water, and the current's {current} m/s along x make no headway; give \
                     the bounds"
                ),
            ))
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
