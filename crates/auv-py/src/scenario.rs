//! `auv.Scenario`: a validated closed-loop run description (`auv_core::scenario::Scenario`).
//!
//! A dict is converted to TOML text and read by the core's TOML reader, so a bad dict raises
//! the same `ScenarioError` (with the dotted key) as a bad file. `to_dict` is the serde
//! serialization of the core's `ScenarioSpec`.

use std::path::PathBuf;

use std::sync::Arc;

use auv_core::scenario::{BUILTIN, Scenario as CoreScenario, ScenarioError};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::to_pyerr;

/// A validated scenario: model, reference, controller, initial state, time span, solver.
#[pyclass(module = "auv", frozen, name = "Scenario")]
#[derive(Clone)]
pub struct Scenario {
    /// Shared, not copied: a `Result` keeps its run's scenario (to record it), and
    /// `simulate_many` hands every worker thread its own handle.
    pub(crate) inner: Arc<CoreScenario>,
}

fn scenario_err(py: Python<'_>, e: ScenarioError) -> PyErr {
    to_pyerr(py, e.into(), None)
}

#[pymethods]
impl Scenario {
    /// Reads and validates a scenario file.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = py
            .detach(|| {
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| ScenarioError::unreadable(&path, &e))?;
                CoreScenario::from_toml_str(&text).map_err(|e| e.in_file(&path))
            })
            .map_err(|e| scenario_err(py, e))?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// Parses and validates a scenario from TOML text.
    #[staticmethod]
    fn from_toml_str(py: Python<'_>, text: &str) -> PyResult<Self> {
        let inner = CoreScenario::from_toml_str(text).map_err(|e| scenario_err(py, e))?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// Validates a scenario given as a dict with the tables of the TOML format.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let table = match to_toml(d, "")? {
            toml::Value::Table(t) => t,
            _ => return Err(PyTypeError::new_err("from_dict expects a dict")),
        };
        let text = toml::to_string(&table)
            .map_err(|e| PyValueError::new_err(format!("cannot write the dict as TOML: {e}")))?;
        Self::from_toml_str(py, &text)
    }

    /// A built-in scenario by name, or by a prefix naming exactly one (`"book-4.3"`) or one and
    /// its variants (`"book-4.5"` is `book-4.5-point-stabilization`).
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        let inner = CoreScenario::builtin(name).map_err(|e| scenario_err(py, e))?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The scenario's description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.spec().description
    }

    /// The bounds ``(min, max)`` (m/s) on the compensator ζ₁ of dynamic feedback linearization
    /// that a run applies: ``[controller] speed_bounds``, or on the actuated REMUS 100 the
    /// vehicle's by default; ``None`` for the book's unbounded law or another controller.
    #[getter]
    fn speed_bounds(&self, py: Python<'_>) -> PyResult<Option<(f64, f64)>> {
        let bounds = self
            .inner
            .speed_bounds()
            .map_err(|e| to_pyerr(py, e, None))?;
        Ok(bounds.map(|b| (b.min(), b.max())))
    }

    /// The scenario as a dict (the tables of the TOML format, with defaults filled in).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = toml::Value::try_from(self.inner.spec())
            .map_err(|e| PyValueError::new_err(format!("cannot serialize the scenario: {e}")))?;
        from_toml(py, &value)
    }

    /// The same scenario without its robust terms (``redesign``, ``matched``,
    /// ``unmatched``): the nominal controller under the same uncertainty, for comparisons.
    fn nominal(&self) -> Self {
        Self {
            inner: Arc::new(self.inner.nominal()),
        }
    }

    /// The scenario as TOML text (the source text if it was read from one).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.inner.name())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .is_ok_and(|o| o.get().inner.spec() == self.inner.spec())
    }

    /// Pickling: the scenario is rebuilt from its TOML text.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let ctor = py.get_type::<Self>().getattr("from_toml_str")?;
        let args = PyTuple::new(py, [slf.get().inner.to_toml()])?;
        PyTuple::new(py, [ctor, args.into_any()])
    }
}

/// The names of the built-in scenarios.
#[pyfunction]
pub fn scenarios() -> Vec<&'static str> {
    BUILTIN.iter().map(|(name, _)| *name).collect()
}

/// A Python value (dict, list, float, int, bool, str, numpy array or scalar) as a TOML value.
fn to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    let here = || {
        if key.is_empty() {
            "the scenario".to_owned()
        } else {
            format!("`{key}`")
        }
    };
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            PyValueError::new_err(format!(
                "{}: the integer {obj} does not fit a 64-bit TOML integer",
                here()
            ))
        });
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{}: keys must be str", here())))?;
            if v.is_none() {
                continue;
            }
            let path = if key.is_empty() {
                k.clone()
            } else {
                format!("{key}.{k}")
            };
            table.insert(k, to_toml(&v, &path)?);
        }
        return Ok(toml::Value::Table(table));
    }
    // numpy arrays and scalars
    if obj.hasattr("tolist")? && obj.hasattr("dtype")? {
        return to_toml(&obj.call_method0("tolist")?, key);
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for item in obj.try_iter()? {
            items.push(to_toml(&item?, key)?);
        }
        return Ok(toml::Value::Array(items));
    }
    Err(PyTypeError::new_err(format!(
        "{}: cannot store a value of type {} in a scenario",
        here(),
        obj.get_type()
    )))
}

/// A TOML value as a Python value.
fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for item in a {
                list.append(from_toml(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, item) in t {
                d.set_item(k, from_toml(py, item)?)?;
            }
            d.into_any()
        }
    })
}
