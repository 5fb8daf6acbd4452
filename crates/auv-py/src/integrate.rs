//! `integrate(fun, t_span, y0, ...)`: the core's RK45 (`auv_core::integrate`) on a Python
//! callable, with states of any length (`nalgebra::Dyn`).
//!
//! No numerics live here. The right-hand side and the event functions are Python callables,
//! called with the GIL held. An exception they raise is stashed, the core is told the
//! right-hand side failed (or an event returned NaN), and once the solver has returned the
//! original exception is raised unchanged. The result is a dict of scipy's `OdeResult` fields
//! (arrays in scipy's layout); `auv.ivp` wraps it, and holds the scipy-compatible interface.

use std::cell::RefCell;

use auv_core::Error;
use auv_core::integrate::{
    DenseSegment, Direction, Event, Failed, OdeSolution as CoreOdeSolution, Solution, SolveOptions,
    Status, Tolerance, solve_ivp,
};
use nalgebra::{DVector, Dyn};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert::{columns_to_numpy, vector, vector_of_len};
use crate::errors::to_pyerr;

/// The continuous solution of `integrate(..., dense_output=True)` (the numerics of scipy's
/// `OdeSolution`; `auv.OdeSolution` wraps it).
#[pyclass(module = "auv._auv", frozen, name = "DenseSolution")]
pub struct DenseSolution {
    inner: CoreOdeSolution<Dyn>,
    dim: usize,
}

#[pymethods]
impl DenseSolution {
    /// Breakpoints: the times of the steps, shape (n_segments + 1,).
    #[getter]
    fn ts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.ts())
    }

    /// Number of per-step interpolants.
    #[getter]
    fn n_segments(&self) -> usize {
        self.inner.segments().len()
    }

    /// The solution at the times `t` (a 1-D array), shape (n, len(t)); outside the span the
    /// first or last interpolant is extrapolated, as in scipy.
    fn evaluate<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let ts = vector(t, "t")?;
        let columns: Vec<DVector<f64>> = ts
            .iter()
            .map(|&ti| self.inner.evaluate_unchecked(ti))
            .collect();
        let columns: Vec<&[f64]> = columns.iter().map(|c| c.as_slice()).collect();
        columns_to_numpy(py, &columns, self.dim)
    }

    /// The solution at one time `t`, shape (n,).
    fn evaluate_one<'py>(&self, py: Python<'py>, t: f64) -> Bound<'py, PyArray1<f64>> {
        let y = self.inner.evaluate_unchecked(t);
        PyArray1::from_slice(py, y.as_slice())
    }

    /// Rebuilds a solution from the parts `__reduce__` gives (for pickling).
    #[staticmethod]
    fn _from_parts(
        ts: Vec<f64>,
        t_old: Vec<f64>,
        t_new: Vec<f64>,
        y_old: Vec<Vec<f64>>,
        q: Vec<[Vec<f64>; 4]>,
        dim: usize,
    ) -> PyResult<Self> {
        let bad = || PyValueError::new_err("DenseSolution: inconsistent parts");
        if t_old.len() != t_new.len() || y_old.len() != t_old.len() || q.len() != t_old.len() {
            return Err(bad());
        }
        let mut segments = Vec::with_capacity(t_old.len());
        for (((&a, &b), y), q) in t_old.iter().zip(&t_new).zip(y_old).zip(q) {
            if y.len() != dim || q.iter().any(|c| c.len() != dim) {
                return Err(bad());
            }
            let q = q.map(DVector::from_vec);
            segments.push(DenseSegment::from_parts(a, b, DVector::from_vec(y), q));
        }
        let inner = CoreOdeSolution::from_parts(ts, segments).map_err(|_| bad())?;
        Ok(Self { inner, dim })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let segments = me.inner.segments();
        let t_old: Vec<f64> = segments.iter().map(DenseSegment::t_old).collect();
        let t_new: Vec<f64> = segments.iter().map(DenseSegment::t).collect();
        let y_old: Vec<Vec<f64>> = segments
            .iter()
            .map(|s| s.y_old().as_slice().to_vec())
            .collect();
        let q: Vec<[Vec<f64>; 4]> = segments
            .iter()
            .map(|s| s.q().clone().map(|c| c.as_slice().to_vec()))
            .collect();
        let args = (me.inner.ts().to_vec(), t_old, t_new, y_old, q, me.dim);
        let ctor = slf.get_type().getattr("_from_parts")?;
        PyTuple::new(py, [ctor, args.into_pyobject(py)?.into_any()])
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

/// Reads a tolerance named `name`: a float or one value per component.
fn tolerance(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Tolerance> {
    if let Ok(a) = obj.extract::<f64>() {
        return Ok(Tolerance::Scalar(a));
    }
    Ok(Tolerance::PerComponent(vector(obj, name)?))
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

/// `(count, direction)` of an event from its `terminal` and `direction` attributes, with
/// scipy's rules: `terminal` None, False or 0 is not terminal, True or a positive integer is
/// the number of occurrences after which to stop.
fn event_settings(event: &Bound<'_, PyAny>, index: usize) -> PyResult<(usize, Direction)> {
    // scipy's message, word for word.
    let message = || {
        PyValueError::new_err(
            "The `terminal` attribute of each event must be a boolean or positive integer.",
        )
    };
    let count = match event.getattr_opt("terminal")? {
        None => 0,
        Some(t) if t.is_none() => 0,
        Some(t) => {
            let v = t.extract::<f64>().map_err(|_| message())?;
            if v == 0.0 {
                0
            } else if v > 0.0 && v.fract() == 0.0 && v < usize::MAX as f64 {
                v as usize
            } else {
                return Err(message());
            }
        }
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

/// Solves an initial value problem for `dy/dt = fun(t, y)` with the core's RK45; returns a
/// dict of the fields of scipy's `OdeResult`.
///
/// See the Python wrapper `auv.integrate` for the documentation.
#[pyfunction]
#[pyo3(signature = (fun, t_span, y0, *, rtol=None, atol=None, t_eval=None, max_step=f64::INFINITY, first_step=None, events=None, dense_output=false))]
#[allow(clippy::too_many_arguments)]
pub fn integrate<'py>(
    py: Python<'py>,
    fun: &Bound<'py, PyAny>,
    t_span: &Bound<'py, PyAny>,
    y0: &Bound<'py, PyAny>,
    rtol: Option<&Bound<'py, PyAny>>,
    atol: Option<&Bound<'py, PyAny>>,
    t_eval: Option<&Bound<'py, PyAny>>,
    max_step: f64,
    first_step: Option<f64>,
    events: Option<&Bound<'py, PyAny>>,
    dense_output: bool,
) -> PyResult<Bound<'py, PyDict>> {
    if !fun.is_callable() {
        return Err(PyTypeError::new_err("fun must be callable as fun(t, y)"));
    }
    let span = self::t_span(t_span)?;
    let y0 = vector(y0, "y0")?;
    let n = y0.len();
    let mut options = SolveOptions::default()
        .max_step(max_step)
        .dense_output(dense_output);
    if let Some(r) = rtol {
        options = options.rtol(tolerance(r, "rtol")?);
    }
    if let Some(a) = atol {
        options = options.atol(tolerance(a, "atol")?);
    }
    if let Some(h) = first_step {
        options = options.first_step(h);
    }
    if let Some(te) = t_eval.filter(|te| !te.is_none()) {
        options = options.t_eval(vector(te, "t_eval")?);
    }
    let has_events = events.is_some_and(|e| !e.is_none());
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
    to_result(py, solution, n, has_events)
}

/// The fields of scipy's `OdeResult` (plus `naccept`, `nreject`) in scipy's layout: `y` of
/// shape (n, len(t)), `t_events`/`y_events` None without events and `y_events[i]` of shape
/// (0,) for an event that never occurred.
fn to_result<'py>(
    py: Python<'py>,
    s: Solution<Dyn>,
    n: usize,
    has_events: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let ys: Vec<&[f64]> = s.y.iter().map(|y| y.as_slice()).collect();
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &s.t))?;
    d.set_item("y", columns_to_numpy(py, &ys, n)?)?;
    let sol = match s.sol {
        Some(inner) => Py::new(py, DenseSolution { inner, dim: n })?.into_any(),
        None => py.None(),
    };
    d.set_item("sol", sol)?;
    if has_events {
        let t_events = PyList::empty(py);
        let y_events = PyList::empty(py);
        for (te, ye) in s.t_events.iter().zip(&s.y_events) {
            t_events.append(PyArray1::from_slice(py, te))?;
            if ye.is_empty() {
                y_events.append(PyArray1::<f64>::zeros(py, [0], false))?;
            } else {
                let mut flat = Vec::with_capacity(ye.len() * n);
                for y in ye {
                    flat.extend_from_slice(y.as_slice());
                }
                y_events.append(PyArray1::from_vec(py, flat).reshape([ye.len(), n])?)?;
            }
        }
        d.set_item("t_events", t_events)?;
        d.set_item("y_events", y_events)?;
    } else {
        d.set_item("t_events", py.None())?;
        d.set_item("y_events", py.None())?;
    }
    let status = match s.status {
        Status::Failed => -1,
        Status::Finished => 0,
        Status::TerminalEvent => 1,
    };
    d.set_item("nfev", s.stats.nfev)?;
    d.set_item("njev", 0)?;
    d.set_item("nlu", 0)?;
    d.set_item("status", status)?;
    d.set_item("message", s.message)?;
    d.set_item("success", status >= 0)?;
    d.set_item("naccept", s.stats.naccept)?;
    d.set_item("nreject", s.stats.nreject)?;
    Ok(d)
}
