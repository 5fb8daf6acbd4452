//! The JSON messages of each channel, built from a [`ScenarioSample`].

use nalgebra::{UnitQuaternion, Vector4, Vector6};
use serde::Serialize;

use crate::scenario::ScenarioSample;

/// Foxglove's `time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

/// `foxglove.FrameTransform`.
#[derive(Debug, Serialize)]
pub(crate) struct FrameTransform<'a> {
    pub timestamp: Time,
    pub parent_frame_id: &'a str,
    pub child_frame_id: &'a str,
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// `foxglove.PoseInFrame`.
#[derive(Debug, Serialize)]
pub(crate) struct PoseInFrame<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub pose: Pose,
}

/// `foxglove.PosesInFrame`.
#[derive(Debug, Serialize)]
pub(crate) struct PosesInFrame<'a> {
    pub timestamp: Time,
    pub frame_id: &'a str,
    pub poses: &'a [Pose],
}

/// `foxglove.Log`.
#[derive(Debug, Serialize)]
pub(crate) struct Log<'a> {
    pub timestamp: Time,
    pub level: u8,
    pub message: &'a str,
    pub name: &'a str,
    pub file: &'a str,
    pub line: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Reference {
    pub q: Configuration,
    pub v: BodyInputs,
    pub x: Chained,
    pub u: ChainedInputs,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input: Option<ChainedInputs>,
}

/// `auv.State`.
#[derive(Debug, Serialize)]
pub(crate) struct State<'a> {
    pub timestamp: Time,
    pub t: f64,
    pub q: Configuration,
    pub v: BodyInputs,
    pub x: Chained,
    pub u: ChainedInputs,
    pub zeta: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<Reference>,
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
                eq[i] = crate::geometry::so2::wrap_angle(eq[i]);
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
            error: errors(s),
        }
    }
}
