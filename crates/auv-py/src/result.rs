//! The `Result` of a closed-loop run (`auv.simulate`): numpy arrays, and what it takes to
//! record the run again (`to_mcap`) and to pickle it.

use std::path::PathBuf;

use auv_core::integrate::Status;
use auv_core::reference::FlatTrajectory;
use auv_core::scenario::RunOverrides;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::derived::{Derived, Lazy};
use crate::reference::PyReference;

/// The response of a closed-loop run (`auv.simulate`).
#[pyclass(module = "auv", frozen, name = "Result")]
pub struct SimResult {
    /// Scenario name.
    #[pyo3(get)]
    pub(crate) name: String,
    /// Times, shape (n,).
    #[pyo3(get)]
    pub(crate) t: Py<PyAny>,
    /// Configuration q = [x, y, z, φ, θ, ψ], shape (n, 6).
    #[pyo3(get)]
    pub(crate) q: Py<PyAny>,
    pub(crate) v: Option<Py<PyAny>>,
    pub(crate) x: Option<Py<PyAny>>,
    pub(crate) u: Option<Py<PyAny>>,
    /// Compensator state ζ, shape (n, k) (k = 2 for dynamic feedback, else 0).
    #[pyo3(get)]
    pub(crate) zeta: Py<PyAny>,
    pub(crate) q_ref: Option<Py<PyAny>>,
    pub(crate) v_ref: Option<Py<PyAny>>,
    pub(crate) x_ref: Option<Py<PyAny>>,
    pub(crate) u_ref: Option<Py<PyAny>>,
    pub(crate) q_error: Option<Py<PyAny>>,
    pub(crate) x_error: Option<Py<PyAny>>,
    pub(crate) u_error: Option<Py<PyAny>>,
    /// On the REMUS 100 model (`[model] kind = "remus100"`): body velocity
    /// ν = [u, v, w, p, q, r], shape (n, 6); None for the other models.
    #[pyo3(get)]
    pub(crate) nu: Option<Py<PyAny>>,
    /// On the REMUS 100 model: generalized force τ = [X, 0, 0, K, M, N] (N, N m), shape (n, 6);
    /// None for the other models.
    #[pyo3(get)]
    pub(crate) tau: Option<Py<PyAny>>,
    /// On the REMUS 100 model: sideslip β = atan2(v, u) (rad), shape (n,); None otherwise.
    #[pyo3(get)]
    pub(crate) sideslip: Option<Py<PyAny>>,
    /// On the REMUS 100 model: angle of attack α = atan2(w, u) (rad), shape (n,); None
    /// otherwise.
    #[pyo3(get)]
    pub(crate) angle_of_attack: Option<Py<PyAny>>,
    /// With `[model.actuators]` (the REMUS 100 driven by its propeller and fins): shaft speed
    /// n (rev/s), shape (n,); None for a run without actuators.
    #[pyo3(get)]
    pub(crate) shaft_speed: Option<Py<PyAny>>,
    /// With `[model.actuators]`: the fin angles δ (rad) [upper rudder, lower rudder, port
    /// stern plane, starboard stern plane], shape (n, 4); None without actuators.
    #[pyo3(get)]
    pub(crate) fins: Option<Py<PyAny>>,
    /// With `[model.actuators]`: the allocation's shaft-speed command n_c (rev/s), shape (n,);
    /// None without actuators.
    #[pyo3(get)]
    pub(crate) shaft_speed_command: Option<Py<PyAny>>,
    /// With `[model.actuators]`: the allocation's fin-angle commands δ_c (rad), in the order
    /// of `fins`, shape (n, 4); None without actuators.
    #[pyo3(get)]
    pub(crate) fin_commands: Option<Py<PyAny>>,
    /// With `[model.actuators]`: the velocity loop's wanted force on the actuated rows
    /// [X, K, M, N] (N, N m), as an equivalent force, shape (n, 4); None without actuators.
    #[pyo3(get)]
    pub(crate) tau_wanted: Option<Py<PyAny>>,
    /// With `[model.actuators]`: the force the actuators give in their present state, on the
    /// rows and terms of `tau_wanted`, shape (n, 4); None without actuators.
    #[pyo3(get)]
    pub(crate) tau_achieved: Option<Py<PyAny>>,
    /// With `[model.actuators]`: whether any actuator is at a limit (any flag of
    /// `saturation`), bool, shape (n,); None without actuators.
    #[pyo3(get)]
    pub(crate) saturated: Option<Py<PyAny>>,
    /// With `[model.actuators]`: which actuator is at which limit, bool, shape (n, 9): column 0
    /// the shaft (propeller force at the end of its range), 1–4 the fins' angle limits and
    /// 5–8 their rate limits (fins in the order of `fins`); None without actuators.
    #[pyo3(get)]
    pub(crate) saturation: Option<Py<PyAny>>,
    /// With `[model.actuators]`: the time (s) the actuators spent at a limit, the sum of the
    /// output intervals `t[i+1] − t[i]` whose first sample `i` is `saturated` (as fine as the
    /// output grid); None without actuators.
    #[pyo3(get)]
    pub(crate) time_saturated: Option<f64>,
    /// On a line-of-sight run (`[controller] kind = "line-of-sight"`): the arc length (m) of
    /// the virtual target on the `[mission]` path, shape (n,); None for the other runs.
    #[pyo3(get)]
    pub(crate) path_s: Option<Py<PyAny>>,
    /// On a line-of-sight run: the active leg, the index of the path's segment holding the
    /// target, int, shape (n,).
    #[pyo3(get)]
    pub(crate) segment: Option<Py<PyAny>>,
    /// On a line-of-sight run: the track errors [along, cross, vertical] (m; ahead, to
    /// starboard, below positive), shape (n, 3).
    #[pyo3(get)]
    pub(crate) track_error: Option<Py<PyAny>>,
    /// On a line-of-sight run: the desired heading ψ_d (rad), shape (n,).
    #[pyo3(get)]
    pub(crate) heading_d: Option<Py<PyAny>>,
    /// On a line-of-sight run: the desired pitch θ_d (rad), shape (n,).
    #[pyo3(get)]
    pub(crate) pitch_d: Option<Py<PyAny>>,
    /// On a line-of-sight run: the horizontal and vertical laws' states (e_i or β̂),
    /// shape (n, 2).
    #[pyo3(get)]
    pub(crate) law_states: Option<Py<PyAny>>,
    /// On a line-of-sight run over a `[seabed]`: the altitude above it (m), shape (n,).
    #[pyo3(get)]
    pub(crate) altitude: Option<Py<PyAny>>,
    /// Whether the scenario tracks a reference (False for a point stabilizer and a
    /// line-of-sight run).
    #[pyo3(get)]
    pub(crate) tracking: bool,
    /// -1 failed (singularity, integrator failure), 0 reached the end of the time span.
    #[pyo3(get)]
    pub(crate) status: i32,
    /// Why the run stopped.
    #[pyo3(get)]
    pub(crate) message: String,
    pub(crate) nfev: usize,
    pub(crate) naccept: usize,
    pub(crate) nreject: usize,
    /// What `to_mcap` needs to record the run again: the scenario and the settings of the
    /// call (absent in a `Result` restored from a pickle of a run with a Python reference).
    pub(crate) recording: Option<Recording>,
    /// On a kinematic run: its states, from which the ten columns above that are None are
    /// derived when first read (see `derived.rs`).
    pub(crate) lazy: Option<Lazy>,
}

/// How a run was made, to record it: the core is deterministic, so running the same scenario
/// with the same settings streams the same samples, bit for bit, straight into the recorder
/// (no copy of the samples is kept beside the arrays).
pub(crate) struct Recording {
    pub(crate) scenario: std::sync::Arc<auv_core::scenario::Scenario>,
    pub(crate) overrides: Overrides,
    /// The Python reference callable, if the run had one.
    pub(crate) reference: Option<Py<PyAny>>,
}

#[pymethods]
impl SimResult {
    /// The run as a pandas DataFrame indexed by ``t``, the columns named as in the MCAP
    /// recording (``q.x``, ``error.chained.x3``, ``dynamics.nu.u``, ``actuators.shaft_rpm``).
    /// Needs pandas (``pip install 'auv[pandas]'``).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("auv._frames")?
            .call_method1("result_frame", (slf,))
    }

    /// Figures of the run, a shortcut to :mod:`auv.plot`: ``plot("position")`` is
    /// ``auv.plot.position(result)``; ``plot()`` or ``plot(["position", "path_3d"])`` is
    /// ``auv.plot.figures(result, names)``, a dict of figures. ``"actuators"`` draws
    /// :func:`auv.plot.actuators`. Needs matplotlib (``pip install 'auv[plot]'``).
    #[pyo3(signature = (names=None))]
    fn plot<'py>(
        slf: &Bound<'py, Self>,
        names: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        slf.py()
            .import("auv.plot")?
            .call_method1("of_result", (slf, names))
    }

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
            let settings = auv_record::RecordSettings::default();
            let mut recorder = auv_record::Recorder::create(&path, &rec.scenario, settings)?;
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
                None => recorder.finish(&auv_record::Outcome::of_streaming(&result)),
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
            auv_record::RecordError::Io { .. } => {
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

    /// Body inputs v = [v_x, ω_x, ω_y, ω_z], shape (n, 4).
    #[getter]
    fn v(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.derived_column(py, |r| &r.v, |d| &d.v)?
            .ok_or_else(|| PyValueError::new_err("internal: a Result without v"))
    }

    /// Chained state x = T(q) (eq. 3.23), shape (n, 6).
    #[getter]
    fn x(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.x, |d| &d.x)
    }

    /// Chained inputs u (eq. 3.25), shape (n, 4).
    #[getter]
    fn u(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.u, |d| &d.u)
    }

    /// Reference configuration q_d, shape (n, 6) (zeros for a point stabilizer).
    #[getter]
    fn q_ref(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.q_ref, |d| &d.q_ref)
    }

    /// Reference body inputs v_d, shape (n, 4).
    #[getter]
    fn v_ref(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.v_ref, |d| &d.v_ref)
    }

    /// Reference chained state x_d, shape (n, 6).
    #[getter]
    fn x_ref(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.x_ref, |d| &d.x_ref)
    }

    /// Reference chained inputs u_d, shape (n, 4).
    #[getter]
    fn u_ref(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.u_ref, |d| &d.u_ref)
    }

    /// q − q_d with the angle differences wrapped to (−π, π], shape (n, 6).
    #[getter]
    fn q_error(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.q_error, |d| &d.q_error)
    }

    /// x − x_d, shape (n, 6).
    #[getter]
    fn x_error(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.x_error, |d| &d.x_error)
    }

    /// u − u_d, shape (n, 4).
    #[getter]
    fn u_error(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        self.derived_column(py, |r| &r.u_error, |d| &d.u_error)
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
        for (k, v) in r.chained_arrays(py)? {
            d.set_item(k, v)?;
        }
        for (k, v) in r.dynamic_arrays() {
            d.set_item(k, v)?;
        }
        for (k, v) in r.guidance_arrays() {
            d.set_item(k, v)?;
        }
        for (k, v) in r.actuator_arrays() {
            d.set_item(k, v)?;
        }
        d.set_item("time_saturated", r.time_saturated)?;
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
        // The 6-DOF and actuator arrays: None, or absent from a state pickled before they
        // existed.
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
            v: Some(arr("v")?),
            x: optional("x")?,
            u: optional("u")?,
            zeta: arr("zeta")?,
            q_ref: optional("q_ref")?,
            v_ref: optional("v_ref")?,
            x_ref: optional("x_ref")?,
            u_ref: optional("u_ref")?,
            q_error: optional("q_error")?,
            x_error: optional("x_error")?,
            u_error: optional("u_error")?,
            nu: optional("nu")?,
            tau: optional("tau")?,
            sideslip: optional("sideslip")?,
            angle_of_attack: optional("angle_of_attack")?,
            shaft_speed: optional("shaft_speed")?,
            fins: optional("fins")?,
            shaft_speed_command: optional("shaft_speed_command")?,
            fin_commands: optional("fin_commands")?,
            tau_wanted: optional("tau_wanted")?,
            tau_achieved: optional("tau_achieved")?,
            saturated: optional("saturated")?,
            saturation: optional("saturation")?,
            time_saturated: state
                .get_item("time_saturated")?
                .map_or(Ok(None), |v| v.extract())?,
            path_s: optional("path_s")?,
            segment: optional("segment")?,
            track_error: optional("track_error")?,
            heading_d: optional("heading_d")?,
            pitch_d: optional("pitch_d")?,
            law_states: optional("law_states")?,
            altitude: optional("altitude")?,
            tracking: get("tracking")?.extract()?,
            status: get("status")?.extract()?,
            message: get("message")?.extract()?,
            nfev: get("nfev")?.extract()?,
            naccept: get("naccept")?.extract()?,
            nreject: get("nreject")?.extract()?,
            recording,
            lazy: None,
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

/// A column of a `Result` and its name.
type NamedColumn = (&'static str, Option<Py<PyAny>>);

/// `Result.status`: -1 failed, 0 reached the end, 1 stopped by a terminal event.
pub(crate) const fn status_code(status: Status) -> i32 {
    match status {
        Status::Failed => -1,
        Status::Finished => 0,
        Status::TerminalEvent => 1,
    }
}

impl SimResult {
    fn arrays(&self) -> [(&'static str, &Py<PyAny>); 3] {
        [("t", &self.t), ("q", &self.q), ("zeta", &self.zeta)]
    }

    /// A column that a kinematic run derives from its states when first read (`derived`),
    /// or that the run computed (`eager`).
    fn derived_column(
        &self,
        py: Python<'_>,
        eager: impl Fn(&Self) -> &Option<Py<PyAny>>,
        derived: impl Fn(&Derived) -> &Py<PyAny>,
    ) -> PyResult<Option<Py<PyAny>>> {
        match &self.lazy {
            Some(lazy) => Ok(Some(derived(lazy.derived(py)?).clone_ref(py))),
            None => Ok(eager(self).as_ref().map(|a| a.clone_ref(py))),
        }
    }

    /// `v` and the chained, reference and error arrays (these None for a line-of-sight run),
    /// derived if they were not yet.
    fn chained_arrays(&self, py: Python<'_>) -> PyResult<[NamedColumn; 10]> {
        Ok([
            ("v", Some(self.v(py)?)),
            ("x", self.x(py)?),
            ("u", self.u(py)?),
            ("q_ref", self.q_ref(py)?),
            ("v_ref", self.v_ref(py)?),
            ("x_ref", self.x_ref(py)?),
            ("u_ref", self.u_ref(py)?),
            ("q_error", self.q_error(py)?),
            ("x_error", self.x_error(py)?),
            ("u_error", self.u_error(py)?),
        ])
    }

    /// The path following's arrays (each None but on a line-of-sight run; `altitude` needs a `[seabed]` too).
    fn guidance_arrays(&self) -> [(&'static str, &Option<Py<PyAny>>); 7] {
        [
            ("path_s", &self.path_s),
            ("segment", &self.segment),
            ("track_error", &self.track_error),
            ("heading_d", &self.heading_d),
            ("pitch_d", &self.pitch_d),
            ("law_states", &self.law_states),
            ("altitude", &self.altitude),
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

    /// The actuators' arrays (each None for a run without `[model.actuators]`).
    fn actuator_arrays(&self) -> [(&'static str, &Option<Py<PyAny>>); 8] {
        [
            ("shaft_speed", &self.shaft_speed),
            ("fins", &self.fins),
            ("shaft_speed_command", &self.shaft_speed_command),
            ("fin_commands", &self.fin_commands),
            ("tau_wanted", &self.tau_wanted),
            ("tau_achieved", &self.tau_achieved),
            ("saturated", &self.saturated),
            ("saturation", &self.saturation),
        ]
    }
}

/// Settings of one `simulate` call, read from Python.
#[derive(Clone)]
pub(crate) struct Overrides {
    pub(crate) rtol: Option<f64>,
    pub(crate) atol: Option<f64>,
    pub(crate) t_eval: Option<Vec<f64>>,
}

impl Overrides {
    pub(crate) fn as_core<'a>(
        &'a self,
        reference: Option<&'a dyn FlatTrajectory>,
    ) -> RunOverrides<'a> {
        RunOverrides {
            rtol: self.rtol,
            atol: self.atol,
            t_eval: self.t_eval.as_deref(),
            reference,
            interrupt: None,
        }
    }
}
