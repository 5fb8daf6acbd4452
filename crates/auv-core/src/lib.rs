//! # auv-core
//!
//! Modeling, control design and simulation of autonomous underwater vehicles, after
//! *Autonomous Underwater Vehicles: Modeling, Control Design, and Simulation* (S. A. Wadoo and
//! P. Kachroo). The book is a source of equations, not of truth: every formula here was derived
//! again and checked by tests; the places where this crate departs from the printed text are
//! listed in `docs/errata.md` of the repository, each with the test that shows it.
//!
//! ## Map from the book to the modules
//!
//! | book | topic | module |
//! |------|-------|--------|
//! | ch. 1 | SO(2), SO(3), SE(2), SE(3), skew/vee, exp/log | [`geometry`] |
//! | ch. 1, eqs. 3.1–3.5 | ZYX Euler angles, Euler-rate map J₂(η) | [`geometry::euler`] |
//! | §1.3.1 | Frenet–Serret frame, left-invariant systems ġ = g·X(u) | [`geometry::frenet`], [`geometry::lie_group`] |
//! | ch. 2–3, eqs. 2.17, 2.19, 3.6–3.13 | driftless control-affine models q̇ = G(q)v, Pfaffian constraints A(q) | [`models`] |
//! | §3.2, eqs. 3.14–3.18 | Lie brackets, Lie-algebra rank condition, linearization about a trajectory | [`analysis`] |
//! | §3.3, eqs. 3.19–3.25 | chained form and its input map | [`transforms::chained_form`], [`transforms::chained_input`] |
//! | §4.5.2, eqs. 4.35–4.38 | power form | [`transforms::power_form`] |
//! | §4.2, eqs. 4.1–4.6 | references from flat outputs; sinusoid, line, helix | [`reference`](mod@reference) |
//! | — | adaptive Dormand–Prince 5(4) integrator (scipy `RK45` / MATLAB `ode45` semantics) | [`integrate`] |
//! | §4.3–4.5, eqs. 4.11–4.41 | approximate linearization, dynamic feedback linearization, time-varying point stabilization | [`controllers`] |
//! | ch. 4 | the closed loop on the nonlinear vehicle, terminal singularity events | [`simulate`] |
//! | ch. 4 on eqs. 5.4–5.5 | kinematic controllers on the 6-DOF craft through an inner velocity loop (computed torque), sideslip | [`simulate_dynamic`], [`controllers::VelocityLoop`] |
//! | ch. 6 | disturbances and input uncertainty θ (bias, sinusoid, band-limited random) | [`disturbance`] |
//! | §5.2, §6.1–6.2, eqs. 5.23–5.39, 6.5–6.64 | backstepping, Lyapunov redesign, robust backstepping | [`controllers`] |
//! | — (Fossen 2021, ch. 12) | paths through waypoints, surveys, LOS / ILOS / ALOS guidance | [`guidance`] |
//! | ch. 6 | Monte Carlo studies (parallel, deterministic per seed) | [`monte_carlo`] |
//! | — | many runs at once, one sequential run per thread | [`parallel`] |
//! | — | scenario files (TOML) and the book's scenarios | [`scenario`] |
//! | — | sine, cosine and arctangent within 1 ulp, fast, one or many at a time (the hot paths' trigonometry) | [`trig`] |
//!
//! ## Conventions
//!
//! * World frame: North–East–Down, z points down into the water (book §3.1.1).
//! * Configuration of the AUV: `q = [x, y, z, φ, θ, ψ]` (roll, pitch, yaw), with
//!   `R = Rz(ψ)·Ry(θ)·Rx(φ)` mapping body coordinates to world coordinates.
//! * Kinematic inputs: `v = [v_x, ω_x, ω_y, ω_z]` (forward speed and body angular rates).
//! * Every fallible function returns [`Result`] with a typed [`Error`]; nothing here panics on
//!   bad input, and nothing returns a silent NaN.

pub mod analysis;
pub mod controllers;
pub mod disturbance;
pub mod error;
pub mod geometry;
pub mod guidance;
pub mod integrate;
pub mod models;
pub mod monte_carlo;
pub mod parallel;
pub mod reference;
pub mod scalar;
pub mod scenario;
mod simd;
pub mod simulate;
pub mod simulate_dynamic;
pub mod stepping;
pub mod transforms;
pub mod trig;

pub use error::{DomainError, Error, SINGULARITY_TOL, SingularityError, SingularityKind};
pub use integrate::Failed;

/// The crate's result type.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// The README's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
