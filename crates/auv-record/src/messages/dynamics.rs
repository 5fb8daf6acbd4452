//! The `dynamics` part of `auv.State`: the 6-DOF quantities of a run on the REMUS 100 model.

use auv_core::scenario::DynamicState;
#[cfg(test)]
use serde::Serialize;

use crate::json::{WriteJson, object};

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

impl From<&DynamicState> for Dynamics {
    fn from(d: &DynamicState) -> Self {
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
