//! `simulate(scenario, ...)`, `simulate_many(...)` and the `Result` of a closed-loop run.
//!
//! A run without Python callables happens with the GIL released. A reference given as a
//! Python callable is a core [`FlatTrajectory`] over the Python object ([`PyReference`]): it
//! is called with the GIL, and an exception it raises is stashed and re-raised unchanged after
//! the run.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use auv_core::Error;
use auv_core::integrate::Status;
use auv_core::reference::{FlatOutputs, FlatTrajectory, ReferencePoint};
use auv_core::scenario::schema::ModelSpec;
use auv_core::scenario::{DynamicState, MAX_COMPENSATOR, RunOverrides, ScenarioSample};
use auv_core::simulate::{Interrupt, RunSummary};
use nalgebra::{Vector4, Vector6};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{vector, vector_of_len};
use crate::errors::to_pyerr;
use crate::scenario::Scenario;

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
    /// calls, and an exception raised ahead of time, at a time the run never reached, would
    /// be reported as the run's.
    fn evaluate_ahead(&self) -> bool {
        false
    }
}

/// The response of a closed-loop run (`auv.simulate`).
#[pyclass(module = "auv", frozen, name = "Result")]
pub struct SimResult {
    /// Scenario name.
    #[pyo3(get)]
    name: String,
    /// Times, shape (n,).
    #[pyo3(get)]
    t: Py<PyAny>,
    /// Configuration q = [x, y, z, φ, θ, ψ], shape (n, 6).
    #[pyo3(get)]
    q: Py<PyAny>,
    /// Body inputs v = [v_x, ω_x, ω_y, ω_z], shape (n, 4).
    #[pyo3(get)]
    v: Py<PyAny>,
    /// Chained state x = T(q) (eq. 3.23), shape (n, 6).
    #[pyo3(get)]
    x: Py<PyAny>,
    /// Chained inputs u (eq. 3.25), shape (n, 4).
    #[pyo3(get)]
    u: Py<PyAny>,
    /// Compensator state ζ, shape (n, k) (k = 2 for dynamic feedback, else 0).
    #[pyo3(get)]
    zeta: Py<PyAny>,
    /// Reference configuration q_d, shape (n, 6) (zeros for a point stabilizer).
    #[pyo3(get)]
    q_ref: Py<PyAny>,
    /// Reference body inputs v_d, shape (n, 4).
    #[pyo3(get)]
    v_ref: Py<PyAny>,
    /// Reference chained state x_d, shape (n, 6).
    #[pyo3(get)]
    x_ref: Py<PyAny>,
    /// Reference chained inputs u_d, shape (n, 4).
    #[pyo3(get)]
    u_ref: Py<PyAny>,
    /// q − q_d with the angle differences wrapped to (−π, π], shape (n, 6).
    #[pyo3(get)]
    q_error: Py<PyAny>,
    /// x − x_d, shape (n, 6).
    #[pyo3(get)]
    x_error: Py<PyAny>,
    /// u − u_d, shape (n, 4).
    #[pyo3(get)]
    u_error: Py<PyAny>,
    /// On the REMUS 100 model (`[model] kind = "remus100"`): body velocity
    /// ν = [u, v, w, p, q, r], shape (n, 6); None for the other models.
    #[pyo3(get)]
    nu: Option<Py<PyAny>>,
    /// On the REMUS 100 model: generalized force τ = [X, 0, 0, K, M, N] (N, N m), shape (n, 6);
    /// None for the other models.
    #[pyo3(get)]
    tau: Option<Py<PyAny>>,
    /// On the REMUS 100 model: sideslip β = atan2(v, u) (rad), shape (n,); None otherwise.
    #[pyo3(get)]
    sideslip: Option<Py<PyAny>>,
    /// On the REMUS 100 model: angle of attack α = atan2(w, u) (rad), shape (n,); None
    /// otherwise.
    #[pyo3(get)]
    angle_of_attack: Option<Py<PyAny>>,
    /// Whether the scenario tracks a reference (False for a point stabilizer).
    #[pyo3(get)]
    tracking: bool,
    /// -1 failed (singularity, integrator failure), 0 reached the end of the time span.
    #[pyo3(get)]
    status: i32,
    /// Why the run stopped.
    #[pyo3(get)]
    message: String,
    nfev: usize,
    naccept: usize,
    nreject: usize,
    /// What `to_mcap` needs to record the run again: the scenario and the settings of the
    /// call (absent in a `Result` restored from a pickle of a run with a Python reference).
    recording: Option<Recording>,
}

/// How a run was made, to record it: the core is deterministic, so running the same scenario
/// with the same settings streams the same samples, bit for bit, straight into the recorder
/// (no copy of the samples is kept beside the arrays).
struct Recording {
    scenario: std::sync::Arc<auv_core::scenario::Scenario>,
    overrides: Overrides,
    /// The Python reference callable, if the run had one.
    reference: Option<Py<PyAny>>,
}

#[pymethods]
impl SimResult {
    /// Records the run to an MCAP file that opens in Foxglove (the recorder of the ``auv run``
    /// command: ``/tf``, ``/auv/pose``, ``/auv/path``, ``/auv/reference_path``, ``/auv/events``,
    /// ``/auv/state``; times are simulation time in ns; see ``docs/foxglove.md``).
    ///
    /// The run is made again with the same scenario and settings, straight into the recorder:
    /// the core is deterministic, so the file holds exactly this Result's numbers (a Result
    /// keeps no copy of the samples beside its arrays). This works on an unpickled Result
    /// too, except for a run with a Python ``reference`` callable.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The file to write (overwritten).
    ///
    /// Returns
    /// -------
    /// dict
    ///     ``{"path": str, "samples": int, "messages": int}``.
    ///
    /// Raises
    /// ------
    /// OSError
    ///     The file cannot be written.
    /// ValueError
    ///     The ``Result`` was restored from a pickle of a run with a Python ``reference``
    ///     callable, or that callable returned other values when called again.
    fn to_mcap<'py>(&self, py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
        let rec = self.recording.as_ref().ok_or_else(|| {
            PyValueError::new_err(
                "this Result was restored from a pickle of a run with a Python reference \
                 callable, which cannot be pickled with it; run auv.simulate again to record it",
            )
        })?;
        let record = |reference: Option<&dyn FlatTrajectory>| {
            let settings = auv_core::record::RecordSettings::default();
            let mut recorder = auv_core::record::Recorder::create(&path, &rec.scenario, settings)?;
            let mut failed = None;
            let result = rec
                .scenario
                .run_streaming_with(&rec.overrides.as_core(reference), |s| {
                    if failed.is_none() {
                        failed = recorder.sample(s).err();
                    }
                });
            match failed {
                Some(e) => Err(e),
                None => recorder.finish(&auv_core::record::Outcome::of_streaming(&result)),
            }
        };
        let written = match &rec.reference {
            None => py.detach(|| record(None)),
            Some(fun) => {
                let pyref = PyReference::new(fun.clone_ref(py));
                let written = record(Some(&pyref));
                if let Some(e) = pyref.take_error() {
                    return Err(e);
                }
                written
            }
        };
        let summary = written.map_err(|e| match e {
            auv_core::record::RecordError::Io { .. } => {
                pyo3::exceptions::PyOSError::new_err(e.to_string())
            }
            other => PyValueError::new_err(other.to_string()),
        })?;
        let n = self.t.bind(py).len()?;
        if summary.samples != n {
            return Err(PyValueError::new_err(format!(
                "the recording has {} samples where this Result has {n}: the reference \
                 callable did not return the same values when called again",
                summary.samples
            )));
        }
        let d = PyDict::new(py);
        d.set_item("path", path.display().to_string())?;
        d.set_item("samples", summary.samples)?;
        d.set_item("messages", summary.messages)?;
        Ok(d)
    }

    /// Whether the run reached the end of its time span.
    #[getter]
    fn success(&self) -> bool {
        self.status >= 0
    }

    /// Integrator work: a dict with ``nfev``, ``naccept``, ``nreject``.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("nfev", self.nfev)?;
        d.set_item("naccept", self.naccept)?;
        d.set_item("nreject", self.nreject)?;
        Ok(d)
    }

    /// Pickling: the arrays and fields as a dict, rebuilt by `Result._from_state`.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let py = slf.py();
        let r = slf.get();
        let d = PyDict::new(py);
        for (k, v) in r.arrays() {
            d.set_item(k, v)?;
        }
        for (k, v) in r.dynamic_arrays() {
            d.set_item(k, v)?;
        }
        d.set_item("name", &r.name)?;
        d.set_item("tracking", r.tracking)?;
        d.set_item("status", r.status)?;
        d.set_item("message", &r.message)?;
        d.set_item("nfev", r.nfev)?;
        d.set_item("naccept", r.naccept)?;
        d.set_item("nreject", r.nreject)?;
        // How to record the run again (not for a Python reference callable, which need not
        // pickle).
        if let Some(rec) = r.recording.as_ref().filter(|rec| rec.reference.is_none()) {
            d.set_item("_scenario_toml", rec.scenario.to_toml())?;
            d.set_item("_rtol", rec.overrides.rtol)?;
            d.set_item("_atol", rec.overrides.atol)?;
            d.set_item("_t_eval", rec.overrides.t_eval.clone())?;
        }
        let ctor = py.get_type::<Self>().getattr("_from_state")?;
        let args = pyo3::types::PyTuple::new(py, [d])?;
        pyo3::types::PyTuple::new(py, [ctor, args.into_any()])
    }

    /// Rebuilds a `Result` from the dict of `__reduce__` (pickling only).
    #[staticmethod]
    fn _from_state(state: &Bound<'_, PyDict>) -> PyResult<Self> {
        let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
            state
                .get_item(k)?
                .ok_or_else(|| PyValueError::new_err(format!("Result state lacks {k:?}")))
        };
        let arr = |k: &str| -> PyResult<Py<PyAny>> { Ok(get(k)?.unbind()) };
        // The 6-DOF arrays: None, or absent from a state pickled before they existed.
        let optional = |k: &str| -> PyResult<Option<Py<PyAny>>> {
            Ok(state
                .get_item(k)?
                .filter(|v| !v.is_none())
                .map(Bound::unbind))
        };
        let recording = match state.get_item("_scenario_toml")? {
            None => None,
            Some(toml) => {
                let toml: String = toml.extract()?;
                let scenario = auv_core::scenario::Scenario::from_toml_str(&toml)
                    .map_err(|e| PyValueError::new_err(format!("Result state: {e}")))?;
                let opt = |k: &str| -> PyResult<Option<f64>> {
                    state.get_item(k)?.map_or(Ok(None), |v| v.extract())
                };
                let t_eval: Option<Vec<f64>> = state
                    .get_item("_t_eval")?
                    .map_or(Ok(None), |v| v.extract())?;
                Some(Recording {
                    scenario: scenario.into(),
                    overrides: Overrides {
                        rtol: opt("_rtol")?,
                        atol: opt("_atol")?,
                        t_eval,
                    },
                    reference: None,
                })
            }
        };
        Ok(Self {
            name: get("name")?.extract()?,
            t: arr("t")?,
            q: arr("q")?,
            v: arr("v")?,
            x: arr("x")?,
            u: arr("u")?,
            zeta: arr("zeta")?,
            q_ref: arr("q_ref")?,
            v_ref: arr("v_ref")?,
            x_ref: arr("x_ref")?,
            u_ref: arr("u_ref")?,
            q_error: arr("q_error")?,
            x_error: arr("x_error")?,
            u_error: arr("u_error")?,
            nu: optional("nu")?,
            tau: optional("tau")?,
            sideslip: optional("sideslip")?,
            angle_of_attack: optional("angle_of_attack")?,
            tracking: get("tracking")?.extract()?,
            status: get("status")?.extract()?,
            message: get("message")?.extract()?,
            nfev: get("nfev")?.extract()?,
            naccept: get("naccept")?.extract()?,
            nreject: get("nreject")?.extract()?,
            recording,
        })
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let n = self.t.bind(py).len().unwrap_or(0);
        format!(
            "Result(name={:?}, samples={n}, status={}, message={:?})",
            self.name, self.status, self.message
        )
    }
}

impl SimResult {
    fn arrays(&self) -> [(&'static str, &Py<PyAny>); 13] {
        [
            ("t", &self.t),
            ("q", &self.q),
            ("v", &self.v),
            ("x", &self.x),
            ("u", &self.u),
            ("zeta", &self.zeta),
            ("q_ref", &self.q_ref),
            ("v_ref", &self.v_ref),
            ("x_ref", &self.x_ref),
            ("u_ref", &self.u_ref),
            ("q_error", &self.q_error),
            ("x_error", &self.x_error),
            ("u_error", &self.u_error),
        ]
    }

    /// The 6-DOF arrays (each None for a kinematic run).
    fn dynamic_arrays(&self) -> [(&'static str, &Option<Py<PyAny>>); 4] {
        [
            ("nu", &self.nu),
            ("tau", &self.tau),
            ("sideslip", &self.sideslip),
            ("angle_of_attack", &self.angle_of_attack),
        ]
    }
}

fn zero_reference(t: f64) -> ReferencePoint {
    ReferencePoint {
        t,
        flat: FlatOutputs::new(Vector4::zeros(), Vector4::zeros(), Vector4::zeros()),
        x: Vector6::zeros(),
        u: Vector4::zeros(),
        q: Vector6::zeros(),
        v: Vector4::zeros(),
    }
}

// `build_result` stores every row in a `[f64; 6]`.
const _: () = assert!(MAX_COMPENSATOR <= 6);

/// The columns of a `Result`, filled one sample at a time, each column written once into its
/// own buffer: 13 arrays of n rows, and the 6-DOF ones when the model has them.
struct Columns {
    compensator_dim: usize,
    dynamic: bool,
    tracking: Option<bool>,
    t: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
    zeta: Vec<f64>,
    q_ref: Vec<f64>,
    v_ref: Vec<f64>,
    x_ref: Vec<f64>,
    u_ref: Vec<f64>,
    q_error: Vec<f64>,
    x_error: Vec<f64>,
    u_error: Vec<f64>,
    nu: Vec<f64>,
    tau: Vec<f64>,
    sideslip: Vec<f64>,
    angle_of_attack: Vec<f64>,
}

impl Columns {
    fn new(n: usize, compensator_dim: usize, dynamic: bool) -> Self {
        let col = |k: usize| Vec::<f64>::with_capacity(n * k);
        let dyn_col = |k: usize| if dynamic { col(k) } else { Vec::new() };
        Self {
            compensator_dim,
            dynamic,
            tracking: None,
            t: col(1),
            q: col(6),
            v: col(4),
            x: col(6),
            u: col(4),
            zeta: col(compensator_dim),
            q_ref: col(6),
            v_ref: col(4),
            x_ref: col(6),
            u_ref: col(4),
            q_error: col(6),
            x_error: col(6),
            u_error: col(4),
            nu: dyn_col(6),
            tau: dyn_col(6),
            sideslip: dyn_col(1),
            angle_of_attack: dyn_col(1),
        }
    }

    fn push(&mut self, sample: &ScenarioSample) {
        let s = &sample.base;
        self.tracking.get_or_insert(s.reference.is_some());
        // A point stabilizer has no reference: it is the origin (zeros) in every column, and
        // the errors are taken against it. The sample is read in place (it is 592 bytes).
        let origin;
        let r = match &s.reference {
            Some(r) => r,
            None => {
                origin = zero_reference(s.t);
                &origin
            }
        };
        self.t.push(s.t);
        self.q.extend_from_slice(s.q.as_slice());
        self.v.extend_from_slice(s.v.as_slice());
        self.x.extend_from_slice(s.x.as_slice());
        self.u.extend_from_slice(s.u.as_slice());
        self.zeta.extend(s.zeta.iter().take(self.compensator_dim));
        self.q_ref.extend_from_slice(r.q.as_slice());
        self.v_ref.extend_from_slice(r.v.as_slice());
        self.x_ref.extend_from_slice(r.x.as_slice());
        self.u_ref.extend_from_slice(r.u.as_slice());
        self.q_error.extend_from_slice(r.q_error(&s.q).as_slice());
        self.x_error.extend_from_slice(r.x_error(&s.x).as_slice());
        self.u_error.extend_from_slice(r.u_error(&s.u).as_slice());
        if self.dynamic {
            // The 6-DOF quantities (NaN in a sample without them, which a 6-DOF run does not
            // have).
            let d = sample.dynamics.unwrap_or(DynamicState {
                nu: Vector6::from_element(f64::NAN),
                tau: Vector6::from_element(f64::NAN),
                sideslip: f64::NAN,
                angle_of_attack: f64::NAN,
            });
            self.nu.extend_from_slice(d.nu.as_slice());
            self.tau.extend_from_slice(d.tau.as_slice());
            self.sideslip.push(d.sideslip);
            self.angle_of_attack.push(d.angle_of_attack);
        }
    }

    /// The `Result` holding these columns as numpy arrays (moved, not copied).
    fn into_result(self, py: Python<'_>, name: &str, summary: &RunSummary) -> PyResult<SimResult> {
        let n = self.t.len();
        let dynamic = self.dynamic;
        // One numpy array on the column's buffer (no copy, and no reshaped view of a flat
        // array: one Python object fewer per column).
        let array = |flat: Vec<f64>, k: usize| -> PyResult<Py<PyAny>> {
            let a = Array2::from_shape_vec((n, k), flat)
                .map_err(|e| PyValueError::new_err(format!("internal: a column's shape: {e}")))?;
            Ok(PyArray2::from_owned_array(py, a).into_any().unbind())
        };
        let optional = |flat: Vec<f64>, k: usize| dynamic.then(|| array(flat, k)).transpose();
        let vector =
            |flat: Vec<f64>| dynamic.then(|| PyArray1::from_vec(py, flat).into_any().unbind());
        let status = match summary.status {
            Status::Failed => -1,
            Status::Finished => 0,
            Status::TerminalEvent => 1,
        };
        Ok(SimResult {
            name: name.to_owned(),
            t: PyArray1::from_vec(py, self.t).into_any().unbind(),
            q: array(self.q, 6)?,
            v: array(self.v, 4)?,
            x: array(self.x, 6)?,
            u: array(self.u, 4)?,
            zeta: array(self.zeta, self.compensator_dim)?,
            q_ref: array(self.q_ref, 6)?,
            v_ref: array(self.v_ref, 4)?,
            x_ref: array(self.x_ref, 6)?,
            u_ref: array(self.u_ref, 4)?,
            q_error: array(self.q_error, 6)?,
            x_error: array(self.x_error, 6)?,
            u_error: array(self.u_error, 4)?,
            nu: optional(self.nu, 6)?,
            tau: optional(self.tau, 6)?,
            sideslip: vector(self.sideslip),
            angle_of_attack: vector(self.angle_of_attack),
            tracking: self.tracking.unwrap_or(true),
            status,
            message: summary.message.clone(),
            nfev: summary.stats.nfev,
            naccept: summary.stats.naccept,
            nreject: summary.stats.nreject,
            recording: None,
        })
    }
}

/// Settings of one `simulate` call, read from Python.
#[derive(Clone)]
struct Overrides {
    rtol: Option<f64>,
    atol: Option<f64>,
    t_eval: Option<Vec<f64>>,
}

impl Overrides {
    fn as_core<'a>(&'a self, reference: Option<&'a dyn FlatTrajectory>) -> RunOverrides<'a> {
        RunOverrides {
            rtol: self.rtol,
            atol: self.atol,
            t_eval: self.t_eval.as_deref(),
            reference,
            parallel_samples: false,
            interrupt: None,
        }
    }
}

/// Ctrl-C during a run whose GIL is released: Python's signal handler only sets a flag, which
/// [`requested`](Self::interrupt) reads now and then (through `check_signals`, which sees it
/// on the main thread) and which stops the run; the `KeyboardInterrupt` it raises is kept to
/// be raised when the run has returned, with the partial `Result`.
#[derive(Default)]
struct KeyboardInterrupt {
    raised: Arc<Mutex<Option<PyErr>>>,
}

impl KeyboardInterrupt {
    fn interrupt(&self) -> Interrupt {
        let raised = Arc::clone(&self.raised);
        Interrupt::new(move || {
            Python::attach(|py| match py.check_signals() {
                Ok(()) => false,
                Err(e) => {
                    if let Ok(mut slot) = raised.lock() {
                        slot.get_or_insert(e);
                    }
                    true
                }
            })
        })
    }

    fn take(&self) -> Option<PyErr> {
        self.raised.lock().ok().and_then(|mut e| e.take())
    }
}

/// Whether a single run of `samples` output points should integrate on a second core while
/// this thread computes the samples (the results are the same bit for bit either way).
///
/// It pays when the other core is there, the samples are many enough to be worth handing over,
/// and the pool's worker is awake, or the samples outweigh waking it: waking a sleeping worker
/// on an idle virtual CPU costs 100–250 µs here. So a call within [`WARM`] of the previous one
/// (a loop over runs) goes parallel, and so does a run of [`ALWAYS_SAMPLES`] output points or
/// more; a first or isolated call with fewer runs on this thread
/// (`cargo bench -p auv-core --bench call_latency`, `bench/bench.py --only edge`).
fn parallel_samples_pay(samples: usize) -> bool {
    /// Below this many output points the samples cost less than the hand-over.
    const MIN_SAMPLES: usize = 64;
    crate::available_cores() >= 2
        && samples >= MIN_SAMPLES
        && (samples >= ALWAYS_SAMPLES
            || LAST_RUN_END
                .lock()
                .ok()
                .and_then(|last| *last)
                .is_some_and(|t| t.elapsed() < WARM))
}

/// When the last `simulate` call of this process ended: the pool's worker is still awake for
/// about [`WARM`] after a run.
static LAST_RUN_END: Mutex<Option<std::time::Instant>> = Mutex::new(None);
/// How long the core run of the last `simulate` call of this process took, in seconds (the
/// bits of an `f64`), for [`last_run_seconds`].
static LAST_RUN_SECONDS: AtomicU64 = AtomicU64::new(0);

/// The seconds that the core run of the last `auv.simulate` call (without a Python
/// reference) took, inside the call: what the call cost beyond it is the Python edge. For the
/// benchmarks (`bench/bench.py --only edge`), which subtract the two in one process instead
/// of comparing with a separate Rust process on a host whose speed drifts.
#[pyfunction]
#[pyo3(name = "_last_run_seconds")]
pub fn last_run_seconds() -> f64 {
    f64::from_bits(LAST_RUN_SECONDS.load(Ordering::Relaxed))
}

/// How recent the last run must be for the pool's worker to be counted awake.
const WARM: std::time::Duration = std::time::Duration::from_millis(1);

/// From this many output points a run goes parallel even with the pool's worker asleep.
///
/// A cold parallel call of book-4.3 (1001 points) costs no more than the call on one thread:
/// after 45 ms of other work (as `bench/bench.py` runs the scipy loop before it), 372–405 µs
/// against 380–443 µs (medians of 25 calls, three processes each, 2026-12-23); back to back,
/// 199–253 µs against 332–334 µs. It leaves the worker awake for the next call. The rule was
/// 2048 points before, when a cold start was worth it from about there (docs/benchmarks.md).
const ALWAYS_SAMPLES: usize = 1000;

/// What one run produced, before it meets Python.
struct Outcome {
    columns: Columns,
    summary: RunSummary,
    error: Option<Error>,
}

fn run_one(scenario: &Scenario, overrides: &RunOverrides<'_>) -> Outcome {
    let dynamic = matches!(scenario.inner.spec().model, ModelSpec::Remus100 { .. });
    let n = expected_samples(scenario, overrides);
    let mut columns = Columns::new(n, scenario.inner.compensator_dim(), dynamic);
    // Each sample goes into the columns as it comes, on this thread (with parallel samples
    // beside the integration on the other core). Gathering the samples first and filling the
    // columns after the run was measured too: no faster on one thread (book-4.3, 1 ms between
    // calls: 473–481 against 470–478 µs), slower after 20 ms of other work (530 against
    // 483–490 µs: 600 kB more memory to bring back into the caches).
    let end = scenario
        .inner
        .run_streaming_with(overrides, |s| columns.push(s));
    let (summary, error) = match end {
        Ok(s) => (s, None),
        Err(f) => (f.partial, Some(f.error)),
    };
    Outcome {
        columns,
        summary,
        error,
    }
}

/// The number of output samples a run will deliver if it reaches its end (the `t_eval`
/// override, or the scenario's grid), to size the sample buffer once; 256 without a grid.
fn expected_samples(scenario: &Scenario, overrides: &RunOverrides<'_>) -> usize {
    const MAX_RESERVE: f64 = 1e6;
    if let Some(t) = overrides.t_eval {
        return t.len();
    }
    let time = &scenario.inner.spec().time;
    match time.step {
        Some(step) if step > 0.0 => {
            let n = ((time.end - time.start) / step).round() + 2.0;
            if n.is_finite() && n > 0.0 {
                // At most MAX_RESERVE: a longer run grows the buffer as it goes.
                n.min(MAX_RESERVE) as usize
            } else {
                256
            }
        }
        _ => 256,
    }
}

/// The `Result` of one outcome, whether or not the run reached its end.
fn result_object(
    py: Python<'_>,
    scenario: &Scenario,
    columns: Columns,
    summary: &RunSummary,
    recording: Recording,
) -> PyResult<Py<PyAny>> {
    let mut result = columns.into_result(py, scenario.inner.name(), summary)?;
    result.recording = Some(recording);
    Ok(Py::new(py, result)?.into_any())
}

/// The Python value of one outcome: the `Result`, or the exception (with `.result`).
fn finish(
    py: Python<'_>,
    scenario: &Scenario,
    outcome: Outcome,
    recording: Recording,
    ignore_errors: bool,
) -> PyResult<Py<PyAny>> {
    let Outcome {
        columns,
        summary,
        error,
    } = outcome;
    let result = result_object(py, scenario, columns, &summary, recording)?;
    match error {
        None => Ok(result),
        Some(Error::InvalidParameter {
            name,
            value,
            reason,
        }) => Err(to_pyerr(
            py,
            Error::InvalidParameter {
                name,
                value,
                reason,
            },
            None,
        )),
        Some(_) if ignore_errors => Ok(result),
        Some(error) => {
            let err = to_pyerr(py, error, None);
            err.value(py).setattr("result", result)?;
            Err(err)
        }
    }
}

fn overrides(
    rtol: Option<f64>,
    atol: Option<f64>,
    t_eval: Option<&Bound<'_, PyAny>>,
) -> PyResult<Overrides> {
    let t_eval = match t_eval.filter(|t| !t.is_none()) {
        Some(t) => Some(vector(t, "t_eval")?),
        None => None,
    };
    Ok(Overrides { rtol, atol, t_eval })
}

/// Runs a scenario. See the Python wrapper `auv.simulate` for the documentation.
#[pyfunction]
#[pyo3(signature = (scenario, *, rtol=None, atol=None, t_eval=None, reference=None, ignore_errors=false))]
pub fn simulate(
    py: Python<'_>,
    scenario: &Bound<'_, Scenario>,
    rtol: Option<f64>,
    atol: Option<f64>,
    t_eval: Option<&Bound<'_, PyAny>>,
    reference: Option<&Bound<'_, PyAny>>,
    ignore_errors: bool,
) -> PyResult<Py<PyAny>> {
    let scenario = scenario.get();
    let o = overrides(rtol, atol, t_eval)?;
    let reference = reference.filter(|r| !r.is_none());
    let keyboard = KeyboardInterrupt::default();
    let (outcome, callable_error) = match reference {
        None => py.detach(|| {
            let interrupt = keyboard.interrupt();
            let mut core = o.as_core(None);
            core.interrupt = Some(&interrupt);
            core.parallel_samples = parallel_samples_pay(expected_samples(scenario, &core));
            let start = std::time::Instant::now();
            let outcome = run_one(scenario, &core);
            let end = std::time::Instant::now();
            LAST_RUN_SECONDS.store((end - start).as_secs_f64().to_bits(), Ordering::Relaxed);
            if let Ok(mut last) = LAST_RUN_END.lock() {
                *last = Some(end);
            }
            (outcome, keyboard.take())
        }),
        Some(r) => {
            if !r.is_callable() {
                return Err(PyTypeError::new_err(
                    "reference must be callable as reference(t) -> (value, rate, accel)",
                ));
            }
            let pyref = PyReference::new(r.clone().unbind());
            let outcome = run_one(scenario, &o.as_core(Some(&pyref)));
            (outcome, pyref.take_error())
        }
    };
    let recording = Recording {
        scenario: scenario.inner.clone(),
        overrides: o,
        reference: reference.map(|r| r.clone().unbind()),
    };
    if let Some(e) = callable_error {
        // The callable's own exception (or Ctrl-C's `KeyboardInterrupt`), unchanged but for
        // `.result`: the samples before it. (One whose class takes no attributes goes
        // without.)
        let result = result_object(py, scenario, outcome.columns, &outcome.summary, recording)?;
        let _ = e.value(py).setattr("result", result);
        return Err(e);
    }
    finish(py, scenario, outcome, recording, ignore_errors)
}

/// Runs scenarios in parallel on `threads` threads (GIL released); results in input order,
/// a failed run's exception in its slot. See the Python wrapper `auv.simulate_many`.
#[pyfunction]
#[pyo3(signature = (scenarios, *, threads=None, rtol=None, atol=None, t_eval=None))]
pub fn simulate_many<'py>(
    py: Python<'py>,
    scenarios: &Bound<'py, PyAny>,
    threads: Option<usize>,
    rtol: Option<f64>,
    atol: Option<f64>,
    t_eval: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let mut list: Vec<Scenario> = Vec::new();
    for item in scenarios.try_iter()? {
        let item = item?;
        let s = item.cast::<Scenario>().map_err(|_| {
            PyTypeError::new_err(format!(
                "simulate_many expects auv.Scenario objects, got {}",
                item.get_type()
            ))
        })?;
        list.push(s.get().clone()); // a handle: the core scenario is shared
    }
    let threads = match threads {
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(n) => n,
        None => crate::available_cores(),
    }
    .min(list.len().max(1));
    let o = overrides(rtol, atol, t_eval)?;
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Outcome>>> = list.iter().map(|_| Mutex::new(None)).collect();
    let interrupted = with_ctrl_c(py, threads, |interrupt, stop| {
        let mut core = o.as_core(None);
        core.interrupt = Some(interrupt);
        while !stop.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(s) = list.get(i) else { break };
            let outcome = run_one(s, &core);
            if let Ok(mut slot) = slots[i].lock() {
                *slot = Some(outcome);
            }
        }
    });
    let outcomes = slots.into_iter().map(|m| m.into_inner().ok().flatten());
    let out = PyList::empty(py);
    for (s, outcome) in list.iter().zip(outcomes) {
        let outcome = match outcome {
            Some(outcome) => outcome,
            // Not run: interrupted before it started.
            None if interrupted.is_some() => {
                out.append(py.None())?;
                continue;
            }
            None => Outcome {
                columns: Columns::new(0, 0, false),
                summary: RunSummary {
                    t: f64::NAN,
                    samples: 0,
                    stats: auv_core::integrate::Stats::default(),
                    status: Status::Failed,
                    message: "the worker thread failed".to_owned(),
                },
                error: Some(Error::InvalidParameter {
                    name: "threads",
                    value: f64::NAN,
                    reason: "a worker thread failed",
                }),
            },
        };
        let recording = Recording {
            scenario: s.inner.clone(),
            overrides: o.clone(),
            reference: None,
        };
        match finish(py, s, outcome, recording, false) {
            Ok(r) => out.append(r)?,
            Err(e) => out.append(e.into_value(py))?,
        }
    }
    if let Some(e) = interrupted {
        // Ctrl-C: raised, with what the batch computed (None for the runs not started).
        let _ = e.value(py).setattr("results", &out);
        return Err(e);
    }
    Ok(out)
}

/// Runs `work(interrupt, stop)` on `threads` scoped threads with the GIL released, while this
/// thread, the one that sees Python's signals, watches for Ctrl-C (every 20 ms, and when a
/// worker ends). On Ctrl-C `stop` is set and `interrupt` says yes, so the runs in progress
/// end as interrupted and the workers start no other; the `KeyboardInterrupt` is returned.
pub(crate) fn with_ctrl_c(
    py: Python<'_>,
    threads: usize,
    work: impl Fn(&Interrupt, &AtomicBool) + Sync,
) -> Option<PyErr> {
    let keyboard = KeyboardInterrupt::default();
    let stop = Arc::new(AtomicBool::new(false));
    py.detach(|| {
        let interrupt = {
            let stop = Arc::clone(&stop);
            Interrupt::new(move || stop.load(Ordering::Relaxed))
        };
        let working = AtomicUsize::new(threads);
        let this = std::thread::current();
        std::thread::scope(|scope| {
            for _ in 0..threads {
                scope.spawn(|| {
                    // Counted out however the worker ends, and this thread woken.
                    let _done = Done(&working, &this);
                    work(&interrupt, &stop);
                });
            }
            let watch = keyboard.interrupt();
            while working.load(Ordering::Acquire) > 0 {
                std::thread::park_timeout(std::time::Duration::from_millis(20));
                if working.load(Ordering::Acquire) > 0 && watch.requested() {
                    stop.store(true, Ordering::Relaxed);
                }
            }
        });
    });
    keyboard.take()
}

/// Counts a worker of [`with_ctrl_c`] out when it ends (even by a panic) and wakes the
/// thread that waits for them.
struct Done<'a>(&'a AtomicUsize, &'a std::thread::Thread);

impl Drop for Done<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::Release);
        self.1.unpark();
    }
}
