//! numpy arrays in and out of the core's maps over a batch of rows, with the GIL released for
//! large batches; the core shares a large batch over the cores
//! ([`auv_core::transforms::rows::in_ranges`]).
//!
//! The loop stops at the first failing row and reports its index. A row whose result is not
//! finite (a float64 overflow, e.g. `to_power` of components near 1e308) is reported as well,
//! so no NaN or infinity ever reaches Python.

use auv_core::transforms::rows::{RowFailure, in_ranges};
use nalgebra::SVector;
use numpy::ndarray::IxDyn;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{float64_array, python_shape};
use crate::errors::PyAuvErr;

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

/// `result` as a row's outcome: a core error, or a non-finite result. (The batch maps of
/// [`auv_core::transforms::rows`] check their results themselves.)
#[inline(always)]
fn checked<const M: usize>(
    map: &'static str,
    result: auv_core::Result<SVector<f64, M>>,
) -> Result<SVector<f64, M>, RowError> {
    match result {
        // A fold, not `all`: no branch per component.
        Ok(out) if out.iter().fold(true, |ok, v| ok & v.is_finite()) => Ok(out),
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

/// A C-contiguous float64 argument of shape `(N,)` or `(rows, N)`, read in place (no copy).
pub(crate) struct Contiguous<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    rows: usize,
    batched: bool,
}

/// `obj` (the argument called `name`) as a [`Contiguous`] batch of `N`-vectors, or `None` when
/// it is of another layout or shape: the caller then takes the general path of
/// [`rows`](crate::convert::rows), which reads any layout and reports every shape error.
///
/// # Errors
/// Those of [`float64_array`] (a non-numeric argument), exactly as `rows` raises them.
pub(crate) fn contiguous<'py, const N: usize>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Option<Contiguous<'py>>> {
    let array = float64_array(obj, name)?;
    let Ok(array) = array.try_readonly() else {
        return Ok(None);
    };
    if !array.is_c_contiguous() {
        return Ok(None);
    }
    let (rows, batched) = match *array.shape() {
        [n] if n == N => (1, false),
        [rows, n] if n == N => (rows, true),
        _ => return Ok(None),
    };
    Ok(Some(Contiguous {
        array,
        rows,
        batched,
    }))
}

/// The input slice of `c` (of `rows × N` values).
fn input_slice<'a, const N: usize>(c: &'a Contiguous<'_>) -> PyResult<&'a [f64]> {
    match c.array.as_slice() {
        Ok(s) if s.len() == c.rows * N => Ok(s),
        _ => Err(PyValueError::new_err(
            "internal: the array is not contiguous",
        )),
    }
}

/// The array for the result, of shape `(rows, M)` (`(M,)` for one vector): a new float64
/// array, or the caller's `out` once checked ([`out_array`]).
///
/// # Errors
/// Those of [`out_array`].
fn output<'py>(
    py: Python<'py>,
    rows: usize,
    m: usize,
    batched: bool,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let dims: &[usize] = if batched { &[rows, m] } else { &[m] };
    match out {
        None => Ok(PyArrayDyn::zeros(py, IxDyn(dims), false)),
        Some(out) => out_array(out, dims),
    }
}

/// `out` as the array for a result of shape `dims`: a float64 numpy array of that shape,
/// C-contiguous and writeable (numpy's own `out=` casts and takes any layout; this one writes
/// the rows in place, as the map computes them).
///
/// # Errors
/// `TypeError` for anything but a float64 numpy array, `ValueError` for another shape or a
/// layout that is not C-contiguous (a read-only `out` fails in [`writeable`]).
pub(crate) fn out_array<'py>(
    out: &Bound<'py, PyAny>,
    dims: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let array = out.cast::<PyArrayDyn<f64>>().map_err(|_| {
        let what = out.getattr("dtype").map_or_else(
            |_| format!("a {}", out.get_type()),
            |d| format!("an array of dtype {d}"),
        );
        PyTypeError::new_err(format!("out must be a numpy array of float64, got {what}"))
    })?;
    if array.shape() != dims {
        return Err(PyValueError::new_err(format!(
            "out has shape {}, the result has shape {}",
            python_shape(array.shape()),
            python_shape(dims)
        )));
    }
    if !array.is_c_contiguous() {
        return Err(PyValueError::new_err(
            "out must be C-contiguous (numpy.ascontiguousarray, or a new numpy.empty)",
        ));
    }
    Ok(array.clone())
}

/// `out`'s contents, writeable, for the duration of the map.
///
/// # Errors
/// `ValueError` when `out` is read-only or shares memory with an input still being read.
fn writeable<'py>(
    out: &Bound<'py, PyArrayDyn<f64>>,
) -> PyResult<numpy::PyReadwriteArrayDyn<'py, f64>> {
    out.try_readwrite().map_err(|e| match e {
        numpy::BorrowError::NotWriteable => PyValueError::new_err("out is read-only"),
        _ => PyValueError::new_err(
            "out shares memory with an input; pass a separate array (or none, for a new one)",
        ),
    })
}

/// `rows` as the result array: a new one, or written into the caller's `out` (checked by
/// [`out_array`]); `batched` gives shape `(len, N)`, else `(N,)`.
///
/// # Errors
/// Those of [`out_array`] and [`writeable`].
pub(crate) fn to_output<'py, const N: usize>(
    py: Python<'py>,
    rows: &[SVector<f64, N>],
    batched: bool,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let Some(out) = out else {
        return crate::convert::to_numpy(py, rows, batched);
    };
    let dims: &[usize] = if batched { &[rows.len(), N] } else { &[N] };
    let array = out_array(out, dims)?;
    {
        let mut w = writeable(&array)?;
        let y = w
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("internal: out is not contiguous"))?;
        for (o, r) in y.chunks_exact_mut(N).zip(rows) {
            o.copy_from_slice(r.as_slice());
        }
    }
    Ok(array.into_any())
}

/// A core map over the rows of a row-major buffer, `N` values a row in and `M` out.
pub(crate) trait RowMap<const N: usize, const M: usize>: Send + Sync {
    /// Writes the result of each row of `x` into the same row of `y`, in row order, up to the
    /// first failing row, which it returns (its index in `x`, and why; `map` is the Python name
    /// of the map, for the message).
    fn write(&self, map: &'static str, x: &[f64], y: &mut [f64]) -> Result<(), (usize, RowError)>;
}

/// [`RowMap`] of two row-major buffers read in step (`N` and `M` values a row, `K` out).
pub(crate) trait RowPairMap<const N: usize, const M: usize, const K: usize>:
    Send + Sync
{
    /// [`RowMap::write`] of the pairs of rows of `a` and `b`.
    fn write(
        &self,
        map: &'static str,
        a: &[f64],
        b: &[f64],
        y: &mut [f64],
    ) -> Result<(), (usize, RowError)>;
}

/// A one-state map of the core applied row by row.
pub(crate) struct EachRow<F>(pub(crate) F);

impl<const N: usize, const M: usize, F> RowMap<N, M> for EachRow<F>
where
    F: Fn(&SVector<f64, N>) -> auv_core::Result<SVector<f64, M>> + Send + Sync,
{
    #[inline]
    fn write(&self, map: &'static str, x: &[f64], y: &mut [f64]) -> Result<(), (usize, RowError)> {
        for (i, (r, o)) in x.chunks_exact(N).zip(y.chunks_exact_mut(M)).enumerate() {
            let r = checked(map, (self.0)(&SVector::from_column_slice(r))).map_err(|e| (i, e))?;
            o.copy_from_slice(r.as_slice());
        }
        Ok(())
    }
}

impl<const N: usize, const M: usize, const K: usize, F> RowPairMap<N, M, K> for EachRow<F>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, M>) -> auv_core::Result<SVector<f64, K>> + Send + Sync,
{
    #[inline]
    fn write(
        &self,
        map: &'static str,
        a: &[f64],
        b: &[f64],
        y: &mut [f64],
    ) -> Result<(), (usize, RowError)> {
        let rows = a.chunks_exact(N).zip(b.chunks_exact(M));
        for (i, ((p, q), o)) in rows.zip(y.chunks_exact_mut(K)).enumerate() {
            let (p, q) = (SVector::from_column_slice(p), SVector::from_column_slice(q));
            let r = checked(map, (self.0)(&p, &q)).map_err(|e| (i, e))?;
            o.copy_from_slice(r.as_slice());
        }
        Ok(())
    }
}

/// A batch map of the core from rows of 6 values to rows of 6 ([`auv_core::transforms::rows`]:
/// the trigonometry of a block of rows evaluated together), e.g.
/// `BatchRows(rows::to_chained_into)`.
pub(crate) struct BatchRows(pub(crate) fn(&[f64], &mut [f64]) -> RowsOutcome);

/// What a batch map of the core returns.
type RowsOutcome = Result<(), RowFailure>;

/// [`BatchRows`] of two row-major buffers read in step, rows of 6 and 4 values to rows of 4,
/// e.g. `BatchRowPairs(rows::chained_inputs_into)`.
pub(crate) struct BatchRowPairs(pub(crate) fn(&[f64], &[f64], &mut [f64]) -> RowsOutcome);

/// A failed row of a batch map of the core, as a row's outcome here: those maps check their
/// results themselves, so an error is always the core's.
fn core_row(f: RowFailure) -> (usize, RowError) {
    (f.row, RowError::Core(f.error))
}

impl RowMap<6, 6> for BatchRows {
    #[inline]
    fn write(&self, _: &'static str, x: &[f64], y: &mut [f64]) -> Result<(), (usize, RowError)> {
        (self.0)(x, y).map_err(core_row)
    }
}

impl RowPairMap<6, 4, 4> for BatchRowPairs {
    #[inline]
    fn write(
        &self,
        _: &'static str,
        a: &[f64],
        b: &[f64],
        y: &mut [f64],
    ) -> Result<(), (usize, RowError)> {
        (self.0)(a, b, y).map_err(core_row)
    }
}

/// [`map_rows`] on a contiguous argument, written straight into a new numpy array: no
/// intermediate vectors, the map monomorphized into the row loop (no indirect call), the GIL
/// released from [`DETACH_ROWS`] rows, a large batch shared over the cores by the core's
/// [`in_ranges`]. The error is the first failing row's, as in [`map_rows`].
///
/// # Errors
/// The first failing row, as a Python exception.
pub(crate) fn map_contiguous<'py, const N: usize, const M: usize, F: RowMap<N, M>>(
    py: Python<'py>,
    map: &'static str,
    input: &Contiguous<'py>,
    f: F,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let x = input_slice::<N>(input)?;
    let out = output(py, input.rows, M, input.batched, out)?;
    fill(py, &out, input.batched, x, N, M, |x, y, _| {
        f.write(map, x, y)
    })?;
    Ok(out.into_any())
}

/// [`map_row_pairs`] on two contiguous arguments with the same number of rows (see
/// [`map_contiguous`]); `None` when they do not pair up (the caller then takes the general
/// path, which reports the mismatch).
///
/// # Errors
/// The first failing row, as a Python exception.
pub(crate) fn map_contiguous_pairs<
    'py,
    const N: usize,
    const M: usize,
    const K: usize,
    F: RowPairMap<N, M, K>,
>(
    py: Python<'py>,
    map: &'static str,
    a: &Contiguous<'py>,
    b: &Contiguous<'py>,
    f: F,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    if a.batched != b.batched || a.rows != b.rows {
        return Ok(None);
    }
    let (xa, xb) = (input_slice::<N>(a)?, input_slice::<M>(b)?);
    let out = output(py, a.rows, K, a.batched, out)?;
    fill(py, &out, a.batched, xa, N, K, |xa, y, first| {
        f.write(map, xa, xb.get(first * M..).unwrap_or_default(), y)
    })?;
    Ok(Some(out.into_any()))
}

/// Writes the rows of `out` by `write(x_range, y_range, first_row)` over the [`in_ranges`]
/// ranges of the rows of `x` (`n_in` values a row; `n_out` out), the GIL released from
/// [`DETACH_ROWS`] rows.
///
/// # Errors
/// [`writeable`]'s, and the first failing row, as a Python exception.
fn fill<'py>(
    py: Python<'py>,
    out: &Bound<'py, PyArrayDyn<f64>>,
    batched: bool,
    x: &[f64],
    n_in: usize,
    n_out: usize,
    write: impl Fn(&[f64], &mut [f64], usize) -> Result<(), (usize, RowError)> + Sync + Send,
) -> PyResult<()> {
    let rows = x.len() / n_in;
    let mut w = writeable(out)?;
    let y = w
        .as_slice_mut()
        .map_err(|_| PyValueError::new_err("internal: a new array is not contiguous"))?;
    run(py, rows, move || in_ranges(x, n_in, y, n_out, write))
        .map_err(|(i, error)| PyAuvErr::from(at(i, batched, error)))?;
    Ok(())
}
