//! The JSON messages of each channel, built from a
//! [`ScenarioSample`](auv_core::scenario::ScenarioSample).
//!
//! Each message type writes its own JSON ([`WriteJson`](crate::json::WriteJson)); under
//! `cfg(test)` they also derive `Serialize`, and the tests check that both encodings are the
//! same bytes.

mod actuators;
mod dynamics;
mod foxglove;
mod guidance;
mod pose;
mod scene;
mod state;
#[cfg(test)]
mod tests;

pub(crate) use actuators::Actuators;
pub(crate) use foxglove::{FrameTransform, Log, PoseInFrame, PosesInFrame, Time};
pub(crate) use guidance::Guidance;
pub(crate) use pose::{Pose, PoseJson, Quaternion, Vector3};
pub(crate) use scene::{Arrow, Color, Cube, Cylinder, Entity, LineStrip, SceneUpdate, Sphere};
pub(crate) use state::{State, errors};
