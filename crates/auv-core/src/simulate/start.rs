//! What both closed loops compute the same way: the reference point at a time, and the
//! controller's compensator at the start of a run.

use nalgebra::{SVector, Vector6};

use crate::Result;
use crate::controllers::Controller;
use crate::reference::{FlatTrajectory, ReferencePoint};
use crate::transforms::to_chained;

/// The point of `reference` at `t` (eqs. 4.1–4.6), or `None` without a reference.
///
/// # Errors
/// Those of [`FlatTrajectory::reference_point`].
pub(crate) fn reference_point(
    reference: Option<&dyn FlatTrajectory>,
    t: f64,
) -> Result<Option<ReferencePoint>> {
    match reference {
        Some(r) => Ok(Some(r.flat_outputs(t)?.reference_point(t)?)),
        None => Ok(None),
    }
}

/// The compensator ζ₀ of `controller` for the vehicle at `q0` and the reference at `t0`.
///
/// # Errors
/// A singular `q0` (outside the chained form's domain), reference or compensator.
pub(crate) fn initial_compensator<C: Controller<NC>, const NC: usize>(
    controller: &C,
    reference: Option<&dyn FlatTrajectory>,
    t0: f64,
    q0: &Vector6<f64>,
) -> Result<SVector<f64, NC>> {
    let x0 = to_chained(q0)?;
    let r0 = reference_point(reference, t0)?;
    controller.initial_compensator(t0, &x0, r0.as_ref())
}
