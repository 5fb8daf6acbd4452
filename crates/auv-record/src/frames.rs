//! The coordinate frames of a recording.

/// The z-up display frame, parent of [`NED`].
pub const ENU: &str = "enu";
/// The world frame of the book: x north, y east, z down.
pub const NED: &str = "ned";
/// The vehicle's body frame (x forward, y starboard, z down).
pub const VEHICLE: &str = "auv";
/// The reference vehicle's frame (tracking only).
pub const REFERENCE: &str = "auv_reference";
