//! `simulate(scenario, ...)` and `simulate_many(...)`: a scenario's run in the core, its
//! samples into the columns of a `Result`, its error into a Python exception.
//!
//! A run without Python callables happens with the GIL released. A batch runs on the core's
//! pool ([`auv_core::parallel::map_in_order`]), one run per thread at a time.

use auv_core::Error;
use auv_core::integrate::{Stats, Status};
use auv_core::parallel::map_in_order;
use auv_core::scenario::RunOverrides;
use auv_core::scenario::schema::ModelSpec;
use auv_core::simulate::{RunSummary, expected_samples};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::columns::{Columns, Plant};
use crate::convert::vector;
use crate::derived::States;
use crate::errors::to_pyerr;
use crate::interrupt::{KeyboardInterrupt, with_ctrl_c};
use crate::reference::PyReference;
use crate::result::{Overrides, Recording, SimResult};
use crate::scenario::Scenario;

/// What a run collected: every column of its samples, or (a kinematic run with no Python
/// reference) its states, from which the rest is derived when read ([`crate::derived`]).
#[allow(clippy::large_enum_variant)] // one a run, moved once
enum Collected {
    Samples(Columns),
    States(States),
}

/// What one run produced, before it meets Python.
struct Outcome {
    collected: Collected,
    summary: RunSummary,
    error: Option<Error>,
}

fn run_one(scenario: &Scenario, overrides: &RunOverrides<'_>) -> Outcome {
    let plant = match scenario.inner.spec().model {
        ModelSpec::Remus100 {
            actuators: Some(_), ..
        } => Plant::Actuated,
        ModelSpec::Remus100 { .. } => Plant::Dynamic,
        _ => Plant::Kinematic,
    };
    let n = expected_samples(scenario.inner.output_times(overrides).as_ref());
    let dim = scenario.inner.compensator_dim();
    // A Python reference is called during the run only, never when a column is read later.
    let (collected, end) =
        if overrides.reference.is_none() && scenario.inner.samples_follow_from_states() {
            let mut states = States::new(n, dim);
            let end = scenario
                .inner
                .run_states_with(overrides, |t, s| states.push(t, s));
            (Collected::States(states), end)
        } else {
            let mut columns = Columns::new(n, dim, plant);
            let end = scenario
                .inner
                .run_streaming_with(overrides, |s| columns.push(s));
            (Collected::Samples(columns), end)
        };
    let (summary, error) = match end {
        Ok(s) => (s, None),
        Err(f) => (f.partial, Some(f.error)),
    };
    Outcome {
        collected,
        summary,
        error,
    }
}

/// The `Result` of one outcome, whether or not the run reached its end.
fn result_object(
    py: Python<'_>,
    scenario: &Scenario,
    collected: Collected,
    summary: &RunSummary,
    recording: Recording,
) -> PyResult<Py<PyAny>> {
    let name = scenario.inner.name();
    let mut result = match collected {
        Collected::Samples(columns) => columns.into_result(py, name, summary)?,
        Collected::States(states) => {
            let (arrays, lazy) = states.into_arrays(py, scenario.inner.clone())?;
            let tracking = scenario.inner.tracks_reference();
            SimResult::of_states(name, arrays, lazy, tracking, summary)
        }
    };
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
        collected,
        summary,
        error,
    } = outcome;
    let result = result_object(py, scenario, collected, &summary, recording)?;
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
            (run_one(scenario, &core), keyboard.take())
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
        let result = result_object(py, scenario, outcome.collected, &outcome.summary, recording)?;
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
    let o = overrides(rtol, atol, t_eval)?;
    let (outcomes, interrupted) = with_ctrl_c(py, |interrupt| {
        let mut core = o.as_core(None);
        core.interrupt = Some(interrupt);
        map_in_order(list.len(), threads, Some(interrupt), |i| {
            run_one(&list[i], &core)
        })
    });
    let outcomes = match outcomes {
        Some(Ok(outcomes)) => outcomes,
        Some(Err(e)) => return Err(to_pyerr(py, e, None)),
        None => {
            return Err(PyValueError::new_err(
                "internal: the simulate_many worker failed",
            ));
        }
    };
    let out = PyList::empty(py);
    for (s, outcome) in list.iter().zip(outcomes) {
        let outcome = match outcome {
            Some(Ok(outcome)) => outcome,
            // Not started: the batch was interrupted before.
            None => {
                out.append(py.None())?;
                continue;
            }
            Some(Err(_panic)) => Outcome {
                collected: Collected::Samples(Columns::new(0, 0, Plant::Kinematic)),
                summary: RunSummary {
                    t: f64::NAN,
                    samples: 0,
                    stats: Stats::default(),
                    status: Status::Failed,
                    message: "the run panicked".to_owned(),
                },
                error: Some(Error::InvalidParameter {
                    name: "scenario",
                    value: f64::NAN,
                    reason: "the run panicked (a bug: please report it)",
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
