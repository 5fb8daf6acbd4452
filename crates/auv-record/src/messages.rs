//! The JSON messages of each channel, built from a [`ScenarioSample`].
//!
//! Each message type writes its own JSON ([`WriteJson`]); under `cfg(test)` they also derive
//! `Serialize`, and the tests check that both encodings are the same bytes.

use nalgebra::{UnitQuaternion, Vector4, Vector6};
#[cfg(test)]
use serde::Serialize;

use crate::json::{WriteJson, object};
use auv_core::scenario::ScenarioSample;

/// Foxglove's `time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Time {
    pub sec: u64,
    pub nsec: u32,
}

impl Time {
    pub(crate) const fn from_ns(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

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

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Pose {
    pub position: Vector3,
    pub orientation: Quaternion,
}

impl Pose {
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

    pub(crate) const fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The JSON of the pose.
    pub(crate) fn text(&self) -> &[u8] {
        &self.text
    }

    /// The JSON of the position (`{"x":…,"y":…,"z":…}`).
    fn position(&self) -> Raw<'_> {
        Raw(&self.text[Self::POSITION_START..self.position_end])
    }

    /// The JSON of the orientation (`{"x":…,"y":…,"z":…,"w":…}`).
    fn orientation(&self) -> Raw<'_> {
        Raw(&self.text[self.position_end + Self::ORIENTATION_KEY..self.text.len() - 1])
    }
}

/// JSON text already rendered, copied as it is.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Raw<'a>(pub &'a [u8]);

impl WriteJson for Raw<'_> {
    #[inline]
    fn write_json(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(self.0);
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

/// `foxglove.PoseInFrame`.
#[derive(Debug)]
pub(crate) struct PoseInFrame<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub pose: &'a PoseJson,
}

/// `foxglove.PosesInFrame`.
#[derive(Debug)]
pub(crate) struct PosesInFrame<'a, P: WriteJson + ?Sized> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    /// The poses, written as a JSON array.
    pub poses: &'a P,
}

/// `foxglove.Log`.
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

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Configuration {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
}

impl From<&Vector6<f64>> for Configuration {
    fn from(q: &Vector6<f64>) -> Self {
        Self {
            x: q[0],
            y: q[1],
            z: q[2],
            roll: q[3],
            pitch: q[4],
            yaw: q[5],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct BodyInputs {
    pub v_x: f64,
    pub omega_x: f64,
    pub omega_y: f64,
    pub omega_z: f64,
}

impl From<&Vector4<f64>> for BodyInputs {
    fn from(v: &Vector4<f64>) -> Self {
        Self {
            v_x: v[0],
            omega_x: v[1],
            omega_y: v[2],
            omega_z: v[3],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Chained {
    pub x1: f64,
    pub x2: f64,
    pub x3: f64,
    pub x4: f64,
    pub x5: f64,
    pub x6: f64,
}

impl From<&Vector6<f64>> for Chained {
    fn from(x: &Vector6<f64>) -> Self {
        Self {
            x1: x[0],
            x2: x[1],
            x3: x[2],
            x4: x[3],
            x5: x[4],
            x6: x[5],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct ChainedInputs {
    pub u1: f64,
    pub u2: f64,
    pub u3: f64,
    pub u4: f64,
}

impl From<&Vector4<f64>> for ChainedInputs {
    fn from(u: &Vector4<f64>) -> Self {
        Self {
            u1: u[0],
            u2: u[1],
            u3: u[2],
            u4: u[3],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Reference {
    pub q: Configuration,
    pub v: BodyInputs,
    pub x: Chained,
    pub u: ChainedInputs,
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Errors {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    pub position: f64,
    pub chained: Chained,
    pub chained_norm: f64,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub input: Option<ChainedInputs>,
}

/// Body velocities `ν = [u, v, w, p, q, r]` of the 6-DOF model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct BodyVelocity {
    pub u: f64,
    pub v: f64,
    pub w: f64,
    pub p: f64,
    pub q: f64,
    pub r: f64,
}

/// Generalized forces `τ = [X, Y, Z, K, M, N]`, keys lowercase.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct BodyForces {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub k: f64,
    pub m: f64,
    pub n: f64,
}

/// The 6-DOF quantities of a run on the REMUS 100 model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Dynamics {
    pub nu: BodyVelocity,
    pub tau: BodyForces,
    pub sideslip: f64,
    pub angle_of_attack: f64,
}

impl From<&auv_core::scenario::DynamicState> for Dynamics {
    fn from(d: &auv_core::scenario::DynamicState) -> Self {
        let (n, t) = (&d.nu, &d.tau);
        Self {
            nu: BodyVelocity {
                u: n[0],
                v: n[1],
                w: n[2],
                p: n[3],
                q: n[4],
                r: n[5],
            },
            tau: BodyForces {
                x: t[0],
                y: t[1],
                z: t[2],
                k: t[3],
                m: t[4],
                n: t[5],
            },
            sideslip: d.sideslip,
            angle_of_attack: d.angle_of_attack,
        }
    }
}

impl WriteJson for BodyVelocity {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; u: self.u, v: self.v, w: self.w, p: self.p, q: self.q, r: self.r);
    }
}

impl WriteJson for BodyForces {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; x: self.x, y: self.y, z: self.z, k: self.k, m: self.m, n: self.n);
    }
}

impl WriteJson for Dynamics {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            nu: self.nu,
            tau: self.tau,
            sideslip: self.sideslip,
            angle_of_attack: self.angle_of_attack,
        );
    }
}

/// `auv.State`.
#[derive(Debug)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct State<'a> {
    pub timestamp: Time,
    pub t: f64,
    pub q: Configuration,
    pub v: BodyInputs,
    pub x: Chained,
    pub u: ChainedInputs,
    pub zeta: &'a [f64],
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub reference: Option<Reference>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub dynamics: Option<Dynamics>,
    pub error: Errors,
}

/// The configuration error `q − q_d` (angles wrapped) and chained error `x − x_d`; without a
/// reference, relative to the origin (the point stabilizers' target).
#[must_use]
pub(crate) fn errors(s: &ScenarioSample) -> Errors {
    let (eq, ex) = match (s.q_error(), s.x_error()) {
        (Some(eq), Some(ex)) => (eq, ex),
        _ => {
            let mut eq = s.q;
            for i in 3..6 {
                eq[i] = auv_core::geometry::so2::wrap_angle(eq[i]);
            }
            (eq, s.x)
        }
    };
    Errors {
        x: eq[0],
        y: eq[1],
        z: eq[2],
        roll: eq[3],
        pitch: eq[4],
        yaw: eq[5],
        position: eq.fixed_rows::<3>(0).norm(),
        chained: Chained::from(&ex),
        chained_norm: ex.norm(),
        input: s.u_error().as_ref().map(ChainedInputs::from),
    }
}

impl<'a> State<'a> {
    pub(crate) fn new(timestamp: Time, s: &ScenarioSample, zeta: &'a [f64]) -> Self {
        Self {
            timestamp,
            t: s.t,
            q: Configuration::from(&s.q),
            v: BodyInputs::from(&s.v),
            x: Chained::from(&s.x),
            u: ChainedInputs::from(&s.u),
            zeta,
            reference: s.reference.as_ref().map(|r| Reference {
                q: Configuration::from(&r.q),
                v: BodyInputs::from(&r.v),
                x: Chained::from(&r.x),
                u: ChainedInputs::from(&r.u),
            }),
            dynamics: s.dynamics.as_ref().map(Dynamics::from),
            error: errors(s),
        }
    }
}

impl WriteJson for Time {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; sec: self.sec, nsec: self.nsec);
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

impl WriteJson for Configuration {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            x: self.x, y: self.y, z: self.z, roll: self.roll, pitch: self.pitch, yaw: self.yaw,
        );
    }
}

impl WriteJson for BodyInputs {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            v_x: self.v_x, omega_x: self.omega_x, omega_y: self.omega_y, omega_z: self.omega_z,
        );
    }
}

impl WriteJson for Chained {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            x1: self.x1, x2: self.x2, x3: self.x3, x4: self.x4, x5: self.x5, x6: self.x6,
        );
    }
}

impl WriteJson for ChainedInputs {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; u1: self.u1, u2: self.u2, u3: self.u3, u4: self.u4);
    }
}

impl WriteJson for Reference {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; q: self.q, v: self.v, x: self.x, u: self.u);
    }
}

impl WriteJson for Errors {
    fn write_json(&self, out: &mut Vec<u8>) {
        let fields = |out: &mut Vec<u8>| {
            object!(out;
                x: self.x,
                y: self.y,
                z: self.z,
                roll: self.roll,
                pitch: self.pitch,
                yaw: self.yaw,
                position: self.position,
                chained: self.chained,
                chained_norm: self.chained_norm,
            );
        };
        match &self.input {
            None => fields(out),
            Some(input) => {
                fields(out);
                // Reopen the object for the optional field.
                out.pop();
                out.extend_from_slice(b",\"input\":");
                input.write_json(out);
                out.push(b'}');
            }
        }
    }
}

impl WriteJson for State<'_> {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            timestamp: self.timestamp,
            t: self.t,
            q: self.q,
            v: self.v,
            x: self.x,
            u: self.u,
            zeta: self.zeta,
        );
        out.pop();
        if let Some(reference) = &self.reference {
            out.extend_from_slice(b",\"reference\":");
            reference.write_json(out);
        }
        if let Some(dynamics) = &self.dynamics {
            out.extend_from_slice(b",\"dynamics\":");
            dynamics.write_json(out);
        }
        out.extend_from_slice(b",\"error\":");
        self.error.write_json(out);
        out.push(b'}');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_core::scenario::Scenario;

    fn json(v: &impl WriteJson) -> String {
        let mut out = Vec::new();
        v.write_json(&mut out);
        String::from_utf8(out).unwrap()
    }

    /// The message layouts as they were serialized with serde, field for field.
    #[derive(Serialize)]
    struct SerdeFrameTransform<'a> {
        timestamp: Time,
        parent_frame_id: &'a str,
        child_frame_id: &'a str,
        translation: Vector3,
        rotation: Quaternion,
    }

    #[derive(Serialize)]
    struct SerdePoseInFrame<'a> {
        timestamp: Time,
        frame_id: &'a str,
        pose: Pose,
    }

    #[derive(Serialize)]
    struct SerdePosesInFrame<'a> {
        timestamp: Time,
        frame_id: &'a str,
        poses: &'a [Pose],
    }

    fn samples() -> Vec<ScenarioSample> {
        let mut all = Vec::new();
        for name in [
            "book-4.3",
            "book-4.4",
            "book-4.5-point-stabilization",
            "remus100-4.4",
        ] {
            let run = Scenario::builtin(name).unwrap().run().unwrap();
            let n = run.samples.len();
            all.extend([run.samples[0], run.samples[n / 2], run.samples[n - 1]]);
        }
        all
    }

    #[test]
    fn hand_written_json_is_the_serde_json_encoding_byte_for_byte() {
        let timestamp = Time::from_ns(12_345_678_901);
        for s in samples() {
            let pose = Pose::of_configuration(&s.q);
            let rendered = PoseJson::new(pose);
            assert_eq!(json(&pose), serde_json::to_string(&pose).unwrap());
            assert_eq!(json(&Raw(rendered.text())), json(&pose));
            let tf = FrameTransform {
                timestamp,
                parent_frame_id: "ned",
                child_frame_id: "auv",
                pose: &rendered,
            };
            let serde_tf = SerdeFrameTransform {
                timestamp,
                parent_frame_id: "ned",
                child_frame_id: "auv",
                translation: pose.position,
                rotation: pose.orientation,
            };
            assert_eq!(json(&tf), serde_json::to_string(&serde_tf).unwrap());
            let pif = PoseInFrame {
                timestamp,
                frame_id: "ned",
                pose: &rendered,
            };
            let serde_pif = SerdePoseInFrame {
                timestamp,
                frame_id: "ned",
                pose,
            };
            assert_eq!(json(&pif), serde_json::to_string(&serde_pif).unwrap());
            let poses = [pose, Pose::of_configuration(&(s.q * 0.5))];
            let path = PosesInFrame {
                timestamp,
                frame_id: "ned",
                poses: poses.as_slice(),
            };
            let serde_path = SerdePosesInFrame {
                timestamp,
                frame_id: "ned",
                poses: &poses,
            };
            assert_eq!(json(&path), serde_json::to_string(&serde_path).unwrap());
            for zeta in [&[][..], &s.zeta.as_slice()[..2.min(s.zeta.len())]] {
                let state = State::new(timestamp, &s, zeta);
                assert_eq!(json(&state), serde_json::to_string(&state).unwrap());
            }
            let e = errors(&s);
            assert_eq!(json(&e), serde_json::to_string(&e).unwrap());
        }
        let log = Log {
            timestamp,
            level: 4,
            message: "run ended early: singularity `zeta1_zero` \"quoted\"\n",
            name: "auv",
            file: "",
            line: 0,
        };
        assert_eq!(json(&log), serde_json::to_string(&log).unwrap());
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
