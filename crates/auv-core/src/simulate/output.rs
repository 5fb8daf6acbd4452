//! What a run produces: its [`Sample`]s, its [`RunSummary`], or both as a [`Run`].

use nalgebra::{SVector, Vector4, Vector6};

use crate::integrate::{OutputTimes, Stats, Status};
use crate::reference::ReferencePoint;

/// At most this many samples are reserved before a run ([`expected_samples`]).
const MAX_RESERVE: usize = 1_000_000;

/// The samples to reserve a buffer for before a run with output times `t_eval`: their
/// number, at most 10⁶ (a longer run grows the buffer as it goes); 256 without output times
/// (the run then samples every step).
#[must_use]
pub fn expected_samples(t_eval: Option<&OutputTimes>) -> usize {
    t_eval.map_or(256, |t| t.len().min(MAX_RESERVE))
}

/// The position error `|p − p_d|` against the reference, or the distance `|p|` to the origin
/// (a point stabilizer's target) without one.
pub(crate) fn position_error(q: &Vector6<f64>, reference: Option<&ReferencePoint>) -> f64 {
    let p = q.fixed_rows::<3>(0);
    reference.map_or_else(|| p.norm(), |r| (p - r.q.fixed_rows::<3>(0)).norm())
}

/// The closed loop at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const NC: usize> {
    /// Time.
    pub t: f64,
    /// Vehicle configuration `q`.
    pub q: Vector6<f64>,
    /// Body inputs `v = F(q)⁻¹u` applied to the vehicle.
    pub v: Vector4<f64>,
    /// Chained coordinates `x = T(q)`.
    pub x: Vector6<f64>,
    /// Chained inputs `u` from the controller.
    pub u: Vector4<f64>,
    /// Compensator state ζ.
    pub zeta: SVector<f64, NC>,
    /// The reference at `t` (tracking controllers).
    pub reference: Option<ReferencePoint>,
}

impl<const NC: usize> Sample<NC> {
    /// A sample of NaN without a reference, to be filled in place.
    pub(crate) fn blank() -> Self {
        Self {
            t: f64::NAN,
            q: Vector6::repeat(f64::NAN),
            v: Vector4::repeat(f64::NAN),
            x: Vector6::repeat(f64::NAN),
            u: Vector4::repeat(f64::NAN),
            zeta: SVector::repeat(f64::NAN),
            reference: None,
        }
    }

    /// `q − q_d`, with the angle errors wrapped to (−π, π] ([`ReferencePoint::q_error`]).
    #[must_use]
    pub fn q_error(&self) -> Option<Vector6<f64>> {
        self.reference.as_ref().map(|r| r.q_error(&self.q))
    }

    /// `x − x_d` in chained coordinates.
    #[must_use]
    pub fn x_error(&self) -> Option<Vector6<f64>> {
        self.reference.as_ref().map(|r| r.x_error(&self.x))
    }

    /// `u − u_d` in chained inputs.
    #[must_use]
    pub fn u_error(&self) -> Option<Vector4<f64>> {
        self.reference.as_ref().map(|r| r.u_error(&self.u))
    }

    /// The position error `|p − p_d|` for a tracking controller, and the distance `|p|` to
    /// the origin (the point stabilizer's target) without a reference.
    #[must_use]
    pub fn position_error(&self) -> f64 {
        position_error(&self.q, self.reference.as_ref())
    }
}

/// How a run went, without its samples (the streaming result).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Time reached.
    pub t: f64,
    /// Number of samples delivered.
    pub samples: usize,
    /// Integrator work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// A human-readable message.
    pub message: String,
}

impl RunSummary {
    /// The summary of a run that has not started (at `t0`, no samples, failed until told).
    pub(crate) fn start(t0: f64) -> Self {
        Self {
            t: t0,
            samples: 0,
            stats: Stats::default(),
            status: Status::Failed,
            message: String::new(),
        }
    }
}

/// A run with all its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Run<const NC: usize> {
    /// The samples at the output grid (or at every step without `t_eval`).
    pub samples: Vec<Sample<NC>>,
    /// Integrator work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// A human-readable message.
    pub message: String,
}

impl<const NC: usize> Run<NC> {
    /// The run of these samples that ended as `summary` says.
    pub(crate) fn new(samples: Vec<Sample<NC>>, summary: RunSummary) -> Self {
        Self {
            samples,
            stats: summary.stats,
            status: summary.status,
            message: summary.message,
        }
    }
}
