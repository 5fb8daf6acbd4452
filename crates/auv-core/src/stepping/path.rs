//! [`PathTask`]: the actuated REMUS 100 following a path, stepped under actuator commands.
//!
//! The state is the guided loop's, `[η; ν; n; δ₁ … δ₄; s, ξ_h, ξ_v]` ([`PATH_STATE`]), with the
//! active leg beside it: the follower's virtual target and laws move with the vehicle as in
//! [`GuidedClosedLoop`], so the observation (track errors, desired heading and pitch) is the one
//! the line-of-sight guidance would act on, whatever commands the actuators. With
//! acceptance-radius switching the leg advances at the end of a step in which the vehicle came
//! within the radius of the leg's end (or its target passed it), as in a discrete-time
//! guidance system.

use nalgebra::{SVector, Vector3, Vector6};

use crate::controllers::{Allocator, VelocityLoopGains};
use crate::geometry::so2::wrap_angle;
use crate::guidance::{PathErrors, PathFollower, Seabed};
use crate::integrate::{SolveOptions, Stats, solve_ivp_streaming};
use crate::models::actuators::ActuatorLimits;
use crate::models::{ActuatedCraft, ActuatorCommand};
use crate::simulate_dynamic::{CommandFeedforward, GUIDED_STATE, GuidedClosedLoop};
use crate::{Error, Result};

/// The state dimension of a [`PathTask`] (the guided loop's).
pub const PATH_STATE: usize = GUIDED_STATE;

type State = SVector<f64, PATH_STATE>;

/// What a path-following vehicle observes at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathObservation {
    /// The track errors relative to the virtual target (m).
    pub errors: PathErrors,
    /// `ψ_d − ψ`, the LOS guidance's desired heading less the heading (rad, wrapped).
    pub heading_error: f64,
    /// `θ_d − θ`, the desired pitch less the pitch (rad).
    pub pitch_error: f64,
    /// The virtual target's arc length along the path (m).
    pub s: f64,
    /// The active leg.
    pub segment: usize,
    /// The altitude above the seabed (m), with one.
    pub altitude: Option<f64>,
}

/// The outcome of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathStep {
    /// The state at the end of the step.
    pub state: State,
    /// The active leg at the end of the step.
    pub leg: usize,
    /// The integrator's work over the step.
    pub stats: Stats,
}

/// The actuated REMUS 100 and a path to follow, stepped under actuator commands (see the
/// [module docs](self)).
#[derive(Debug, Clone)]
pub struct PathTask {
    follower: PathFollower,
    plant: ActuatedCraft,
    allocator: Allocator,
    gains: VelocityLoopGains,
    seabed: Option<Seabed>,
    solve: SolveOptions,
}

impl PathTask {
    /// The task of following `follower`'s path with `plant`, the baseline's velocity loop
    /// `gains` and `allocator`, over `seabed` if given, each step solved with `solve`'s
    /// tolerances (its output times are not used).
    #[must_use]
    pub fn new(
        follower: PathFollower,
        plant: ActuatedCraft,
        allocator: Allocator,
        gains: VelocityLoopGains,
        seabed: Option<Seabed>,
        solve: SolveOptions,
    ) -> Self {
        let solve = super::step_options(solve);
        Self {
            follower,
            plant,
            allocator,
            gains,
            seabed,
            solve,
        }
    }

    fn closed_loop(&self) -> GuidedClosedLoop<'_> {
        let cl = GuidedClosedLoop::new(&self.follower, &self.plant, self.gains, &self.allocator);
        match self.seabed {
            Some(b) => cl.with_seabed(b),
            None => cl,
        }
    }

    /// The follower (its path, laws and speed).
    #[must_use]
    pub const fn follower(&self) -> &PathFollower {
        &self.follower
    }

    /// The actuators' limits: the actions lie in `[−n_max, n_max]` and `[−δ_max, δ_max]`.
    #[must_use]
    pub const fn limits(&self) -> &ActuatorLimits {
        self.plant.limits()
    }

    /// The state at the pose `q0` with the body velocity `nu0` (the cruise speed ahead without
    /// it), the shaft at its trim speed, the fins centred, the target at the nearest point of
    /// the path; and the leg it is on.
    ///
    /// # Errors
    /// A non-finite pose or velocity, or a pose below the seabed.
    pub fn initial_state(
        &self,
        q0: &Vector6<f64>,
        nu0: Option<&Vector6<f64>>,
    ) -> Result<(State, usize)> {
        let cl = self.closed_loop();
        let mut s = cl.initial_state(q0, nu0)?;
        let leg = self
            .follower
            .path()
            .segment_at(s[crate::models::ACTUATED_STATE]);
        let leg = cl.enter_leg(leg, &mut s);
        Ok((s, leg))
    }

    /// The observation at state `s` on leg `leg`.
    ///
    /// # Errors
    /// A singular attitude or a non-finite state.
    pub fn observe(&self, s: &State, leg: usize) -> Result<PathObservation> {
        crate::models::check_finite("state", s.as_slice())?;
        let c = self.closed_loop().follower_command(s, leg)?;
        let q = Vector6::from_fn(|i, _| s[i]);
        Ok(PathObservation {
            errors: c.errors,
            heading_error: wrap_angle(c.heading - q[5]),
            pitch_error: c.pitch - q[4],
            s: s[crate::models::ACTUATED_STATE],
            segment: c.segment,
            altitude: self
                .seabed
                .map(|b| b.altitude(&Vector3::new(q[0], q[1], q[2]))),
        })
    }

    /// The baseline action at `s` on leg `leg`: what the mission's line-of-sight guidance,
    /// velocity loop and allocation command there (with the guidance's command derivative as
    /// feedforward, as in the closed loop).
    ///
    /// # Errors
    /// A singular attitude or a failing allocation.
    pub fn baseline(&self, s: &State, leg: usize) -> Result<ActuatorCommand> {
        self.closed_loop()
            .command_at(s, leg, CommandFeedforward::default())
            .map(|(c, _)| c)
    }

    /// Advances `s` on leg `leg` by `dt` seconds under `command`, held.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `dt` (positive and finite) or the command; a
    /// singular attitude or an integrator failure; reaching the seabed (a
    /// [`DomainError`](crate::DomainError) on `altitude`).
    pub fn step(
        &self,
        s: &State,
        leg: usize,
        command: &ActuatorCommand,
        dt: f64,
    ) -> Result<PathStep> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "must be positive and finite",
            });
        }
        crate::models::check_finite("shaft_speed", &[command.shaft_speed])?;
        crate::models::check_finite("fins", &command.fins)?;
        let cl = self.closed_loop();
        let rhs = |_t: f64, y: &State| cl.rhs_commanded(y, leg, command);
        let summary = solve_ivp_streaming(rhs, (0.0, dt), *s, &self.solve, &mut [], |_, _| {})
            .map_err(|f| crate::simulate::unwrap_rhs(f.error))?;
        let mut state = summary.y;
        if let Some(b) = self.seabed {
            let altitude = b.altitude(&Vector3::new(state[0], state[1], state[2]));
            if altitude <= 0.0 {
                return Err(crate::guidance::grounded(altitude));
            }
        }
        let leg = cl.enter_leg(leg, &mut state);
        Ok(PathStep {
            state,
            leg,
            stats: summary.stats,
        })
    }

    /// [`step`](Self::step) for each vehicle of a batch, in order: the outcome of each.
    #[must_use]
    pub fn step_many(
        &self,
        states: &[State],
        legs: &[usize],
        commands: &[ActuatorCommand],
        dt: f64,
    ) -> Vec<Result<PathStep>> {
        states
            .iter()
            .zip(legs)
            .zip(commands)
            .map(|((s, &leg), c)| self.step(s, leg, c, dt))
            .collect()
    }
}
