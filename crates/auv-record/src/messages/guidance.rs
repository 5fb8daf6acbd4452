//! `auv.Guidance`: the path following of a line-of-sight run at one output time, in metres and
//! degrees for plotting.

use auv_core::scenario::GuidanceState;
#[cfg(test)]
use serde::Serialize;

use super::foxglove::Time;
use crate::json::{WriteJson, object};

/// `auv.Guidance`: the virtual target on the path, the active leg, the track errors, the
/// commanded heading and pitch, the laws' states.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(test, derive(Serialize))]
pub(crate) struct Guidance {
    pub timestamp: Time,
    pub t: f64,
    pub s: f64,
    pub segment: u64,
    pub along_track: f64,
    pub cross_track: f64,
    pub vertical_track: f64,
    pub heading_deg: f64,
    pub pitch_deg: f64,
    pub horizontal_state: f64,
    pub vertical_state: f64,
    pub altitude: Option<f64>,
}

impl Guidance {
    /// The message of the guidance state `g` at time `t`, logged at `timestamp`.
    pub(crate) fn new(timestamp: Time, t: f64, g: &GuidanceState) -> Self {
        Self {
            timestamp,
            t,
            s: g.s,
            segment: g.segment as u64,
            along_track: g.errors.along,
            cross_track: g.errors.cross,
            vertical_track: g.errors.vertical,
            heading_deg: g.heading.to_degrees(),
            pitch_deg: g.pitch.to_degrees(),
            horizontal_state: g.law_states[0],
            vertical_state: g.law_states[1],
            altitude: g.altitude,
        }
    }
}

impl WriteJson for Guidance {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            timestamp: self.timestamp,
            t: self.t,
            s: self.s,
            segment: self.segment,
            along_track: self.along_track,
            cross_track: self.cross_track,
            vertical_track: self.vertical_track,
            heading_deg: self.heading_deg,
            pitch_deg: self.pitch_deg,
            horizontal_state: self.horizontal_state,
            vertical_state: self.vertical_state,
        );
        if let Some(altitude) = self.altitude {
            // Reopen the object for the optional field.
            out.pop();
            out.extend_from_slice(b",\"altitude\":");
            altitude.write_json(out);
            out.push(b'}');
        }
    }
}
