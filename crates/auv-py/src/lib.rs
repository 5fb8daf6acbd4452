//! The compiled part of the Python module `auv` (imported as `auv._auv`).
//!
//! This crate is a thin binding: it converts types and errors at the edge and holds no model
//! logic; everything it exposes lives in `auv-core`.

use pyo3::prelude::*;

/// The compiled extension module `auv._auv`.
#[pymodule]
#[pyo3(name = "_auv")]
mod extension {
    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}
