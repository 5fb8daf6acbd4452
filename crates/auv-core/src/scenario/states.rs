//! A kinematic scenario run for its states only, and its samples derived from them later
//! ([`crate::simulate::ClosedLoop::run_states`]): the run a caller makes when it may never
//! read the chained coordinates, inputs, references and errors of every sample.

use super::build::{Built, BuiltController};
use super::run::pad;
use super::{RunOverrides, Scenario, ScenarioSample};
use crate::controllers::Controller;
use crate::disturbance::UncertainInputs;
use crate::reference::FlatTrajectory;
use crate::simulate::{ClosedLoop, RunSummary, failed};
use crate::{Error, Failed};

/// What is done with a scenario's kinematic closed loop, whatever its controller.
trait WithLoop {
    type Output;

    fn with<C: Controller<NC>, const N: usize, const NC: usize>(
        self,
        lp: &ClosedLoop<'_, C, N, NC>,
    ) -> Self::Output;
}

/// The error of a states-only run of a scenario that is not on the kinematic model.
const NOT_KINEMATIC: Error = Error::InvalidParameter {
    name: "model",
    value: f64::NAN,
    reason: "a run for its states alone is for the kinematic model (a remus100 model or \
             line-of-sight guidance records every sample as it runs)",
};

/// `w` on the built scenario's kinematic loop, with `reference`: the controller of the spec,
/// with the scenario's input uncertainty and disturbance, as [`Scenario::run_streaming_with`]
/// builds it.
fn with_loop<W: WithLoop>(
    built: &Built,
    reference: Option<&dyn FlatTrajectory>,
    w: W,
) -> Result<W::Output, Error> {
    if built.remus100.is_some() {
        return Err(NOT_KINEMATIC);
    }
    match &built.controller {
        BuiltController::Approx(c) => uncertain::<_, _, 6, 0>(*c, built, reference, w),
        BuiltController::Dynamic(c) => uncertain::<_, _, 8, 2>(*c, built, reference, w),
        BuiltController::TimeVarying(c) => uncertain::<_, _, 6, 0>(*c, built, reference, w),
        BuiltController::TrackingRedesign(c) => uncertain::<_, _, 8, 2>(*c, built, reference, w),
        BuiltController::PointRedesign(c) => uncertain::<_, _, 6, 0>(*c, built, reference, w),
        BuiltController::Backstepping(c) => uncertain::<_, _, 10, 4>(*c, built, reference, w),
        BuiltController::Guidance(..) => Err(NOT_KINEMATIC),
    }
}

fn uncertain<C: Controller<NC>, W: WithLoop, const N: usize, const NC: usize>(
    controller: C,
    built: &Built,
    reference: Option<&dyn FlatTrajectory>,
    w: W,
) -> Result<W::Output, Error> {
    match built.input_uncertainty {
        Some(theta) => {
            let c = UncertainInputs::new(controller, theta);
            Ok(w.with(&loop_of::<_, N, NC>(&c, built, reference)?))
        }
        None => Ok(w.with(&loop_of::<_, N, NC>(&controller, built, reference)?)),
    }
}

fn loop_of<'a, C: Controller<NC>, const N: usize, const NC: usize>(
    controller: &'a C,
    built: &Built,
    reference: Option<&'a dyn FlatTrajectory>,
) -> Result<ClosedLoop<'a, C, N, NC>, Error> {
    Ok(ClosedLoop::new(controller, reference)?.with_disturbance(built.disturbance))
}

/// The states-only run.
struct States<'a, F> {
    built: &'a Built,
    on_state: F,
}

impl<F: FnMut(f64, &[f64])> WithLoop for States<'_, F> {
    type Output = Result<RunSummary, Failed<RunSummary>>;

    fn with<C: Controller<NC>, const N: usize, const NC: usize>(
        mut self,
        lp: &ClosedLoop<'_, C, N, NC>,
    ) -> Self::Output {
        let b = self.built;
        lp.run_states(b.t_span, &b.q0, &b.options, |t, s| {
            (self.on_state)(t, s.as_slice());
        })
    }
}

/// The samples derived from states.
struct Derive<'a, F> {
    t: &'a [f64],
    states: &'a [f64],
    on_sample: F,
}

impl<F: FnMut(&ScenarioSample)> WithLoop for Derive<'_, F> {
    type Output = Result<(), Error>;

    fn with<C: Controller<NC>, const N: usize, const NC: usize>(
        mut self,
        lp: &ClosedLoop<'_, C, N, NC>,
    ) -> Self::Output {
        lp.samples_from_states(self.t, self.states, |s| (self.on_sample)(&pad(s)))
    }
}

impl Scenario {
    /// Whether the scenario's samples follow from its states alone, so that it can be run by
    /// [`run_states_with`](Self::run_states_with): a kinematic model under a chapter-4 to 6
    /// controller (not the REMUS 100, nor line-of-sight guidance).
    #[must_use]
    pub fn samples_follow_from_states(&self) -> bool {
        use super::schema::{ControllerSpec, ModelSpec};
        !matches!(self.spec.model, ModelSpec::Remus100 { .. })
            && !matches!(self.spec.controller, ControllerSpec::LineOfSight(_))
    }

    /// [`run_streaming_with`](Self::run_streaming_with) handing `on_state` the time and the
    /// integrated state `[q; ζ]` (`6 + compensator_dim` values) at each output time instead of
    /// the sample: the same steps and the same end. [`samples_from_states`] turns the states
    /// into the samples `run_streaming_with` delivers, bit for bit.
    ///
    /// The samples are not computed, so one that would fail (a reference singular at an output
    /// time only) does not end this run; its error is met when it is derived.
    ///
    /// [`samples_from_states`]: Self::samples_from_states
    ///
    /// # Errors
    /// As [`run_streaming_with`](Self::run_streaming_with) but for a sample's failure, and
    /// [`Error::InvalidParameter`] naming `model` for a scenario whose samples do not follow
    /// from its states ([`samples_follow_from_states`](Self::samples_follow_from_states)).
    #[allow(clippy::result_large_err)]
    pub fn run_states_with(
        &self,
        overrides: &RunOverrides<'_>,
        on_state: impl FnMut(f64, &[f64]),
    ) -> Result<RunSummary, Failed<RunSummary>> {
        let start = RunSummary::start(self.spec.time.start);
        let built = match self.build_with(overrides) {
            Ok(b) => b,
            Err(e) => return failed(start, Error::Scenario(e)),
        };
        let reference = built.reference_with(overrides);
        let run = States {
            built: &built,
            on_state,
        };
        with_loop(&built, reference, run).unwrap_or_else(|e| failed(start, e))
    }

    /// The samples at times `t` of the states `states` (row after row of `[q; ζ]`, as
    /// [`run_states_with`](Self::run_states_with) delivered them), handed to `on_sample` in
    /// order: those of [`run_streaming_with`](Self::run_streaming_with) with the same
    /// `reference` override, bit for bit.
    ///
    /// # Errors
    /// The first sample's failure, with its time (the samples before it were delivered), as a
    /// run reports it; [`Error::InvalidParameter`] naming `states` when their number is not
    /// `t.len() · (6 + compensator_dim)`, or `model` as for `run_states_with`.
    pub fn samples_from_states(
        &self,
        reference: Option<&dyn FlatTrajectory>,
        t: &[f64],
        states: &[f64],
        on_sample: impl FnMut(&ScenarioSample),
    ) -> Result<(), Error> {
        let built = self.build().map_err(Error::Scenario)?;
        let overrides = RunOverrides {
            reference,
            ..RunOverrides::default()
        };
        let derive = Derive {
            t,
            states,
            on_sample,
        };
        with_loop(&built, built.reference_with(&overrides), derive)?
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::BUILTIN;

    /// Every built-in kinematic scenario: the states-only run ends as the full run, and the
    /// samples derived from its states are the full run's, bit for bit (as text: NaN too).
    #[test]
    fn derived_samples_are_the_full_runs_for_every_builtin() {
        let mut checked = 0;
        for name in BUILTIN.iter().map(|b| b.0) {
            let s = Scenario::builtin(name).unwrap();
            if !s.samples_follow_from_states() {
                let err = s.run_states_with(&RunOverrides::default(), |_, _| {});
                assert!(err.is_err(), "{name}");
                continue;
            }
            let mut full = Vec::new();
            let end = s.run_streaming(|x| full.push(format!("{x:?}")));
            let (mut t, mut states) = (Vec::new(), Vec::new());
            let end_states = s.run_states_with(&RunOverrides::default(), |ti, x| {
                t.push(ti);
                states.extend_from_slice(x);
            });
            let summary = |e: Result<RunSummary, Failed<RunSummary>>| match e {
                Ok(s) => format!("{s:?}"),
                Err(f) => format!("{} {:?}", f.error, f.partial),
            };
            assert_eq!(summary(end), summary(end_states), "{name}");
            assert_eq!(states.len(), t.len() * (6 + s.compensator_dim()), "{name}");
            let (mut derived, mut with_reference) = (Vec::new(), Vec::new());
            s.samples_from_states(None, &t, &states, |x| {
                derived.push(format!("{x:?}"));
                with_reference.push(x.reference.is_some());
            })
            .unwrap();
            assert!(derived == full, "{name}");
            assert_eq!(s.tracks_reference(), with_reference[0], "{name}");
            checked += 1;
        }
        assert!(checked >= 6, "{checked} kinematic built-ins");
    }

    #[test]
    fn states_of_the_wrong_size_are_an_invalid_parameter() {
        let s = Scenario::builtin("book-4.4").unwrap();
        let err = s
            .samples_from_states(None, &[0.0, 1.0], &[0.0; 15], |_| {})
            .unwrap_err();
        assert!(
            matches!(err, Error::InvalidParameter { name: "states", .. }),
            "{err}"
        );
    }

    /// A sample that fails when derived reports its time, as the full run would, after the
    /// samples before it.
    #[test]
    fn a_failing_sample_is_reported_with_its_time() {
        let s = Scenario::builtin("book-4.3").unwrap();
        let (mut t, mut states) = (Vec::new(), Vec::new());
        s.run_states_with(&RunOverrides::default(), |ti, x| {
            t.push(ti);
            states.extend_from_slice(x);
        })
        .unwrap();
        // θ of the fourth state at π/2: out of the chained form's domain.
        states[3 * 6 + 4] = std::f64::consts::FRAC_PI_2;
        let mut delivered = 0;
        let err = s
            .samples_from_states(None, &t, &states, |_| delivered += 1)
            .unwrap_err();
        assert_eq!(delivered, 3);
        assert!(err.to_string().contains("0.03"), "{err}");
    }
}
