//! Row-by-row application of a core map to a batch, with the GIL released for large batches.
//!
//! The loop stops at the first failing row and reports its index. A row whose result is not
//! finite (a float64 overflow, e.g. `to_power` of components near 1e308) is reported as well,
//! so no NaN or infinity ever reaches Python.

use nalgebra::SVector;
use pyo3::prelude::*;

/// Batches with at least this many rows are computed with the GIL released.
const DETACH_ROWS: usize = 256;

/// Why a row of a batch failed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RowError {
    /// The core map returned an error.
    Core(auv_core::Error),
    /// The core map returned a non-finite result (overflow of float64) for finite input.
    NonFinite {
        /// The Python name of the map, e.g. `"to_power"`.
        map: &'static str,
        /// The result that was computed.
        output: Vec<f64>,
    },
}

/// A failed row of a batch: which row, and why.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BatchError {
    /// Index of the failing row; `None` when the argument was a single vector.
    pub(crate) index: Option<usize>,
    /// What went wrong.
    pub(crate) error: RowError,
}

/// Applies `f` to every row of `rows`, stopping at the first failure.
///
/// `batched` only decides whether a failure carries a row index.
pub(crate) fn map_rows<const N: usize, const M: usize>(
    py: Python<'_>,
    map: &'static str,
    rows: &[SVector<f64, N>],
    batched: bool,
    f: fn(&SVector<f64, N>) -> auv_core::Result<SVector<f64, M>>,
) -> Result<Vec<SVector<f64, M>>, BatchError> {
    run(py, rows.len(), || {
        rows.iter()
            .enumerate()
            .map(|(i, r)| checked(map, f(r)).map_err(|error| at(i, batched, error)))
            .collect()
    })
}

/// Applies `f` to every pair of rows of `a` and `b` (of equal length), stopping at the first
/// failure.
pub(crate) fn map_row_pairs<const N: usize, const M: usize, const K: usize>(
    py: Python<'_>,
    map: &'static str,
    a: &[SVector<f64, N>],
    b: &[SVector<f64, M>],
    batched: bool,
    f: fn(&SVector<f64, N>, &SVector<f64, M>) -> auv_core::Result<SVector<f64, K>>,
) -> Result<Vec<SVector<f64, K>>, BatchError> {
    run(py, a.len(), || {
        a.iter()
            .zip(b)
            .enumerate()
            .map(|(i, (x, y))| checked(map, f(x, y)).map_err(|error| at(i, batched, error)))
            .collect()
    })
}

/// Runs `work`, with the GIL released when there are at least [`DETACH_ROWS`] rows.
fn run<T, F>(py: Python<'_>, n: usize, work: F) -> T
where
    F: FnOnce() -> T + Send,
    T: Send,
{
    if n >= DETACH_ROWS {
        py.detach(work)
    } else {
        work()
    }
}

fn checked<const M: usize>(
    map: &'static str,
    result: auv_core::Result<SVector<f64, M>>,
) -> Result<SVector<f64, M>, RowError> {
    match result {
        Ok(out) if out.iter().all(|v| v.is_finite()) => Ok(out),
        Ok(out) => Err(RowError::NonFinite {
            map,
            output: out.iter().copied().collect(),
        }),
        Err(e) => Err(RowError::Core(e)),
    }
}

fn at(i: usize, batched: bool, error: RowError) -> BatchError {
    BatchError {
        index: batched.then_some(i),
        error,
    }
}
