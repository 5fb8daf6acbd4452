//! Feedback controllers for the AUV (book ch. 4–6), each in its own file, behind the common
//! [`Controller`] trait.
//!
//! Every controller computes the *chained* inputs `u`; the closed loop applies them to the
//! nonlinear vehicle through the exact inverse input map `v = F(q)⁻¹u`
//! ([`crate::transforms::body_inputs`]).

pub mod allocation;
mod approx_linearization;
mod backstepping;
mod dynamic_linearization;
mod lyapunov_redesign;
mod place;
mod saturation;
mod speed_bounds;
mod time_varying;
mod velocity_loop;

pub use allocation::{ActuatorSaturation, Allocation, AllocationWeights, Allocator, RollControl};
pub use approx_linearization::{ApproxLinearization, ApproxLinearizationGains};
pub use backstepping::Backstepping;
pub use dynamic_linearization::{DynamicLinearization, PdGains};
pub use lyapunov_redesign::{
    PointStabilizerRedesign, REDESIGN_RESIDUAL, RedesignBound, TrackingRedesign,
};
pub use place::{Pole, place_chained};
pub use saturation::Saturation;
pub use speed_bounds::SpeedBounds;
pub use time_varying::{StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams};
pub use velocity_loop::{ACTUATED, UNACTUATED, VelocityLoop, VelocityLoopGains};

use nalgebra::{SVector, Vector4, Vector6};

use crate::Result;
use crate::error::SingularityKind;
use crate::reference::ReferencePoint;
use crate::transforms::power_form::to_power;

/// A kinematic controller with `NC` compensator states (0 for static feedback).
///
/// The closed loop integrates the vehicle configuration q (6 states) together with the
/// compensator state ζ (`NC` states); the controller sees the chained coordinates `x = T(q)`.
///
/// An implementation states what is its own: its [`NAME`](Self::NAME), whether it
/// [tracks a reference](Self::TRACKS_REFERENCE), its [singular set](Self::SINGULAR_SET) if it
/// has one, its initial compensator if that is not zero, and its law
/// ([`control`](Self::control)).
///
/// A controller is a function of its inputs, with no state of its own between calls, so one
/// may be shared by runs on several threads (`Sync`).
pub trait Controller<const NC: usize>: Sync {
    /// A short name, e.g. `"approximate-linearization"`.
    const NAME: &'static str;

    /// Whether the controller tracks a reference (`false` for point stabilization).
    const TRACKS_REFERENCE: bool;

    /// The controller's own singular set, if it has one (e.g. ζ₁ = 0,
    /// [`SingularSet::ZETA1_ZERO`]); the closed loop stops when its indicator's magnitude
    /// falls to the singularity margin.
    const SINGULAR_SET: Option<SingularSet<NC>> = None;

    /// The compensator state at the start of a run, for the vehicle at chained coordinates
    /// `x0` and the reference `r0` at `t0`.
    ///
    /// The default, for static feedback and compensators that start at rest, is zero.
    ///
    /// # Errors
    /// When the initial compensator would be singular.
    fn initial_compensator(
        &self,
        t0: f64,
        x0: &Vector6<f64>,
        r0: Option<&ReferencePoint>,
    ) -> Result<SVector<f64, NC>> {
        let _ = (t0, x0, r0);
        Ok(SVector::zeros())
    }

    /// The chained inputs `u` and the compensator rates `ζ̇` at time `t`.
    ///
    /// # Errors
    /// A missing reference for a tracking controller, or the controller's singularity.
    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        zeta: &SVector<f64, NC>,
        r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, NC>)>;
}

/// A controller's singular set: its kind, and a smooth indicator of the compensator state that
/// is zero on the set.
#[derive(Debug, Clone, Copy)]
pub struct SingularSet<const NC: usize> {
    /// What the set is.
    pub kind: SingularityKind,
    /// The indicator, e.g. ζ₁.
    pub indicator: fn(&SVector<f64, NC>) -> f64,
}

impl SingularSet<2> {
    /// `ζ₁ = 0`, where the decoupling matrix of dynamic feedback linearization (determinant ζ₁²,
    /// eqs. 4.27–4.29) is singular; the indicator is ζ₁.
    pub const ZETA1_ZERO: Self = Self {
        kind: SingularityKind::Zeta1Zero,
        indicator: zeta1,
    };
}

fn zeta1(zeta: &SVector<f64, 2>) -> f64 {
    zeta[0]
}

/// The reference a tracking controller needs, or a typed error.
pub(crate) fn require_reference(r: Option<&ReferencePoint>) -> Result<&ReferencePoint> {
    // A match, not `ok_or(error)`, which would build and drop the error on every call.
    match r {
        Some(r) => Ok(r),
        None => Err(crate::Error::InvalidParameter {
            name: "reference",
            value: f64::NAN,
            reason: "a tracking controller needs a reference trajectory",
        }),
    }
}

/// [`Controller::control`] of a static law `u = H(p, t)` on the power form `p` of the chained
/// coordinates `x` (eqs. 4.37–4.38): the point stabilizers of §4.5 and §6.1.2.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] for a non-finite `x`.
pub(crate) fn power_form_control(
    x: &Vector6<f64>,
    law: impl FnOnce(&Vector6<f64>) -> Vector4<f64>,
) -> Result<(Vector4<f64>, SVector<f64, 0>)> {
    Ok((law(&to_power(x)?), SVector::zeros()))
}
