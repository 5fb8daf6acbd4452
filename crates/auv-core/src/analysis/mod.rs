//! Nonlinear controllability analysis (book §3.2): Lie brackets with exact derivatives, the
//! Lie-algebra rank condition and the linearization about a reference trajectory.

mod controllability;
mod lie_bracket;

pub use controllability::{
    ControllabilityReport, Linearization, MAX_BRACKET_LENGTH, RankReport, controllability,
    lie_algebra_rank, linearize,
};
pub use lie_bracket::{
    Bracket, InputCombination, InputField, VectorField, directional_derivative, jacobian,
};
