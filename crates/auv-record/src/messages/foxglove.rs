//! Foxglove's well-known messages the recorder writes (`FrameTransform`, `PoseInFrame`,
//! `PosesInFrame`, `Log`) and their `time` type.

#[cfg(test)]
use serde::Serialize;

use super::pose::PoseJson;
use crate::json::{Raw, WriteJson, object};

/// Foxglove's `time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Time {
    pub sec: u64,
    pub nsec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after 0.
    pub(crate) const fn from_ns(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

impl WriteJson for Time {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; sec: self.sec, nsec: self.nsec);
    }
}

/// `foxglove.FrameTransform`: `child_frame_id`'s pose in `parent_frame_id`.
#[derive(Debug)]
pub(crate) struct FrameTransform<'a> {
    pub timestamp: Time,
    pub parent_frame_id: &'a str,
    pub child_frame_id: &'a str,
    /// Translation and rotation.
    pub pose: &'a PoseJson,
}

/// `foxglove.PoseInFrame`: a pose in `frame_id`.
#[derive(Debug)]
pub(crate) struct PoseInFrame<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub pose: &'a PoseJson,
}

/// `foxglove.PosesInFrame`: poses in `frame_id` (a path).
#[derive(Debug)]
pub(crate) struct PosesInFrame<'a, P: WriteJson + ?Sized> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    /// The poses, written as a JSON array.
    pub poses: &'a P,
}

/// `foxglove.Log`: a message with its level.
#[derive(Debug)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Log<'a> {
    pub timestamp: Time,
    pub level: u8,
    pub message: &'a str,
    pub name: &'a str,
    pub file: &'a str,
    pub line: u32,
}

impl WriteJson for FrameTransform<'_> {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            timestamp: self.timestamp,
            parent_frame_id: self.parent_frame_id,
            child_frame_id: self.child_frame_id,
            translation: self.pose.position(),
            rotation: self.pose.orientation(),
        );
    }
}

impl WriteJson for PoseInFrame<'_> {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            timestamp: self.timestamp,
            frame_id: self.frame_id,
            pose: Raw(self.pose.text()),
        );
    }
}

impl<P: WriteJson + ?Sized> WriteJson for PosesInFrame<'_, P> {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; timestamp: self.timestamp, frame_id: self.frame_id, poses: self.poses);
    }
}

impl WriteJson for Log<'_> {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            timestamp: self.timestamp,
            level: self.level,
            message: self.message,
            name: self.name,
            file: self.file,
            line: self.line,
        );
    }
}
