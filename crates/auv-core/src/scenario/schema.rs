//! The scenario file format: serde types mirroring the TOML tables.
//!
//! Every table rejects unknown keys. Values are validated when the scenario is built
//! ([`Scenario::from_toml_str`](super::Scenario::from_toml_str)), with errors naming the key.

use serde::{Deserialize, Serialize};

/// A complete description of one closed-loop run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Name of the scenario (also the default name of its recording).
    pub name: String,
    /// One line on what it shows.
    #[serde(default)]
    pub description: String,
    /// The vehicle model.
    #[serde(default)]
    pub model: ModelSpec,
    /// The reference trajectory (absent for point stabilization).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceSpec>,
    /// The path a line-of-sight controller follows (`[controller] kind = "line-of-sight"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mission: Option<super::mission::MissionSpec>,
    /// The seabed under a line-of-sight mission: its altitude in the samples, a survey at an
    /// altitude, and a run that stops if the vehicle reaches it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seabed: Option<super::mission::SeabedSpec>,
    /// The controller and its gains.
    pub controller: ControllerSpec,
    /// The initial state of the vehicle.
    pub initial: InitialSpec,
    /// Time span and output grid.
    pub time: TimeSpec,
    /// Integrator settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// An optional disturbance on the body inputs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disturbance: Option<DisturbanceSpec>,
    /// Input uncertainty θ of chapter 6 on the chained inputs and on the generalized force.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintySpec>,
}

/// `[model]`: the vehicle model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum ModelSpec {
    /// The kinematic model q̇ = G(q)v (eqs. 3.6–3.13).
    #[default]
    Kinematic,
    /// The reduced dynamic model `M u̇ = ū` on the power-form inputs (eqs. 5.6, 5.12) with the
    /// kinematics; used by the backstepping controller.
    ReducedDynamics {
        /// The symmetric positive definite inertia `M` (rows), default the identity.
        #[serde(default = "identity4")]
        mass: [[f64; 4]; 4],
    },
    /// Prestero's 6-DOF REMUS 100 (`models::remus100`, book eqs. 5.4–5.5), driven by a
    /// chapter-4 kinematic controller through the computed-torque velocity loop
    /// ([`crate::controllers::VelocityLoop`], [`crate::simulate_dynamic`]).
    ///
    /// The inner loop's design model is the nominal vehicle (`set`, `trim`, `current`); the
    /// simulated plant is the same vehicle with its added mass and hydrodynamic forces scaled
    /// by `added_mass_scale` and `damping_scale` (model error the loop does not know).
    Remus100 {
        /// Prestero's coefficient set (default `"field-adjusted"`).
        #[serde(default)]
        set: Remus100SetSpec,
        /// Constant ocean current in the world (NED) frame (m/s), default `[0, 0, 0]`; known
        /// to the inner loop.
        #[serde(default)]
        current: [f64; 3],
        /// Trim to neutral buoyancy (`B = W`; default `false`: Prestero's `B − W = 7 N`).
        #[serde(default)]
        trim: bool,
        /// The velocity-loop gains `K` on `[u, p, q, r]` (1/s), one number or four; default 10.
        #[serde(default = "default_inner_gains")]
        inner_gains: Gains4,
        /// Plant-only factor on the added-mass matrix `M_A` (default 1).
        #[serde(default = "one")]
        added_mass_scale: f64,
        /// Plant-only factor on the hydrodynamic damping and lift `D(ν_r)ν_r` (every
        /// coefficient of [`crate::models::TorpedoHydrodynamics`], and the fins' lift and
        /// drag with `[model.actuators]`; default 1).
        #[serde(default = "one")]
        damping_scale: f64,
        /// `[model.actuators]`: drive the vehicle by its propeller and fins
        /// ([`crate::simulate_dynamic::ActuatedClosedLoop`]) instead of applying the velocity
        /// loop's force as computed.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        actuators: Option<ActuatorsSpec>,
    },
}

/// `[model.actuators]`: the REMUS 100's propeller and fins, their limits and the allocation
/// ([`crate::models::remus100_actuated`], [`crate::controllers::Allocator`]). A key left out
/// takes the REMUS 100's value ([`crate::models::remus100_actuator_limits`],
/// [`crate::controllers::AllocationWeights::default`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSpec {
    /// Largest fin deflection (°), in (0, 45]; 13.6 (Prestero).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fin_angle_deg: Option<f64>,
    /// Largest fin rate (°/s), positive; 60.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fin_rate_deg_s: Option<f64>,
    /// Fin servo time constant (s), positive; 0.1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fin_time_constant: Option<f64>,
    /// Largest shaft speed (rpm), positive; 1525.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_speed_rpm: Option<f64>,
    /// Shaft time constant (s), positive; 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_time_constant: Option<f64>,
    /// `"passive"` (fins in pairs, the default) or `"active"` (differential deflection
    /// rolls the vehicle), [`crate::controllers::RollControl`].
    #[serde(default)]
    pub roll: RollSpec,
    /// The allocation's weights on the surge, roll, pitch and yaw errors, positive;
    /// `[1, 0.1, 1, 1]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<[f64; 4]>,
}

/// `roll` of `[model.actuators]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RollSpec {
    /// Fins in pairs ([`crate::controllers::RollControl::Passive`]).
    #[default]
    Passive,
    /// Fins on their own ([`crate::controllers::RollControl::Active`]).
    Active,
}

/// `set` of `[model] kind = "remus100"`: which of Prestero's coefficient sets.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Remus100SetSpec {
    /// Tables 4.2/4.3 as derived ([`crate::models::Remus100Set::Derived`]).
    Derived,
    /// With the field corrections ([`crate::models::Remus100Set::FieldAdjusted`]).
    #[default]
    FieldAdjusted,
}

fn default_inner_gains() -> Gains4 {
    Gains4::Uniform(10.0)
}

fn identity4() -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))))
}

/// `[controller.redesign]`, `[controller.matched]`, `[controller.unmatched]`: the uncertainty
/// bound `‖θ‖ ≤ ρ + κ₀‖v‖` and the smoothing ε of a Lyapunov redesign (§6.1.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RedesignSpec {
    /// `ρ ≥ 0`, the bound on the uncertainty.
    pub rho: f64,
    /// `0 ≤ κ₀ < 1` (default 0).
    #[serde(default)]
    pub kappa0: f64,
    /// The smoothing `ε > 0`: the disturbance's contribution to V̇ stays below `0.3003 ε`.
    pub epsilon: f64,
}

/// `[reference]`: a built-in reference trajectory (§4.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum ReferenceSpec {
    /// `x = x₀ + s·t, y = y₀ + a sin ωt, z = z₀` (eq. 4.7).
    Sinusoid {
        /// `a` (m).
        amplitude: f64,
        /// `ω` (rad/s).
        omega: f64,
        /// `s` (m/s), default 1.
        #[serde(default = "one")]
        speed: f64,
        /// `(x₀, y₀, z₀)` (m), default `[0, 0, 0]`.
        #[serde(default)]
        origin: [f64; 3],
    },
    /// `p(t) = start + velocity·t`.
    Line {
        /// Start point (m).
        start: [f64; 3],
        /// Constant velocity (m/s), with a nonzero x component.
        velocity: [f64; 3],
    },
    /// A helix about an axis parallel to x.
    Helix {
        /// Radius (m).
        radius: f64,
        /// Turn rate (rad/s).
        omega: f64,
        /// Advance along x (m/s).
        speed: f64,
        /// Origin (m), default `[0, 0, 0]`.
        #[serde(default)]
        origin: [f64; 3],
    },
    /// A gentle sinusoid sized by the turn radius ([`crate::reference::Sinusoid::weave`]).
    Weave {
        /// Speed along x (m/s).
        speed: f64,
        /// Lateral amplitude (m).
        amplitude: f64,
        /// Smallest radius of curvature of the path, at the crests (m).
        turn_radius: f64,
        /// Origin (m), default `[0, 0, 0]`.
        #[serde(default)]
        origin: [f64; 3],
    },
    /// A helix about an axis along x whose flight-path angle stays below a dive angle, the axis
    /// sinking at `descent` ([`crate::reference::Helix::descending`]).
    DescendingHelix {
        /// Speed along x (m/s).
        speed: f64,
        /// Radius (m).
        radius: f64,
        /// Largest flight-path angle (degrees, in (0, 90)).
        dive_angle_deg: f64,
        /// Sink rate of the axis (m/s, down positive), default 0.
        #[serde(default)]
        descent: f64,
        /// Origin (m), default `[0, 0, 0]`.
        #[serde(default)]
        origin: [f64; 3],
    },
    /// A path through waypoints, legs joined by fillets of `turn_radius`
    /// ([`crate::guidance::Path::from_waypoints`]), flown at `speed` slowing for the turns
    /// within `max_turn_rate_deg` and `max_acceleration`
    /// ([`crate::guidance::PathReference`]). The chained trackers need the course within
    /// ±90° of north all along.
    Waypoints {
        /// The waypoints `[north, east, down]` (m), two or more.
        waypoints: Vec<[f64; 3]>,
        /// Cruise speed (m/s).
        speed: f64,
        /// Fillet radius at the waypoints (m, ≥ 0; 0 leaves sharp corners).
        turn_radius: f64,
        /// Largest turn rate (degrees per second); default `speed / turn_radius` (no slowing
        /// in the turns).
        #[serde(default)]
        max_turn_rate_deg: Option<f64>,
        /// Largest along-track acceleration (m/s²), default 0.1.
        #[serde(default = "tenth")]
        max_acceleration: f64,
        /// Largest dive or climb angle of a leg (degrees, in (0, 90]), default 30.
        #[serde(default = "thirty")]
        max_dive_angle_deg: f64,
    },
    /// A straight leg, a turn and a second leg ([`crate::reference::Turn`]).
    Turn {
        /// Speed on the legs (m/s).
        speed: f64,
        /// Heading change (degrees, positive to starboard, nonzero and below 180 in magnitude).
        heading_change_deg: f64,
        /// Smallest radius of curvature, at the turn's centre (m).
        turn_radius: f64,
        /// Distance along x from the start to the turn's centre (m).
        turn_at: f64,
        /// Start point (m), default `[0, 0, 0]`.
        #[serde(default)]
        origin: [f64; 3],
    },
}

fn one() -> f64 {
    1.0
}

fn tenth() -> f64 {
    0.1
}

fn thirty() -> f64 {
    30.0
}

/// `[controller]`: the control law and its gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// Approximate linearization (§4.3): exactly one of `poles` (six real closed-loop poles,
    /// ordered x₁, (x₂, x₃), (x₄, x₅), x₆) or `gains` (k₁ … k₆).
    ApproximateLinearization {
        /// Closed-loop poles.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        poles: Option<[f64; 6]>,
        /// Gains k₁ … k₆.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gains: Option<[f64; 6]>,
    },
    /// Dynamic feedback linearization (§4.4): PD gains, one number for all four chains or one
    /// per chain.
    DynamicFeedbackLinearization {
        /// Derivative gains `k_v`.
        kv: Gains4,
        /// Proportional gains `k_p`.
        kp: Gains4,
        /// Lyapunov redesign for an error on u₂, u₃ (`[controller.redesign]`, §6.1.2).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        redesign: Option<RedesignSpec>,
        /// Bounds `[min, max]` (m/s) at which the compensator ζ₁ (the commanded speed along x)
        /// stops integrating ([`crate::controllers::SpeedBounds`]). Unbounded by default (the
        /// book's law); with `[model.actuators]`, [`crate::controllers::SpeedBounds::for_vehicle`]
        /// by default: the vehicle's top speed plus the current along x, and half the
        /// reference's slowest speed along x (none if the reference stops or turns back along x).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        speed_bounds: Option<[f64; 2]>,
    },
    /// Time-varying point stabilization (§4.5).
    TimeVaryingPointStabilization {
        /// `c₁ > 0`.
        c1: f64,
        /// `c₂ > 0`.
        c2: f64,
        /// Linear range ε of the saturation.
        epsilon: f64,
        /// Bound δ of the saturation.
        delta: f64,
        /// `"corrected"` (default) or `"printed"` (the book's eq. 4.40, which diverges).
        #[serde(default)]
        form: FormSpec,
        /// Lyapunov redesign for an error on the chained inputs (`[controller.redesign]`,
        /// eqs. 6.9–6.25, well-posed).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        redesign: Option<RedesignSpec>,
    },
    /// Backstepping from the time-varying stabilizer to the reduced dynamics (§5.2.4), robust
    /// to matched and/or unmatched uncertainty (§6.2) with `[controller.matched]` and
    /// `[controller.unmatched]`. Needs `[model] kind = "reduced-dynamics"`.
    Backstepping {
        /// `c₁ > 0` of the stabilizer.
        c1: f64,
        /// `c₂ > 0` of the stabilizer.
        c2: f64,
        /// Linear range ε of the saturation.
        epsilon: f64,
        /// Bound δ of the saturation.
        delta: f64,
        /// The gain `k > 0` on `l = u − H`.
        k: f64,
        /// The power-form inputs at the start (default at rest).
        #[serde(default)]
        initial_inputs: [f64; 4],
        /// Redesign for θ on the generalized force (6.45–6.56).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        matched: Option<RedesignSpec>,
        /// Redesign for θ on the power-form inputs (6.28–6.44).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        unmatched: Option<RedesignSpec>,
    },
    /// Line-of-sight guidance along the `[mission]` path (Fossen 2021, ch. 12), on the
    /// actuated REMUS 100 ([`crate::guidance::PathFollower`]).
    LineOfSight(super::mission::GuidanceSpec),
}

/// One gain for every chain, or one per chain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Gains4 {
    /// The same on all four chains.
    Uniform(f64),
    /// Per chain `(x₁, x₃, x₅, x₆)`.
    PerChain([f64; 4]),
}

impl Gains4 {
    /// The four gains.
    #[must_use]
    pub const fn expand(self) -> [f64; 4] {
        match self {
            Self::Uniform(k) => [k; 4],
            Self::PerChain(k) => k,
        }
    }
}

/// Sign convention of the stabilizer's oscillating terms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FormSpec {
    /// The corrected, stabilizing law.
    #[default]
    Corrected,
    /// The law as printed in eq. (4.40).
    Printed,
}

/// `[initial]`: the vehicle's initial state, given in exactly one set of coordinates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// `q = [x, y, z, φ, θ, ψ]` (m, rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<[f64; 6]>,
    /// Chained coordinates `x` (eq. 3.23).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chained: Option<[f64; 6]>,
    /// Power-form coordinates `[y₁, y₂, y₃, y₄, z₁, z₂]` (eq. 4.37).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power: Option<[f64; 6]>,
}

/// `[time]`: time span and output grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Start time (s), default 0.
    #[serde(default)]
    pub start: f64,
    /// End time (s).
    pub end: f64,
    /// Spacing of the output grid (s); without it every integrator step is an output.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
}

impl TimeSpec {
    /// The output grid `start, start + step, …, end` of [`step`](Self::step), generated on the
    /// fly (a long run at a fine rate keeps no list of times); `None` without a step.
    #[must_use]
    pub fn output_times(&self) -> Option<crate::integrate::OutputTimes> {
        self.step
            .map(|step| crate::integrate::OutputTimes::uniform(self.start, self.end, step))
    }
}

/// `[solver]`: integrator settings (scipy's names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// Relative tolerance (default 1e-6).
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance (default 1e-9).
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Largest step (s); default unbounded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_step: Option<f64>,
    /// First step (s); default chosen automatically.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_step: Option<f64>,
    /// Step limit; default the integrator's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_steps: Option<u64>,
    /// Distance to a singular set at which the run stops (default 1e-6).
    #[serde(default = "default_margin")]
    pub singularity_margin: f64,
}

impl Default for SolverSpec {
    fn default() -> Self {
        Self {
            rtol: default_rtol(),
            atol: default_atol(),
            max_step: None,
            first_step: None,
            max_steps: None,
            singularity_margin: default_margin(),
        }
    }
}

fn default_rtol() -> f64 {
    1e-6
}

fn default_atol() -> f64 {
    1e-9
}

fn default_margin() -> f64 {
    1e-6
}

/// `[disturbance]`: additive disturbance on the body inputs
/// `d(t) = bias + amplitude ⊙ sin(ω t + phase) + random(t)` on `[v_x, ω_x, ω_y, ω_z]` (and the
/// same fields for `[uncertainty.input]` and `[uncertainty.force]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// Constant part.
    #[serde(default)]
    pub bias: [f64; 4],
    /// Amplitudes of the sinusoid.
    #[serde(default)]
    pub amplitude: [f64; 4],
    /// Its angular frequency (rad/s).
    #[serde(default)]
    pub omega: f64,
    /// Phases (rad).
    #[serde(default)]
    pub phase: [f64; 4],
    /// Seeded band-limited random part (`[disturbance.random]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random: Option<RandomSpec>,
}

/// `random = { amplitude = [..], cutoff = .., seed = .. }`: a smooth random signal with
/// `|θᵢ| ≤ amplitudeᵢ` and half-power frequency `cutoff` (rad/s)
/// ([`crate::disturbance::BandLimitedNoise`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSpec {
    /// Per-channel bounds (≥ 0).
    pub amplitude: [f64; 4],
    /// Half-power frequency (rad/s).
    pub cutoff: f64,
    /// Seed (default 0).
    #[serde(default)]
    pub seed: u64,
}

/// `[uncertainty]`: the input uncertainty θ of chapter 6, same fields as `[disturbance]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// `[uncertainty.input]`: θ on the chained (power-form) inputs, `ẏ = g(y)(u + θ)` (6.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input: Option<DisturbanceSpec>,
    /// `[uncertainty.force]`: θ on the generalized force, `M u̇ = ū + θ` (6.45); reduced
    /// dynamics only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<DisturbanceSpec>,
}
