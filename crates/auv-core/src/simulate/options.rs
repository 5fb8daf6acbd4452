//! [`SimulationOptions`]: the settings of a closed-loop run.

use super::Interrupt;
use crate::integrate::SolveOptions;
use crate::{Error, Result};

/// Options of a closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOptions {
    /// Integrator settings (`rtol`, `atol`, `t_eval` = the output grid, `max_step`, …).
    pub solve: SolveOptions,
    /// Distance to a singular set at which a run stops (default `1e-6`): the terminal events
    /// fire when `cos ψ cos θ`, `(1 + tr R)/4`, `|u_d1|` or a controller's singularity
    /// indicator (e.g. `|ζ₁|`) fall to it.
    pub singularity_margin: f64,
    /// Asked every [`KEEP_GOING_EVERY`](crate::integrate::KEEP_GOING_EVERY) accepted steps
    /// whether to stop the run (default: never). When it says yes the run ends with
    /// [`IntegrationError::Interrupted`](crate::integrate::IntegrationError::Interrupted) and
    /// the samples computed so far, even if its step size has collapsed and no sample is due:
    /// how the command-line tool and the Python module honour Ctrl-C.
    pub interrupt: Option<Interrupt>,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            solve: SolveOptions::default(),
            singularity_margin: 1e-6,
            interrupt: None,
        }
    }
}

/// [`SimulationOptions::singularity_margin`] must be in (0, 0.5).
pub(crate) fn check_margin(margin: f64) -> Result<()> {
    if margin.is_finite() && margin > 0.0 && margin < 0.5 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "singularity_margin",
            value: margin,
            reason: "must be in (0, 0.5)",
        })
    }
}
