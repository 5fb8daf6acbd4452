//! [`KinematicTask`]: the book's kinematic vehicle (eqs. 3.6–3.13) stepped under body or
//! chained inputs, with the scenario's reference and its static chapter-4 law as the baseline.
//!
//! With body inputs `v = [v_x, ω_x, ω_y, ω_z]` held over a step, the configuration moves by
//! `q̇ = G(q) v` (singular only at the Euler angles' gimbal lock). With chained inputs `u` held,
//! the chained state moves by the chained system (eq. 3.24) and the configuration is mapped
//! back (eq. 4.4): the chained form's domain `|ψ| < π/2`, `cos θ ≠ 0` must hold at both ends.

use nalgebra::{Vector4, Vector6};

use crate::controllers::{ApproxLinearization, Controller, TimeVaryingStabilizer};
use crate::integrate::{SolveOptions, solve_ivp_streaming};
use crate::models::{AuvKinematic, DriftlessSystem};
use crate::reference::{FlatTrajectory, ReferencePoint};
use crate::transforms::{body_inputs, chained_dynamics, from_chained, to_chained};
use crate::{Error, Result};

/// Which inputs a [`KinematicTask`]'s actions are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Inputs {
    /// The body inputs `v = [v_x, ω_x, ω_y, ω_z]` (eq. 3.6).
    #[default]
    Body,
    /// The chained inputs `u = [u₁ … u₄]` (eq. 3.25).
    Chained,
}

/// A static chapter-4 law, as a baseline policy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KinematicBaseline {
    /// Approximate linearization (§4.3), a tracker.
    Approx(ApproxLinearization),
    /// The time-varying point stabilizer (§4.5).
    TimeVarying(TimeVaryingStabilizer),
}

/// The kinematic vehicle, a reference to track (or none: stabilize at the origin) and a
/// baseline law (see the [module docs](self)).
pub struct KinematicTask {
    reference: Option<Box<dyn FlatTrajectory>>,
    baseline: Option<KinematicBaseline>,
    solve: SolveOptions,
}

impl std::fmt::Debug for KinematicTask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KinematicTask")
            .field("tracks", &self.tracks())
            .field("baseline", &self.baseline)
            .field("solve", &self.solve)
            .finish_non_exhaustive()
    }
}

impl KinematicTask {
    /// The task of tracking `reference` (stabilizing at the origin without one), with the
    /// `baseline` law if any, each step solved with `solve`'s tolerances.
    #[must_use]
    pub fn new(
        reference: Option<Box<dyn FlatTrajectory>>,
        baseline: Option<KinematicBaseline>,
        solve: SolveOptions,
    ) -> Self {
        let solve = super::step_options(solve);
        Self {
            reference,
            baseline,
            solve,
        }
    }

    /// Whether the task tracks a reference.
    #[must_use]
    pub fn tracks(&self) -> bool {
        self.reference.is_some()
    }

    /// Whether the task has a baseline law.
    #[must_use]
    pub const fn has_baseline(&self) -> bool {
        self.baseline.is_some()
    }

    /// The reference at `t` (None when stabilizing).
    ///
    /// # Errors
    /// The reference's singularity (it turns through ±90° of yaw).
    pub fn reference_point(&self, t: f64) -> Result<Option<ReferencePoint>> {
        self.reference
            .as_ref()
            .map(|r| r.reference_point(t))
            .transpose()
    }

    /// The baseline law's input at `t`, `q`, as `inputs`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`baseline`) without one; the chained form's domain.
    pub fn baseline(&self, t: f64, q: &Vector6<f64>, inputs: Inputs) -> Result<Vector4<f64>> {
        let x = to_chained(q)?;
        let r = self.reference_point(t)?;
        let zero = nalgebra::SVector::<f64, 0>::zeros();
        let u = match self.baseline {
            Some(KinematicBaseline::Approx(c)) => c.control(t, &x, &zero, r.as_ref())?.0,
            Some(KinematicBaseline::TimeVarying(c)) => c.control(t, &x, &zero, r.as_ref())?.0,
            None => {
                return Err(Error::InvalidParameter {
                    name: "baseline",
                    value: f64::NAN,
                    reason: "the scenario's controller is not a static law (approximate \
                             linearization or the time-varying point stabilizer)",
                });
            }
        };
        match inputs {
            Inputs::Chained => Ok(u),
            Inputs::Body => body_inputs(q, &u),
        }
    }

    /// Advances `q` from `t` by `dt` seconds under `action`, held, as `inputs`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `dt` or `action`; the gimbal lock (body inputs) or
    /// the chained form's domain (chained inputs); an integrator failure.
    pub fn step(
        &self,
        q: &Vector6<f64>,
        action: &Vector4<f64>,
        inputs: Inputs,
        dt: f64,
    ) -> Result<Vector6<f64>> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "must be positive and finite",
            });
        }
        crate::models::check_finite("action", action.as_slice())?;
        let solve = |rhs: &dyn Fn(&Vector6<f64>) -> Result<Vector6<f64>>, y0: Vector6<f64>| {
            solve_ivp_streaming(
                |_t, y: &Vector6<f64>| rhs(y),
                (0.0, dt),
                y0,
                &self.solve,
                &mut [],
                |_, _| {},
            )
            .map(|s| s.y)
            .map_err(|f| crate::simulate::unwrap_rhs(f.error))
        };
        match inputs {
            Inputs::Body => solve(&|y| AuvKinematic.velocity(y, action), *q),
            Inputs::Chained => {
                let x = solve(&|y| Ok(chained_dynamics(y, action)), to_chained(q)?)?;
                from_chained(&x)
            }
        }
    }
}
