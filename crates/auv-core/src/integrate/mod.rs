//! Adaptive Dormand–Prince 5(4) integration with the semantics of scipy's
//! `solve_ivp(method="RK45")` and MATLAB's `ode45`.

mod error;

pub use error::IntegrationError;
