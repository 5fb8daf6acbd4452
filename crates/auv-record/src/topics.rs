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
/// The 3-D scene (`foxglove.SceneUpdate`): the vehicle with its fins, the reference's ghost,
/// the active leg and the current.
pub const SCENE: &str = "/auv/scene";
/// The mission's planned path and waypoints as 3-D entities (`foxglove.SceneUpdate`), once
/// at the start.
pub const MISSION_SCENE: &str = "/auv/mission/scene";
/// Every topic, in the order the channels are added.
pub const ALL: [&str; 12] = [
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
    SCENE,
    MISSION_SCENE,
];
