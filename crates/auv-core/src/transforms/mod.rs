//! Coordinate and input transformations of the AUV kinematic model: chained form (§3.3,
//! eqs. 3.19–3.25) and power form (§4.5.2, eqs. 4.35–4.38).
//!
//! | map | forward | inverse |
//! |-----|---------|---------|
//! | state, q → chained x (3.23) | [`to_chained`] | [`from_chained`] |
//! | inputs, v → chained u (3.25) | [`chained_inputs`] | [`body_inputs`] |
//! | chained x → power p (4.37) | [`to_power`] | [`from_power`] |
//!
//! [`rows`] has the chained form and its input maps over many states at once (a batch's
//! trigonometry evaluated together).

pub mod chained_form;
pub mod chained_input;
pub mod power_form;
pub mod rows;

pub use chained_form::{ChainedSystem, chained_dynamics, from_chained, to_chained};
pub use chained_input::{body_inputs, chained_inputs, input_matrix, inverse_input_matrix};
pub use power_form::{PowerSystem, from_power, power_dynamics, to_power};
