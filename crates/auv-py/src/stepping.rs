//! `auv._auv.PathTask`: the core's `stepping::PathTask` (the actuated REMUS 100 following a
//! mission path, stepped under actuator commands), batched over vehicles, numpy in and out.

use auv_core::models::ActuatorCommand;
use auv_core::stepping::{PATH_STATE, PathTask as CoreTask};
use nalgebra::{SVector, Vector6};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::convert::{rows, to_numpy, vector_of_len};
use crate::errors::to_pyerr;
use crate::scenario::Scenario;

/// What `step` returns: the states, the legs, and each vehicle's error or None.
type Stepped<'py> = (
    Bound<'py, PyAny>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyList>,
);

/// Two vectors: a reference's `(q_d, v_d)`.
type Pair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The number of columns of an observation row (see `observe`).
const OBSERVATION: usize = 8;

/// A line-of-sight scenario's vehicle and path, stepped under actuator commands.
#[pyclass(module = "auv._auv", frozen, name = "PathTask")]
pub struct PathTask {
    inner: CoreTask,
    q0: Vector6<f64>,
}

/// The legs of a batch of `n`, as indices.
fn legs_of(legs: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<usize>> {
    let legs: Vec<i64> = legs.extract()?;
    if legs.len() != n {
        return Err(PyValueError::new_err(format!(
            "legs must have one entry per state ({n}), got {}",
            legs.len()
        )));
    }
    legs.iter()
        .map(|&l| {
            usize::try_from(l)
                .map_err(|_| PyValueError::new_err(format!("legs: {l} is not a leg index")))
        })
        .collect()
}

/// The rows of `f` at each state of a batch and its leg, as an (n, N) array; the first error
/// raised.
fn per_state<'py, const N: usize>(
    py: Python<'py>,
    states: &Bound<'py, PyAny>,
    legs: &Bound<'py, PyAny>,
    f: impl Fn(&SVector<f64, PATH_STATE>, usize) -> auv_core::Result<SVector<f64, N>>,
) -> PyResult<Bound<'py, PyAny>> {
    let states = rows::<PATH_STATE>(states, "states")?.rows;
    let legs = legs_of(legs, states.len())?;
    let out = states
        .iter()
        .zip(&legs)
        .map(|(s, &leg)| f(s, leg).map_err(|e| to_pyerr(py, e, None)))
        .collect::<PyResult<Vec<_>>>()?;
    to_numpy(py, &out, true)
}

#[pymethods]
impl PathTask {
    /// The task of a line-of-sight `scenario` (`[controller] kind = "line-of-sight"`).
    #[new]
    fn new(py: Python<'_>, scenario: &Bound<'_, Scenario>) -> PyResult<Self> {
        let (inner, q0) = scenario
            .get()
            .inner
            .path_task()
            .map_err(|e| to_pyerr(py, e.into(), None))?;
        Ok(Self { inner, q0 })
    }

    /// The scenario's initial pose `[x, y, z, φ, θ, ψ]`.
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.q0.as_slice())
    }

    /// The largest shaft speed (rev/s) and fin angle (rad).
    #[getter]
    fn limits(&self) -> (f64, f64) {
        let l = self.inner.limits();
        (l.shaft_speed, l.fin_angle)
    }

    /// The path's length (m).
    #[getter]
    fn path_length(&self) -> f64 {
        self.inner.follower().path().length()
    }

    /// The number of legs (segments) of the path.
    #[getter]
    fn legs(&self) -> usize {
        self.inner.follower().path().segments().len()
    }

    /// The cruise speed of the mission's guidance (m/s).
    #[getter]
    fn speed(&self) -> f64 {
        self.inner.follower().speed()
    }

    /// The state of shape (20,) at the pose `q0` (with the body velocity `nu0`, the cruise
    /// speed ahead without it), and its leg.
    #[pyo3(signature = (q0, nu0=None))]
    fn initial_state<'py>(
        &self,
        py: Python<'py>,
        q0: &Bound<'py, PyAny>,
        nu0: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, usize)> {
        let q0 = Vector6::from_vec(vector_of_len(q0, "q0", 6)?);
        let nu0 = nu0
            .map(|v| vector_of_len(v, "nu0", 6).map(Vector6::from_vec))
            .transpose()?;
        let (s, leg) = self
            .inner
            .initial_state(&q0, nu0.as_ref())
            .map_err(|e| to_pyerr(py, e, None))?;
        Ok((PyArray1::from_slice(py, s.as_slice()), leg))
    }

    /// Observations of shape (n, 8): along, cross and vertical track errors (m), ψ_d − ψ and
    /// θ_d − θ (rad), the target's arc length s (m), the leg, the altitude (NaN without a
    /// seabed).
    fn observe<'py>(
        &self,
        py: Python<'py>,
        states: &Bound<'py, PyAny>,
        legs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        per_state(py, states, legs, |s, leg| {
            self.inner.observe(s, leg).map(|o| {
                SVector::<f64, OBSERVATION>::from([
                    o.errors.along,
                    o.errors.cross,
                    o.errors.vertical,
                    o.heading_error,
                    o.pitch_error,
                    o.s,
                    o.segment as f64,
                    o.altitude.unwrap_or(f64::NAN),
                ])
            })
        })
    }

    /// The baseline actions of shape (n, 5), `[n_c, δ₁ … δ₄]`: the mission's line-of-sight
    /// guidance, velocity loop and allocation at each state.
    fn baseline<'py>(
        &self,
        py: Python<'py>,
        states: &Bound<'py, PyAny>,
        legs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        per_state(py, states, legs, |s, leg| {
            self.inner.baseline(s, leg).map(|c| {
                SVector::<f64, 5>::from([c.shaft_speed, c.fins[0], c.fins[1], c.fins[2], c.fins[3]])
            })
        })
    }

    /// Steps each vehicle by `dt` seconds under its action `[n_c, δ₁ … δ₄]` (held): the
    /// states (n, 20), the legs (n,), and for each vehicle None or the exception that stopped
    /// it (its state then unchanged).
    fn step<'py>(
        &self,
        py: Python<'py>,
        states: &Bound<'py, PyAny>,
        legs: &Bound<'py, PyAny>,
        actions: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<Stepped<'py>> {
        let states = rows::<PATH_STATE>(states, "states")?.rows;
        let legs = legs_of(legs, states.len())?;
        let actions = rows::<5>(actions, "actions")?.rows;
        if actions.len() != states.len() {
            return Err(PyValueError::new_err(format!(
                "actions must have one row per state ({}), got {}",
                states.len(),
                actions.len()
            )));
        }
        let commands: Vec<ActuatorCommand> = actions
            .iter()
            .map(|a| ActuatorCommand {
                shaft_speed: a[0],
                fins: [a[1], a[2], a[3], a[4]],
            })
            .collect();
        let outcomes = py.detach(|| self.inner.step_many(&states, &legs, &commands, dt));
        let mut next = Vec::with_capacity(states.len());
        let mut next_legs = Vec::with_capacity(states.len());
        let errors = PyList::empty(py);
        for ((outcome, s), &leg) in outcomes.into_iter().zip(&states).zip(&legs) {
            match outcome {
                Ok(step) => {
                    next.push(step.state);
                    next_legs.push(step.leg as i64);
                    errors.append(py.None())?;
                }
                Err(e) => {
                    next.push(*s);
                    next_legs.push(leg as i64);
                    errors.append(to_pyerr(py, e, None).value(py))?;
                }
            }
        }
        let legs = PyArray1::from_vec(py, next_legs);
        Ok((to_numpy(py, &next, true)?, legs, errors))
    }
}

/// A kinematic scenario's vehicle, reference and static law, stepped under body or chained
/// inputs.
#[pyclass(module = "auv._auv", frozen, name = "KinematicTask")]
pub struct KinematicTask {
    inner: auv_core::stepping::KinematicTask,
    inputs: auv_core::stepping::Inputs,
    q0: Vector6<f64>,
    t_span: (f64, f64),
}

#[pymethods]
impl KinematicTask {
    /// The task of a kinematic `scenario`, its actions the `inputs` ("body" or "chained").
    #[new]
    #[pyo3(signature = (scenario, inputs="body"))]
    fn new(py: Python<'_>, scenario: &Bound<'_, Scenario>, inputs: &str) -> PyResult<Self> {
        use auv_core::stepping::Inputs;
        let inputs = match inputs {
            "body" => Inputs::Body,
            "chained" => Inputs::Chained,
            other => {
                return Err(PyValueError::new_err(format!(
                    "inputs must be \"body\" or \"chained\", got {other:?}"
                )));
            }
        };
        let (inner, q0, t_span) = scenario
            .get()
            .inner
            .kinematic_task()
            .map_err(|e| to_pyerr(py, e.into(), None))?;
        Ok(Self {
            inner,
            inputs,
            q0,
            t_span,
        })
    }

    /// The scenario's initial configuration.
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.q0.as_slice())
    }

    /// The scenario's time span `(t0, tf)`.
    #[getter]
    fn t_span(&self) -> (f64, f64) {
        self.t_span
    }

    /// Whether the task tracks a reference (False: stabilize at the origin).
    #[getter]
    fn tracks(&self) -> bool {
        self.inner.tracks()
    }

    /// Whether the scenario's controller is a static law the baseline can use.
    #[getter]
    fn has_baseline(&self) -> bool {
        self.inner.has_baseline()
    }

    /// The reference `(q_d, v_d)` at `t`, shapes (6,) and (4,); zeros when stabilizing.
    fn reference<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Pair<'py>> {
        let r = self
            .inner
            .reference_point(t)
            .map_err(|e| to_pyerr(py, e, None))?;
        let (q, v) = r.map_or(([0.0; 6], [0.0; 4]), |r| (r.q.into(), r.v.into()));
        Ok((PyArray1::from_slice(py, &q), PyArray1::from_slice(py, &v)))
    }

    /// The baseline law's input at `t`, `q` (shape (4,)).
    fn baseline<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = Vector6::from_vec(vector_of_len(q, "q", 6)?);
        let a = self
            .inner
            .baseline(t, &q, self.inputs)
            .map_err(|e| to_pyerr(py, e, None))?;
        Ok(PyArray1::from_slice(py, a.as_slice()))
    }

    /// Steps each configuration (n, 6) by `dt` under its action (n, 4), held: the next
    /// configurations, and for each None or the exception that stopped it (unchanged then).
    fn step<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        actions: &Bound<'py, PyAny>,
        dt: f64,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyList>)> {
        let qs = rows::<6>(q, "q")?.rows;
        let actions = rows::<4>(actions, "actions")?.rows;
        if actions.len() != qs.len() {
            return Err(PyValueError::new_err(format!(
                "actions must have one row per configuration ({}), got {}",
                qs.len(),
                actions.len()
            )));
        }
        let inputs = self.inputs;
        let outcomes: Vec<_> = py.detach(|| {
            qs.iter()
                .zip(&actions)
                .map(|(q, a)| self.inner.step(q, a, inputs, dt))
                .collect()
        });
        let errors = PyList::empty(py);
        let mut next = Vec::with_capacity(qs.len());
        for (outcome, q) in outcomes.into_iter().zip(&qs) {
            match outcome {
                Ok(q1) => {
                    next.push(q1);
                    errors.append(py.None())?;
                }
                Err(e) => {
                    next.push(*q);
                    errors.append(to_pyerr(py, e, None).value(py))?;
                }
            }
        }
        Ok((to_numpy(py, &next, true)?, errors))
    }
}
