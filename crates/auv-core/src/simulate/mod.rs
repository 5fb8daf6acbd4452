//! The closed loop on the nonlinear vehicle: kinematic controller + AUV kinematics + RK45.
//!
//! The integrated state is `s = [q; ζ]`: the configuration `q = [x, y, z, φ, θ, ψ]` of the
//! real vehicle and the controller's compensator `ζ` (`NC` states). At every evaluation the
//! controller sees the chained coordinates `x = T(q)` (3.23) and returns chained inputs `u`;
//! the vehicle is driven by the body inputs `v = F(q)⁻¹u` (inverse of 3.25) through
//! `q̇ = G(q)v` (3.13). Nothing is linearized or decoupled: this is the system the book's
//! MATLAB listings approximate.
//!
//! Terminal events stop a run before a singularity — `cos ψ cos θ` or `(1 + tr R)/4` falling
//! to the margin, a controller's own singular set (ζ₁ → 0), or the reference stopping
//! (`|u_d1|` → margin) — and the run returns a typed [`SingularityError`](crate::SingularityError)
//! naming it, with every sample computed up to that moment ([`Failed::partial`](crate::Failed)).
//!
//! A run is sequential: it integrates and samples on the calling thread. Parallelism goes
//! across runs ([`crate::monte_carlo`]).
//!
//! | file | what |
//! |------|------|
//! | `options.rs` | [`SimulationOptions`] |
//! | `interrupt.rs` | [`Interrupt`], a caller's request to stop a run |
//! | `output.rs` | [`Sample`], [`RunSummary`], [`Run`]: what a run produces |
//! | `closed_loop.rs` | [`ClosedLoop`]: the kinematic loop's right-hand side and samples |
//! | `events.rs` | the terminal singularity events shared by the kinematic and 6-DOF loops |
//! | `driver.rs` | the one driver of both loops: integrate, sample, turn the end into a summary |
//! | `points_ahead.rs` | reference points computed a few output times ahead of the samples |
//! | `start.rs` | the reference point and the start compensator, for both loops |
//! | `states.rs` | [`ClosedLoop::run_states`]: a run delivering its states, samples derived later |
//! | `errors.rs` | how errors met during a run are reported |
//!
//! The 6-DOF loop, its sibling, is [`crate::simulate_dynamic`].

mod closed_loop;
mod driver;
mod errors;
mod events;
mod interrupt;
mod options;
mod output;
mod points_ahead;
mod start;
mod states;

pub use closed_loop::ClosedLoop;
pub use interrupt::Interrupt;
pub use options::SimulationOptions;
pub use output::{Run, RunSummary, Sample, expected_samples};

pub(crate) use driver::{Loop, collect, drive};
pub(crate) use errors::{check_reference, failed, sample_failed, unwrap_rhs};
pub(crate) use events::TerminalEvents;
pub(crate) use output::position_error;
pub(crate) use start::{initial_compensator, reference_point};
