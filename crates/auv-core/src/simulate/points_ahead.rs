//! Reference points computed a few output times ahead of the samples that need them.

use crate::integrate::OutputTimes;
use crate::reference::{FlatTrajectory, POINTS_AHEAD, ReferencePoint, reference_points_into};

/// The reference points of a run's next output times, computed a few at a time
/// ([`reference_points_into`]) for the samples at those times, which then need not compute
/// their own: the samples come in the order of the output times, and a reference point
/// depends on its time only.
pub(super) struct PointsAhead<'a> {
    reference: &'a dyn FlatTrajectory,
    t_eval: &'a OutputTimes,
    /// The index in `t_eval` of the next sample's time.
    next: usize,
    /// The index in `t_eval` of `points[0]`, and how many points there are.
    start: usize,
    len: usize,
    points: [ReferencePoint; POINTS_AHEAD],
    ok: [bool; POINTS_AHEAD],
}

impl<'a> PointsAhead<'a> {
    pub(super) fn new(reference: &'a dyn FlatTrajectory, t_eval: &'a OutputTimes) -> Self {
        Self {
            reference,
            t_eval,
            next: 0,
            start: 0,
            len: 0,
            points: [ReferencePoint::blank(); POINTS_AHEAD],
            ok: [false; POINTS_AHEAD],
        }
    }

    /// The reference point at the time `t` of the next sample, if it is the next output time
    /// and its point could be computed ahead (else the sample computes its own).
    pub(super) fn at(&mut self, t: f64) -> Option<&ReferencePoint> {
        let i = self.next;
        if self.t_eval.get(i) != Some(t) {
            return None;
        }
        self.next = i + 1;
        if !(self.start..self.start + self.len).contains(&i) {
            let mut times = [0.0; POINTS_AHEAD];
            let n = POINTS_AHEAD.min(self.t_eval.len() - i);
            for (k, time) in times[..n].iter_mut().enumerate() {
                *time = self.t_eval.get(i + k).unwrap_or(f64::NAN);
            }
            self.start = i;
            self.len =
                reference_points_into(self.reference, &times[..n], &mut self.points, &mut self.ok);
        }
        let k = i - self.start;
        self.ok[k].then_some(&self.points[k])
    }
}
