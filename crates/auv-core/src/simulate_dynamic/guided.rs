//! [`GuidedClosedLoop`]: a craft driven by its propeller and fins following a path by
//! line-of-sight guidance ([`PathFollower`]), the guidance's body-velocity command tracked by
//! the velocity loop and allocated to the actuators as in
//! [`ActuatedClosedLoop`](super::ActuatedClosedLoop).
//!
//! Unlike the chapter-4 loops it uses no chained coordinates, so it has no singularity at a
//! course of ±90°: it flies a lawnmower's U-turns. Its only singular attitude is the Euler
//! angles' gimbal lock, `θ = ±π/2`, which the follower's pitch limit keeps away.

use std::cell::RefCell;

use nalgebra::{SVector, Vector3, Vector4, Vector6};

use super::actuated::{ActuatorSample, actuator_sample, initial_actuated_state};
use super::command::check_feedforward;
use super::{CommandFeedforward, DynamicSimulationOptions};
use crate::controllers::{Allocation, Allocator, VelocityLoopGains};
use crate::guidance::{FollowerCommand, PathErrors, PathFollower, Seabed, Switching, grounded};
use crate::integrate::{Direction, Event, IntegrationError, Stats, Status, solve_ivp_streaming};
use crate::models::{ACTUATED_STATE, ActuatedCraft, ActuatorCommand, SHAFT};
use crate::simulate::{Interrupt, RunSummary, failed, sample_failed, unwrap_rhs};
use crate::{Error, Failed, Result};

/// The state dimension: `[η; ν; n; δ₁ … δ₄; s, ξ_h, ξ_v]`.
pub const GUIDED_STATE: usize = ACTUATED_STATE + 3;

type State = SVector<f64, GUIDED_STATE>;

/// The guided loop at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidedSample {
    /// Time.
    pub t: f64,
    /// Pose `η = [x, y, z, φ, θ, ψ]`.
    pub q: Vector6<f64>,
    /// Body velocity `ν = [u, v, w, p, q, r]` (relative to the ground).
    pub nu: Vector6<f64>,
    /// The guidance's command `[u, p, q, r]`.
    pub v_c: Vector4<f64>,
    /// The actuators' generalized force (N, N m).
    pub tau: Vector6<f64>,
    /// The virtual target's arc length `s` and the laws' states `(ξ_h, ξ_v)`.
    pub follower: Vector3<f64>,
    /// The track errors relative to the target.
    pub errors: PathErrors,
    /// The desired heading and pitch (rad).
    pub heading: f64,
    /// The desired pitch (rad).
    pub pitch: f64,
    /// The active leg: the index of the path's segment holding the target.
    pub segment: usize,
    /// The altitude above the seabed (m), with one ([`GuidedClosedLoop::with_seabed`]).
    pub altitude: Option<f64>,
    /// The actuators.
    pub actuators: ActuatorSample,
}

/// A guided run: its samples and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct GuidedRun {
    /// One sample per output time.
    pub samples: Vec<GuidedSample>,
    /// Integrator statistics.
    pub stats: Stats,
    /// How the run ended.
    pub status: Status,
    /// Why.
    pub message: String,
}

/// The work counters of two phases of one run.
const fn add_stats(a: Stats, b: Stats) -> Stats {
    Stats {
        nfev: a.nfev + b.nfev,
        naccept: a.naccept + b.naccept,
        nreject: a.nreject + b.nreject,
    }
}

/// A path follower driving a craft through its propeller and four fins.
///
/// The state is `[η; ν; n; δ₁ … δ₄; s, ξ_h, ξ_v]` ([`GUIDED_STATE`]): the craft's, and the
/// [`PathFollower`]'s virtual target and law states. The follower's command `v_c = [u, p, q, r]`
/// is tracked by the velocity loop and allocated to the actuators as in
/// [`ActuatedClosedLoop`](super::ActuatedClosedLoop), with its derivative along the motion as
/// feedforward. No chained coordinates are used, so there is no singularity at a course of
/// ±90°: a lawnmower's U-turns are flown. The only singular attitude is the Euler angles'
/// gimbal lock `θ = ±π/2`, which the follower's pitch limit keeps away.
pub struct GuidedClosedLoop<'a> {
    follower: &'a PathFollower,
    plant: &'a ActuatedCraft,
    gains: VelocityLoopGains,
    allocator: &'a Allocator,
    seabed: Option<Seabed>,
}

struct Evaluation {
    command: FollowerCommand,
    allocation: Allocation,
    tau: Vector6<f64>,
    s_dot: State,
}

impl<'a> GuidedClosedLoop<'a> {
    /// The loop of `follower` on `plant`, with the velocity-loop gains `gains` and the
    /// allocation `allocator`.
    #[must_use]
    pub const fn new(
        follower: &'a PathFollower,
        plant: &'a ActuatedCraft,
        gains: VelocityLoopGains,
        allocator: &'a Allocator,
    ) -> Self {
        Self {
            follower,
            plant,
            gains,
            allocator,
            seabed: None,
        }
    }

    /// The loop over `seabed`: the samples report the altitude, and a run that reaches the
    /// seabed stops there with a [`DomainError`](crate::DomainError) (`altitude > 0`).
    #[must_use]
    pub const fn with_seabed(mut self, seabed: Seabed) -> Self {
        self.seabed = Some(seabed);
        self
    }

    fn parts(s: &State) -> (Vector6<f64>, Vector6<f64>, Vector3<f64>) {
        (
            s.fixed_rows::<6>(0).into_owned(),
            s.fixed_rows::<6>(6).into_owned(),
            s.fixed_rows::<3>(ACTUATED_STATE).into_owned(),
        )
    }

    /// `η̇ = J(η)ν` (it does not depend on the force: the derivative under `τ = 0` gives it).
    fn pose_rate(&self, s: &State) -> Result<Vector6<f64>> {
        let plant_state = SVector::<f64, 12>::from_fn(|i, _| s[i]);
        Ok(self
            .plant
            .hull()
            .derivative(&plant_state, &Vector6::zeros())?
            .fixed_rows::<6>(0)
            .into_owned())
    }

    fn evaluate(
        &self,
        s: &State,
        leg: usize,
        feedforward: CommandFeedforward,
    ) -> Result<Evaluation> {
        let (q, nu, state) = Self::parts(s);
        let q_dot = self.pose_rate(s)?;
        let command = self.follower.command_on_leg(leg, &q, &q_dot.xyz(), &state);
        let v_c_dot = match feedforward {
            CommandFeedforward::Off => Vector4::zeros(),
            CommandFeedforward::AlongMotion { step: h } => {
                let along = |k: f64| {
                    let q = q + q_dot * (k * h);
                    let state = state + command.state_rate * (k * h);
                    self.follower
                        .command_on_leg(leg, &q, &q_dot.xyz(), &state)
                        .v_c
                };
                (along(1.0) - along(-1.0)) / (2.0 * h)
            }
        };
        let a_d = self
            .gains
            .demanded_acceleration(&nu, &command.v_c, &v_c_dot);
        let craft_state = SVector::<f64, ACTUATED_STATE>::from_fn(|i, _| s[i]);
        let fins = self.plant.applied_fins(&craft_state);
        let allocation = self.allocator.allocate(&q, &nu, s[SHAFT], &fins, &a_d)?;
        let (d, tau) = self.plant.derivative(&craft_state, &allocation.command)?;
        let s_dot = State::from_fn(|i, _| {
            if i < ACTUATED_STATE {
                d[i]
            } else {
                command.state_rate[i - ACTUATED_STATE]
            }
        });
        Ok(Evaluation {
            command,
            allocation,
            tau,
            s_dot,
        })
    }

    /// The initial state at the pose `q0`: the body velocity `nu0`, or the cruise speed
    /// `[U, 0, 0, 0, 0, 0]` without it; the shaft at its trim speed there; the fins centred;
    /// the target at the nearest point of the path.
    ///
    /// # Errors
    /// A non-finite `q0` or `nu0`.
    pub fn initial_state(&self, q0: &Vector6<f64>, nu0: Option<&Vector6<f64>>) -> Result<State> {
        crate::models::check_finite("q0", q0.as_slice())?;
        let nu0 = match nu0 {
            Some(nu) => {
                crate::models::check_finite("nu0", nu.as_slice())?;
                *nu
            }
            None => Vector6::new(self.follower.speed(), 0.0, 0.0, 0.0, 0.0, 0.0),
        };
        if let Some(altitude) = self.seabed.map(|b| b.altitude(&q0.xyz()))
            && altitude < 0.0
        {
            return Err(grounded(altitude));
        }
        let follower = self.follower.initial_state(q0);
        Ok(initial_actuated_state(
            self.allocator,
            q0,
            &nu0,
            follower.as_slice(),
        ))
    }

    /// The loop at `(t, s)` with the active leg `leg` (used with
    /// [`Switching::AcceptanceRadius`] only): every recorded quantity.
    ///
    /// # Errors
    /// A singular attitude or a failing allocation.
    pub fn sample(
        &self,
        t: f64,
        s: &State,
        leg: usize,
        feedforward: CommandFeedforward,
    ) -> Result<GuidedSample> {
        let (q, nu, follower) = Self::parts(s);
        let e = self.evaluate(s, leg, feedforward)?;
        let craft_state = SVector::<f64, ACTUATED_STATE>::from_fn(|i, _| s[i]);
        let actuators = actuator_sample(
            self.plant,
            self.allocator,
            &craft_state,
            &e.allocation,
            &e.tau,
        );
        Ok(GuidedSample {
            t,
            q,
            nu,
            v_c: e.command.v_c,
            tau: e.tau,
            follower,
            errors: e.command.errors,
            heading: e.command.heading,
            pitch: e.command.pitch,
            segment: e.command.segment,
            altitude: self.seabed.map(|b| b.altitude(&q.xyz())),
            actuators,
        })
    }

    /// The right-hand side `ṡ = [J(η)ν; M⁻¹(τ_act + n(η, ν)); ṅ; δ̇; ṡ, ξ̇_h, ξ̇_v]` with the
    /// active leg `leg` (used with [`Switching::AcceptanceRadius`] only).
    ///
    /// # Errors
    /// A singular attitude or a failing allocation.
    pub fn rhs(&self, s: &State, leg: usize, feedforward: CommandFeedforward) -> Result<State> {
        self.evaluate(s, leg, feedforward).map(|e| e.s_dot)
    }

    /// The terminal event of reaching the seabed, if there is one.
    fn seabed_event(&self) -> Option<Event<'static, nalgebra::Const<GUIDED_STATE>>> {
        self.seabed.map(|b| {
            Event::new(move |_t, y: &State| b.altitude(&y.fixed_rows::<3>(0).into_owned()))
                .terminal()
                .direction(Direction::Decreasing)
        })
    }

    /// The right-hand side with the actuators under `command`, held, instead of the loop's
    /// allocation (a learning environment's action); the follower's state moves as in the
    /// loop, with the active leg `leg`.
    ///
    /// # Errors
    /// A singular attitude or a non-finite command.
    pub fn rhs_commanded(&self, s: &State, leg: usize, command: &ActuatorCommand) -> Result<State> {
        let (q, _, state) = Self::parts(s);
        let q_dot = self.pose_rate(s)?;
        let follower = self.follower.command_on_leg(leg, &q, &q_dot.xyz(), &state);
        let craft_state = SVector::<f64, ACTUATED_STATE>::from_fn(|i, _| s[i]);
        let (d, _) = self.plant.derivative(&craft_state, command)?;
        Ok(State::from_fn(|i, _| {
            if i < ACTUATED_STATE {
                d[i]
            } else {
                follower.state_rate[i - ACTUATED_STATE]
            }
        }))
    }

    /// The follower's command at `s` on leg `leg` (its track errors, desired heading and
    /// pitch), without the velocity loop and the allocation.
    ///
    /// # Errors
    /// A singular attitude.
    pub fn follower_command(&self, s: &State, leg: usize) -> Result<FollowerCommand> {
        let (q, _, state) = Self::parts(s);
        let q_dot = self.pose_rate(s)?;
        Ok(self.follower.command_on_leg(leg, &q, &q_dot.xyz(), &state))
    }

    /// What the loop commands at `s` on leg `leg`: the guidance's command through the
    /// velocity loop and the allocation, with the follower's quantities behind it.
    ///
    /// # Errors
    /// A singular attitude or a failing allocation.
    pub fn command_at(
        &self,
        s: &State,
        leg: usize,
        feedforward: CommandFeedforward,
    ) -> Result<(ActuatorCommand, FollowerCommand)> {
        self.evaluate(s, leg, feedforward)
            .map(|e| (e.allocation.command, e.command))
    }

    /// With [`Switching::AcceptanceRadius`], the leg to fly from the state `s` on leg `leg`:
    /// the first leg, from `leg` on, whose end is farther than the radius and not yet passed by
    /// the target; the state with the target placed on it if the leg changed.
    pub(crate) fn enter_leg(&self, mut leg: usize, s: &mut State) -> usize {
        let Switching::AcceptanceRadius(radius) = self.follower.switching() else {
            return leg;
        };
        let path = self.follower.path();
        let last = path.segments().len() - 1;
        while leg < last
            && ((s.fixed_rows::<3>(0) - path.segments()[leg].end()).norm() <= radius
                || s[ACTUATED_STATE] >= path.segment_start(leg + 1))
        {
            leg += 1;
            let q = s.fixed_rows::<6>(0).into_owned();
            let laws = (s[ACTUATED_STATE + 1], s[ACTUATED_STATE + 2]);
            s.fixed_rows_mut::<3>(ACTUATED_STATE)
                .copy_from(&self.follower.leg_start_state(leg, &q, laws));
        }
        leg
    }

    /// The terminal events that end leg `leg`: the vehicle enters the sphere of acceptance
    /// about its end, or the target passes that end (none on the last leg, or without
    /// [`Switching::AcceptanceRadius`]).
    fn leg_events(&self, leg: usize) -> Vec<Event<'static, nalgebra::Const<GUIDED_STATE>>> {
        let Switching::AcceptanceRadius(radius) = self.follower.switching() else {
            return Vec::new();
        };
        let path = self.follower.path();
        if leg + 1 >= path.segments().len() {
            return Vec::new();
        }
        let end = path.segments()[leg].end();
        let s_end = path.segment_start(leg + 1);
        vec![
            Event::new(move |_t, y: &State| (y.fixed_rows::<3>(0) - end).norm() - radius)
                .terminal()
                .direction(Direction::Decreasing),
            Event::new(move |_t, y: &State| y[ACTUATED_STATE] - s_end)
                .terminal()
                .direction(Direction::Increasing),
        ]
    }

    /// Runs the loop from the pose `q0` (and `nu0`, see [`initial_state`](Self::initial_state))
    /// over `t_span`, handing each sample at the output times of `options` to `on_sample`.
    /// `options.simulation.interrupt` stops the run (Ctrl-C) with the samples so far.
    ///
    /// # Errors
    /// On invalid options, a singular attitude, an integrator failure or an interruption: the
    /// error with the partial summary; every sample up to the failure has been delivered.
    #[allow(clippy::result_large_err)]
    pub fn run_streaming(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        nu0: Option<&Vector6<f64>>,
        options: &DynamicSimulationOptions,
        mut on_sample: impl FnMut(&GuidedSample),
    ) -> std::result::Result<RunSummary, Failed<RunSummary>> {
        let mut summary = RunSummary::start(t_span.0);
        if let Err(e) = check_feedforward(options.feedforward) {
            return failed(summary, e);
        }
        let s0 = match self.initial_state(q0, nu0) {
            Ok(s) => s,
            Err(e) => return failed(summary, e),
        };
        let feedforward = options.feedforward;
        let interrupt = options.simulation.interrupt.as_ref();
        // A sample that fails stops the run at the next evaluation, with its error.
        let sample_error: RefCell<Option<Error>> = RefCell::new(None);
        let mut solve = options.simulation.solve.clone();
        let (mut t0, mut y0) = (t_span.0, s0);
        let mut leg = self.follower.path().segment_at(y0[ACTUATED_STATE]);
        let mut samples = 0;
        // One phase per leg with acceptance-radius switching (a single one otherwise): each
        // ends at the terminal event that switches legs, and the next restarts from its state.
        loop {
            leg = self.enter_leg(leg, &mut y0);
            let phase_leg = leg;
            let rhs = |t: f64, s: &State| {
                if let Some(e) = sample_error.borrow().as_ref() {
                    return Err(e.clone());
                }
                if interrupt.is_some_and(Interrupt::requested) {
                    return Err(IntegrationError::Interrupted { t }.into());
                }
                self.rhs(s, phase_leg, feedforward)
            };
            // Without output times, a restart's first point is the last phase's event point.
            let mut skip_first = t0 > t_span.0 && solve.t_eval.is_none();
            let mut events = self.leg_events(leg);
            let switch_events = events.len();
            events.extend(self.seabed_event());
            let result =
                solve_ivp_streaming(rhs, (t0, t_span.1), y0, &solve, &mut events, |t, s| {
                    if std::mem::take(&mut skip_first) || sample_error.borrow().is_some() {
                        return;
                    }
                    match self.sample(t, s, phase_leg, feedforward) {
                        Ok(x) => {
                            samples += 1;
                            on_sample(&x);
                        }
                        Err(e) => *sample_error.borrow_mut() = Some(sample_failed(e, t)),
                    }
                });
            summary.samples = samples;
            match result {
                Ok(s) => {
                    summary.t = s.t;
                    summary.stats = add_stats(summary.stats, s.stats);
                    if s.t_events.get(switch_events).is_some_and(|t| !t.is_empty()) {
                        let altitude = self
                            .seabed
                            .map_or(0.0, |b| b.altitude(&s.y.fixed_rows::<3>(0).into_owned()));
                        return failed(summary, grounded(altitude));
                    }
                    if s.status == Status::TerminalEvent && s.t < t_span.1 {
                        // A leg switch: go on from the event.
                        t0 = s.t;
                        y0 = s.y;
                        leg += 1;
                        let s_new = self.follower.leg_start_state(
                            leg,
                            &y0.fixed_rows::<6>(0).into_owned(),
                            (y0[ACTUATED_STATE + 1], y0[ACTUATED_STATE + 2]),
                        );
                        y0.fixed_rows_mut::<3>(ACTUATED_STATE).copy_from(&s_new);
                        solve.t_eval = solve.t_eval.map(|te| te.after(t0));
                        solve.max_steps = solve.max_steps.saturating_sub(s.stats.naccept).max(1);
                        continue;
                    }
                    if let Some(e) = sample_error.take() {
                        return failed(summary, e);
                    }
                    summary.status = Status::Finished;
                    summary.message = if s.status == Status::TerminalEvent {
                        crate::integrate::solve_ivp::MESSAGE_FINISHED.to_owned()
                    } else {
                        s.message
                    };
                    return Ok(summary);
                }
                Err(f) => {
                    summary.t = f.partial.t;
                    summary.stats = add_stats(summary.stats, f.partial.stats);
                    // A failed sample, or the right-hand side's failure (an interruption
                    // raised there comes out of `unwrap_rhs` as itself).
                    let error = sample_error.take().unwrap_or_else(|| unwrap_rhs(f.error));
                    return failed(summary, error);
                }
            }
        }
    }

    /// Runs the loop and collects every sample.
    ///
    /// # Errors
    /// As [`run_streaming`](Self::run_streaming), with the partial [`GuidedRun`].
    #[allow(clippy::result_large_err)]
    pub fn run(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        nu0: Option<&Vector6<f64>>,
        options: &DynamicSimulationOptions,
    ) -> std::result::Result<GuidedRun, Failed<GuidedRun>> {
        let mut samples = Vec::new();
        let result = self.run_streaming(t_span, q0, nu0, options, |s| samples.push(*s));
        let run = |summary: RunSummary, samples: Vec<GuidedSample>| GuidedRun {
            samples,
            stats: summary.stats,
            status: summary.status,
            message: summary.message,
        };
        match result {
            Ok(summary) => Ok(run(summary, samples)),
            Err(f) => Err(Failed {
                error: f.error,
                partial: run(f.partial, samples),
            }),
        }
    }
}
