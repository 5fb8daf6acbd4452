//! `integrate(fun, t_span, y0, ...)`: the core's RK45 (`auv_core::integrate`) on a Python
//! callable, with states of any length (`nalgebra::Dyn`).
//!
//! No numerics live here. The right-hand side and the event functions are Python callables,
//! called with the GIL held. An exception they raise is stashed, the core is told the
//! right-hand side failed (or an event returned NaN), and once the solver has returned the
//! original exception is raised unchanged.

use std::cell::RefCell;

use auv_core::Error;
use auv_core::integrate::{
    Atol, Direction, Event, Failed, OdeSolution as CoreOdeSolution, Solution, SolveOptions, Status,
    solve_ivp,
};
use nalgebra::{DVector, Dyn};
use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::convert::{rows_to_numpy, vector, vector_of_len};
use crate::errors::to_pyerr;

/// The result of `integrate` (scipy's `OdeResult`, with `y` of shape `(n, len(y0))`).
#[pyclass(module = "auv", frozen, name = "OdeResult")]
pub struct OdeResult {
    /// Times, shape (n,).
    #[pyo3(get)]
    t: Py<PyAny>,
    /// States, shape (n, len(y0)): one row per time (scipy: (len(y0), n)).
    #[pyo3(get)]
    y: Py<PyAny>,
    /// Number of evaluations of `fun`.
    #[pyo3(get)]
    nfev: usize,
    /// Number of accepted steps.
    #[pyo3(get)]
    naccept: usize,
    /// Number of rejected steps.
    #[pyo3(get)]
    nreject: usize,
    /// -1 failed, 0 reached the end of t_span, 1 a terminal event occurred.
    #[pyo3(get)]
    status: i32,
    /// Why the solver stopped.
    #[pyo3(get)]
    message: String,
    /// One array of event times per event function.
    #[pyo3(get)]
    t_events: Py<PyAny>,
    /// One array of shape (k, len(y0)) of states at the events per event function.
    #[pyo3(get)]
    y_events: Py<PyAny>,
    /// The continuous solution (`OdeSolution`) when `dense_output=True`, else None.
    #[pyo3(get)]
    sol: Py<PyAny>,
}

#[pymethods]
impl OdeResult {
    /// Whether the solver reached the end of t_span or a terminal event (status >= 0).
    #[getter]
    fn success(&self) -> bool {
        self.status >= 0
    }

    /// Number of evaluations of the Jacobian (always 0: RK45 is explicit).
    #[getter]
    fn njev(&self) -> usize {
        0
    }

    /// Number of LU decompositions (always 0: RK45 is explicit).
    #[getter]
    fn nlu(&self) -> usize {
        0
    }

    fn __repr__(&self) -> String {
        format!(
            "OdeResult(status={}, message={:?}, nfev={}, naccept={}, nreject={})",
            self.status, self.message, self.nfev, self.naccept, self.nreject
        )
    }
}

/// The continuous solution of `integrate(..., dense_output=True)`: call it with a time or an
/// array of times.
#[pyclass(module = "auv", frozen, name = "OdeSolution")]
pub struct OdeSolution {
    inner: CoreOdeSolution<Dyn>,
    dim: usize,
}

#[pymethods]
impl OdeSolution {
    /// Start of the covered interval (the smaller end).
    #[getter]
    fn t_min(&self) -> f64 {
        self.inner.t_min()
    }

    /// End of the covered interval (the larger end).
    #[getter]
    fn t_max(&self) -> f64 {
        self.inner.t_max()
    }

    /// Breakpoints: the times of the steps, shape (n_steps + 1,).
    #[getter]
    fn ts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.ts())
    }

    /// The solution at `t`: shape (len(y0),) for a scalar, (m, len(y0)) for m times.
    fn __call__<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if let Ok(t) = t.extract::<f64>() {
            let y = self.inner.evaluate(t).map_err(|e| to_pyerr(py, e, None))?;
            return Ok(PyArray1::from_slice(py, y.as_slice()).into_any());
        }
        let ts = vector(t, "t")?;
        let mut rows = Vec::with_capacity(ts.len());
        for &ti in &ts {
            let y = self.inner.evaluate(ti).map_err(|e| to_pyerr(py, e, None))?;
            rows.push(y.as_slice().to_vec());
        }
        rows_to_numpy(py, &rows, self.dim)
    }
}

/// Reads `t_span = (t0, tf)`.
fn t_span(obj: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
    let v = vector(obj, "t_span")?;
    match v[..] {
        [t0, tf] => Ok((t0, tf)),
        _ => Err(PyValueError::new_err(format!(
            "t_span must be a pair (t0, tf), got {} values",
            v.len()
        ))),
    }
}

/// Reads `atol`: a float or one value per component.
fn atol(obj: &Bound<'_, PyAny>) -> PyResult<Atol> {
    if let Ok(a) = obj.extract::<f64>() {
        return Ok(Atol::Scalar(a));
    }
    Ok(Atol::PerComponent(vector(obj, "atol")?))
}

/// The event callables: None, one callable, or a sequence of callables.
fn event_list<'py>(events: Option<&Bound<'py, PyAny>>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    match events {
        None => Ok(Vec::new()),
        Some(e) if e.is_none() => Ok(Vec::new()),
        Some(e) if e.is_callable() => Ok(vec![e.clone()]),
        Some(e) => {
            let mut out = Vec::new();
            for item in e.try_iter().map_err(|_| {
                PyTypeError::new_err("events must be a callable or a sequence of callables")
            })? {
                let item = item?;
                if !item.is_callable() {
                    return Err(PyTypeError::new_err(format!(
                        "events must be callables, got {}",
                        item.get_type()
                    )));
                }
                out.push(item);
            }
            Ok(out)
        }
    }
}

/// `(count, direction)` of an event from its `terminal` and `direction` attributes (scipy's).
fn event_settings(event: &Bound<'_, PyAny>, index: usize) -> PyResult<(usize, Direction)> {
    let count = match event.getattr_opt("terminal")? {
        None => 0,
        Some(t) if t.is_instance_of::<pyo3::types::PyBool>() => usize::from(t.extract::<bool>()?),
        Some(t) if t.is_none() => 0,
        Some(t) => t.extract::<usize>().map_err(|_| {
            PyValueError::new_err(format!(
                "events[{index}].terminal must be a bool or a non-negative int"
            ))
        })?,
    };
    let direction = match event.getattr_opt("direction")? {
        None => 0.0,
        Some(d) => d.extract::<f64>().map_err(|_| {
            PyValueError::new_err(format!("events[{index}].direction must be a number"))
        })?,
    };
    let direction = if direction > 0.0 {
        Direction::Increasing
    } else if direction < 0.0 {
        Direction::Decreasing
    } else {
        Direction::Either
    };
    Ok((count, direction))
}

/// Marks a Python failure inside the solve (the stashed exception is raised instead).
fn python_failed(t: f64) -> Error {
    Error::InvalidParameter {
        name: "fun",
        value: t,
        reason: "the Python callable raised an exception",
    }
}

/// Solves an initial value problem for `dy/dt = fun(t, y)` with the core's RK45.
///
/// See the Python wrapper `auv.integrate` for the documentation.
#[pyfunction]
#[pyo3(signature = (fun, t_span, y0, *, rtol=1e-3, atol=None, t_eval=None, max_step=f64::INFINITY, first_step=None, events=None, dense_output=false))]
#[allow(clippy::too_many_arguments)]
pub fn integrate<'py>(
    py: Python<'py>,
    fun: &Bound<'py, PyAny>,
    t_span: &Bound<'py, PyAny>,
    y0: &Bound<'py, PyAny>,
    rtol: f64,
    atol: Option<&Bound<'py, PyAny>>,
    t_eval: Option<&Bound<'py, PyAny>>,
    max_step: f64,
    first_step: Option<f64>,
    events: Option<&Bound<'py, PyAny>>,
    dense_output: bool,
) -> PyResult<OdeResult> {
    if !fun.is_callable() {
        return Err(PyTypeError::new_err("fun must be callable as fun(t, y)"));
    }
    let span = self::t_span(t_span)?;
    let y0 = vector(y0, "y0")?;
    let n = y0.len();
    let mut options = SolveOptions::default()
        .rtol(rtol)
        .max_step(max_step)
        .dense_output(dense_output);
    if let Some(a) = atol {
        options = options.atol(self::atol(a)?);
    }
    if let Some(h) = first_step {
        options = options.first_step(h);
    }
    if let Some(te) = t_eval.filter(|te| !te.is_none()) {
        options = options.t_eval(vector(te, "t_eval")?);
    }
    let callables = event_list(events)?;
    let mut settings = Vec::with_capacity(callables.len());
    for (i, e) in callables.iter().enumerate() {
        settings.push(event_settings(e, i)?);
    }

    let stash: RefCell<Option<PyErr>> = RefCell::new(None);
    let keep = |e: PyErr| {
        let mut s = stash.borrow_mut();
        if s.is_none() {
            *s = Some(e);
        }
    };
    let rhs = |t: f64, y: &DVector<f64>| -> Result<DVector<f64>, Error> {
        let call = || -> PyResult<Vec<f64>> {
            let out = fun.call1((t, PyArray1::from_slice(py, y.as_slice())))?;
            vector_of_len(&out, "fun(t, y)", n)
        };
        match call() {
            Ok(v) => Ok(DVector::from_vec(v)),
            Err(e) => {
                keep(e);
                Err(python_failed(t))
            }
        }
    };
    let mut core_events: Vec<Event<'_, Dyn>> = callables
        .iter()
        .zip(&settings)
        .enumerate()
        .map(|(i, (g, &(count, direction)))| {
            let keep = &keep;
            Event::new(move |t: f64, y: &DVector<f64>| {
                let value = g
                    .call1((t, PyArray1::from_slice(py, y.as_slice())))
                    .and_then(|v| v.extract::<f64>())
                    .map_err(|e| {
                        if e.is_instance_of::<PyTypeError>(py) {
                            PyTypeError::new_err(format!(
                                "events[{i}](t, y) must return a float: {}",
                                e.value(py)
                            ))
                        } else {
                            e
                        }
                    });
                match value {
                    Ok(v) => v,
                    Err(e) => {
                        keep(e);
                        f64::NAN
                    }
                }
            })
            .terminal_after(count)
            .direction(direction)
        })
        .collect();

    let result = solve_ivp(rhs, span, DVector::from_vec(y0), &options, &mut core_events);
    drop(core_events);
    if let Some(e) = stash.into_inner() {
        return Err(e);
    }
    let solution = match result {
        Ok(s) => s,
        Err(Failed {
            error: error @ Error::InvalidParameter { .. },
            ..
        }) => return Err(to_pyerr(py, error, None)),
        Err(Failed { partial, .. }) => partial,
    };
    to_result(py, solution, n)
}

fn to_result(py: Python<'_>, s: Solution<Dyn>, n: usize) -> PyResult<OdeResult> {
    let ys: Vec<&[f64]> = s.y.iter().map(|y| y.as_slice()).collect();
    let t_events = PyList::empty(py);
    let y_events = PyList::empty(py);
    for (te, ye) in s.t_events.iter().zip(&s.y_events) {
        t_events.append(PyArray1::from_slice(py, te))?;
        let rows: Vec<&[f64]> = ye.iter().map(|y| y.as_slice()).collect();
        y_events.append(rows_to_numpy(py, &rows, n)?)?;
    }
    let status = match s.status {
        Status::Failed => -1,
        Status::Finished => 0,
        Status::TerminalEvent => 1,
    };
    let sol = match s.sol {
        Some(inner) => Py::new(py, OdeSolution { inner, dim: n })?.into_any(),
        None => py.None(),
    };
    Ok(OdeResult {
        t: PyArray1::from_slice(py, &s.t).into_any().unbind(),
        y: rows_to_numpy(py, &ys, n)?.unbind(),
        nfev: s.stats.nfev,
        naccept: s.stats.naccept,
        nreject: s.stats.nreject,
        status,
        message: s.message,
        t_events: t_events.into_any().unbind(),
        y_events: y_events.into_any().unbind(),
        sol,
    })
}
