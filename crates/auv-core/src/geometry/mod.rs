//! Rigid-body geometry (book ch. 1 and §3.1): rotation groups, rigid motions, Euler angles,
//! moving frames and left-invariant systems on Lie groups.
//!
//! The module builds on nalgebra's types: SO(2) is [`Rotation2`](nalgebra::Rotation2), SO(3) is
//! [`Rotation3`](nalgebra::Rotation3) (or [`UnitQuaternion`](nalgebra::UnitQuaternion)), SE(2)
//! and SE(3) are [`Isometry2`](nalgebra::Isometry2) and [`Isometry3`](nalgebra::Isometry3).
//! Composition is `a * b`, the inverse `a.inverse()`, the action on a point `g * p`; the
//! submodules add what nalgebra lacks: hat/vee maps, validated construction from matrices,
//! numerically careful `exp`/`log`, ZYX Euler angles with a typed gimbal-lock error, a
//! fourth-order Lie-group integrator and the Frenet–Serret frame.
//!
//! ## Conventions
//!
//! * Twists of se(2) are `[v_x, v_y, ω]`; twists of se(3) are `[v; ω] = [v_x, v_y, v_z, ω_x,
//!   ω_y, ω_z]` (linear part first), with hat map `[v; ω]^ = [[S(ω), v], [0, 0]]`.
//! * Left-invariant systems are `ġ = g·X`, i.e. `X` is the velocity in the *body* frame.
//! * Errors: a non-finite (NaN or infinite) input is reported as
//!   [`Error::InvalidParameter`](crate::Error::InvalidParameter) with reason
//!   [`NOT_FINITE`] (a finite input so large that the result overflows: reason [`OVERFLOW`]);
//!   a finite matrix that is not on the manifold (not orthonormal, not skew, …)
//!   as [`Error::Domain`](crate::Error::Domain); a Euler-angle singularity as
//!   [`Error::Singularity`](crate::Error::Singularity). Pure linear coordinate maps (`hat`,
//!   unvalidated `vee`) do not validate and cannot fail.

mod check;
pub mod euler;
pub mod frenet;
pub mod lie_group;
pub mod se2;
pub mod se3;
pub mod so2;
pub mod so3;

pub use check::{MANIFOLD_TOLERANCE, NOT_FINITE, OVERFLOW};
pub use lie_group::LieGroup;
pub use se2::Se2;
pub use se3::Se3;
pub use so2::So2;
pub use so3::So3;
