//! Shared validation helpers and tolerances of the geometry module.

use crate::{DomainError, Error, Result};

/// Default tolerance of the validated constructors (`from_matrix`, `try_vee`, …): a matrix is
/// accepted when its distance from the manifold (max-abs entry of `RᵀR − I`, `|det R − 1|`,
/// `M + Mᵀ`, …) is at most this value.
pub const MANIFOLD_TOLERANCE: f64 = 1e-9;

/// The `reason` of every [`Error::InvalidParameter`] raised for a NaN or infinite input.
pub const NOT_FINITE: &str = "must be finite (not NaN or infinite)";

/// The `reason` of the [`Error::InvalidParameter`] raised when a finite input is so large that
/// the result overflows (e.g. `so3::exp` of a vector of norm above ~1e154).
pub const OVERFLOW: &str = "too large: the result overflows f64";

/// `Ok` if every output value is finite, else `InvalidParameter` with reason [`OVERFLOW`] and
/// the largest input magnitude `input` as value.
pub(crate) fn no_overflow(name: &'static str, input: f64, values: &[f64]) -> Result<()> {
    if values.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            value: input,
            reason: OVERFLOW,
        })
    }
}

/// `Ok` if every value is finite, else `InvalidParameter` naming the first bad value.
pub(crate) fn finite(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().find(|x| !x.is_finite()) {
        None => Ok(()),
        Some(&value) => Err(Error::InvalidParameter {
            name,
            value,
            reason: NOT_FINITE,
        }),
    }
}

/// A tolerance must be finite and non-negative.
pub(crate) fn tolerance(tol: f64) -> Result<()> {
    if tol.is_finite() && tol >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "tolerance",
            value: tol,
            reason: "must be finite and non-negative",
        })
    }
}

/// `Err(Domain)` when `value > tol`.
pub(crate) fn within(
    map: &'static str,
    condition: &'static str,
    quantity: &'static str,
    value: f64,
    tol: f64,
) -> Result<()> {
    if value <= tol {
        Ok(())
    } else {
        Err(DomainError {
            map,
            condition,
            quantity,
            value,
        }
        .into())
    }
}

/// Maps an angle from `atan2` (range `[−π, π]`) to the principal range `(−π, π]`.
pub(crate) fn principal(angle: f64) -> f64 {
    if angle <= -core::f64::consts::PI {
        angle + 2.0 * core::f64::consts::PI
    } else {
        angle
    }
}
