//! `auv.State`: the closed loop at one output time (configuration, inputs, chained
//! coordinates, compensator, reference, 6-DOF quantities and errors).

use auv_core::geometry::so2::wrap_angle;
use auv_core::scenario::ScenarioSample;
use nalgebra::{Vector4, Vector6};
#[cfg(test)]
use serde::Serialize;

use super::dynamics::Dynamics;
use super::foxglove::Time;
use crate::json::{WriteJson, object};

/// The configuration `q` by name (`q.x` … `q.yaw`).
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

/// The body inputs `v = [v_x, ω_x, ω_y, ω_z]` by name.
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

/// Chained coordinates `x1` … `x6` (eq. 3.23).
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

/// Chained inputs `u1` … `u4` (eq. 3.25).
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

/// The reference at the same time (tracking only).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Reference {
    pub q: Configuration,
    pub v: BodyInputs,
    pub x: Chained,
    pub u: ChainedInputs,
}

/// The errors against the reference (or the origin), as [`errors`] computes them.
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

/// `auv.State`: one sample, every field named for Foxglove Plot paths.
#[derive(Debug)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct State<'a> {
    pub timestamp: Time,
    pub t: f64,
    pub q: Configuration,
    pub v: BodyInputs,
    /// Absent on a line-of-sight run, which has no chained form.
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub x: Option<Chained>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub u: Option<ChainedInputs>,
    pub zeta: &'a [f64],
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub reference: Option<Reference>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub dynamics: Option<Dynamics>,
    /// Absent on a line-of-sight run: its errors are the track errors of `/auv/guidance`.
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    pub error: Option<Errors>,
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
                eq[i] = wrap_angle(eq[i]);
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
    /// The message of sample `s` at `timestamp`, with the compensator state `zeta`.
    pub(crate) fn new(timestamp: Time, s: &ScenarioSample, zeta: &'a [f64]) -> Self {
        Self {
            timestamp,
            t: s.t,
            q: Configuration::from(&s.q),
            v: BodyInputs::from(&s.v),
            x: s.has_chained().then(|| Chained::from(&s.x)),
            u: s.has_chained().then(|| ChainedInputs::from(&s.u)),
            zeta,
            reference: s.reference.as_ref().map(|r| Reference {
                q: Configuration::from(&r.q),
                v: BodyInputs::from(&r.v),
                x: Chained::from(&r.x),
                u: ChainedInputs::from(&r.u),
            }),
            dynamics: s.dynamics.as_ref().map(Dynamics::from),
            error: s.has_chained().then(|| errors(s)),
        }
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
        );
        out.pop();
        if let Some(x) = &self.x {
            out.extend_from_slice(b",\"x\":");
            x.write_json(out);
        }
        if let Some(u) = &self.u {
            out.extend_from_slice(b",\"u\":");
            u.write_json(out);
        }
        out.extend_from_slice(b",\"zeta\":");
        self.zeta.write_json(out);
        if let Some(reference) = &self.reference {
            out.extend_from_slice(b",\"reference\":");
            reference.write_json(out);
        }
        if let Some(dynamics) = &self.dynamics {
            out.extend_from_slice(b",\"dynamics\":");
            dynamics.write_json(out);
        }
        if let Some(error) = &self.error {
            out.extend_from_slice(b",\"error\":");
            error.write_json(out);
        }
        out.push(b'}');
    }
}
