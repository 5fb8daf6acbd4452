//! The scalar type of generic model code.
//!
//! Vector fields of the models are written once, generic over a [`Real`] scalar. Evaluated on
//! `f64` they give values; evaluated on (nested) forward-mode dual numbers of the `num-dual`
//! crate they give exact directional derivatives, which is how [`crate::analysis`] computes Lie
//! brackets and Jacobians without finite differences.

pub use num_dual::{Dual, DualNum};

/// A real scalar: `f64` or a (nested) forward-mode dual number over `f64`.
pub trait Real: DualNum<Primitive = f64> + Copy + From<f64> {}

impl<T: DualNum<Primitive = f64> + Copy + From<f64>> Real for T {}

/// The constant `c` as a scalar of type `T`.
#[inline]
#[must_use]
pub fn cst<T: Real>(c: f64) -> T {
    T::from(c)
}
