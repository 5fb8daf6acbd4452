//! Running a scenario: dispatch to the closed loop of its controller.

use std::ops::{Deref, DerefMut};

use nalgebra::{SVector, Vector6};

use super::build::{Built, BuiltController};
use super::build_remus100::Remus100Plant;
use super::schema::ControllerSpec;
use super::{Scenario, ScenarioError};
use crate::controllers::Controller;
use crate::disturbance::UncertainInputs;
use crate::integrate::OutputTimes;
use crate::integrate::{Stats, Status};
use crate::reference::FlatTrajectory;
use crate::simulate::{ClosedLoop, Interrupt, RunSummary, Sample, collect, failed};
use crate::simulate_dynamic::{
    ActuatedClosedLoop, ActuatorSample, CommandFeedforward, DynamicClosedLoop, DynamicSample,
    DynamicSimulationOptions,
};
use crate::{Error, Failed};

pub use super::run_guided::GuidanceState;
use super::run_guided::run_guided;

/// The largest compensator of the built-in controllers (backstepping: the four power-form
/// inputs of the reduced dynamics).
pub const MAX_COMPENSATOR: usize = 4;

/// The 6-DOF quantities of a sample of a scenario on the REMUS 100 model
/// (`[model] kind = "remus100"`, [`DynamicSample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicState {
    /// Body velocity `ν = [u, v, w, p, q, r]` (relative to the ground).
    pub nu: Vector6<f64>,
    /// Applied generalized force (N, N m): `τ = [X, 0, 0, K, M, N]` from the velocity loop,
    /// or with `[model.actuators]` the actuators' force (the fins' sway and heave included).
    pub tau: Vector6<f64>,
    /// Sideslip `β = atan2(v, u)` (rad).
    pub sideslip: f64,
    /// Angle of attack `α = atan2(w, u)` (rad).
    pub angle_of_attack: f64,
    /// The propeller and fins, with `[model.actuators]`.
    pub actuators: Option<ActuatorSample>,
}

/// A sample of a scenario run: the closed-loop [`Sample`] (compensator padded with zeros to
/// [`MAX_COMPENSATOR`], see [`ScenarioRun::compensator_dim`]) and, on the REMUS 100 model, the
/// 6-DOF quantities.
///
/// It dereferences to its [`Sample`], so `s.t`, `s.q`, `s.q_error()` read the common fields.
/// On the REMUS 100 model, `q` is the pose `η` of the 6-DOF vehicle, `v` is the controller's
/// command `v_c = F(q)⁻¹u = [v_x, ω_x, ω_y, ω_z]` (what the kinematic model would receive, and
/// what the inner loop tracks; the vehicle's actual `[u, p, q, r]` are in
/// [`DynamicState::nu`]), and `u` the chained inputs.
///
/// The kinematic [`Sample`] type is left unchanged (no per-sample cost for kinematic runs); the
/// 6-DOF quantities are added here, at the scenario level.
///
/// A line-of-sight run (`[controller] kind = "line-of-sight"`) has no chained coordinates: its
/// `guidance` is set, `x` and `u` hold NaN and `reference` is `None` (read
/// [`has_chained`](Self::has_chained) before `x`, `u`), `v` is the guidance's command
/// `[u, p, q, r]` and `zeta` the follower's state `(s, ξ_h, ξ_v)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenarioSample {
    /// The quantities every closed loop has.
    pub base: Sample<MAX_COMPENSATOR>,
    /// The 6-DOF quantities (`None` unless the model is `remus100`).
    pub dynamics: Option<DynamicState>,
    /// The path following of a line-of-sight run.
    pub guidance: Option<GuidanceState>,
}

impl ScenarioSample {
    /// Whether the sample has chained coordinates `x` and inputs `u` (every run but a
    /// line-of-sight one).
    #[must_use]
    pub const fn has_chained(&self) -> bool {
        self.guidance.is_none()
    }
}

impl Deref for ScenarioSample {
    type Target = Sample<MAX_COMPENSATOR>;

    fn deref(&self) -> &Self::Target {
        &self.base
    }
}

impl DerefMut for ScenarioSample {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.base
    }
}

/// The result of a scenario run.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRun {
    /// The samples at the output grid.
    pub samples: Vec<ScenarioSample>,
    /// How many entries of each sample's `zeta` are the controller's compensator.
    pub compensator_dim: usize,
    /// Integrator work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// A human-readable message.
    pub message: String,
}

/// Settings of one run that replace the scenario's own (`None`: the scenario's value).
///
/// The overrides are checked when the run starts: an invalid value (a non-positive `rtol`, a
/// `t_eval` outside the scenario's time span or not increasing) ends the run at once with
/// [`Error::InvalidParameter`] naming it.
///
/// # Example
/// ```
/// use auv_core::scenario::{RunOverrides, Scenario};
/// let s = Scenario::builtin("book-4.3")?;
/// let overrides = RunOverrides {
///     rtol: Some(1e-8),
///     t_eval: Some(&[0.0, 0.5, 1.0]),
///     ..RunOverrides::default()
/// };
/// let mut times = Vec::new();
/// s.run_streaming_with(&overrides, |sample| times.push(sample.t))?;
/// assert_eq!(times, [0.0, 0.5, 1.0]);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Clone, Copy, Default)]
pub struct RunOverrides<'a> {
    /// Relative tolerance of the integrator (`solver.rtol`).
    pub rtol: Option<f64>,
    /// Absolute tolerance of the integrator (`solver.atol`).
    pub atol: Option<f64>,
    /// Output times (replaces the grid of `time.step`), within `[time.start, time.end]`.
    pub t_eval: Option<&'a [f64]>,
    /// A reference trajectory that replaces the scenario's `[reference]` (for a tracking
    /// controller; ignored by a point stabilizer), e.g. one implemented outside this crate.
    pub reference: Option<&'a dyn FlatTrajectory>,
    /// A request to stop the run ([`SimulationOptions::interrupt`](crate::simulate::SimulationOptions)).
    pub interrupt: Option<&'a Interrupt>,
}

impl std::fmt::Debug for RunOverrides<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOverrides")
            .field("rtol", &self.rtol)
            .field("atol", &self.atol)
            .field("t_eval", &self.t_eval)
            .field("reference", &self.reference.map(|_| "dyn FlatTrajectory"))
            .field("interrupt", &self.interrupt)
            .finish()
    }
}

pub(super) fn pad<const NC: usize>(s: &Sample<NC>) -> ScenarioSample {
    ScenarioSample {
        base: Sample {
            t: s.t,
            q: s.q,
            v: s.v,
            x: s.x,
            u: s.u,
            zeta: SVector::from_fn(|i, _| if i < NC { s.zeta[i] } else { 0.0 }),
            reference: s.reference,
        },
        dynamics: None,
        guidance: None,
    }
}

fn pad_dynamic<const NC: usize>(s: &DynamicSample<NC>) -> ScenarioSample {
    ScenarioSample {
        base: Sample {
            t: s.t,
            q: s.q,
            v: s.v_c,
            x: s.x,
            u: s.u,
            zeta: SVector::from_fn(|i, _| if i < NC { s.zeta[i] } else { 0.0 }),
            reference: s.reference,
        },
        dynamics: Some(DynamicState {
            nu: s.nu,
            tau: s.tau,
            sideslip: s.sideslip,
            angle_of_attack: s.angle_of_attack,
            actuators: s.actuators,
        }),
        guidance: None,
    }
}

impl Scenario {
    /// The size of the controller's compensator state.
    #[must_use]
    pub fn compensator_dim(&self) -> usize {
        match self.spec.controller {
            ControllerSpec::Backstepping { .. } => 4,
            ControllerSpec::DynamicFeedbackLinearization { .. } => 2,
            ControllerSpec::LineOfSight(_) => 3,
            ControllerSpec::ApproximateLinearization { .. }
            | ControllerSpec::TimeVaryingPointStabilization { .. } => 0,
        }
    }

    /// Runs the scenario, handing each sample to `on_sample` as it is computed (memory stays
    /// flat however long the run).
    ///
    /// # Errors
    /// A singularity or integrator failure, with the partial summary (every sample up to the
    /// failure has been delivered); a [`ScenarioError`] cannot occur here,
    /// as the scenario was validated when it was made.
    #[allow(clippy::result_large_err)]
    pub fn run_streaming(
        &self,
        on_sample: impl FnMut(&ScenarioSample),
    ) -> Result<RunSummary, Failed<RunSummary>> {
        self.run_streaming_with(&RunOverrides::default(), on_sample)
    }

    /// [`run_streaming`](Self::run_streaming) with some settings replaced for this run (see
    /// [`RunOverrides`]); with `RunOverrides::default()` it is `run_streaming`.
    ///
    /// # Errors
    /// As [`run_streaming`](Self::run_streaming), and [`Error::InvalidParameter`] for an
    /// invalid override.
    #[allow(clippy::result_large_err)]
    pub fn run_streaming_with(
        &self,
        overrides: &RunOverrides<'_>,
        mut on_sample: impl FnMut(&ScenarioSample),
    ) -> Result<RunSummary, Failed<RunSummary>> {
        let built = match self.build_with(overrides) {
            Ok(b) => b,
            Err(e) => {
                return failed(RunSummary::start(self.spec.time.start), Error::Scenario(e));
            }
        };
        let reference = built.reference_with(overrides);
        let (b, f) = (&built, &mut on_sample);
        // The const parameters: kinematic state [q; ζ], 6-DOF state [η; ν; ζ], actuated
        // state [η; ν; n; δ; ζ], compensator.
        match &built.controller {
            BuiltController::Approx(c) => run_uncertain::<_, 6, 12, 17, 0>(*c, b, reference, f),
            BuiltController::Dynamic(c) => run_uncertain::<_, 8, 14, 19, 2>(*c, b, reference, f),
            BuiltController::TimeVarying(c) => {
                run_uncertain::<_, 6, 12, 17, 0>(*c, b, reference, f)
            }
            BuiltController::TrackingRedesign(c) => {
                run_uncertain::<_, 8, 14, 19, 2>(*c, b, reference, f)
            }
            BuiltController::PointRedesign(c) => {
                run_uncertain::<_, 6, 12, 17, 0>(*c, b, reference, f)
            }
            BuiltController::Guidance(follower, seabed) => run_guided(follower, *seabed, b, f),
            BuiltController::Backstepping(c) => {
                run_uncertain::<_, 10, 16, 21, 4>(*c, b, reference, f)
            }
        }
    }

    /// The run's parts with the settings of `overrides` in its options.
    pub(super) fn build_with(&self, overrides: &RunOverrides<'_>) -> Result<Built, ScenarioError> {
        let mut built = self.build()?;
        let solve = &mut built.options.solve;
        if let Some(rtol) = overrides.rtol {
            solve.rtol = rtol.into();
        }
        if let Some(atol) = overrides.atol {
            solve.atol = atol.into();
        }
        if let Some(t_eval) = overrides.t_eval {
            solve.t_eval = Some(t_eval.into());
        }
        if let Some(interrupt) = overrides.interrupt {
            built.options.interrupt = Some(interrupt.clone());
        }
        Ok(built)
    }

    /// Runs the scenario and collects every sample.
    ///
    /// # Errors
    /// As [`run_streaming`](Self::run_streaming), with the partial [`ScenarioRun`].
    #[allow(clippy::result_large_err)]
    pub fn run(&self) -> Result<ScenarioRun, Failed<ScenarioRun>> {
        let compensator_dim = self.compensator_dim();
        let t_eval = self.output_times(&RunOverrides::default());
        collect(
            t_eval.as_ref(),
            |on_sample| self.run_streaming(on_sample),
            |samples, s| ScenarioRun {
                samples,
                compensator_dim,
                stats: s.stats,
                status: s.status,
                message: s.message,
            },
        )
    }

    /// The output times of a run with `overrides`: the `t_eval` override, else the grid of
    /// the scenario's `time.step`; `None` without either (the run then samples every step).
    #[must_use]
    pub fn output_times(&self, overrides: &RunOverrides<'_>) -> Option<OutputTimes> {
        match overrides.t_eval {
            Some(t) => Some(OutputTimes::Points(t.to_vec())),
            None => self.spec.time.output_times(),
        }
    }
}

/// [`run_with`], the controller's chained inputs reaching the vehicle with the scenario's
/// `[uncertainty.input]` when it has one. On the REMUS 100 model that is an error of the
/// kinematic controller's command: the inner loop tracks `F⁻¹(u + θ)`.
#[allow(clippy::result_large_err)]
fn run_uncertain<
    C: Controller<NC>,
    const N: usize,
    const ND: usize,
    const NA: usize,
    const NC: usize,
>(
    controller: C,
    built: &Built,
    reference: Option<&dyn FlatTrajectory>,
    on_sample: &mut impl FnMut(&ScenarioSample),
) -> Result<RunSummary, Failed<RunSummary>> {
    match built.input_uncertainty {
        Some(theta) => run_with::<_, N, ND, NA, NC>(
            &UncertainInputs::new(controller, theta),
            built,
            reference,
            on_sample,
        ),
        None => run_with::<_, N, ND, NA, NC>(&controller, built, reference, on_sample),
    }
}

/// The kinematic loop ([`ClosedLoop`], state dimension `N`), or on the REMUS 100 model the
/// 6-DOF loop ([`DynamicClosedLoop`], state dimension `ND`), or with its actuators the
/// actuated loop ([`ActuatedClosedLoop`], state dimension `NA`).
#[allow(clippy::result_large_err)]
fn run_with<
    C: Controller<NC>,
    const N: usize,
    const ND: usize,
    const NA: usize,
    const NC: usize,
>(
    controller: &C,
    built: &Built,
    reference: Option<&dyn FlatTrajectory>,
    on_sample: &mut impl FnMut(&ScenarioSample),
) -> Result<RunSummary, Failed<RunSummary>> {
    let not_started = |e| failed(RunSummary::start(built.t_span.0), e);
    let options = || DynamicSimulationOptions {
        simulation: built.options.clone(),
        feedforward: CommandFeedforward::default(),
    };
    match &built.remus100 {
        Some(Remus100Plant::Forces { plant, inner }) => {
            let cl = match DynamicClosedLoop::<C, ND, NC>::new(controller, reference, plant, inner)
            {
                Ok(cl) => cl.with_disturbance(built.disturbance),
                Err(e) => return not_started(e),
            };
            return cl.run_streaming(built.t_span, &built.q0, None, &options(), |s| {
                on_sample(&pad_dynamic(s));
            });
        }
        Some(Remus100Plant::Actuated {
            plant,
            allocator,
            gains,
        }) => {
            let cl = match ActuatedClosedLoop::<C, NA, NC>::new(
                controller, reference, plant, *gains, allocator,
            ) {
                Ok(cl) => cl.with_disturbance(built.disturbance),
                Err(e) => return not_started(e),
            };
            return cl.run_streaming(built.t_span, &built.q0, None, &options(), |s| {
                on_sample(&pad_dynamic(s));
            });
        }
        None => {}
    }
    let cl = match ClosedLoop::<C, N, NC>::new(controller, reference) {
        Ok(cl) => cl.with_disturbance(built.disturbance),
        Err(e) => return not_started(e),
    };
    cl.run_streaming(built.t_span, &built.q0, &built.options, |s| {
        on_sample(&pad(s))
    })
}

impl ScenarioRun {
    /// The sample nearest to time `t`.
    #[must_use]
    pub fn sample_near(&self, t: f64) -> Option<&ScenarioSample> {
        self.samples
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
    }

    /// A plain-text table of the tracking errors (or, without a reference, of the distance to
    /// the origin in power form) at the samples nearest to `times`.
    #[must_use]
    pub fn error_table(&self, times: &[f64]) -> String {
        use std::fmt::Write;
        let tracking = self.samples.first().is_some_and(|s| s.reference.is_some());
        let guided = self.samples.first().is_some_and(|s| s.guidance.is_some());
        let mut out = String::new();
        if guided {
            out.push_str("      t    along (m)    cross (m)    vertical (m)  leg\n");
            for &t in times {
                if let Some((s, g)) = self.sample_near(t).and_then(|s| Some((s, s.guidance?))) {
                    let e = g.errors;
                    let _ = writeln!(
                        out,
                        "{:7.2}  {:11.3e}  {:11.3e}  {:11.3e}  {:4}",
                        s.t, e.along, e.cross, e.vertical, g.segment
                    );
                }
            }
        } else if tracking {
            out.push_str("      t    |x − x_d|    |q − q_d|    |u − u_d|\n");
        } else {
            out.push_str("      t    |p| (power form)    |q|\n");
        }
        for &t in times.iter().filter(|_| !guided) {
            let Some(s) = self.sample_near(t) else {
                continue;
            };
            let _ = match (s.x_error(), s.q_error(), s.u_error()) {
                (Some(ex), Some(eq), Some(eu)) => writeln!(
                    out,
                    "{:7.2}  {:11.3e}  {:11.3e}  {:11.3e}",
                    s.t,
                    ex.norm(),
                    eq.norm(),
                    eu.norm()
                ),
                _ => {
                    let p = crate::transforms::to_power(&s.x).map_or(f64::NAN, |p| p.norm());
                    writeln!(out, "{:7.2}  {:18.4e}  {:11.4e}", s.t, p, s.q.norm())
                }
            };
        }
        let _ = writeln!(
            out,
            "{} samples, nfev = {}, {} accepted / {} rejected steps: {}",
            self.samples.len(),
            self.stats.nfev,
            self.stats.naccept,
            self.stats.nreject,
            self.message
        );
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::Sinusoid;

    fn collect(s: &Scenario, o: &RunOverrides<'_>) -> (Vec<ScenarioSample>, RunSummary) {
        let mut samples = Vec::new();
        let summary = s
            .run_streaming_with(o, |x| samples.push(*x))
            .unwrap_or_else(|f| f.partial);
        (samples, summary)
    }

    #[test]
    fn default_overrides_are_the_plain_run() {
        let s = Scenario::builtin("book-4.3").unwrap();
        let run = s.run().unwrap();
        let (samples, summary) = collect(&s, &RunOverrides::default());
        assert_eq!(samples, run.samples);
        assert_eq!(summary.stats, run.stats);
    }

    #[test]
    fn tolerances_and_grid_are_replaced() {
        let s = Scenario::builtin("book-4.3").unwrap();
        let plain = s.run().unwrap();
        let grid = [0.0, 2.5, 5.0];
        let o = RunOverrides {
            rtol: Some(1e-9),
            atol: Some(1e-12),
            t_eval: Some(&grid),
            reference: None,
            interrupt: None,
        };
        let (samples, summary) = collect(&s, &o);
        assert_eq!(samples.iter().map(|x| x.t).collect::<Vec<_>>(), grid);
        assert!(summary.stats.nfev > plain.stats.nfev);
    }

    #[test]
    fn invalid_override_is_an_invalid_parameter() {
        let s = Scenario::builtin("book-4.3").unwrap();
        let grid = [0.0, 20.0];
        for o in [
            RunOverrides {
                rtol: Some(-1.0),
                ..RunOverrides::default()
            },
            RunOverrides {
                t_eval: Some(&grid),
                ..RunOverrides::default()
            },
        ] {
            let err = s.run_streaming_with(&o, |_| {}).unwrap_err();
            assert!(matches!(err.error, Error::InvalidParameter { .. }), "{o:?}");
        }
    }

    #[test]
    fn reference_is_replaced() {
        let s = Scenario::builtin("book-4.3").unwrap();
        let other = Sinusoid::new(2.0, 1.0, 1.0, nalgebra::Vector3::new(0.0, 0.0, 1.0)).unwrap();
        let o = RunOverrides {
            reference: Some(&other),
            ..RunOverrides::default()
        };
        let (samples, _) = collect(&s, &o);
        let r = samples[10].reference.unwrap();
        assert_eq!(r.q, other.reference_point(samples[10].t).unwrap().q);
    }
}
