//! The topics of a recording.

/// Frame transforms (`foxglove.FrameTransform`).
pub const TF: &str = "/tf";
/// The vehicle's pose (`foxglove.PoseInFrame`).
pub const POSE: &str = "/auv/pose";
/// The vehicle's path (`foxglove.PosesInFrame`).
pub const PATH: &str = "/auv/path";
/// The reference's path (`foxglove.PosesInFrame`).
pub const REFERENCE_PATH: &str = "/auv/reference_path";
/// Events (`foxglove.Log`).
pub const EVENTS: &str = "/auv/events";
/// The closed-loop state (`auv.State`).
pub const STATE: &str = "/auv/state";
/// The propeller and fins (`auv.Actuators`), on runs with `[model.actuators]` only.
pub const ACTUATORS: &str = "/auv/actuators";
/// The path following (`auv.Guidance`), on line-of-sight runs only.
pub const GUIDANCE: &str = "/auv/guidance";
/// The planned path of a `[mission]` (`foxglove.PosesInFrame`), once at the start.
pub const MISSION_PATH: &str = "/auv/mission/path";
/// The waypoints of a `[mission]` (`foxglove.PosesInFrame`), once at the start.
pub const MISSION_WAYPOINTS: &str = "/auv/mission/waypoints";
/// Every topic, in the order the channels are added.
pub const ALL: [&str; 10] = [
    TF,
    POSE,
    PATH,
    REFERENCE_PATH,
    EVENTS,
    STATE,
    ACTUATORS,
    GUIDANCE,
    MISSION_PATH,
    MISSION_WAYPOINTS,
];
