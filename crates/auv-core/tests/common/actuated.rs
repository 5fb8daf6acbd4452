//! The actuated REMUS 100 of the built-in flights, and what their tests measure of a run.

use auv_core::models::{
    ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated, remus100_actuator_limits,
};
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

/// `examples/remus100_speed_bounds.rs`, the code of docs/remus100.md's speed-bounds tables.
#[path = "../../../../examples/remus100_speed_bounds.rs"]
pub mod speed_bounds;
