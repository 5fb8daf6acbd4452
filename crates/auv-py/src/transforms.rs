//! Wrappers of `auv_core::transforms`: chained form (3.23), its input map (3.25) and the power
//! form (4.37), each on one vector or a batch of rows. No logic lives here; see
//! [`convert`](crate::convert) for the argument checks and [`batch`](crate::batch) for the loop.
//!
//! Each takes an optional `out` (numpy's `out=`: a C-contiguous float64 array of the result's
//! shape, checked by [`batch::out_array`]), which receives the result instead of a new array.
//!
//! A C-contiguous float64 argument (the usual numpy array) is read in place and the result
//! written straight into the new array (or `out`) ([`batch::map_contiguous`]; the chained form, its
//! inverse and its input maps through [`auv_core::transforms::rows`], which evaluates the
//! trigonometry of a block of rows together); any other layout goes
//! through the general conversion of [`convert::rows`](crate::convert::rows).

use auv_core::transforms;
use pyo3::prelude::*;

use crate::batch::{self, BatchRowPairs, BatchRows, EachRow, map_row_pairs, map_rows};
use crate::convert::{row_pairs, rows};
use crate::errors::PyAuvErr;

/// Chained coordinates x = T(q) of q = [x, y, z, roll, pitch, yaw] (eq. 3.23).
///
/// q has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
#[pyo3(signature = (q, *, out=None))]
pub fn to_chained<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(q, "q")? {
        return batch::map_contiguous(
            py,
            "to_chained",
            &c,
            BatchRows(transforms::rows::to_chained_into),
            out,
        );
    }
    let q = rows::<6>(q, "q")?;
    let x = map_rows(py, "to_chained", &q.rows, q.batched, transforms::to_chained)
        .map_err(PyAuvErr::from)?;
    batch::to_output(py, &x, q.batched, out)
}

/// Configuration q = T⁻¹(x) of chained coordinates x (the exact inverse of eq. 3.23).
///
/// x has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
#[pyo3(signature = (x, *, out=None))]
pub fn from_chained<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(x, "x")? {
        return batch::map_contiguous(
            py,
            "from_chained",
            &c,
            BatchRows(transforms::rows::from_chained_into),
            out,
        );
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
    batch::to_output(py, &q, x.batched, out)
}

/// Chained inputs u = F(q) v of body inputs v = [v_x, ω_x, ω_y, ω_z] (eq. 3.25).
///
/// q has shape (6,) and v (4,), or q (N, 6) and v (N, 4); u has the shape of v.
#[pyfunction]
#[pyo3(signature = (q, v, *, out=None))]
pub fn chained_inputs<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    // In the order of `row_pairs`: q is read (and may fail) before v.
    if let Some(ca) = batch::contiguous::<6>(q, "q")?
        && let Some(cb) = batch::contiguous::<4>(v, "v")?
        && let Some(out) = batch::map_contiguous_pairs(
            py,
            "chained_inputs",
            &ca,
            &cb,
            BatchRowPairs(transforms::rows::chained_inputs_into),
            out,
        )?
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
    batch::to_output(py, &u, q.batched, out)
}

/// Body inputs v = F(q)⁻¹ u producing chained inputs u (the inverse of eq. 3.25).
///
/// q has shape (6,) and u (4,), or q (N, 6) and u (N, 4); v has the shape of u.
#[pyfunction]
#[pyo3(signature = (q, u, *, out=None))]
pub fn body_inputs<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    // In the order of `row_pairs`: q is read (and may fail) before u.
    if let Some(ca) = batch::contiguous::<6>(q, "q")?
        && let Some(cb) = batch::contiguous::<4>(u, "u")?
        && let Some(out) = batch::map_contiguous_pairs(
            py,
            "body_inputs",
            &ca,
            &cb,
            BatchRowPairs(transforms::rows::body_inputs_into),
            out,
        )?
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
    batch::to_output(py, &v, q.batched, out)
}

/// Power-form coordinates p = [y1, y2, y3, y4, z1, z2] of chained coordinates x (eq. 4.37).
///
/// x has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
#[pyo3(signature = (x, *, out=None))]
pub fn to_power<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(x, "x")? {
        return batch::map_contiguous(py, "to_power", &c, EachRow(transforms::to_power), out);
    }
    let x = rows::<6>(x, "x")?;
    let p = map_rows(py, "to_power", &x.rows, x.batched, transforms::to_power)
        .map_err(PyAuvErr::from)?;
    batch::to_output(py, &p, x.batched, out)
}

/// Chained coordinates x of power-form coordinates p (the inverse of eq. 4.37).
///
/// p has shape (6,) or (N, 6); the result has the same shape.
#[pyfunction]
#[pyo3(signature = (p, *, out=None))]
pub fn from_power<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(c) = batch::contiguous::<6>(p, "p")? {
        return batch::map_contiguous(py, "from_power", &c, EachRow(transforms::from_power), out);
    }
    let p = rows::<6>(p, "p")?;
    let x = map_rows(py, "from_power", &p.rows, p.batched, transforms::from_power)
        .map_err(PyAuvErr::from)?;
    batch::to_output(py, &x, p.batched, out)
}
