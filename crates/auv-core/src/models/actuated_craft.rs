//! [`ActuatedCraft`]: a marine craft driven by its propeller and fins, their states part of
//! the integrated state.

use nalgebra::{SVector, Vector6};

use super::actuators::{ActuatorLimits, Fins, Propeller};
use super::{MarineCraft, check_finite};
use crate::Result;

/// Entries of the state of an [`ActuatedCraft`]: `[η (6); ν (6); n; δ₁ … δ₄]`.
pub const ACTUATED_STATE: usize = 17;

/// Index of the shaft speed n (rev/s) in the state of an [`ActuatedCraft`].
pub const SHAFT: usize = 12;

/// Index of the first fin angle δ₁ (rad) in the state of an [`ActuatedCraft`]; the fins are
/// in the order of [`Fins`].
pub const FIN: usize = 13;

/// What the actuators are told: a shaft speed (rev/s) and four fin angles (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorCommand {
    /// Shaft speed command `n_c` (rev/s).
    pub shaft_speed: f64,
    /// Fin angle commands `δ_c` (rad), in the order of [`Fins`].
    pub fins: [f64; 4],
}

/// A marine craft in Fossen's form (book eqs. 5.4–5.5) whose generalized force comes from its
/// actuators: the propeller and the four fins, each with its own dynamics and limits
/// ([`ActuatorLimits`]).
///
/// The state is `s = [η; ν; n; δ₁ … δ₄]` ([`ACTUATED_STATE`] entries): the pose, the body
/// velocity, the shaft speed and the fin angles. Under a command `(n_c, δ_c)`,
///
/// ```text
/// η̇ = J(η)ν,   M ν̇ = τ(ν_r, n, δ) + n(η, ν),   ṅ = (n_c − n)/T_n,   δ̇ = servo(δ, δ_c)
/// τ = [X_prop(n, u_r), 0, 0, K_prop(n, u_r), 0, 0] + Σᵢ τ_fin,i(ν_r, δᵢ)
/// ```
///
/// with `ν_r` the velocity relative to the water. The hull's hydrodynamics must not hold the
/// fins' lift (the fins give it, and its moments, from their local flow): see
/// [`remus100_actuated`](super::remus100_actuated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatedCraft {
    hull: MarineCraft,
    propeller: Propeller,
    fins: Fins,
    limits: ActuatorLimits,
}

impl ActuatedCraft {
    /// The hull `hull` with the given actuators.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for invalid limits ([`ActuatorLimits::new`]).
    pub fn new(
        hull: MarineCraft,
        propeller: Propeller,
        fins: Fins,
        limits: ActuatorLimits,
    ) -> Result<Self> {
        Ok(Self {
            hull,
            propeller,
            fins,
            limits: ActuatorLimits::new(limits)?,
        })
    }

    /// The hull.
    #[must_use]
    pub const fn hull(&self) -> &MarineCraft {
        &self.hull
    }

    /// The propeller.
    #[must_use]
    pub const fn propeller(&self) -> &Propeller {
        &self.propeller
    }

    /// The fins.
    #[must_use]
    pub const fn fins(&self) -> &Fins {
        &self.fins
    }

    /// The actuator limits.
    #[must_use]
    pub const fn limits(&self) -> &ActuatorLimits {
        &self.limits
    }

    /// The same craft with other actuator limits.
    ///
    /// # Errors
    /// As [`ActuatorLimits::new`].
    pub fn with_limits(mut self, limits: ActuatorLimits) -> Result<Self> {
        self.limits = ActuatorLimits::new(limits)?;
        Ok(self)
    }

    /// The speed `U` (m/s) of a straight, level run through still water at the shaft limit with
    /// the fins centred: the root of the surge force `X_hull(U) + X_prop(n_max, U) + X_fins(U)`.
    /// The along-track speed no command can exceed for long (in a current the speed over the
    /// ground differs by the current's component).
    ///
    /// # Example
    /// ```
    /// use auv_core::models::{ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated,
    ///     remus100_actuator_limits};
    /// let (hull, propeller, fins) = remus100_actuated(Remus100Set::FieldAdjusted)?;
    /// let craft = ActuatedCraft::new(MarineCraft::new(hull)?, propeller, fins,
    ///     remus100_actuator_limits()?)?;
    /// // 1525 rpm; Prestero's 1.51–1.54 m/s are at 1500 rpm.
    /// assert!((1.52..1.58).contains(&craft.top_speed()));
    /// # Ok::<(), auv_core::Error>(())
    /// ```
    #[must_use]
    pub fn top_speed(&self) -> f64 {
        let level = Vector6::zeros();
        // ν with ν_r = (U, 0, …) at η = 0: the current is added back.
        let water = -self.hull.relative_velocity(&level, &Vector6::zeros());
        let n_max = self.limits.shaft_speed;
        let surge = |u: f64| {
            let nu = water + Vector6::new(u, 0.0, 0.0, 0.0, 0.0, 0.0);
            self.hull.generalized_forces(&level, &nu)[0]
                + self.actuator_force(&level, &nu, n_max, &[0.0; 4])[0]
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        while surge(hi) > 0.0 && hi < 1e3 {
            (lo, hi) = (hi, 2.0 * hi);
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if surge(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The fin angles applied in state `s` (each within `±δ_max`).
    #[must_use]
    pub fn applied_fins(&self, s: &SVector<f64, ACTUATED_STATE>) -> [f64; 4] {
        std::array::from_fn(|i| self.limits.applied_angle(s[FIN + i]))
    }

    /// The generalized force of the actuators, `τ = τ_prop + Σ τ_fin`, at pose `eta`, body
    /// velocity `nu`, shaft speed `n` and applied fin angles `fins`.
    #[must_use]
    pub fn actuator_force(
        &self,
        eta: &Vector6<f64>,
        nu: &Vector6<f64>,
        n: f64,
        fins: &[f64; 4],
    ) -> Vector6<f64> {
        let nu_r = self.hull.relative_velocity(eta, nu);
        let u = nu_r[0];
        let prop = Vector6::new(
            self.propeller.surge_force(n, u),
            0.0,
            0.0,
            self.propeller.roll_moment(n, u),
            0.0,
            0.0,
        );
        prop + self.fins.force(&nu_r, fins)
    }

    /// The state derivative under the command `command`, and the actuators' generalized force.
    ///
    /// # Errors
    /// [`crate::SingularityKind::PitchGimbalLock`] at θ = ±π/2; non-finite input.
    pub fn derivative(
        &self,
        s: &SVector<f64, ACTUATED_STATE>,
        command: &ActuatorCommand,
    ) -> Result<(SVector<f64, ACTUATED_STATE>, Vector6<f64>)> {
        check_finite("shaft_speed", &[command.shaft_speed])?;
        check_finite("fins", &command.fins)?;
        let eta = Vector6::from_fn(|i, _| s[i]);
        let nu = Vector6::from_fn(|i, _| s[6 + i]);
        let tau = self.actuator_force(&eta, &nu, s[SHAFT], &self.applied_fins(s));
        let plant = SVector::<f64, 12>::from_fn(|i, _| s[i]);
        let d = self.hull.derivative(&plant, &tau)?;
        let shaft = self
            .limits
            .shaft_acceleration(s[SHAFT], command.shaft_speed);
        let ds = SVector::from_fn(|i, _| match i {
            0..12 => d[i],
            SHAFT => shaft,
            _ => self.limits.fin_rate_of(s[i], command.fins[i - FIN]),
        });
        Ok((ds, tau))
    }
}
