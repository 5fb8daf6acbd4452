//! The compiled part of the Python package `auv` (imported as `auv._auv`; private, the public
//! API is the Python package).
//!
//! This crate is a thin binding: it converts arrays and errors at the edge and holds no model
//! logic; everything it exposes lives in `auv-core`.
//!
//! | file | role |
//! |------|------|
//! | `lib.rs` | the single export list of the module |
//! | `convert.rs` | numpy ↔ nalgebra vectors, shape and dtype checks |
//! | `batch.rs` | numpy arrays in and out of the core's batch maps, GIL released |
//! | `errors.rs` | the exception tree and the one conversion of core errors |
//! | `transforms.rs` | chained form, input map, power form |
//! | `scenario.rs` | `Scenario`: TOML / dict ↔ the core's validated scenario; built-ins |
//! | `simulate.rs` | `simulate`, `simulate_many` |
//! | `result.rs` | the run's `Result`: arrays, `to_mcap`, pickling |
//! | `columns.rs` | a run's samples into the `Result`'s arrays |
//! | `derived.rs` | a kinematic run's states, its other columns derived when first read |
//! | `guidance.rs` | paths (waypoints, helices, surveys) and the LOS laws |
//! | `flatness.rs` | the flat outputs of §4.2 and the chained state and input, both ways |
//! | `reference.rs` | a Python callable as the core's reference trajectory |
//! | `interrupt.rs` | Ctrl-C while the GIL is released |
//! | `monte_carlo.rs` | `monte_carlo`: the core's parallel Monte Carlo study, metrics as arrays |
//! | `integrate.rs` | `integrate`: the core's RK45 on a Python callable, any state length |
//! | `analysis.rs` | Lie brackets, rank condition, linearization, Kalman rank, Gramian |

mod analysis;
mod batch;
mod columns;
mod convert;
mod derived;
mod errors;
mod flatness;
mod guidance;
mod integrate;
mod interrupt;
mod monte_carlo;
mod reference;
mod result;
mod scenario;
mod simulate;
mod stepping;
mod transforms;

use pyo3::prelude::*;

/// The allocator of what this extension allocates, on Linux: jemalloc, which keeps freed pages
/// for reuse, so the columns of one `Result` after another are not faulted in afresh from the
/// kernel (Python and numpy keep their own allocators; numpy frees the columns moved into it
/// through this one). polars does the same for its Python module; see docs/dependencies.md.
#[cfg(target_os = "linux")]
#[global_allocator]
static ALLOCATOR: tikv_jemallocator::Jemalloc = tikv_jemallocator::Jemalloc;

/// The compiled extension module `auv._auv`.
#[pymodule]
#[pyo3(name = "_auv")]
mod extension {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::analysis::{controllability, gramian, lie_algebra_rank, lie_bracket, linearize};
    #[pymodule_export]
    use crate::errors::{AuvError, IntegrationError, ScenarioError, SingularityError};
    #[pymodule_export]
    use crate::flatness::{flat_chained, flat_outputs};
    #[pymodule_export]
    use crate::guidance::{Path, los_command};
    #[pymodule_export]
    use crate::integrate::{DenseSolution, integrate};
    #[pymodule_export]
    use crate::monte_carlo::{MonteCarloResult, monte_carlo};
    #[pymodule_export]
    use crate::result::SimResult;
    #[pymodule_export]
    use crate::scenario::{Scenario, scenarios};
    #[pymodule_export]
    use crate::simulate::{simulate, simulate_many};
    #[pymodule_export]
    use crate::stepping::{KinematicTask, PathTask};
    #[pymodule_export]
    use crate::transforms::{
        body_inputs, chained_inputs, from_chained, from_power, to_chained, to_power,
    };

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("DomainError", crate::errors::domain_error_type(m.py())?)?;
        m.add(
            "SINGULARITY_KINDS",
            crate::errors::SINGULARITY_KINDS.to_vec(),
        )?;
        m.add("SINGULARITY_TOL", auv_core::SINGULARITY_TOL)?;
        Ok(())
    }
}
