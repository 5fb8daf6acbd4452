//! The message schemas: Foxglove's well-known schemas (JSON encoding, jsonschema) and the
//! recorder's own `auv.State`.
//!
//! The Foxglove schemas are those of the Foxglove SDK (`schemas/jsonschema/*.json`), without
//! the optional provenance fields (`message_id`, `lineage`) this recorder never writes.

/// A schema: its name, its encoding and its text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SchemaDef {
    /// The schema name, e.g. `"foxglove.FrameTransform"` (Foxglove recognizes panels by it).
    pub name: &'static str,
    /// The schema encoding: always `"jsonschema"`.
    pub encoding: &'static str,
    /// The JSON schema text.
    pub data: &'static str,
}

/// The encoding of every schema.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// The encoding of every message.
pub const MESSAGE_ENCODING: &str = "json";

/// `foxglove.FrameTransform`: a child frame's pose in its parent frame.
pub const FRAME_TRANSFORM: SchemaDef = SchemaDef {
    name: "foxglove.FrameTransform",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/FrameTransform.json"),
};

/// `foxglove.PoseInFrame`: a timestamped pose.
pub const POSE_IN_FRAME: SchemaDef = SchemaDef {
    name: "foxglove.PoseInFrame",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/PoseInFrame.json"),
};

/// `foxglove.PosesInFrame`: a timestamped array of poses (a path).
pub const POSES_IN_FRAME: SchemaDef = SchemaDef {
    name: "foxglove.PosesInFrame",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/PosesInFrame.json"),
};

/// `foxglove.Log`: a log message with a level.
pub const LOG: SchemaDef = SchemaDef {
    name: "foxglove.Log",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/Log.json"),
};

/// `foxglove.SceneUpdate`: entities of the 3-D panel (the vehicle's body and fins, the
/// reference's ghost, the mission, the current).
pub const SCENE_UPDATE: SchemaDef = SchemaDef {
    name: "foxglove.SceneUpdate",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/SceneUpdate.json"),
};

/// `auv.State`: the closed loop at one output time (configuration, inputs, chained
/// coordinates, reference and errors), named for Foxglove Plot paths such as
/// `/auv/state.error.y`.
pub const STATE: SchemaDef = SchemaDef {
    name: "auv.State",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/State.json"),
};

/// `auv.Actuators`: the propeller and fins at one output time (shaft speed in rpm, fin angles
/// in degrees, wanted and achieved force, saturation flags), for Foxglove Plot paths such as
/// `/auv/actuators.fins_deg.upper_rudder`.
pub const ACTUATORS: SchemaDef = SchemaDef {
    name: "auv.Actuators",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/Actuators.json"),
};

/// `auv.Guidance`: the path following of a line-of-sight run at one output time (the virtual
/// target's arc length, the active leg, the track errors, the commanded heading and pitch), for
/// Foxglove Plot paths such as `/auv/guidance.cross_track`.
pub const GUIDANCE: SchemaDef = SchemaDef {
    name: "auv.Guidance",
    encoding: SCHEMA_ENCODING,
    data: include_str!("schemas/Guidance.json"),
};
