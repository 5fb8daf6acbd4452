//! The columns of a kinematic run that follow from its states — `v`, `x`, `u`, the references
//! and the errors — computed when one of them is first read, not by every `simulate` call.
//!
//! The run keeps the times and states it integrated ([`States`]); the core derives the samples
//! from them ([`auv_core::scenario::Scenario::samples_from_states`]), bit for bit those of a
//! run that computes them as it goes, and [`Columns`] makes them arrays, once.

use std::sync::Arc;

use auv_core::scenario::Scenario;
use auv_core::simulate::RunSummary;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use crate::columns::{Columns, Plant};
use crate::errors::to_pyerr;
use crate::result::{SimResult, status_code};

/// The arrays `t`, `q` and `ζ` of a `Result`.
pub(crate) type StateArrays = (Py<PyAny>, Py<PyAny>, Py<PyAny>);

/// The times and integrated states `[q; ζ]` of a run, as it delivers them.
pub(crate) struct States {
    pub(crate) t: Vec<f64>,
    pub(crate) states: Vec<f64>,
    /// `6 + compensator_dim`: the values of one state.
    pub(crate) width: usize,
}

impl States {
    pub(crate) fn new(n: usize, compensator_dim: usize) -> Self {
        let width = 6 + compensator_dim;
        Self {
            t: Vec::with_capacity(n),
            states: Vec::with_capacity(n * width),
            width,
        }
    }

    pub(crate) fn push(&mut self, t: f64, state: &[f64]) {
        self.t.push(t);
        self.states.extend_from_slice(state);
    }

    /// The arrays `t` (n,), `q` (n, 6) and `ζ` (n, k) of the `Result`, and the columns left to
    /// derive.
    pub(crate) fn into_arrays(
        self,
        py: Python<'_>,
        scenario: Arc<Scenario>,
    ) -> PyResult<(StateArrays, Lazy)> {
        let (n, w) = (self.t.len(), self.width);
        let block = |from: usize, k: usize| -> PyResult<Py<PyAny>> {
            let a = Array2::from_shape_fn((n, k), |(i, j)| self.states[i * w + from + j]);
            Ok(PyArray2::from_owned_array(py, a).into_any().unbind())
        };
        let q = block(0, 6)?;
        let zeta = block(6, w - 6)?;
        let t = PyArray1::from_slice(py, &self.t).into_any().unbind();
        let lazy = Lazy {
            scenario,
            states: self,
            derived: PyOnceLock::new(),
        };
        Ok(((t, q, zeta), lazy))
    }
}

/// The columns derived from the states of a run.
pub(crate) struct Derived {
    pub(crate) v: Py<PyAny>,
    pub(crate) x: Py<PyAny>,
    pub(crate) u: Py<PyAny>,
    pub(crate) q_ref: Py<PyAny>,
    pub(crate) v_ref: Py<PyAny>,
    pub(crate) x_ref: Py<PyAny>,
    pub(crate) u_ref: Py<PyAny>,
    pub(crate) q_error: Py<PyAny>,
    pub(crate) x_error: Py<PyAny>,
    pub(crate) u_error: Py<PyAny>,
}

/// The states of a run and, once read, the columns derived from them.
pub(crate) struct Lazy {
    scenario: Arc<Scenario>,
    states: States,
    derived: PyOnceLock<Derived>,
}

impl Lazy {
    /// The derived columns, computed on the first call (with the GIL released).
    ///
    /// # Errors
    /// The error of a sample that cannot be derived (a singular state or reference at an
    /// output time), with its time, as `simulate` raises it.
    pub(crate) fn derived(&self, py: Python<'_>) -> PyResult<&Derived> {
        self.derived.get_or_try_init(py, || {
            let s = &self.states;
            let n = s.t.len();
            let dim = s.width - 6;
            let mut columns = Columns::new(n, dim, Plant::Kinematic);
            let end = py.detach(|| {
                self.scenario
                    .samples_from_states(None, &s.t, &s.states, |x| columns.push(x))
            });
            end.map_err(|e| to_pyerr(py, e, None))?;
            let c = columns.take_chained(py)?;
            let [
                v,
                x,
                u,
                q_ref,
                v_ref,
                x_ref,
                u_ref,
                q_error,
                x_error,
                u_error,
            ] = c;
            let some = |a: Option<Py<PyAny>>| {
                a.ok_or_else(|| PyValueError::new_err("internal: a kinematic run's columns"))
            };
            Ok(Derived {
                v: some(v)?,
                x: some(x)?,
                u: some(u)?,
                q_ref: some(q_ref)?,
                v_ref: some(v_ref)?,
                x_ref: some(x_ref)?,
                u_ref: some(u_ref)?,
                q_error: some(q_error)?,
                x_error: some(x_error)?,
                u_error: some(u_error)?,
            })
        })
    }
}

impl SimResult {
    /// The `Result` of a kinematic run that kept its states: `t`, `q` and `ζ`, the other
    /// columns derived from `lazy` when first read.
    pub(crate) fn of_states(
        name: &str,
        (t, q, zeta): StateArrays,
        lazy: Lazy,
        tracking: bool,
        summary: &RunSummary,
    ) -> Self {
        Self {
            name: name.to_owned(),
            t,
            q,
            v: None,
            x: None,
            u: None,
            zeta,
            q_ref: None,
            v_ref: None,
            x_ref: None,
            u_ref: None,
            q_error: None,
            x_error: None,
            u_error: None,
            nu: None,
            tau: None,
            sideslip: None,
            angle_of_attack: None,
            shaft_speed: None,
            fins: None,
            shaft_speed_command: None,
            fin_commands: None,
            tau_wanted: None,
            tau_achieved: None,
            saturated: None,
            saturation: None,
            time_saturated: None,
            path_s: None,
            segment: None,
            track_error: None,
            heading_d: None,
            pitch_d: None,
            law_states: None,
            altitude: None,
            tracking,
            status: status_code(summary.status),
            message: summary.message.clone(),
            nfev: summary.stats.nfev,
            naccept: summary.stats.naccept,
            nreject: summary.stats.nreject,
            recording: None,
            lazy: Some(lazy),
        }
    }
}
