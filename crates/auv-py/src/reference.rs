//! A reference trajectory given as a Python callable: a core [`FlatTrajectory`] over the
//! Python object, called with the GIL; an exception it raises is stashed, to be re-raised
//! unchanged after the run.

use std::sync::Mutex;

use auv_core::Error;
use auv_core::reference::{FlatOutputs, FlatTrajectory};
use nalgebra::Vector4;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::vector_of_len;

/// A reference trajectory given by a Python callable `f(t) -> (value[4], rate[4], accel[4])`:
/// the flat outputs `(x, y, z, x₆)` and their first two derivatives (eq. 4.1).
pub(crate) struct PyReference {
    fun: Py<PyAny>,
    error: Mutex<Option<PyErr>>,
}

impl PyReference {
    pub(crate) fn new(fun: Py<PyAny>) -> Self {
        Self {
            fun,
            error: Mutex::new(None),
        }
    }

    /// The exception the callable raised, if any (taken: the next call returns None).
    pub(crate) fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }

    fn call(&self, py: Python<'_>, t: f64) -> PyResult<FlatOutputs> {
        let out = self.fun.bind(py).call1((t,))?;
        let parts: Vec<Bound<'_, PyAny>> = out
            .try_iter()
            .and_then(|it| it.collect::<PyResult<Vec<_>>>())
            .map_err(|_| {
                PyTypeError::new_err(
                    "reference(t) must return (value, rate, accel), three arrays of shape (4,)",
                )
            })?;
        let [value, rate, accel] = parts.as_slice() else {
            return Err(PyValueError::new_err(format!(
                "reference(t) must return (value, rate, accel), got {} items",
                parts.len()
            )));
        };
        let v4 = |obj: &Bound<'_, PyAny>, name: &str| -> PyResult<Vector4<f64>> {
            Ok(Vector4::from_column_slice(&vector_of_len(obj, name, 4)?))
        };
        Ok(FlatOutputs::new(
            v4(value, "reference(t)[0] (value)")?,
            v4(rate, "reference(t)[1] (rate)")?,
            v4(accel, "reference(t)[2] (accel)")?,
        ))
    }
}

impl FlatTrajectory for PyReference {
    fn flat_outputs(&self, t: f64) -> auv_core::Result<FlatOutputs> {
        Python::attach(|py| self.call(py, t)).map_err(|e| {
            if let Ok(mut slot) = self.error.lock()
                && slot.is_none()
            {
                *slot = Some(e);
            }
            Error::InvalidParameter {
                name: "reference",
                value: t,
                reason: "the Python reference callable raised an exception",
            }
        })
    }

    /// Called only where and when the run needs it: a user's function may count or log its
    /// calls, and an exception raised ahead of time, at a time the run never reached, would be
    /// reported as the run's.
    fn evaluate_ahead(&self) -> bool {
        false
    }
}
