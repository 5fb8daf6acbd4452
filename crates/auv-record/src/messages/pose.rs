//! Foxglove's geometry types (`Vector3`, `Quaternion`, `Pose`), and a pose with its JSON
//! rendered once for every message that carries it.

use nalgebra::{UnitQuaternion, Vector6};
#[cfg(test)]
use serde::Serialize;

use crate::json::{Raw, WriteJson, object};

/// Foxglove's `Vector3`: a position, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// Foxglove's `Quaternion`: an orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Quaternion {
    /// The rotation `R = Rz(ψ)·Ry(θ)·Rx(φ)` (body → world) of a configuration.
    pub(crate) fn of_configuration(q: &Vector6<f64>) -> Self {
        let r = UnitQuaternion::from_euler_angles(q[3], q[4], q[5]);
        Self {
            x: r.i,
            y: r.j,
            z: r.k,
            w: r.w,
        }
    }
}

/// Foxglove's `Pose`: a position and an orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Pose {
    pub position: Vector3,
    pub orientation: Quaternion,
}

impl Pose {
    /// The pose of a configuration `q = [x, y, z, φ, θ, ψ]`.
    pub(crate) fn of_configuration(q: &Vector6<f64>) -> Self {
        Self {
            position: Vector3 {
                x: q[0],
                y: q[1],
                z: q[2],
            },
            orientation: Quaternion::of_configuration(q),
        }
    }
}

impl WriteJson for Vector3 {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; x: self.x, y: self.y, z: self.z);
    }
}

impl WriteJson for Quaternion {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; x: self.x, y: self.y, z: self.z, w: self.w);
    }
}

impl WriteJson for Pose {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; position: self.position, orientation: self.orientation);
    }
}

/// A pose with its JSON text (`{"position":{…},"orientation":{…}}`), rendered once and copied
/// into every message that carries the pose (`/tf`, `/auv/pose`, the paths).
#[derive(Debug, Clone)]
pub(crate) struct PoseJson {
    pose: Pose,
    text: Vec<u8>,
    /// End of the position object in `text`.
    position_end: usize,
}

impl PoseJson {
    /// Length of `{"position":`.
    const POSITION_START: usize = 12;
    /// Length of `,"orientation":`.
    const ORIENTATION_KEY: usize = 15;

    /// `pose`, rendered.
    pub(crate) fn new(pose: Pose) -> Self {
        let mut p = Self {
            pose,
            text: Vec::with_capacity(256),
            position_end: 0,
        };
        p.set(pose);
        p
    }

    /// Replaces the pose (and its text).
    pub(crate) fn set(&mut self, pose: Pose) {
        self.pose = pose;
        self.text.clear();
        self.text.extend_from_slice(b"{\"position\":");
        pose.position.write_json(&mut self.text);
        self.position_end = self.text.len();
        self.text.extend_from_slice(b",\"orientation\":");
        pose.orientation.write_json(&mut self.text);
        self.text.push(b'}');
    }

    /// Makes `self` a copy of `other`, reusing its buffer.
    pub(crate) fn copy_from(&mut self, other: &Self) {
        self.pose = other.pose;
        self.text.clear();
        self.text.extend_from_slice(&other.text);
        self.position_end = other.position_end;
    }

    /// The pose.
    pub(crate) const fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The JSON of the pose.
    pub(crate) fn text(&self) -> &[u8] {
        &self.text
    }

    /// The JSON of the position (`{"x":…,"y":…,"z":…}`).
    pub(crate) fn position(&self) -> Raw<'_> {
        Raw(&self.text[Self::POSITION_START..self.position_end])
    }

    /// The JSON of the orientation (`{"x":…,"y":…,"z":…,"w":…}`).
    pub(crate) fn orientation(&self) -> Raw<'_> {
        Raw(&self.text[self.position_end + Self::ORIENTATION_KEY..self.text.len() - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn json(v: &impl WriteJson) -> String {
        let mut out = Vec::new();
        v.write_json(&mut out);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn a_pose_json_can_be_set_again() {
        let mut p = PoseJson::new(Pose::of_configuration(&Vector6::zeros()));
        let pose = Pose::of_configuration(&Vector6::new(1.0, -2.0, 3.5, 0.1, 0.2, 0.3));
        p.set(pose);
        assert_eq!(p.pose(), &pose);
        assert_eq!(json(&p.position()), json(&pose.position));
        assert_eq!(json(&p.orientation()), json(&pose.orientation));
    }
}
