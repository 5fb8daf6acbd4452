//! Feedback controllers for the AUV (book ch. 4–6), each in its own file, behind the common
//! [`Controller`] trait.
//!
//! Every controller computes the *chained* inputs `u`; the closed loop applies them to the
//! nonlinear vehicle through the exact inverse input map `v = F(q)⁻¹u`
//! ([`crate::transforms::body_inputs`]).

mod approx_linearization;
mod backstepping;
mod dynamic_linearization;
mod lyapunov_redesign;
mod place;
mod saturation;
mod time_varying;
mod velocity_loop;

pub use approx_linearization::{ApproxLinearization, ApproxLinearizationGains};
pub use backstepping::Backstepping;
pub use dynamic_linearization::{DynamicLinearization, PdGains};
pub use lyapunov_redesign::{
    PointStabilizerRedesign, REDESIGN_RESIDUAL, RedesignBound, TrackingRedesign,
};
pub use place::{Pole, place_chained};
pub use saturation::Saturation;
pub use time_varying::{StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams};
pub use velocity_loop::{ACTUATED, UNACTUATED, VelocityLoop, VelocityLoopGains};

use nalgebra::{SVector, Vector4, Vector6};

use crate::Result;
use crate::error::SingularityKind;
use crate::reference::ReferencePoint;

/// A kinematic controller with `NC` compensator states (0 for static feedback).
///
/// The closed loop integrates the vehicle configuration q (6 states) together with the
/// compensator state ζ (`NC` states); the controller sees the chained coordinates `x = T(q)`.
///
/// A controller is a function of its inputs (`Sync`): a run may evaluate it on two threads
/// ([`SimulationOptions::parallel_samples`](crate::simulate::SimulationOptions)).
pub trait Controller<const NC: usize>: Sync {
    /// A short name, e.g. `"approximate-linearization"`.
    fn name(&self) -> &'static str;

    /// Whether the controller tracks a reference (`false` for point stabilization).
    fn tracks_reference(&self) -> bool;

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

    /// The controller's own singular set, if it has one (e.g. ζ₁ = 0).
    fn singularity(&self) -> Option<SingularityKind> {
        None
    }

    /// A smooth indicator of the controller's singular set: zero on it (e.g. ζ₁). The closed
    /// loop stops when its magnitude falls to the singularity margin.
    fn singularity_indicator(&self, zeta: &SVector<f64, NC>) -> f64 {
        let _ = zeta;
        1.0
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

/// The reference a tracking controller needs, or a typed error.
pub(crate) fn require_reference(r: Option<&ReferencePoint>) -> Result<&ReferencePoint> {
    // A match, not `ok_or(error)`: that built and dropped the error on every call (2 % of the
    // instructions of a run).
    match r {
        Some(r) => Ok(r),
        None => Err(crate::Error::InvalidParameter {
            name: "reference",
            value: f64::NAN,
            reason: "a tracking controller needs a reference trajectory",
        }),
    }
}
