//! The actuated REMUS 100 of the built-in flights, and what their tests measure of a run.

use auv_core::models::{
    ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated, remus100_actuator_limits,
};
use auv_core::scenario::ScenarioRun;
use nalgebra::Vector3;

/// The design craft of a built-in actuated scenario: trimmed, in its current, default limits.
pub fn design(current: [f64; 3]) -> ActuatedCraft {
    let (mut hull, propeller, fins) = remus100_actuated(Remus100Set::FieldAdjusted).unwrap();
    hull.buoyancy = hull.weight;
    let hull = MarineCraft::new(hull)
        .unwrap()
        .with_current(Vector3::from(current))
        .unwrap();
    ActuatedCraft::new(hull, propeller, fins, remus100_actuator_limits().unwrap()).unwrap()
}

/// The largest position error from `t0` s on.
pub fn late_error(run: &ScenarioRun, t0: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.t >= t0)
        .map(|s| s.position_error())
        .fold(0.0, f64::max)
}
