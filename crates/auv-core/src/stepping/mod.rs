//! Runs advanced one interval at a time under actions chosen outside the closed loop: the
//! plants of learning environments (the Python module's `auv.gym`).
//!
//! A step holds the action over the interval and integrates the plant with the RK45 solver
//! ([`crate::integrate`]), so a step is as accurate as a closed-loop run at the same
//! tolerances, and the same state, action and interval give the same next state bit for bit.
//! A batch of steps ([`PathTask::step_many`]) is one call over many vehicles.
//!
//! * [`path`]: the actuated REMUS 100 following a `[mission]` path ([`PathTask`]): actions are
//!   the shaft-speed and fin-angle commands, the observation is the path following's, and the
//!   mission's own line-of-sight guidance, velocity loop and allocation give the baseline
//!   action;
//! * [`kinematic`]: the book's kinematic vehicle ([`KinematicTask`]) under body or chained
//!   inputs, tracking the scenario's reference or stabilizing at the origin, with its static
//!   chapter-4 law as the baseline.

pub mod kinematic;
pub mod path;

pub use kinematic::{Inputs, KinematicBaseline, KinematicTask};
pub use path::{PATH_STATE, PathObservation, PathStep, PathTask};

/// `solve` for one step: no output times and no dense output (a step needs its end only).
fn step_options(solve: crate::integrate::SolveOptions) -> crate::integrate::SolveOptions {
    crate::integrate::SolveOptions {
        t_eval: None,
        dense_output: false,
        ..solve
    }
}
