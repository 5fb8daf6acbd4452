//! Scenarios: a complete, validated description of one closed-loop run, read from TOML.
//!
//! A scenario names the model, the reference trajectory, the controller and its gains, the
//! initial state, the time span and output grid, the integrator tolerances and an optional
//! disturbance. The book's simulations ship as scenario files in `examples/scenarios/`;
//! the CLI and the Python module read the same files.
//!
//! ```toml
//! name = "book-4.3-approximate-linearization"
//!
//! [reference]
//! kind = "sinusoid"
//! amplitude = 1.0
//! omega = 3.141592653589793
//! origin = [0.0, 0.0, 1.0]
//!
//! [controller]
//! kind = "approximate-linearization"
//! poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]
//!
//! [initial]
//! chained = [1.0, 3.141592653589793, 2.0, 0.0, 3.0, 0.0]
//!
//! [time]
//! end = 10.0
//! step = 0.01
//! ```
//!
//! Unknown keys, missing keys and invalid values are rejected with a [`ScenarioError`] naming
//! the file, line and key.

mod build;
mod build_reference;
mod build_remus100;
mod builtin;
mod error;
mod load;
pub mod mission;
mod run;
mod run_guided;
pub mod schema;
mod speed_bounds;
mod states;
mod tasks;

pub use builtin::BUILTIN;
pub use error::ScenarioError;
pub use run::{
    DynamicState, GuidanceState, MAX_COMPENSATOR, RunOverrides, ScenarioRun, ScenarioSample,
};
pub use schema::ScenarioSpec;
pub use tasks::KinematicStart;

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    spec: ScenarioSpec,
    source: Option<String>,
}

impl Scenario {
    /// The scenario's description.
    #[must_use]
    pub const fn spec(&self) -> &ScenarioSpec {
        &self.spec
    }

    /// The scenario's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// Whether the controller tracks a reference trajectory (chapter 4's approximate and
    /// dynamic feedback linearizations, with or without their chapter-6 redesign); a point
    /// stabilizer, backstepping and line-of-sight guidance do not, and their samples have no
    /// reference point.
    #[must_use]
    pub const fn tracks_reference(&self) -> bool {
        use schema::ControllerSpec as C;
        matches!(
            self.spec.controller,
            C::ApproximateLinearization { .. } | C::DynamicFeedbackLinearization { .. }
        )
    }

    /// The initial configuration `q₀`, whichever coordinates the file gives it in.
    ///
    /// # Errors
    /// Cannot occur for a validated scenario (kept typed for scenarios built in code).
    pub fn initial_configuration(&self) -> crate::Result<nalgebra::Vector6<f64>> {
        self.build().map(|b| b.q0).map_err(crate::Error::Scenario)
    }

    /// The same scenario without its robust terms (`redesign`, `matched`, `unmatched`): the
    /// nominal controller under the same uncertainty, for comparisons.
    #[must_use]
    pub fn nominal(&self) -> Self {
        use schema::ControllerSpec as C;
        let mut spec = self.spec.clone();
        match &mut spec.controller {
            C::DynamicFeedbackLinearization { redesign, .. }
            | C::TimeVaryingPointStabilization { redesign, .. } => *redesign = None,
            C::Backstepping {
                matched, unmatched, ..
            } => {
                *matched = None;
                *unmatched = None;
            }
            C::ApproximateLinearization { .. } | C::LineOfSight(_) => {}
        }
        spec.name = format!("{}-nominal", spec.name);
        Self { spec, source: None }
    }
}
