//! The columns of a `Result`, filled one sample at a time as the run delivers them, then
//! moved into numpy arrays without a copy.

use auv_core::reference::{FlatOutputs, ReferencePoint};
use auv_core::scenario::{DynamicState, MAX_COMPENSATOR, ScenarioSample};
use auv_core::simulate::RunSummary;
use auv_core::simulate_dynamic::{ActuatorSample, SaturationTime};
use nalgebra::{Vector4, Vector6};
use numpy::ndarray::Array2;
use numpy::{Element, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::result::{SimResult, status_code};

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

/// One numpy array of shape (n, k) on the column's buffer (no copy, and no reshaped view of a
/// flat array: one Python object fewer per column).
fn matrix<T: Element>(py: Python<'_>, flat: Vec<T>, n: usize, k: usize) -> PyResult<Py<PyAny>> {
    let a = Array2::from_shape_vec((n, k), flat)
        .map_err(|e| PyValueError::new_err(format!("internal: a column's shape: {e}")))?;
    Ok(PyArray2::from_owned_array(py, a).into_any().unbind())
}

/// One numpy array of shape (n,) on the column's buffer.
fn column<T: Element>(py: Python<'_>, flat: Vec<T>) -> Py<PyAny> {
    PyArray1::from_vec(py, flat).into_any().unbind()
}

// The compensator's columns hold at most six values a row.
const _: () = assert!(MAX_COMPENSATOR <= 6);

/// Which columns beyond the 13 common ones a run fills: none (a kinematic model), the 6-DOF
/// ones (`[model] kind = "remus100"`), or those and the actuators' (with `[model.actuators]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Plant {
    Kinematic,
    Dynamic,
    Actuated,
}

/// How many flags a row of `saturation` holds: the shaft, then the four fins' angle limits,
/// then their rate limits.
const SATURATION_FLAGS: usize = 9;

/// The columns of a `Result`, filled one sample at a time, each column written once into its
/// own buffer: 13 arrays of n rows, the 6-DOF ones when the model has them, and the actuators'
/// when it has those.
pub(crate) struct Columns {
    compensator_dim: usize,
    dynamic: bool,
    actuated: bool,
    tracking: Option<bool>,
    /// Whether the run is a line-of-sight one (no chained form, no reference; path columns).
    guided: Option<bool>,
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
    shaft_speed: Vec<f64>,
    fins: Vec<f64>,
    shaft_speed_command: Vec<f64>,
    fin_commands: Vec<f64>,
    tau_wanted: Vec<f64>,
    tau_achieved: Vec<f64>,
    saturated: Vec<bool>,
    saturation: Vec<bool>,
    time_saturated: SaturationTime,
    path_s: Vec<f64>,
    segment: Vec<u64>,
    track_error: Vec<f64>,
    heading_d: Vec<f64>,
    pitch_d: Vec<f64>,
    law_states: Vec<f64>,
    altitude: Vec<f64>,
}

impl Columns {
    pub(crate) fn new(n: usize, compensator_dim: usize, plant: Plant) -> Self {
        let dynamic = plant != Plant::Kinematic;
        let actuated = plant == Plant::Actuated;
        let col = |k: usize| Vec::<f64>::with_capacity(n * k);
        let dyn_col = |k: usize| if dynamic { col(k) } else { Vec::new() };
        let act_col = |k: usize| if actuated { col(k) } else { Vec::new() };
        let flags = |k: usize| {
            if actuated {
                Vec::<bool>::with_capacity(n * k)
            } else {
                Vec::new()
            }
        };
        Self {
            compensator_dim,
            dynamic,
            actuated,
            tracking: None,
            guided: None,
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
            shaft_speed: act_col(1),
            fins: act_col(4),
            shaft_speed_command: act_col(1),
            fin_commands: act_col(4),
            tau_wanted: act_col(4),
            tau_achieved: act_col(4),
            saturated: flags(1),
            saturation: flags(SATURATION_FLAGS),
            time_saturated: SaturationTime::default(),
            path_s: Vec::new(),
            segment: Vec::new(),
            track_error: Vec::new(),
            heading_d: Vec::new(),
            pitch_d: Vec::new(),
            law_states: Vec::new(),
            altitude: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, sample: &ScenarioSample) {
        let s = &sample.base;
        self.tracking.get_or_insert(s.reference.is_some());
        let guided = *self.guided.get_or_insert(sample.guidance.is_some());
        if guided {
            self.push_guided(sample);
            return;
        }
        // A point stabilizer has no reference: it is the origin (zeros) in every column, and
        // the errors are taken against it. The sample is read in place, not copied.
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
                actuators: None,
            });
            self.nu.extend_from_slice(d.nu.as_slice());
            self.tau.extend_from_slice(d.tau.as_slice());
            self.sideslip.push(d.sideslip);
            self.angle_of_attack.push(d.angle_of_attack);
            if self.actuated {
                self.push_actuators(s.t, d.actuators.as_ref());
            }
        }
    }

    /// A line-of-sight sample: the common and 6-DOF columns, and the path following's (its
    /// chained, reference and error columns do not exist).
    fn push_guided(&mut self, sample: &ScenarioSample) {
        let s = &sample.base;
        self.t.push(s.t);
        self.q.extend_from_slice(s.q.as_slice());
        self.v.extend_from_slice(s.v.as_slice());
        self.zeta.extend(s.zeta.iter().take(self.compensator_dim));
        if let Some(g) = sample.guidance {
            self.path_s.push(g.s);
            self.segment.push(g.segment as u64);
            self.track_error.extend_from_slice(&[
                g.errors.along,
                g.errors.cross,
                g.errors.vertical,
            ]);
            self.heading_d.push(g.heading);
            self.pitch_d.push(g.pitch);
            self.law_states.extend_from_slice(&g.law_states);
            if let Some(a) = g.altitude {
                self.altitude.push(a);
            }
        }
        if let Some(d) = sample.dynamics {
            self.nu.extend_from_slice(d.nu.as_slice());
            self.tau.extend_from_slice(d.tau.as_slice());
            self.sideslip.push(d.sideslip);
            self.angle_of_attack.push(d.angle_of_attack);
            if self.actuated {
                self.push_actuators(s.t, d.actuators.as_ref());
            }
        }
    }

    /// The actuators' columns of one sample (NaN, and no flag set, in a sample without them,
    /// which an actuated run does not have).
    fn push_actuators(&mut self, t: f64, a: Option<&ActuatorSample>) {
        self.time_saturated
            .push(t, a.is_some_and(|a| a.saturation.any()));
        let nan4 = [f64::NAN; 4];
        match a {
            Some(a) => {
                self.shaft_speed.push(a.shaft_speed);
                self.fins.extend_from_slice(&a.fins);
                self.shaft_speed_command.push(a.command.shaft_speed);
                self.fin_commands.extend_from_slice(&a.command.fins);
                self.tau_wanted.extend_from_slice(a.tau_wanted.as_slice());
                self.tau_achieved
                    .extend_from_slice(a.tau_achieved.as_slice());
                let sat = &a.saturation;
                self.saturated.push(sat.any());
                self.saturation.push(sat.shaft);
                self.saturation.extend_from_slice(&sat.fin_angle);
                self.saturation.extend_from_slice(&sat.fin_rate);
            }
            None => {
                self.shaft_speed.push(f64::NAN);
                self.fins.extend_from_slice(&nan4);
                self.shaft_speed_command.push(f64::NAN);
                self.fin_commands.extend_from_slice(&nan4);
                self.tau_wanted.extend_from_slice(&nan4);
                self.tau_achieved.extend_from_slice(&nan4);
                self.saturated.push(false);
                self.saturation
                    .extend_from_slice(&[false; SATURATION_FLAGS]);
            }
        }
    }

    /// `v` and the chained, reference and error columns as numpy arrays (moved, not copied),
    /// in the order `v, x, u, q_ref, v_ref, x_ref, u_ref, q_error, x_error, u_error`; all but
    /// `v` None on a line-of-sight run, which has no chained form.
    pub(crate) fn take_chained(&mut self, py: Python<'_>) -> PyResult<[Option<Py<PyAny>>; 10]> {
        let n = self.t.len();
        let guided = self.guided.unwrap_or(false);
        let array = |flat: &mut Vec<f64>, k: usize, always: bool| {
            (always || !guided)
                .then(|| matrix(py, std::mem::take(flat), n, k))
                .transpose()
        };
        Ok([
            array(&mut self.v, 4, true)?,
            array(&mut self.x, 6, false)?,
            array(&mut self.u, 4, false)?,
            array(&mut self.q_ref, 6, false)?,
            array(&mut self.v_ref, 4, false)?,
            array(&mut self.x_ref, 6, false)?,
            array(&mut self.u_ref, 4, false)?,
            array(&mut self.q_error, 6, false)?,
            array(&mut self.x_error, 6, false)?,
            array(&mut self.u_error, 4, false)?,
        ])
    }

    /// The `Result` holding these columns as numpy arrays (moved, not copied).
    pub(crate) fn into_result(
        mut self,
        py: Python<'_>,
        name: &str,
        summary: &RunSummary,
    ) -> PyResult<SimResult> {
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
        ] = self.take_chained(py)?;
        let n = self.t.len();
        let dynamic = self.dynamic;
        let actuated = self.actuated;
        let array = |flat: Vec<f64>, k: usize| matrix(py, flat, n, k);
        let optional = |flat: Vec<f64>, k: usize| dynamic.then(|| array(flat, k)).transpose();
        let vector = |flat: Vec<f64>| dynamic.then(|| column(py, flat));
        let act_array = |flat: Vec<f64>, k: usize| actuated.then(|| array(flat, k)).transpose();
        let act_vector = |flat: Vec<f64>| actuated.then(|| column(py, flat));
        let guided = self.guided.unwrap_or(false);
        let path = |flat: Vec<f64>, k: usize| guided.then(|| array(flat, k)).transpose();
        let path_vector = |flat: Vec<f64>| guided.then(|| column(py, flat));
        Ok(SimResult {
            name: name.to_owned(),
            t: column(py, self.t),
            q: array(self.q, 6)?,
            v,
            x,
            u,
            zeta: array(self.zeta, self.compensator_dim)?,
            q_ref,
            v_ref,
            x_ref,
            u_ref,
            q_error,
            x_error,
            u_error,
            nu: optional(self.nu, 6)?,
            tau: optional(self.tau, 6)?,
            sideslip: vector(self.sideslip),
            angle_of_attack: vector(self.angle_of_attack),
            shaft_speed: act_vector(self.shaft_speed),
            fins: act_array(self.fins, 4)?,
            shaft_speed_command: act_vector(self.shaft_speed_command),
            fin_commands: act_array(self.fin_commands, 4)?,
            tau_wanted: act_array(self.tau_wanted, 4)?,
            tau_achieved: act_array(self.tau_achieved, 4)?,
            saturated: actuated.then(|| column(py, self.saturated)),
            saturation: actuated
                .then(|| matrix(py, self.saturation, n, SATURATION_FLAGS))
                .transpose()?,
            time_saturated: actuated.then_some(self.time_saturated.total()),
            path_s: path_vector(self.path_s),
            segment: guided.then(|| column(py, self.segment)),
            track_error: path(self.track_error, 3)?,
            heading_d: path_vector(self.heading_d),
            pitch_d: path_vector(self.pitch_d),
            law_states: path(self.law_states, 2)?,
            altitude: (guided && self.altitude.len() == n).then(|| column(py, self.altitude)),
            tracking: self.tracking.unwrap_or(true) && !guided,
            status: status_code(summary.status),
            message: summary.message.clone(),
            nfev: summary.stats.nfev,
            naccept: summary.stats.naccept,
            nreject: summary.stats.nreject,
            recording: None,
            lazy: None,
        })
    }
}
