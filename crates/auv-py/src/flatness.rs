//! The flat outputs of §4.2 and the chained state and input, both ways
//! (`auv_core::reference::FlatOutputs`): the forward and reverse maps of `auv.control`'s
//! python-control flat system.

use auv_core::reference::FlatOutputs;
use nalgebra::{Vector4, Vector6};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::vector_of_len;
use crate::errors::to_pyerr;

type Array<'py> = Bound<'py, PyArray1<f64>>;

fn v4(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector4<f64>> {
    Ok(Vector4::from_column_slice(&vector_of_len(obj, name, 4)?))
}

/// The flat outputs `(x, y, z, x₆)`, their rates and accelerations of the chained state `x`
/// under the chained input `u` with `u̇₁ = u1_rate`, `u̇₄ = u4_rate`
/// (`FlatOutputs::from_chained`).
#[pyfunction]
pub fn flat_outputs<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    u1_rate: f64,
    u4_rate: f64,
) -> PyResult<(Array<'py>, Array<'py>, Array<'py>)> {
    let x = Vector6::from_column_slice(&vector_of_len(x, "x", 6)?);
    let f = FlatOutputs::from_chained(&x, &v4(u, "u")?, u1_rate, u4_rate)
        .map_err(|e| to_pyerr(py, e, None))?;
    Ok((
        PyArray1::from_slice(py, f.value.as_slice()),
        PyArray1::from_slice(py, f.rate.as_slice()),
        PyArray1::from_slice(py, f.accel.as_slice()),
    ))
}

/// The chained state and input of flat outputs and their two derivatives (eqs. 4.2–4.3,
/// `FlatOutputs::chained`); `SingularityError` where `ẋ = 0`.
#[pyfunction]
pub fn flat_chained<'py>(
    py: Python<'py>,
    value: &Bound<'py, PyAny>,
    rate: &Bound<'py, PyAny>,
    accel: &Bound<'py, PyAny>,
) -> PyResult<(Array<'py>, Array<'py>)> {
    let f = FlatOutputs::new(v4(value, "value")?, v4(rate, "rate")?, v4(accel, "accel")?);
    let (x, u) = f.chained().map_err(|e| to_pyerr(py, e, None))?;
    Ok((
        PyArray1::from_slice(py, x.as_slice()),
        PyArray1::from_slice(py, u.as_slice()),
    ))
}
