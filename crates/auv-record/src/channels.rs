//! The channel set of a recording: one channel per topic, each with its schema.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use crate::error::RecordError;
use crate::schemas::{self, MESSAGE_ENCODING, SchemaDef};
use crate::sink::Sink;
use crate::topics;

/// Channel ids, in the order the channels are added.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Channels {
    pub(crate) tf: u16,
    pub(crate) pose: u16,
    pub(crate) path: u16,
    pub(crate) reference_path: u16,
    pub(crate) events: u16,
    pub(crate) state: u16,
    pub(crate) actuators: u16,
    pub(crate) guidance: u16,
    pub(crate) mission_path: u16,
    pub(crate) mission_waypoints: u16,
    pub(crate) scene: u16,
    pub(crate) mission_scene: u16,
}

impl Channels {
    /// Writes a schema and a channel for each topic, in the order of [`topics::ALL`] (the two
    /// path channels each with their own copy of `foxglove.PosesInFrame`).
    ///
    /// # Errors
    /// [`RecordError`] when writing fails.
    pub(crate) fn add<W: Write + Seek>(sink: &mut Sink<W>) -> Result<Self, RecordError> {
        let mut add = |schema: SchemaDef, topic: &str| -> Result<u16, RecordError> {
            sink.with_writer(|w| {
                let id = w.add_schema(schema.name, schema.encoding, schema.data.as_bytes())?;
                w.add_channel(id, topic, MESSAGE_ENCODING, &BTreeMap::new())
            })
        };
        Ok(Self {
            tf: add(schemas::FRAME_TRANSFORM, topics::TF)?,
            pose: add(schemas::POSE_IN_FRAME, topics::POSE)?,
            path: add(schemas::POSES_IN_FRAME, topics::PATH)?,
            reference_path: add(schemas::POSES_IN_FRAME, topics::REFERENCE_PATH)?,
            events: add(schemas::LOG, topics::EVENTS)?,
            state: add(schemas::STATE, topics::STATE)?,
            actuators: add(schemas::ACTUATORS, topics::ACTUATORS)?,
            guidance: add(schemas::GUIDANCE, topics::GUIDANCE)?,
            mission_path: add(schemas::POSES_IN_FRAME, topics::MISSION_PATH)?,
            mission_waypoints: add(schemas::POSES_IN_FRAME, topics::MISSION_WAYPOINTS)?,
            scene: add(schemas::SCENE_UPDATE, topics::SCENE)?,
            mission_scene: add(schemas::SCENE_UPDATE, topics::MISSION_SCENE)?,
        })
    }
}
