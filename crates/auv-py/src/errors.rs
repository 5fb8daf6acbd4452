//! The exception tree of `auv`, and the one conversion from core errors to Python exceptions.
//!
//! ```text
//! Exception
//! └── auv.AuvError
//!     ├── auv.SingularityError      .kind .quantity .value .time .state .index
//!     ├── auv.DomainError           .map .condition .quantity .value .index   (also a ValueError)
//!     ├── auv.IntegrationError      .time
//!     └── auv.ScenarioError         .path .line .key .message
//! ```
//!
//! `auv_core::Error::InvalidParameter` becomes a plain `ValueError` with the core's message.
//! Every core variant is matched exhaustively (no wildcard), so a new variant in `auv-core`
//! fails to compile here until it is given its Python class.
//!
//! The attributes are set on the exception instance before it is raised, so they are present
//! however the exception is caught.

use auv_core::integrate::IntegrationError as CoreIntegrationError;
use auv_core::{Error, SingularityKind};
use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

use crate::batch::{BatchError, RowError};

create_exception!(
    auv,
    AuvError,
    PyException,
    "Base class of every error raised by auv for a failure of the model or the numerics."
);
create_exception!(
    auv,
    SingularityError,
    AuvError,
    "A state is at (or numerically at) a singularity of a map or a model.\n\n\
     Attributes: kind (str), quantity (str), value (float), time (float or None), \
     state (numpy.ndarray), index (int or None: the failing row of a batch)."
);
create_exception!(
    auv,
    ScenarioError,
    AuvError,
    "A scenario could not be read or is invalid.\n\n\
     Attributes: path (str or None), line (int or None), key (str or None: the dotted key, \
     e.g. 'controller.poles'), message (str)."
);
create_exception!(
    auv,
    IntegrationError,
    AuvError,
    "The integrator failed before reaching the end of its time span.\n\n\
     Attributes: time (float): the time reached."
);

const DOMAIN_ERROR_DOC: &str = "A state lies outside the domain where a map is defined (but is \
    not singular); also a ValueError.\n\nAttributes: map (str), condition (str), quantity (str), \
    value (float), index (int or None: the failing row of a batch).";

static DOMAIN_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The class `auv.DomainError(AuvError, ValueError)`.
///
/// `create_exception!` takes a single base, so this class is made by calling `type` once.
pub(crate) fn domain_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    DOMAIN_ERROR
        .get_or_try_init(py, || {
            let bases = PyTuple::new(
                py,
                [py.get_type::<AuvError>(), py.get_type::<PyValueError>()],
            )?;
            let namespace = PyDict::new(py);
            namespace.set_item("__module__", "auv")?;
            namespace.set_item("__doc__", DOMAIN_ERROR_DOC)?;
            let class = py
                .get_type::<PyType>()
                .call1(("DomainError", bases, namespace))?;
            Ok::<_, PyErr>(class.cast_into::<PyType>()?.unbind())
        })
        .map(|class| class.bind(py))
}

/// Every stable singularity name (exported as `SINGULARITY_KINDS`), in declaration order.
pub(crate) const SINGULARITY_KINDS: [&str; 6] = {
    let all = SingularityKind::ALL;
    [
        all[0].name(),
        all[1].name(),
        all[2].name(),
        all[3].name(),
        all[4].name(),
        all[5].name(),
    ]
};

/// A core error on its way to Python, with the batch row it came from (if any).
#[derive(Debug)]
pub(crate) struct PyAuvErr {
    error: RowError,
    index: Option<usize>,
}

impl From<Error> for PyAuvErr {
    fn from(error: Error) -> Self {
        Self {
            error: RowError::Core(error),
            index: None,
        }
    }
}

impl From<BatchError> for PyAuvErr {
    fn from(e: BatchError) -> Self {
        Self {
            error: e.error,
            index: e.index,
        }
    }
}

impl From<PyAuvErr> for PyErr {
    fn from(e: PyAuvErr) -> Self {
        Python::attach(|py| match e.error {
            RowError::Core(error) => to_pyerr(py, error, e.index),
            RowError::NonFinite { map, output } => {
                let msg = with_row(
                    e.index,
                    format!("{map}: the result overflows float64 (got {output:?})"),
                );
                raise(&py.get_type::<PyValueError>(), msg, e.index, |_| Ok(()))
            }
        })
    }
}

/// The Python exception for a core error; `index` is the failing row of a batch.
///
/// This is the one place where core errors become Python exceptions.
pub(crate) fn to_pyerr(py: Python<'_>, error: Error, index: Option<usize>) -> PyErr {
    let msg = with_row(index, error.to_string());
    match error {
        Error::Singularity(s) => raise(&py.get_type::<SingularityError>(), msg, index, |exc| {
            exc.setattr("kind", s.kind.name())?;
            exc.setattr("quantity", s.quantity)?;
            exc.setattr("value", s.value)?;
            exc.setattr("time", s.t)?;
            exc.setattr("state", PyArray1::from_vec(py, s.state))?;
            Ok(())
        }),
        Error::Domain(d) => match domain_error_type(py) {
            Ok(class) => raise(class, msg, index, |exc| {
                exc.setattr("map", d.map)?;
                exc.setattr("condition", d.condition)?;
                exc.setattr("quantity", d.quantity)?;
                exc.setattr("value", d.value)?;
                Ok(())
            }),
            Err(e) => e,
        },
        Error::Integration(i) => {
            let (time, cause) = match i {
                CoreIntegrationError::StepSizeTooSmall { t, .. }
                | CoreIntegrationError::NonFinite { t, .. }
                | CoreIntegrationError::MaxSteps { t, .. }
                | CoreIntegrationError::Interrupted { t } => (t, None),
                CoreIntegrationError::Rhs { t, source }
                | CoreIntegrationError::Sample { t, source } => (t, Some(*source)),
            };
            let err = raise(&py.get_type::<IntegrationError>(), msg, index, |exc| {
                exc.setattr("time", time)
            });
            if let Some(source) = cause {
                err.set_cause(py, Some(to_pyerr(py, source, None)));
            }
            err
        }
        Error::Scenario(e) => raise(&py.get_type::<ScenarioError>(), msg, index, |exc| {
            exc.setattr("path", e.path.as_ref().map(|p| p.display().to_string()))?;
            exc.setattr("line", e.line)?;
            exc.setattr("key", e.key.clone())?;
            exc.setattr("message", e.message.clone())?;
            Ok(())
        }),
        Error::InvalidParameter { .. } => {
            raise(&py.get_type::<PyValueError>(), msg, index, |_| Ok(()))
        }
    }
}

/// Prefixes the message with the failing row of a batch.
fn with_row(index: Option<usize>, msg: String) -> String {
    match index {
        Some(i) => format!("row {i}: {msg}"),
        None => msg,
    }
}

/// An instance of `class` with message `msg`, attribute `index` and the attributes set by `set`.
///
/// If building the instance itself fails, that failure is returned instead.
fn raise(
    class: &Bound<'_, PyType>,
    msg: String,
    index: Option<usize>,
    set: impl FnOnce(&Bound<'_, PyAny>) -> PyResult<()>,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let exc = class.call1((msg,))?;
        exc.setattr("index", index)?;
        set(&exc)?;
        Ok(PyErr::from_value(exc))
    };
    build().unwrap_or_else(|e| e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_names_are_distinct_snake_case() {
        let mut names = SINGULARITY_KINDS.to_vec();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), SINGULARITY_KINDS.len());
        for name in SINGULARITY_KINDS {
            assert!(
                name.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
            );
        }
    }

    #[test]
    fn singularity_becomes_singularity_error_with_data() {
        Python::initialize();
        Python::attach(|py| {
            // `.state` is a numpy array; the interpreter that `cargo test` links may lack numpy
            // (set PYTHONPATH to a site-packages with numpy to run this test).
            if py.import("numpy").is_err() {
                eprintln!("numpy is not importable: skipped");
                return;
            }
            let core = auv_core::SingularityError::new(
                SingularityKind::PitchGimbalLock,
                "cos θ",
                1e-17,
                &[0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0],
            );
            let err = to_pyerr(py, core.into(), Some(3));
            assert!(err.is_instance_of::<SingularityError>(py));
            assert!(err.is_instance_of::<AuvError>(py));
            let value = err.value(py);
            let kind: String = value.getattr("kind").unwrap().extract().unwrap();
            assert_eq!(kind, "pitch_gimbal_lock");
            let index: Option<usize> = value.getattr("index").unwrap().extract().unwrap();
            assert_eq!(index, Some(3));
            assert!(value.str().unwrap().to_string().starts_with("row 3: "));
            let state: Vec<f64> = value.getattr("state").unwrap().extract().unwrap();
            assert_eq!(state[4], std::f64::consts::FRAC_PI_2);
        });
    }

    #[test]
    fn domain_error_is_also_a_value_error() {
        Python::initialize();
        Python::attach(|py| {
            let core = auv_core::DomainError {
                map: "chained form (3.23)",
                condition: "|ψ| < π/2",
                quantity: "ψ",
                value: 2.0,
            };
            let err = to_pyerr(py, core.into(), None);
            assert!(err.is_instance_of::<AuvError>(py));
            assert!(err.is_instance_of::<PyValueError>(py));
            let value: f64 = err.value(py).getattr("value").unwrap().extract().unwrap();
            assert_eq!(value, 2.0);
        });
    }

    #[test]
    fn rhs_failure_keeps_its_cause() {
        Python::initialize();
        Python::attach(|py| {
            let inner = Error::InvalidParameter {
                name: "q",
                value: f64::NAN,
                reason: "every component must be finite",
            };
            let core = CoreIntegrationError::Rhs {
                t: 1.5,
                source: Box::new(inner),
            };
            let err = to_pyerr(py, core.into(), None);
            assert!(err.is_instance_of::<IntegrationError>(py));
            let time: f64 = err.value(py).getattr("time").unwrap().extract().unwrap();
            assert_eq!(time, 1.5);
            assert!(err.cause(py).unwrap().is_instance_of::<PyValueError>(py));
        });
    }
}
