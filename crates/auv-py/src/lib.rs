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
//! | `batch.rs` | the row loop over a batch, GIL released |
//! | `errors.rs` | the exception tree and the one conversion of core errors |
//! | `transforms.rs` | chained form, input map, power form |
//! | `scenario.rs` | `Scenario`: TOML / dict ↔ the core's validated scenario; built-ins |
//! | `simulate.rs` | `simulate`, `simulate_many`, the run's `Result`; a Python-callable reference |
//! | `monte_carlo.rs` | `monte_carlo`: the core's parallel Monte Carlo study, metrics as arrays |
//! | `integrate.rs` | `integrate`: the core's RK45 on a Python callable, any state length |

mod batch;
mod convert;
mod errors;
mod integrate;
mod monte_carlo;
mod scenario;
mod simulate;
mod transforms;

use pyo3::prelude::*;

/// The allocator of what this extension allocates, on Linux: jemalloc (Python and numpy keep
/// their own allocators; numpy frees the columns we move into it through this one).
///
/// A `Result` of book-4.3 is 13 columns, 456 kB. With glibc's allocator they come from the top
/// of the heap, and when the previous `Result` is dropped glibc trims that memory back to the
/// kernel, so every call faulted its columns in again: 79 page faults per call, which on a
/// virtual machine cost 3.4 µs each (the EPYC machine of docs/benchmarks.md), ≈ 0.3 ms of a
/// 0.6 ms run. jemalloc keeps freed pages for reuse (for seconds, then returns them): no page
/// faults after the first call. This is what polars does for its Python module.
#[cfg(target_os = "linux")]
#[global_allocator]
static ALLOCATOR: tikv_jemallocator::Jemalloc = tikv_jemallocator::Jemalloc;

/// The number of cores this process may run on, asked once: `available_parallelism` reads the
/// affinity mask and the cgroup quota files at every call (≈ 16 µs here, as much as the whole
/// Python edge of a `simulate` call is allowed); like rayon's pool, the count is fixed at its
/// first use.
pub(crate) fn available_cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get))
}

/// The compiled extension module `auv._auv`.
#[pymodule]
#[pyo3(name = "_auv")]
mod extension {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::errors::{AuvError, IntegrationError, ScenarioError, SingularityError};
    #[pymodule_export]
    use crate::integrate::{OdeResult, OdeSolution, integrate};
    #[pymodule_export]
    use crate::monte_carlo::{MonteCarloResult, monte_carlo};
    #[pymodule_export]
    use crate::scenario::{Scenario, scenarios};
    #[pymodule_export]
    use crate::simulate::{SimResult, last_run_seconds, simulate, simulate_many};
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
