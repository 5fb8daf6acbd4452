//! numpy ↔ fixed-size nalgebra vectors, with the shape and type checks of the Python API.
//!
//! An argument is accepted when numpy can read it as a real numeric array (any float, int or
//! bool dtype, any memory layout: strided views and Fortran order are read through ndarray
//! views, never through `as_slice`). Its shape must be `(N,)` (one vector) or `(rows, N)` (a
//! batch). Anything else raises at the boundary:
//!
//! * a non-numeric argument (strings, objects, complex numbers) → `TypeError`;
//! * a wrong shape → `ValueError` naming the argument and the expected shape.
//!
//! Non-finite values are left to `auv-core`, which rejects them with
//! `Error::InvalidParameter` (→ `ValueError`).

use nalgebra::SVector;
use numpy::{
    PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyList, PyTuple};

/// One vector or a batch of vectors read from a Python argument.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Rows<const N: usize> {
    /// The vectors, one per row (exactly one when not `batched`).
    pub(crate) rows: Vec<SVector<f64, N>>,
    /// Whether the argument was a batch of shape `(rows, N)` rather than one vector `(N,)`.
    pub(crate) batched: bool,
}

impl<const N: usize> Rows<N> {
    /// The shape of the argument as Python writes it: `(N,)` or `(rows, N)`.
    pub(crate) fn shape(&self) -> String {
        if self.batched {
            format!("({}, {N})", self.rows.len())
        } else {
            format!("({N},)")
        }
    }
}

/// Reads `obj` (the argument called `name`) as one `N`-vector or a batch of them.
///
/// # Errors
/// `TypeError` when `obj` is not a real numeric array-like; `ValueError` when its shape is
/// neither `(N,)` nor `(rows, N)`, or when numpy cannot form an array (ragged lists).
pub(crate) fn rows<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Rows<N>> {
    let array = float64_array(obj, name)?;
    let readonly = array
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: cannot read the array ({e})")))?;
    let view = readonly.as_array();
    let shape = view.shape();
    let wrong_shape = || {
        PyValueError::new_err(format!(
            "{name} must have shape ({N},) or (N, {N}), got shape {}",
            python_shape(shape)
        ))
    };
    match *shape {
        [n] if n == N => Ok(Rows {
            rows: vec![SVector::from_iterator(view.iter().copied())],
            batched: false,
        }),
        [_, n] if n == N => Ok(Rows {
            rows: view
                .outer_iter()
                .map(|row| SVector::from_iterator(row.iter().copied()))
                .collect(),
            batched: true,
        }),
        _ => Err(wrong_shape()),
    }
}

/// Reads the pair `(a, b)` of a two-argument map: both single vectors, or two batches with the
/// same number of rows.
///
/// # Errors
/// Those of [`rows`], and `ValueError` when the two arguments do not pair up.
pub(crate) fn row_pairs<const N: usize, const M: usize>(
    a: &Bound<'_, PyAny>,
    a_name: &str,
    b: &Bound<'_, PyAny>,
    b_name: &str,
) -> PyResult<(Rows<N>, Rows<M>)> {
    let ra = rows::<N>(a, a_name)?;
    let rb = rows::<M>(b, b_name)?;
    if ra.batched != rb.batched || ra.rows.len() != rb.rows.len() {
        return Err(PyValueError::new_err(format!(
            "{a_name} and {b_name} must have shapes ({N},) and ({M},), or (N, {N}) and (N, {M}) \
             with the same N; got {a_name} of shape {} and {b_name} of shape {}",
            ra.shape(),
            rb.shape()
        )));
    }
    Ok((ra, rb))
}

/// The numpy array of `rows`: shape `(N,)` when not batched, `(rows, N)` otherwise.
///
/// # Errors
/// Only if numpy fails to allocate.
pub(crate) fn to_numpy<'py, const N: usize>(
    py: Python<'py>,
    rows: &[SVector<f64, N>],
    batched: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    let array = PyArray1::from_vec(py, flat);
    if batched {
        Ok(array.reshape([rows.len(), N])?.into_any())
    } else {
        Ok(array.into_any())
    }
}

/// `obj` as a float64 numpy array, refusing non-numeric dtypes with `TypeError`.
pub(crate) fn float64_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(array.clone());
    }
    let py = obj.py();
    let numpy = py.import("numpy")?;
    let raw = numpy.call_method1("asarray", (obj,)).map_err(|e| {
        if e.is_instance_of::<PyValueError>(py) {
            PyValueError::new_err(format!(
                "{name} is not a regular numeric array: {}",
                e.value(py)
            ))
        } else {
            e
        }
    })?;
    let raw = raw.cast_into::<PyUntypedArray>().map_err(|e| {
        PyTypeError::new_err(format!(
            "{name} must be a numpy array-like, numpy.asarray returned {}",
            e.into_inner().get_type()
        ))
    })?;
    let dtype = raw.dtype();
    // bool, signed and unsigned integers, floats; not complex, strings, objects, dates.
    if !matches!(dtype.kind(), b'b' | b'i' | b'u' | b'f') {
        return Err(PyTypeError::new_err(format!(
            "{name} must be a real numeric array-like, got an array of dtype {dtype}"
        )));
    }
    let converted = raw.call_method1("astype", ("float64",))?;
    Ok(converted.cast_into::<PyArrayDyn<f64>>()?)
}

/// `(3, 5)`, `(5,)` or `()`, as Python prints a shape.
pub(crate) fn python_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// Reads `obj` (the argument called `name`) as one vector of any length: shape `(n,)`.
///
/// # Errors
/// As [`rows`]: `TypeError` for a non-numeric argument, `ValueError` for another shape.
pub(crate) fn vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    if let Some(v) = list_of_floats(obj) {
        return Ok(v);
    }
    let array = float64_array(obj, name)?;
    let readonly = array
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: cannot read the array ({e})")))?;
    let view = readonly.as_array();
    match view.shape() {
        [_] => Ok(view.iter().copied().collect()),
        shape => Err(PyValueError::new_err(format!(
            "{name} must be one-dimensional, got shape {}",
            python_shape(shape)
        ))),
    }
}

/// The values of `obj` when it is a list or tuple of Python floats (exactly `float`, no
/// subclass), read without numpy: what `numpy.asarray(obj).astype("float64")` gives, without
/// the cost of a numpy call (for the `t_eval` of an `auv.simulate` call, or the list a Python
/// `fun(t, y)` returns to `auv.integrate`). `None` for anything else, which takes the numpy
/// path.
fn list_of_floats(obj: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    let float = |item: Bound<'_, PyAny>| Some(item.cast_exact::<PyFloat>().ok()?.value());
    if let Ok(list) = obj.cast_exact::<PyList>() {
        list.iter().map(float).collect()
    } else {
        obj.cast_exact::<PyTuple>()
            .ok()?
            .iter()
            .map(float)
            .collect()
    }
}

/// Reads `obj` as a vector of exactly `n` components (shape `(n,)`).
///
/// # Errors
/// Those of [`vector`], and `ValueError` for another length.
pub(crate) fn vector_of_len(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let v = vector(obj, name)?;
    if v.len() == n {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "{name} must have shape ({n},), got shape ({},)",
            v.len()
        )))
    }
}

/// An `(n, m)` float64 array whose column `j` is `columns[j]` (scipy's layout of `y`: one
/// column per time).
pub(crate) fn columns_to_numpy<'py, C: AsRef<[f64]>>(
    py: Python<'py>,
    columns: &[C],
    n: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let m = columns.len();
    let mut flat = vec![0.0; n * m];
    for (j, c) in columns.iter().enumerate() {
        for (i, &v) in c.as_ref().iter().enumerate() {
            flat[i * m + j] = v;
        }
    }
    Ok(PyArray1::from_vec(py, flat).reshape([n, m])?.into_any())
}

/// Reads `obj` as one `R × C` matrix (shape `(R, C)`) or a stack of them (`(n, R, C)`),
/// returning the matrices and whether it was a stack.
///
/// # Errors
/// As [`rows`]: `TypeError` for a non-numeric argument, `ValueError` for another shape.
pub(crate) fn matrices<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<(Vec<nalgebra::SMatrix<f64, R, C>>, bool)> {
    let array = float64_array(obj, name)?;
    let readonly = array
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: cannot read the array ({e})")))?;
    let view = readonly.as_array();
    let matrix = |m: numpy::ndarray::ArrayViewD<'_, f64>| {
        nalgebra::SMatrix::<f64, R, C>::from_fn(|i, j| m[[i, j]])
    };
    match *view.shape() {
        [r, c] if (r, c) == (R, C) => Ok((vec![matrix(view.view())], false)),
        [_, r, c] if (r, c) == (R, C) => Ok((
            view.outer_iter().map(|m| matrix(m.into_dyn())).collect(),
            true,
        )),
        _ => Err(PyValueError::new_err(format!(
            "{name} must have shape ({R}, {C}) or (N, {R}, {C}), got shape {}",
            python_shape(view.shape())
        ))),
    }
}

/// The numpy array of `matrices`: shape `(R, C)` when not `stacked`, `(n, R, C)` otherwise.
///
/// # Errors
/// Only if numpy fails to allocate.
pub(crate) fn matrices_to_numpy<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    matrices: &[nalgebra::SMatrix<f64, R, C>],
    stacked: bool,
) -> PyResult<Bound<'py, PyAny>> {
    // Row-major, as numpy lays out a C-contiguous array.
    let flat: Vec<f64> = matrices
        .iter()
        .flat_map(|m| (0..R).flat_map(move |i| (0..C).map(move |j| m[(i, j)])))
        .collect();
    let array = PyArray1::from_vec(py, flat);
    if stacked {
        Ok(array.reshape([matrices.len(), R, C])?.into_any())
    } else {
        Ok(array.reshape([R, C])?.into_any())
    }
}
