//! A kinematic controller (book ch. 4) on the 6-DOF marine craft (book eqs. 5.4–5.5), through
//! the inner velocity loop of [`VelocityLoop`]: with the generalized force applied as computed
//! ([`DynamicClosedLoop`]), or through the craft's propeller and fins, allocated within their
//! limits ([`ActuatedClosedLoop`], see its own documentation). [`GuidedClosedLoop`] flies the
//! actuated craft along a path by line-of-sight guidance instead, without chained coordinates.
//!
//! The integrated state is `s = [η; ν; ζ]`: the pose `η = q = [x, y, z, φ, θ, ψ]` of the real
//! vehicle, its body velocity `ν = [u, v, w, p, q, r]` and the kinematic controller's
//! compensator `ζ` (`NC` states), so `N = 12 + NC`. At every evaluation
//!
//! 1. the kinematic controller sees the chained coordinates `x = T(η)` (eq. 3.23) of the real
//!    pose and returns chained inputs `u` and `ζ̇`;
//! 2. the command is the body input the kinematic model would need, `v_c = F(η)⁻¹u`
//!    (inverse of eq. 3.25), `v_c = [v_x, ω_x, ω_y, ω_z]`;
//! 3. the inner loop computes `τ = [X, 0, 0, K, M, N]` so that `[u, p, q, r]` follow `v_c`
//!    (with actuators: the shaft and fin commands that best give it);
//! 4. the plant moves with `M ν̇ = τ + n(η, ν)` and the full kinematics `η̇ = J(η)ν`, sway
//!    and heave included — not with `q̇ = G(q)v`.
//!
//! The sway and heave velocities `v`, `w` are not actuated. The kinematic model assumes them to
//! be zero (the nonholonomic constraints, eqs. 3.7–3.8); here they arise from the dynamics
//! (sideslip `β = atan2(v, u)`, angle of attack `α = atan2(w, u)`), and drive the pose off the
//! path the kinematic controller plans.
//!
//! # The command derivative
//!
//! The computed torque needs `v̇_c`. The command is a function `v_c(t, η, ζ)` (through the
//! reference, `T`, the controller and `F⁻¹`) but not of `ν`, and along the motion
//! `η̇ = J(η)ν`, `ζ̇` are known without `τ`; so the total derivative
//! `v̇_c = ∂v_c/∂t + ∂v_c/∂η · J(η)ν + ∂v_c/∂ζ · ζ̇` is well defined and free of algebraic
//! loops. The [`Controller`](crate::controllers::Controller) trait is written over `f64` only, so it cannot be differentiated
//! with dual numbers; [`CommandFeedforward::AlongMotion`] takes the directional derivative by
//! a central difference along that vector field, with step `h` (default `1e-5` s): truncation
//! error `h²/6 · |d³v_c/dt³|` and rounding `ε|v_c|/h`, both about `1e-11` relative, far below
//! the integrator's tolerances. The result is a smooth function of the state, so the adaptive
//! step control is not disturbed. It adds no state and no lag (a first-order command filter
//! would add a lag `1/Ω` that degrades tracking for reasons unrelated to sideslip).
//! [`CommandFeedforward::Off`] drops the feedforward, for comparison.
//!
//! # Disturbance
//!
//! [`with_disturbance`](DynamicClosedLoop::with_disturbance) adds `d(t)` on the body inputs, as
//! the kinematic loop does ([`crate::simulate::ClosedLoop::with_disturbance`]): there the vehicle
//! moves with `v + d` while the controller commands `v`; here the inner loop tracks `v_c + d(t)`
//! (and its derivative, through the same difference quotient), so the actuated velocities
//! `[u, p, q, r]` settle on `v_c + d` — an error between the controller's command and what the
//! vehicle does, like a miscalibrated velocity loop. The samples record the controller's
//! command `v_c`, so [`DynamicSample::velocity_error`] then contains `d`.
//!
//! # Events and failures
//!
//! The terminal events are those of [`crate::simulate`]: `cos ψ cos θ` or `(1 + tr R)/4`
//! falling to the singularity margin, the controller's own singular set, the reference
//! stopping. A failing run returns the typed error with every sample up to the failure
//! ([`Failed::partial`](crate::Failed::partial)).

mod actuated;
mod closed_loop;
mod command;
mod driven;
mod guided;

pub use actuated::{ActuatedClosedLoop, ActuatorSample, SaturationTime};
pub use closed_loop::DynamicClosedLoop;
pub use guided::{GUIDED_STATE, GuidedClosedLoop, GuidedRun, GuidedSample};

use nalgebra::{SVector, Vector4, Vector6};

use crate::controllers::VelocityLoop;
use crate::integrate::{Stats, Status};
use crate::reference::ReferencePoint;
use crate::simulate::{SimulationOptions, position_error};

/// How the inner loop gets the derivative `v̇_c` of the command (see the
/// [module documentation](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CommandFeedforward {
    /// The total derivative along the closed-loop motion, by a central difference with the
    /// given time step (s) along `(1, J(η)ν, ζ̇)`. Default, with `step = 1e-5`.
    AlongMotion {
        /// The difference step `h` (s), finite and positive.
        step: f64,
    },
    /// No feedforward: `v̇_c = 0`, the velocity error is driven only by `K(v_c − ν_a)`.
    Off,
}

impl Default for CommandFeedforward {
    fn default() -> Self {
        Self::AlongMotion { step: 1e-5 }
    }
}

/// Options of a run on the 6-DOF model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DynamicSimulationOptions {
    /// Integrator settings and singularity margin, as for the kinematic loop.
    pub simulation: SimulationOptions,
    /// How `v̇_c` is obtained (default: along the motion, `h = 1e-5` s).
    pub feedforward: CommandFeedforward,
}

/// The closed loop on the 6-DOF model at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicSample<const NC: usize> {
    /// Time.
    pub t: f64,
    /// Pose `η = q = [x, y, z, φ, θ, ψ]`.
    pub q: Vector6<f64>,
    /// Body velocity `ν = [u, v, w, p, q, r]` (relative to the ground).
    pub nu: Vector6<f64>,
    /// Commanded body inputs `v_c = F(q)⁻¹u = [v_x, ω_x, ω_y, ω_z]`.
    pub v_c: Vector4<f64>,
    /// Applied generalized force (N, N m): `τ = [X, 0, 0, K, M, N]` from the velocity loop,
    /// or the actuators' force (with the fins' sway and heave forces) on an actuated craft.
    pub tau: Vector6<f64>,
    /// Chained coordinates `x = T(q)`.
    pub x: Vector6<f64>,
    /// Chained inputs `u` from the kinematic controller.
    pub u: Vector4<f64>,
    /// Compensator state ζ.
    pub zeta: SVector<f64, NC>,
    /// The reference at `t` (tracking controllers).
    pub reference: Option<ReferencePoint>,
    /// Sideslip angle `β = atan2(v, u)` (rad) of the ground-relative body velocity (in still
    /// water also the hydrodynamic one). Near ±π when backing up (`u < 0`).
    pub sideslip: f64,
    /// Angle of attack `α = atan2(w, u)` (rad).
    pub angle_of_attack: f64,
    /// The actuators' states, commands and forces ([`ActuatedClosedLoop`]; `None` when the
    /// generalized force is applied as computed).
    pub actuators: Option<ActuatorSample>,
}

impl<const NC: usize> DynamicSample<NC> {
    /// `q − q_d`, with the angle errors wrapped to (−π, π].
    #[must_use]
    pub fn q_error(&self) -> Option<Vector6<f64>> {
        self.reference.as_ref().map(|r| r.q_error(&self.q))
    }

    /// The position error `|p − p_d|` for a tracking controller, and the distance `|p|` to the
    /// origin (the target of the point stabilizer) without a reference.
    #[must_use]
    pub fn position_error(&self) -> f64 {
        position_error(&self.q, self.reference.as_ref())
    }

    /// `x − x_d` in chained coordinates.
    #[must_use]
    pub fn x_error(&self) -> Option<Vector6<f64>> {
        self.reference.as_ref().map(|r| r.x_error(&self.x))
    }

    /// The inner loop's tracking error `ν_a − v_c` on `[u, p, q, r]`.
    #[must_use]
    pub fn velocity_error(&self) -> Vector4<f64> {
        VelocityLoop::actuated(&self.nu) - self.v_c
    }

    /// The unactuated velocity `[v, w]`, which the kinematic model assumes to be zero.
    #[must_use]
    pub fn lateral_velocity(&self) -> nalgebra::Vector2<f64> {
        nalgebra::Vector2::new(self.nu[1], self.nu[2])
    }
}

/// A run on the 6-DOF model with all its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicRun<const NC: usize> {
    /// The samples at the output grid (or at every step without `t_eval`).
    pub samples: Vec<DynamicSample<NC>>,
    /// Integrator work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// A human-readable message.
    pub message: String,
}

impl<const NC: usize> DynamicRun<NC> {
    /// The time (s) the actuators spent at a limit: the sum of the output intervals that start
    /// at a saturated sample (zero without actuators). As fine as the output grid.
    #[must_use]
    pub fn time_saturated(&self) -> f64 {
        let mut time = SaturationTime::default();
        for s in &self.samples {
            time.push(s.t, s.actuators.is_some_and(|a| a.saturation.any()));
        }
        time.total()
    }
}
