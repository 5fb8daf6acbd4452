//! A run that delivers only the integrated state at the output times, and the samples derived
//! from those states afterwards.
//!
//! A [`Sample`](super::Sample) is a function of its time and of the integrated state there:
//! the chained coordinates, the controller's inputs, the reference point and the errors are
//! all computed from `(t, [q; ζ])`. A caller that may not read them (a user plotting the path,
//! a batch keeping the end state) runs [`ClosedLoop::run_states`] and derives the samples
//! later with [`ClosedLoop::samples_from_states`], which gives the samples of
//! [`ClosedLoop::run_streaming`] bit for bit (tested). The integration is the same, step for
//! step: the samples are observers of it.

use nalgebra::{SVector, Vector6};

use super::driver::{Loop, drive};
use super::errors::sample_failed;
use super::points_ahead::PointsAhead;
use super::{ClosedLoop, RunSummary, Sample, SimulationOptions, TerminalEvents};
use crate::controllers::Controller;
use crate::integrate::OutputTimes;
use crate::reference::{FlatTrajectory, ReferencePoint};
use crate::{Error, Failed, Result};

/// The time and integrated state `[q; ζ]` at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StateSample<const N: usize> {
    t: f64,
    s: SVector<f64, N>,
}

/// The loop `L` whose samples are its states: the same integration and events, no derived
/// quantity (and no reference point computed ahead for them).
struct StatesOnly<'a, L>(&'a L);

impl<L: Loop<N, NC>, const N: usize, const NC: usize> Loop<N, NC> for StatesOnly<'_, L> {
    type Controller = L::Controller;
    type Sample = StateSample<N>;

    fn terminal(&self) -> TerminalEvents<'_, L::Controller, NC> {
        self.0.terminal()
    }

    fn reference_ahead(&self) -> Option<&dyn FlatTrajectory> {
        None
    }

    fn rhs_fn(&self) -> impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>> {
        self.0.rhs_fn()
    }

    fn sample_into(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        _prepared: Option<&ReferencePoint>,
        out: &mut Option<StateSample<N>>,
    ) -> Result<()> {
        *out = Some(StateSample { t, s: *s });
        Ok(())
    }
}

impl<C: Controller<NC>, const N: usize, const NC: usize> ClosedLoop<'_, C, N, NC> {
    /// [`run_streaming`](Self::run_streaming) handing `on_state` the time and the integrated
    /// state `[q; ζ]` at each output time instead of the sample: the same steps, the same
    /// events and the same end. The samples follow from the states by
    /// [`sample`](Self::sample), bit for bit those of `run_streaming`.
    ///
    /// The samples are not computed, so a sample that would fail (a reference singular at an
    /// output time only) does not end this run: its error is met when it is derived.
    ///
    /// # Errors
    /// As [`run_streaming`](Self::run_streaming), but for a sample's failure.
    #[allow(clippy::result_large_err)]
    pub fn run_states(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        options: &SimulationOptions,
        mut on_state: impl FnMut(f64, &SVector<f64, N>),
    ) -> std::result::Result<RunSummary, Failed<RunSummary>> {
        drive(
            &StatesOnly(self),
            t_span,
            options,
            || self.initial_state(t_span.0, q0),
            |x| on_state(x.t, &x.s),
        )
    }
}

impl<C: Controller<NC>, const N: usize, const NC: usize> ClosedLoop<'_, C, N, NC> {
    /// The samples at times `t` of the integrated states `states` (`N` values a time, in the
    /// order [`run_states`](Self::run_states) delivers them), handed to `on_sample` in order:
    /// those of [`run_streaming`](Self::run_streaming), bit for bit, their reference points
    /// computed a few at a time as a run computes them.
    ///
    /// # Errors
    /// The first sample's failure, with its time (the samples before it were delivered), as a
    /// run reports it; [`Error::InvalidParameter`] naming `states` when there are not `N`
    /// values for every time.
    pub fn samples_from_states(
        &self,
        t: &[f64],
        states: &[f64],
        mut on_sample: impl FnMut(&Sample<NC>),
    ) -> Result<()> {
        if states.len() != t.len() * N {
            return Err(Error::InvalidParameter {
                name: "states",
                value: states.len() as f64,
                reason: "needs 6 + compensator_dim values for every time",
            });
        }
        let times = OutputTimes::Points(t.to_vec());
        let mut ahead = Loop::reference_ahead(self)
            .filter(|r| r.evaluate_ahead())
            .map(|r| PointsAhead::new(r, &times));
        let mut slot = None;
        for (&t, s) in t.iter().zip(states.chunks_exact(N)) {
            let s = SVector::<f64, N>::from_column_slice(s);
            let prepared = ahead.as_mut().and_then(|a| a.at(t));
            self.sample_into(t, &s, prepared, &mut slot)
                .map_err(|e| sample_failed(e, t))?;
            if let Some(sample) = &slot {
                on_sample(sample);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::{
        ApproxLinearization, ApproxLinearizationGains, DynamicLinearization, PdGains,
    };
    use crate::integrate::SolveOptions;
    use crate::reference::Sinusoid;

    fn options(t_eval: Vec<f64>) -> SimulationOptions {
        SimulationOptions {
            solve: SolveOptions::default().rtol(1e-6).atol(1e-9).t_eval(t_eval),
            ..SimulationOptions::default()
        }
    }

    /// The states-only run takes the steps of the full run and its samples, derived from the
    /// states, are the full run's bit for bit (compared as text: NaN included).
    fn derived_samples_are_the_runs<C: Controller<NC>, const N: usize, const NC: usize>(
        lp: &ClosedLoop<'_, C, N, NC>,
        q0: &Vector6<f64>,
    ) {
        let t_eval: Vec<f64> = (0..=400).map(|i| f64::from(i) / 40.0).collect();
        let options = options(t_eval);
        let mut full = Vec::new();
        let end = lp
            .run_streaming((0.0, 10.0), q0, &options, |s| full.push(format!("{s:?}")))
            .unwrap();
        let mut states = Vec::new();
        let end_states = lp
            .run_states((0.0, 10.0), q0, &options, |t, s| states.push((t, *s)))
            .unwrap();
        assert_eq!(end.stats, end_states.stats);
        assert_eq!(end.samples, end_states.samples);
        let each: Vec<String> = states
            .iter()
            .map(|(t, s)| format!("{:?}", lp.sample(*t, s).unwrap()))
            .collect();
        assert_eq!(each.len(), 401);
        assert!(each == full);
        let t: Vec<f64> = states.iter().map(|x| x.0).collect();
        let flat: Vec<f64> = states.iter().flat_map(|x| x.1.iter().copied()).collect();
        let mut derived = Vec::new();
        lp.samples_from_states(&t, &flat, |s| derived.push(format!("{s:?}")))
            .unwrap();
        assert!(derived == full);
    }

    #[test]
    fn states_give_the_samples_of_the_full_run() {
        let reference = Sinusoid::book();
        let gains = ApproxLinearizationGains::new([2.0, 4.0, 4.0, 4.0, 4.0, 2.0]).unwrap();
        let approx = ApproxLinearization::new(gains);
        let q0 = Vector6::new(0.0, 0.1, 0.0, 0.1, -0.05, 0.2);
        let lp = ClosedLoop::<_, 6, 0>::new(&approx, Some(&reference)).unwrap();
        derived_samples_are_the_runs(&lp, &q0);
        // A compensator state ζ (dynamic feedback, §4.4).
        let dynamic = DynamicLinearization::new(PdGains::uniform(4.0, 4.0).unwrap());
        let lp = ClosedLoop::<_, 8, 2>::new(&dynamic, Some(&reference)).unwrap();
        derived_samples_are_the_runs(&lp, &q0);
    }
}
