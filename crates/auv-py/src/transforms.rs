//! Wrappers of `auv_core::transforms`: chained form (3.23), its input map (3.25) and the power
//! form (4.37), each on one vector or a batch of rows. No logic lives here; see
//! [`convert`](crate::convert) for the argument checks and [`batch`](crate::batch) for the loop.
//!
//! A C-contiguous float64 argument (the usual numpy array) is read in place and the result
//! written straight into the new array ([`batch::map_contiguous`]; the chained form, its
//! inverse and its input maps through [`auv_core::transforms::rows`], which evaluates the
//! trigonometry of a block of rows together); any other layout goes
//! through the general conversion of [`convert::rows`](crate::convert::rows).

use auv_core::transforms;
use pyo3::prelude::*;

use crate::batch::{
    self, BodyInputsRows, ChainedInputsRows, EachRow, FromChainedRows, ToChainedRows,
    map_row_pairs, map_rows,
};
use crate::convert::{row_pairs, rows, to_numpy};
use crate::errors::PyAuvErr;

/// Chained coordinates x = T(q) of q = [x, y, z, roll, pitch, yaw] (eq. 3.23).
///
/// q has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
pub fn to_chained<'py>(py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(q, "q")? {
        return batch::map_contiguous(py, "to_chained", &c, ToChainedRows);
    }
    let q = rows::<6>(q, "q")?;
    let x = map_rows(py, "to_chained", &q.rows, q.batched, transforms::to_chained)
        .map_err(PyAuvErr::from)?;
    to_numpy(py, &x, q.batched)
}

/// Configuration q = T⁻¹(x) of chained coordinates x (the exact inverse of eq. 3.23).
///
/// x has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
pub fn from_chained<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(x, "x")? {
        return batch::map_contiguous(py, "from_chained", &c, FromChainedRows);
    }
    let x = rows::<6>(x, "x")?;
    let q = map_rows(
        py,
        "from_chained",
        &x.rows,
        x.batched,
        transforms::from_chained,
    )
    .map_err(PyAuvErr::from)?;
    to_numpy(py, &q, x.batched)
}

/// Chained inputs u = F(q) v of body inputs v = [v_x, ω_x, ω_y, ω_z] (eq. 3.25).
///
/// q has shape (6,) and v (4,), or q (N, 6) and v (N, 4); u has the shape of v.
#[pyfunction]
pub fn chained_inputs<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    // In the order of `row_pairs`: q is read (and may fail) before v.
    if let Some(ca) = batch::contiguous::<6>(q, "q")?
        && let Some(cb) = batch::contiguous::<4>(v, "v")?
        && let Some(out) =
            batch::map_contiguous_pairs(py, "chained_inputs", &ca, &cb, ChainedInputsRows)?
    {
        return Ok(out);
    }
    let (q, v) = row_pairs::<6, 4>(q, "q", v, "v")?;
    let u = map_row_pairs(
        py,
        "chained_inputs",
        &q.rows,
        &v.rows,
        q.batched,
        transforms::chained_inputs,
    )
    .map_err(PyAuvErr::from)?;
    to_numpy(py, &u, q.batched)
}

/// Body inputs v = F(q)⁻¹ u producing chained inputs u (the inverse of eq. 3.25).
///
/// q has shape (6,) and u (4,), or q (N, 6) and u (N, 4); v has the shape of u.
#[pyfunction]
pub fn body_inputs<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    // In the order of `row_pairs`: q is read (and may fail) before u.
    if let Some(ca) = batch::contiguous::<6>(q, "q")?
        && let Some(cb) = batch::contiguous::<4>(u, "u")?
        && let Some(out) = batch::map_contiguous_pairs(py, "body_inputs", &ca, &cb, BodyInputsRows)?
    {
        return Ok(out);
    }
    let (q, u) = row_pairs::<6, 4>(q, "q", u, "u")?;
    let v = map_row_pairs(
        py,
        "body_inputs",
        &q.rows,
        &u.rows,
        q.batched,
        transforms::body_inputs,
    )
    .map_err(PyAuvErr::from)?;
    to_numpy(py, &v, q.batched)
}

/// Power-form coordinates p = [y1, y2, y3, y4, z1, z2] of chained coordinates x (eq. 4.37).
///
/// x has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
pub fn to_power<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(x, "x")? {
        return batch::map_contiguous(py, "to_power", &c, EachRow(transforms::to_power));
    }
    let x = rows::<6>(x, "x")?;
    let p = map_rows(py, "to_power", &x.rows, x.batched, transforms::to_power)
        .map_err(PyAuvErr::from)?;
    to_numpy(py, &p, x.batched)
}

/// Chained coordinates x of power-form coordinates p (the inverse of eq. 4.37).
///
/// p has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
pub fn from_power<'py>(py: Python<'py>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(p, "p")? {
        return batch::map_contiguous(py, "from_power", &c, EachRow(transforms::from_power));
    }
    let p = rows::<6>(p, "p")?;
    let x = map_rows(py, "from_power", &p.rows, p.batched, transforms::from_power)
        .map_err(PyAuvErr::from)?;
    to_numpy(py, &x, p.batched)
}
