//! `auv.guidance`: the core's paths (`auv_core::guidance::Path`: waypoints with fillets,
//! circles, helices, surveys) and line-of-sight laws, numpy in and out.

use auv_core::guidance::{
    Level, LineOfSight, LosLaw, Path as CorePath, PathLimits, Seabed, Segment, Survey,
};
use nalgebra::{Vector2, Vector3};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat};

use crate::convert::{Rows, rows, to_numpy, vector, vector_of_len};
use crate::errors::to_pyerr;

/// A path's error as a Python exception; a bad waypoint is named with its index.
fn path_error(py: Python<'_>, e: auv_core::Error) -> PyErr {
    match e {
        auv_core::Error::InvalidParameter {
            name: "waypoints",
            value,
            reason,
        } if value.fract() == 0.0 && value >= 0.0 => {
            PyValueError::new_err(format!("waypoints[{value}]: {reason}"))
        }
        e => to_pyerr(py, e, None),
    }
}

/// The seabed of a mapping `{"depth": d, "gradient": [g_north, g_east]}` (gradient optional).
fn seabed_of(py: Python<'_>, b: &Bound<'_, PyDict>) -> PyResult<Seabed> {
    for key in b.keys() {
        let k: String = key.extract()?;
        if k != "depth" && k != "gradient" {
            return Err(PyValueError::new_err(format!(
                "seabed: unknown key {k:?} (expected \"depth\" and \"gradient\")"
            )));
        }
    }
    let depth: f64 = b
        .get_item("depth")?
        .ok_or_else(|| PyValueError::new_err("seabed: needs \"depth\" (m)"))?
        .extract()?;
    let gradient = match b.get_item("gradient")? {
        Some(g) => {
            let g = vector_of_len(&g, "seabed.gradient", 2)?;
            Vector2::new(g[0], g[1])
        }
        None => Vector2::zeros(),
    };
    Seabed::new(depth, gradient).map_err(|e| match e {
        auv_core::Error::InvalidParameter {
            name,
            value,
            reason,
        } => PyValueError::new_err(format!("seabed.{name} = {value}: {reason}")),
        e => to_pyerr(py, e, None),
    })
}

/// A path parametrized by arc length (see `auv.guidance.Path`).
#[pyclass(module = "auv._auv", frozen, name = "Path")]
pub struct Path {
    inner: CorePath,
}

/// A float (batched = false) or a 1-D array of floats, the argument called `name`.
fn values(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, bool)> {
    if let Ok(s) = obj.extract::<f64>() {
        return Ok((vec![s], false));
    }
    Ok((vector(obj, name)?, true))
}

/// Arc lengths `s`: a float or a 1-D array.
fn arc_lengths(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, bool)> {
    values(obj, "s")
}

fn scalars<'py>(py: Python<'py>, values: Vec<f64>, batched: bool) -> Bound<'py, PyAny> {
    if batched {
        PyArray1::from_vec(py, values).into_any()
    } else {
        PyFloat::new(py, values[0]).into_any()
    }
}

fn limits(py: Python<'_>, turn_radius: f64, max_dive_angle: f64) -> PyResult<PathLimits> {
    PathLimits::new(turn_radius, max_dive_angle).map_err(|e| to_pyerr(py, e, None))
}

#[pymethods]
impl Path {
    /// The path through `waypoints` (shape (n, 3), north-east-down) with fillets of
    /// `turn_radius` (core `Path::from_waypoints`).
    #[staticmethod]
    #[pyo3(signature = (waypoints, turn_radius=0.0, max_dive_angle=std::f64::consts::FRAC_PI_2))]
    fn from_waypoints(
        py: Python<'_>,
        waypoints: &Bound<'_, PyAny>,
        turn_radius: f64,
        max_dive_angle: f64,
    ) -> PyResult<Self> {
        let Rows { rows: points, .. } = rows::<3>(waypoints, "waypoints")?;
        let limits = limits(py, turn_radius, max_dive_angle)?;
        let inner = CorePath::from_waypoints(&points, &limits).map_err(|e| path_error(py, e))?;
        Ok(Self { inner })
    }

    /// A helix of `turns` turns about `center` (north, east) from `z_start` to `z_end`.
    #[staticmethod]
    #[pyo3(signature = (center, radius, z_start, z_end, turns=1.0, start_angle=0.0, starboard=true))]
    #[allow(clippy::too_many_arguments)]
    fn helix(
        py: Python<'_>,
        center: &Bound<'_, PyAny>,
        radius: f64,
        z_start: f64,
        z_end: f64,
        turns: f64,
        start_angle: f64,
        starboard: bool,
    ) -> PyResult<Self> {
        let c = vector_of_len(center, "center", 2)?;
        let inner = CorePath::helix(
            Vector2::new(c[0], c[1]),
            radius,
            z_start,
            z_end,
            turns,
            start_angle,
            starboard,
        )
        .map_err(|e| to_pyerr(py, e, None))?;
        Ok(Self { inner })
    }

    /// A lawnmower survey (core `Survey`), with fillets of `turn_radius` at its corners.
    #[staticmethod]
    #[pyo3(signature = (origin, course, length, width, spacing, depth=None, *, altitude=None, seabed=None, starboard=true, turn_radius=0.0, max_dive_angle=std::f64::consts::FRAC_PI_2))]
    #[allow(clippy::too_many_arguments)]
    fn survey(
        py: Python<'_>,
        origin: &Bound<'_, PyAny>,
        course: f64,
        length: f64,
        width: f64,
        spacing: f64,
        depth: Option<f64>,
        altitude: Option<f64>,
        seabed: Option<&Bound<'_, PyDict>>,
        starboard: bool,
        turn_radius: f64,
        max_dive_angle: f64,
    ) -> PyResult<Self> {
        let o = vector_of_len(origin, "origin", 2)?;
        let level = match (depth, altitude, seabed) {
            (Some(d), None, None) => Level::Depth(d),
            (None, Some(altitude), Some(b)) => Level::Altitude {
                altitude,
                seabed: seabed_of(py, b)?,
            },
            (None, Some(_), None) => {
                return Err(PyValueError::new_err(
                    "altitude: a survey at an altitude needs the seabed, \
                     seabed={\"depth\": ..., \"gradient\": [g_north, g_east]}",
                ));
            }
            _ => {
                return Err(PyValueError::new_err(
                    "depth, altitude: give the depth, or the altitude with the seabed",
                ));
            }
        };
        let survey = Survey {
            origin: Vector2::new(o[0], o[1]),
            course,
            length,
            width,
            spacing,
            level,
            starboard,
        };
        let limits = limits(py, turn_radius, max_dive_angle)?;
        let inner = survey.path(&limits).map_err(|e| path_error(py, e))?;
        Ok(Self { inner })
    }

    /// Total arc length (m).
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// Arc length at the start of each segment, and the total length last.
    #[getter]
    fn segment_starts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let n = self.inner.segments().len();
        PyArray1::from_vec(py, (0..=n).map(|i| self.inner.segment_start(i)).collect())
    }

    /// The segments, as dicts: `kind` ("line" or "arc") and their geometry.
    #[getter]
    fn segments<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .segments()
            .iter()
            .map(|seg| {
                let d = PyDict::new(py);
                match *seg {
                    Segment::Line { start, end } => {
                        d.set_item("kind", "line")?;
                        d.set_item("start", start.as_slice().to_vec())?;
                        d.set_item("end", end.as_slice().to_vec())?;
                    }
                    Segment::Arc {
                        center,
                        radius,
                        start_angle,
                        sweep,
                        z_start,
                        z_end,
                    } => {
                        d.set_item("kind", "arc")?;
                        d.set_item("center", center.as_slice().to_vec())?;
                        d.set_item("radius", radius)?;
                        d.set_item("start_angle", start_angle)?;
                        d.set_item("sweep", sweep)?;
                        d.set_item("z_start", z_start)?;
                        d.set_item("z_end", z_end)?;
                    }
                }
                Ok(d)
            })
            .collect()
    }

    /// Points at arc lengths `s`: shape (3,) or (n, 3).
    fn point<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (s, batched) = arc_lengths(s)?;
        let rows: Vec<Vector3<f64>> = s.iter().map(|&s| self.inner.point(s)).collect();
        to_numpy(py, &rows, batched)
    }

    /// Unit tangents at `s`: shape (3,) or (n, 3).
    fn tangent<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (s, batched) = arc_lengths(s)?;
        let rows: Vec<Vector3<f64>> = s.iter().map(|&s| self.inner.tangent(s)).collect();
        to_numpy(py, &rows, batched)
    }

    /// The course `χ_p(s)` (rad).
    fn course<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (s, batched) = arc_lengths(s)?;
        Ok(scalars(
            py,
            s.iter().map(|&s| self.inner.course(s)).collect(),
            batched,
        ))
    }

    /// The flight-path angle `γ_p(s)` (rad, positive climbing).
    fn flight_path_angle<'py>(
        &self,
        py: Python<'py>,
        s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (s, batched) = arc_lengths(s)?;
        let v = s.iter().map(|&s| self.inner.flight_path_angle(s)).collect();
        Ok(scalars(py, v, batched))
    }

    /// The signed horizontal curvature at `s` (1/m, positive turning to starboard).
    fn curvature<'py>(
        &self,
        py: Python<'py>,
        s: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (s, batched) = arc_lengths(s)?;
        let v = s
            .iter()
            .map(|&s| self.inner.horizontal_curvature(s))
            .collect();
        Ok(scalars(py, v, batched))
    }

    /// The index of the segment holding `s`.
    fn segment_at(&self, s: f64) -> usize {
        self.inner.segment_at(s)
    }

    /// Track errors `[along, cross, vertical]` of positions `p` relative to the points at `s`:
    /// shape (3,) or (n, 3).
    fn errors<'py>(
        &self,
        py: Python<'py>,
        s: &Bound<'py, PyAny>,
        p: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (s, batched) = arc_lengths(s)?;
        let p = rows::<3>(p, "p")?;
        if p.batched != batched || p.rows.len() != s.len() {
            return Err(PyValueError::new_err(format!(
                "s and p must be a float and shape (3,), or shapes (N,) and (N, 3); got {} \
                 arc lengths and p of shape {}",
                s.len(),
                p.shape()
            )));
        }
        let rows: Vec<Vector3<f64>> = s
            .iter()
            .zip(&p.rows)
            .map(|(&s, p)| {
                let e = self.inner.errors(s, p);
                Vector3::new(e.along, e.cross, e.vertical)
            })
            .collect();
        to_numpy(py, &rows, batched)
    }

    /// Arc lengths of the points of the path nearest to `p` (shape (3,) or (n, 3)).
    fn closest<'py>(&self, py: Python<'py>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let p = rows::<3>(p, "p")?;
        let v = p.rows.iter().map(|p| self.inner.closest(p)).collect();
        Ok(scalars(py, v, p.batched))
    }

    fn __repr__(&self) -> String {
        format!(
            "Path(length={:.3}, segments={})",
            self.inner.length(),
            self.inner.segments().len()
        )
    }
}

/// The LOS law `law` ("plain", "integral", "adaptive") with its `gain` (σ or γ): the desired
/// angles and the state rates at the path angles, errors and states given (arrays of one
/// shape, or floats).
#[pyfunction]
#[pyo3(signature = (lookahead, law, path_angle, error, state, gain=None))]
pub fn los_command<'py>(
    py: Python<'py>,
    lookahead: f64,
    law: &str,
    path_angle: &Bound<'py, PyAny>,
    error: &Bound<'py, PyAny>,
    state: &Bound<'py, PyAny>,
    gain: Option<f64>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let need = |name: &str| {
        gain.ok_or_else(|| PyValueError::new_err(format!("the {name} law needs its gain")))
    };
    let law = match law {
        "plain" => LosLaw::Plain,
        "integral" => LosLaw::Integral {
            sigma: need("integral")?,
        },
        "adaptive" => LosLaw::Adaptive {
            gamma: need("adaptive")?,
        },
        other => {
            return Err(PyValueError::new_err(format!(
                "law must be 'plain', 'integral' or 'adaptive', got {other:?}"
            )));
        }
    };
    let los = LineOfSight::new(lookahead, law).map_err(|e| to_pyerr(py, e, None))?;
    let (angles, batched) = values(path_angle, "path_angle")?;
    let (errors, _) = values(error, "error")?;
    let (states, _) = values(state, "state")?;
    if errors.len() != angles.len() || states.len() != angles.len() {
        return Err(PyValueError::new_err(format!(
            "path_angle, error and state must have the same length, got {}, {} and {}",
            angles.len(),
            errors.len(),
            states.len()
        )));
    }
    let (out, rates): (Vec<f64>, Vec<f64>) = angles
        .iter()
        .zip(&errors)
        .zip(&states)
        .map(|((&a, &e), &x)| los.command(a, e, x))
        .unzip();
    Ok((scalars(py, out, batched), scalars(py, rates, batched)))
}
