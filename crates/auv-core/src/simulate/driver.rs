//! The one driver of the closed loops, kinematic ([`ClosedLoop`](super::ClosedLoop)) and 6-DOF
//! ([`DynamicClosedLoop`](crate::simulate_dynamic::DynamicClosedLoop)): integrate the loop's
//! right-hand side with its terminal events, compute each sample at the output times as the
//! integration reaches them, and turn the integrator's end into the run's summary or its typed
//! failure, every sample up to it delivered.

use nalgebra::{Const, SVector};

use super::errors::{failed, sample_failed, unwrap_rhs, with_time};
use super::options::check_margin;
use super::points_ahead::PointsAhead;
use super::{Interrupt, RunSummary, SimulationOptions, TerminalEvents};
use crate::controllers::Controller;
use crate::integrate::{Observer, OutputTimes, Status, solve_ivp_observe};
use crate::reference::{FlatTrajectory, ReferencePoint};
use crate::{Error, Failed, Result};

/// A closed loop with state dimension `N` and `NC` compensator states, as [`drive`] runs it.
pub(crate) trait Loop<const N: usize, const NC: usize> {
    /// The kinematic controller.
    type Controller: Controller<NC>;
    /// What the loop records at an output time.
    type Sample;

    /// The loop's terminal singularity events.
    fn terminal(&self) -> TerminalEvents<'_, Self::Controller, NC>;

    /// The reference whose points the samples may take computed ahead ([`PointsAhead`]).
    fn reference_ahead(&self) -> Option<&dyn FlatTrajectory>;

    /// The right-hand side `ṡ(t, s)` as the integrator calls it.
    fn rhs_fn(&self) -> impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>>;

    /// The sample at `(t, s)`, written into `out` (a run reuses one for all its samples);
    /// `prepared` is the reference point at `t` when it was computed ahead.
    ///
    /// # Errors
    /// A singular state, reference or controller.
    fn sample_into(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        prepared: Option<&ReferencePoint>,
        out: &mut Option<Self::Sample>,
    ) -> Result<()>;
}

/// Runs `lp` over `t_span` from the state `start` returns (asked after the options are
/// checked), handing each sample to `on_sample` as it is computed: memory stays flat however
/// long the run.
///
/// # Errors
/// Invalid options, a singular start, a singularity or an integrator failure, with the summary
/// so far; every sample up to the failure has been delivered. A sample that fails ends the run
/// with its error after the integration.
#[allow(clippy::result_large_err)]
pub(crate) fn drive<L: Loop<N, NC>, const N: usize, const NC: usize>(
    lp: &L,
    t_span: (f64, f64),
    options: &SimulationOptions,
    start: impl FnOnce() -> Result<SVector<f64, N>>,
    mut on_sample: impl FnMut(&L::Sample),
) -> std::result::Result<RunSummary, Failed<RunSummary>> {
    let mut summary = RunSummary::start(t_span.0);
    let margin = options.singularity_margin;
    if let Err(e) = check_margin(margin) {
        return failed(summary, e);
    }
    let s0 = match start() {
        Ok(s0) => s0,
        Err(e) => return failed(summary, with_time(e, t_span.0)),
    };
    let terminal = lp.terminal();
    let mut ahead = lp
        .reference_ahead()
        .filter(|r| r.evaluate_ahead())
        .zip(options.solve.t_eval.as_ref())
        .map(|(r, t_eval)| PointsAhead::new(r, t_eval));
    let mut sample_error: Option<Error> = None;
    let mut count = 0usize;
    // The samples are evaluated in order into one slot, in place, and delivered; after the
    // first that fails, none (the run then ends with that error).
    let mut slot: Option<L::Sample> = None;
    let mut sampler = Sampler {
        deliver: |t: f64, s: &SVector<f64, N>| {
            if sample_error.is_some() {
                return;
            }
            let prepared = ahead.as_mut().and_then(|a| a.at(t));
            match lp.sample_into(t, s, prepared, &mut slot) {
                Ok(()) => {
                    if let Some(sample) = &slot {
                        count += 1;
                        on_sample(sample);
                    }
                }
                Err(e) => sample_error = Some(sample_failed(e, t)),
            }
        },
        interrupt: options.interrupt.as_ref(),
    };
    let mut events = terminal.events(t_span.0, &s0, margin);
    let result = solve_ivp_observe(
        lp.rhs_fn(),
        t_span,
        s0,
        &options.solve,
        &mut events,
        &mut sampler,
    );
    summary.samples = count;
    match result {
        Ok(end) => {
            summary.t = end.t;
            summary.stats = end.stats;
            summary.status = end.status;
            summary.message = end.message;
            if let Some(e) = sample_error {
                return failed(summary, e);
            }
            if end.status == Status::TerminalEvent {
                let e = terminal.fired(&end.t_events, end.t, &end.y);
                return failed(summary, e.into());
            }
            Ok(summary)
        }
        Err(integration) => {
            summary.t = integration.partial.t;
            summary.stats = integration.partial.stats;
            failed(summary, unwrap_rhs(integration.error))
        }
    }
}

/// The driver's observer: each output point to `deliver`, and the run's [`Interrupt`] asked
/// whether to go on.
struct Sampler<'a, F> {
    deliver: F,
    interrupt: Option<&'a Interrupt>,
}

impl<const N: usize, F: FnMut(f64, &SVector<f64, N>)> Observer<Const<N>> for Sampler<'_, F> {
    fn point(&mut self, t: f64, y: &SVector<f64, N>) {
        (self.deliver)(t, y);
    }

    fn keep_going(&mut self, _t: f64) -> bool {
        !self.interrupt.is_some_and(Interrupt::requested)
    }
}

/// The samples of a streaming run collected, and made into `R` (a [`Run`](super::Run), say)
/// with the run's summary by `into`, whether the run succeeded or failed. `t_eval` sizes the
/// buffer ([`expected_samples`](super::expected_samples)).
#[allow(clippy::result_large_err)]
pub(crate) fn collect<S: Copy, R>(
    t_eval: Option<&OutputTimes>,
    stream: impl FnOnce(&mut dyn FnMut(&S)) -> std::result::Result<RunSummary, Failed<RunSummary>>,
    into: impl FnOnce(Vec<S>, RunSummary) -> R,
) -> std::result::Result<R, Failed<R>> {
    let mut samples = Vec::with_capacity(super::expected_samples(t_eval));
    let end = stream(&mut |s| samples.push(*s));
    match end {
        Ok(summary) => Ok(into(samples, summary)),
        Err(Failed { error, partial }) => Err(Failed {
            error,
            partial: into(samples, partial),
        }),
    }
}
