//! Errors of the crate.
//!
//! One umbrella [`Error`] wraps the error of each module. Every variant carries the data needed
//! to say what went wrong and where (the offending quantity, its value, the time when known).

use crate::integrate::IntegrationError;

/// Any error of `auv-core`.
///
/// The enum is deliberately *not* `#[non_exhaustive]`: bindings match it exhaustively, so a new
/// variant must be handled everywhere.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A state is at (or numerically at) a singularity of a map or a model.
    #[error(transparent)]
    Singularity(#[from] SingularityError),
    /// A state lies outside the domain where a map is defined (but is not singular).
    #[error(transparent)]
    Domain(#[from] DomainError),
    /// The integrator failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// A scenario could not be read or is invalid.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// A parameter has an invalid value.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as the user spells it.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
}

/// Distance to a singular set below which a state counts as singular.
///
/// The quantities compared against it are dimensionless cosines (`cos θ`, `cos ψ · cos θ`,
/// `cos φ`) and `(1 + tr R)/4`. At `1e-9` the maps near the singular set are still finite
/// (entries up to ~1e18), so no NaN can leak out, while any state a simulation could
/// meaningfully reach is accepted.
pub const SINGULARITY_TOL: f64 = 1e-9;

/// Which singularity was met; see [`SingularityError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SingularityKind {
    /// Pitch θ = ±π/2: the Euler-rate map J₂(η) of eq. (3.5) has `tan θ`, `sec θ` and is singular
    /// (gimbal lock); ZYX Euler angles are not unique there.
    PitchGimbalLock,
    /// cos ψ · cos θ = 0: the chained form (3.23) and its input map (3.25) are not defined, since
    /// `u₁ = cos ψ cos θ · v_x` can no longer produce motion along x.
    CosPsiCosThetaZero,
    /// 1 + tr R = 0 (a rotation by π): the chained coordinate
    /// `x₆ = (r₃₂ − r₂₃)/(1 + tr R)` of eq. (3.23) is not defined.
    RotationByPi,
    /// Steering angle φ = ±π/2 of the car-like robot (eq. 2.19): `tan φ` is unbounded and the
    /// front wheel is normal to the body axis ("jammed").
    SteeringJammed,
    /// The reference stops or turns through ±90° of yaw: `u_d1 = ẋ_d1 = 0`, and the chained
    /// reference (4.2)–(4.3) divides by it.
    StoppedReference,
    /// The dynamic compensator of the feedback-linearizing controller (eq. 4.27–4.29) is
    /// singular: its decoupling matrix has determinant ζ₁², and ζ₁ = u₁ = 0.
    Zeta1Zero,
}

impl SingularityKind {
    /// Every kind, in declaration order.
    pub const ALL: [Self; 6] = [
        Self::PitchGimbalLock,
        Self::CosPsiCosThetaZero,
        Self::RotationByPi,
        Self::SteeringJammed,
        Self::StoppedReference,
        Self::Zeta1Zero,
    ];

    /// A stable snake_case name, e.g. `"pitch_gimbal_lock"` (used by the Python module, the
    /// CLI and the MCAP event log).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::PitchGimbalLock => "pitch_gimbal_lock",
            Self::CosPsiCosThetaZero => "cos_psi_cos_theta_zero",
            Self::RotationByPi => "rotation_by_pi",
            Self::SteeringJammed => "steering_jammed",
            Self::StoppedReference => "stopped_reference",
            Self::Zeta1Zero => "zeta1_zero",
        }
    }

    /// A short human description of the condition.
    #[must_use]
    pub const fn describe(self) -> &'static str {
        match self {
            Self::PitchGimbalLock => "pitch θ = ±π/2 (gimbal lock of the ZYX Euler angles)",
            Self::CosPsiCosThetaZero => "cos ψ · cos θ = 0 (chained form undefined)",
            Self::RotationByPi => "1 + tr R = 0 (rotation by π; chained coordinate x₆ undefined)",
            Self::SteeringJammed => "steering angle φ = ±π/2 (car jammed)",
            Self::StoppedReference => {
                "the reference stops or turns through ±90° of yaw (u_d1 = ẋ_d1 = 0)"
            }
            Self::Zeta1Zero => "compensator state ζ₁ = u₁ = 0 (decoupling matrix singular)",
        }
    }
}

/// A state at a singularity.
///
/// `value` is the quantity that vanished (for example `cos θ`), `t` the time when known (during
/// a simulation), `state` the state at which it happened.
///
/// # How to fix
/// Keep the trajectory away from the singular set: |θ| < π/2 for the Euler-angle kinematics, and
/// additionally |ψ| < π/2 for the chained and power forms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {quantity} = {value:e}{} at state {state:?}", .kind.describe(), fmt_time(*.t))]
pub struct SingularityError {
    /// Which singularity.
    pub kind: SingularityKind,
    /// Name of the vanishing quantity, e.g. `"cos θ"`.
    pub quantity: &'static str,
    /// Its value (|value| below the tolerance).
    pub value: f64,
    /// Time at which it happened, when known.
    pub t: Option<f64>,
    /// The state at which it happened.
    pub state: Vec<f64>,
}

impl SingularityError {
    /// A singularity met at `state`, with no time attached.
    #[must_use]
    pub fn new(kind: SingularityKind, quantity: &'static str, value: f64, state: &[f64]) -> Self {
        Self {
            kind,
            quantity,
            value,
            t: None,
            state: state.to_vec(),
        }
    }

    /// The same error with the time attached.
    #[must_use]
    pub fn at_time(mut self, t: f64) -> Self {
        self.t = Some(t);
        self
    }
}

fn fmt_time(t: Option<f64>) -> String {
    t.map_or_else(String::new, |t| format!(" at t = {t}"))
}

/// A state outside the domain of a map (not a singularity, but not covered by the map either).
///
/// For example the chained form is a diffeomorphism on |ψ| < π/2 only; a state with
/// ψ = 2 is outside that domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{map} requires {condition}, but {quantity} = {value}")]
pub struct DomainError {
    /// The map whose domain was left, e.g. `"chained form (3.23)"`.
    pub map: &'static str,
    /// The violated condition, e.g. `"|ψ| < π/2"`.
    pub condition: &'static str,
    /// Name of the offending quantity, e.g. `"ψ"`.
    pub quantity: &'static str,
    /// Its value.
    pub value: f64,
}
