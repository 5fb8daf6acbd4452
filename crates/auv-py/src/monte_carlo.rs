//! `auv.monte_carlo`: the core's parallel Monte Carlo study (`auv_core::monte_carlo`), GIL
//! released and Ctrl-C honoured; per-run metrics as numpy arrays, a failed run's exception in
//! its slot. A result pickles (a part of a study run on an executor travels back that way) and
//! parts concatenate.

use auv_core::Error;
use auv_core::monte_carlo::{MonteCarlo, Perturbation, RunMetrics, summarize};
use auv_core::scenario::schema::ModelSpec;
use nalgebra::Vector6;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::to_pyerr;
use crate::scenario::Scenario;

/// The metrics of a Monte Carlo study, one entry per run in run order.
#[pyclass(module = "auv", frozen, name = "MonteCarloResult")]
pub struct MonteCarloResult {
    metrics: Vec<RunMetrics>,
    /// The failures as Python exceptions when the result was unpickled or concatenated (a
    /// core error does not travel through a pickle; its exception does). The failed runs'
    /// `failure` then holds [`restored_failure`], which only marks them failed.
    restored_errors: Option<Vec<Option<Py<PyAny>>>>,
    scenario: String,
}

/// The marker failure of a run restored from a pickle (its exception is in `restored_errors`).
fn restored_failure(index: usize) -> Error {
    Error::InvalidParameter {
        name: "failure",
        value: index as f64,
        reason: "restored from a pickle: see MonteCarloResult.errors",
    }
}

/// One run as pickled: index, q0, the metrics, the model (TOML) and the exception or None.
type Row = (usize, [f64; 6], [f64; 5], usize, String, Option<Py<PyAny>>);

#[pymethods]
impl MonteCarloResult {
    /// The scenario's name.
    #[getter]
    fn scenario(&self) -> &str {
        &self.scenario
    }

    /// Number of runs.
    fn __len__(&self) -> usize {
        self.metrics.len()
    }

    /// Perturbed initial configurations, shape (runs, 6).
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self
            .metrics
            .iter()
            .flat_map(|m| m.q0.iter().copied())
            .collect();
        Ok(PyArray1::from_vec(py, flat)
            .reshape([self.metrics.len(), 6])?
            .into_any())
    }

    /// `‖q − q_d‖` at the last sample of each run, shape (runs,).
    #[getter]
    fn final_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.final_error)
    }

    /// `max ‖q − q_d‖` over each run.
    #[getter]
    fn max_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.max_error)
    }

    /// `∫‖q − q_d‖² dt` of each run.
    #[getter]
    fn integral_squared_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.integral_squared_error)
    }

    /// `∫‖v‖² dt` of each run (body inputs).
    #[getter]
    fn control_effort<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.control_effort)
    }

    /// Time reached by each run.
    #[getter]
    fn t_end<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.t_end)
    }

    /// Right-hand-side evaluations of each run.
    #[getter]
    fn nfev<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        PyArray1::from_vec(py, self.metrics.iter().map(|m| m.nfev as u64).collect())
    }

    /// The REMUS 100 plant's ``added_mass_scale`` of each run (NaN for other models).
    #[getter]
    fn added_mass_scale<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.hydrodynamic_scales().map_or(f64::NAN, |s| s.0))
    }

    /// The REMUS 100 plant's ``damping_scale`` of each run (NaN for other models).
    #[getter]
    fn damping_scale<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.hydrodynamic_scales().map_or(f64::NAN, |s| s.1))
    }

    /// Whether each run failed.
    #[getter]
    fn failed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_vec(
            py,
            self.metrics.iter().map(|m| m.failure.is_some()).collect(),
        )
    }

    /// The exception of each failed run (``None`` for the others).
    #[getter]
    fn errors(&self, py: Python<'_>) -> Vec<Option<Py<PyAny>>> {
        if let Some(errors) = &self.restored_errors {
            return errors
                .iter()
                .map(|e| e.as_ref().map(|e| e.clone_ref(py)))
                .collect();
        }
        self.metrics
            .iter()
            .map(|m| {
                m.failure
                    .clone()
                    .map(|e| to_pyerr(py, e, Some(m.index)).into_value(py).into_any())
            })
            .collect()
    }

    /// Statistics over the successful runs: ``runs``, ``failures``, ``mean_final_error``,
    /// ``median_final_error``, ``p95_final_error``, ``worst_final_error``,
    /// ``mean_integral_squared_error``, ``mean_control_effort``.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = summarize(&self.metrics);
        let d = PyDict::new(py);
        d.set_item("runs", s.runs)?;
        d.set_item("failures", s.failures)?;
        d.set_item("mean_final_error", s.mean_final_error)?;
        d.set_item("median_final_error", s.median_final_error)?;
        d.set_item("p95_final_error", s.p95_final_error)?;
        d.set_item("worst_final_error", s.worst_final_error)?;
        d.set_item("mean_integral_squared_error", s.mean_integral_squared_error)?;
        d.set_item("mean_control_effort", s.mean_control_effort)?;
        Ok(d)
    }

    /// One row per run, indexed by ``run``, with the columns of ``auv monte-carlo --csv``:
    /// the initial configuration ``x0 … yaw0``, the plant scales, the metrics and the failure
    /// message (``None`` for a run that completed). Needs pandas (``pip install 'auv[pandas]'``).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("auv._frames")?
            .call_method1("monte_carlo_frame", (slf,))
    }

    /// Pickling: one row per run, rebuilt by `_from_rows`.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let errors = me.errors(py);
        let mut rows: Vec<Row> = Vec::with_capacity(me.metrics.len());
        for (m, e) in me.metrics.iter().zip(errors) {
            let model = toml::to_string(&m.model)
                .map_err(|e| PyValueError::new_err(format!("cannot pickle the model: {e}")))?;
            let q0: [f64; 6] = m.q0.into();
            let values = [
                m.final_error,
                m.max_error,
                m.integral_squared_error,
                m.control_effort,
                m.t_end,
            ];
            rows.push((m.index, q0, values, m.nfev, model, e));
        }
        let ctor = slf.get_type().getattr("_from_rows")?;
        let args = (me.scenario.clone(), rows).into_pyobject(py)?;
        PyTuple::new(py, [ctor, args.into_any()])
    }

    /// Rebuilds a result from the rows of `__reduce__` (pickling only).
    #[staticmethod]
    fn _from_rows(scenario: String, rows: Vec<Row>) -> PyResult<Self> {
        let mut metrics = Vec::with_capacity(rows.len());
        let mut errors = Vec::with_capacity(rows.len());
        for (index, q0, v, nfev, model, error) in rows {
            let model: ModelSpec = toml::from_str(&model)
                .map_err(|e| PyValueError::new_err(format!("cannot unpickle the model: {e}")))?;
            metrics.push(RunMetrics {
                index,
                q0: Vector6::from(q0),
                final_error: v[0],
                max_error: v[1],
                integral_squared_error: v[2],
                control_effort: v[3],
                t_end: v[4],
                nfev,
                model,
                failure: error.as_ref().map(|_| restored_failure(index)),
            });
            errors.push(error);
        }
        Ok(Self {
            metrics,
            restored_errors: Some(errors),
            scenario,
        })
    }

    /// The study made of `parts` in order (parts of one study, as `monte_carlo(executor=...)`
    /// runs them).
    #[staticmethod]
    fn _concat(py: Python<'_>, parts: Vec<PyRef<'_, Self>>) -> PyResult<Self> {
        let Some(first) = parts.first() else {
            return Err(PyValueError::new_err("no part to concatenate"));
        };
        let scenario = first.scenario.clone();
        let mut metrics = Vec::new();
        let mut errors = Vec::new();
        for p in &parts {
            metrics.extend(p.metrics.iter().cloned());
            errors.extend(p.errors(py));
        }
        Ok(Self {
            metrics,
            restored_errors: Some(errors),
            scenario,
        })
    }

    fn __repr__(&self) -> String {
        let s = summarize(&self.metrics);
        format!(
            "MonteCarloResult({:?}, runs={}, failures={}, median_final_error={:.3e})",
            self.scenario, s.runs, s.failures, s.median_final_error
        )
    }
}

impl MonteCarloResult {
    fn column<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&RunMetrics) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.metrics.iter().map(f).collect())
    }
}

/// Runs a Monte Carlo study of `scenario` in parallel (GIL released). See the Python wrapper
/// `auv.monte_carlo`.
#[pyfunction]
#[pyo3(signature = (scenario, *, runs=100, seed=0, initial_spread=None, mass_spread=0.0, hydrodynamics_spread=0.0, reseed_disturbances=true, threads=None, part=None))]
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo(
    py: Python<'_>,
    scenario: &Scenario,
    runs: usize,
    seed: u64,
    initial_spread: Option<[f64; 6]>,
    mass_spread: f64,
    hydrodynamics_spread: f64,
    reseed_disturbances: bool,
    threads: Option<usize>,
    part: Option<(usize, usize)>,
) -> PyResult<MonteCarloResult> {
    let study = MonteCarlo::new(
        runs,
        seed,
        Perturbation {
            initial_spread: initial_spread.unwrap_or([0.0; 6]),
            mass_spread,
            hydrodynamics_spread,
            reseed_disturbances,
        },
        threads,
    )
    .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let inner = &scenario.inner;
    let (start, end) = part.unwrap_or((0, runs));
    if start > end {
        return Err(PyValueError::new_err(format!(
            "part: start {start} is after end {end}"
        )));
    }
    // A worker runs the study on its pool; this thread watches for Ctrl-C.
    let (metrics, interrupted) = crate::interrupt::with_ctrl_c(py, |interrupt| {
        study.run_part(inner, start..end, Some(interrupt), |_| {})
    });
    let metrics = metrics
        .ok_or_else(|| PyValueError::new_err("internal: the Monte Carlo worker failed"))?
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let result = MonteCarloResult {
        metrics,
        restored_errors: None,
        scenario: inner.name().to_owned(),
    };
    if let Some(e) = interrupted {
        // Ctrl-C: raised with the study so far (the runs cut short or not started have the
        // interruption as their failure).
        let _ = e.value(py).setattr("result", Py::new(py, result)?);
        return Err(e);
    }
    Ok(result)
}
