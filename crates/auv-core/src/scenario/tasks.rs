//! Scenarios as the tasks of learning environments ([`crate::stepping`]): a line-of-sight
//! scenario as a [`PathTask`], a kinematic one as a [`KinematicTask`].

use nalgebra::Vector6;

use super::build::BuiltController;
use super::build_remus100::Remus100Plant;
use super::{Scenario, ScenarioError};
use crate::stepping::{KinematicBaseline, KinematicTask, PathTask};

/// A kinematic task with the scenario's initial configuration and time span `(t0, tf)`.
pub type KinematicStart = (KinematicTask, Vector6<f64>, (f64, f64));

impl Scenario {
    /// A line-of-sight scenario as a [`PathTask`]: its plant, path,
    /// guidance (the baseline), seabed and tolerances, with its initial pose.
    ///
    /// # Errors
    /// [`ScenarioError`] for an invalid scenario, or one without
    /// `[controller] kind = "line-of-sight"` (key `controller`).
    pub fn path_task(&self) -> Result<(PathTask, Vector6<f64>), ScenarioError> {
        let built = self.build()?;
        let (BuiltController::Guidance(follower, seabed), Some(remus100)) =
            (built.controller, built.remus100)
        else {
            return Err(self.key_error(
                "controller",
                "a path task follows a [mission]: [controller] kind = \"line-of-sight\"",
            ));
        };
        let Remus100Plant::Actuated {
            plant,
            allocator,
            gains,
        } = remus100
        else {
            return Err(self.key_error("model", "a path task needs [model.actuators]"));
        };
        let task = PathTask::new(
            follower,
            plant,
            allocator,
            gains,
            seabed,
            built.options.solve,
        );
        Ok((task, built.q0))
    }
}

impl Scenario {
    /// A kinematic scenario (`[model] kind = "kinematic"`) as a
    /// [`KinematicTask`]: its reference (none for a point
    /// stabilizer), its controller as the baseline when it is a static law, its tolerances;
    /// with its initial configuration and time span.
    ///
    /// # Errors
    /// [`ScenarioError`] for an invalid scenario or another model (key
    /// `model`).
    pub fn kinematic_task(&self) -> Result<KinematicStart, ScenarioError> {
        if !matches!(self.spec.model, super::schema::ModelSpec::Kinematic) {
            return Err(self.key_error(
                "model",
                "a kinematic task needs [model] kind = \"kinematic\"",
            ));
        }
        let built = self.build()?;
        let baseline = match built.controller {
            BuiltController::Approx(c) => Some(KinematicBaseline::Approx(c)),
            BuiltController::TimeVarying(c) => Some(KinematicBaseline::TimeVarying(c)),
            _ => None,
        };
        let task = KinematicTask::new(built.reference, baseline, built.options.solve);
        Ok((task, built.q0, built.t_span))
    }
}
