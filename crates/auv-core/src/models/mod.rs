//! Driftless control-affine models q̇ = G(q)v and their Pfaffian constraints (book ch. 2–3),
//! and the reduced dynamic model of chapter 5.
//!
//! One vehicle per file; the common interface is [`DriftlessSystem`] (input vector fields
//! written once over a generic scalar, so they can be differentiated exactly) and
//! [`Pfaffian`] (the constraint matrix A(q) with A(q)·G(q) = 0).

mod auv_kinematic;
mod car;
mod marine_craft;
mod reduced_dynamics;
mod remus100;
mod system;
mod unicycle;

pub(crate) use system::{check_finite, check_result};

pub use auv_kinematic::AuvKinematic;
pub use car::Car;
pub use marine_craft::{MarineCraft, MarineCraftParams, TorpedoHydrodynamics};
pub use reduced_dynamics::ReducedDynamics;
pub use remus100::{REMUS100_TOML, Remus100Set, remus100};
pub use system::{DriftlessSystem, Pfaffian};
pub use unicycle::Unicycle;
