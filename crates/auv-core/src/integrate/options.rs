//! Options of [`solve_ivp`](super::solve_ivp()) and of the stepper [`Rk45`](super::Rk45).
//!
//! The names and defaults are scipy's (`rtol = 1e-3`, `atol = 1e-6`, `max_step = ∞`,
//! `first_step = None`, `t_eval = None`, `dense_output = false`), plus a step limit
//! [`SolveOptions::max_steps`] that scipy does not have.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, SVector, U1};

use crate::Error;

/// The default limit on the number of accepted steps, [`SolveOptions::max_steps`].
///
/// Ten million steps of Dormand–Prince cost 60 million evaluations of the right-hand side: far
/// beyond any sensible use of a non-stiff explicit method, but reached in seconds by a stiff or
/// chattering problem, which then fails with a typed error instead of running for hours.
/// A collecting [`solve_ivp`](super::solve_ivp()) without `t_eval` stores one point per step, so
/// at the limit it holds `10⁷ · (N + 1)` floats; use the streaming driver for very long runs.
pub const DEFAULT_MAX_STEPS: usize = 10_000_000;

/// A tolerance: one value for all components or one per component (scipy's `rtol` and `atol`
/// both accept either).
#[derive(Debug, Clone, PartialEq)]
pub enum Tolerance {
    /// The same tolerance for every component.
    Scalar(f64),
    /// One tolerance per state component (the length must equal the dimension).
    PerComponent(Vec<f64>),
}

/// Absolute tolerance ([`SolveOptions::atol`]).
pub type Atol = Tolerance;

/// Relative tolerance ([`SolveOptions::rtol`]).
pub type Rtol = Tolerance;

impl Default for Tolerance {
    /// `1e-6`, scipy's default `atol`.
    fn default() -> Self {
        Self::Scalar(1e-6)
    }
}

impl From<f64> for Tolerance {
    fn from(v: f64) -> Self {
        Self::Scalar(v)
    }
}

impl From<Vec<f64>> for Tolerance {
    fn from(v: Vec<f64>) -> Self {
        Self::PerComponent(v)
    }
}

impl From<&[f64]> for Tolerance {
    fn from(v: &[f64]) -> Self {
        Self::PerComponent(v.to_vec())
    }
}

impl<const K: usize> From<[f64; K]> for Tolerance {
    fn from(v: [f64; K]) -> Self {
        Self::PerComponent(v.to_vec())
    }
}

impl Tolerance {
    /// The tolerance as a vector of dimension `N`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`atol`) if a per-component tolerance has the wrong length.
    pub fn to_vector<const N: usize>(&self) -> Result<SVector<f64, N>, Error> {
        self.to_vector_generic(nalgebra::Const::<N>)
    }

    /// The tolerance as a vector of dimension `dim`, static (`Const<N>`) or dynamic (`Dyn(n)`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`atol`) if a per-component tolerance has the wrong length.
    pub fn to_vector_generic<D: Dim>(&self, dim: D) -> Result<OVector<f64, D>, Error>
    where
        DefaultAllocator: Allocator<D>,
    {
        self.to_named_vector(dim, "atol")
    }

    /// [`to_vector_generic`](Self::to_vector_generic), naming the option `name` in the error.
    pub(crate) fn to_named_vector<D: Dim>(
        &self,
        dim: D,
        name: &'static str,
    ) -> Result<OVector<f64, D>, Error>
    where
        DefaultAllocator: Allocator<D>,
    {
        match self {
            Self::Scalar(a) => Ok(OVector::from_element_generic(dim, U1, *a)),
            Self::PerComponent(v) if v.len() == dim.value() => {
                Ok(OVector::from_column_slice_generic(dim, U1, v))
            }
            Self::PerComponent(v) => Err(Error::InvalidParameter {
                name,
                value: v.len() as f64,
                reason: "a per-component tolerance must have one entry per state component \
                         (value = its length)",
            }),
        }
    }

    /// The values: one for a scalar tolerance, one per component otherwise.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        match self {
            Self::Scalar(a) => std::slice::from_ref(a),
            Self::PerComponent(v) => v,
        }
    }
}

/// The spacing of the doubles at `x` (`x` finite): `next_up(|x|) − |x|`.
fn ulp(x: f64) -> f64 {
    let a = x.abs();
    a.next_up() - a
}

/// The output times of a solve (`t_eval`): a list, or a uniform grid generated on the fly so
/// that a long run at a fine output rate holds no list of times (memory flat in run length).
#[derive(Debug, Clone, PartialEq)]
pub enum OutputTimes {
    /// The given times.
    Points(Vec<f64>),
    /// `start + i·step` for `i = 0 … n` (each capped at `end`), then `end` itself when the last
    /// of these falls short of it by more than `1e-12·step`.
    Uniform {
        /// First time.
        start: f64,
        /// Spacing (> 0).
        step: f64,
        /// Number of steps `n` (the grid has `n + 1` or `n + 2` points).
        n: usize,
        /// Last time.
        end: f64,
    },
}

impl OutputTimes {
    /// The grid `start, start + step, …` up to `end` (the output grid of a scenario's
    /// `time.step`): `n = round((end − start)/step)` steps, `end` appended when the grid stops
    /// short of it.
    #[must_use]
    pub fn uniform(start: f64, end: f64, step: f64) -> Self {
        let n = ((end - start) / step).round().max(0.0) as usize;
        Self::Uniform {
            start,
            step,
            n,
            end,
        }
    }

    fn uniform_has_end(start: f64, step: f64, n: usize, end: f64) -> bool {
        (start + n as f64 * step).min(end) < end - 1e-12 * step
    }

    /// Number of output times.
    #[must_use]
    pub fn len(&self) -> usize {
        match *self {
            Self::Points(ref p) => p.len(),
            Self::Uniform {
                start,
                step,
                n,
                end,
            } => n + 1 + usize::from(Self::uniform_has_end(start, step, n, end)),
        }
    }

    /// Whether there are no output times.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Output time `i` (`None` past the end).
    #[must_use]
    pub fn get(&self, i: usize) -> Option<f64> {
        match *self {
            Self::Points(ref p) => p.get(i).copied(),
            Self::Uniform {
                start,
                step,
                n,
                end,
            } => match i.cmp(&(n + 1)) {
                std::cmp::Ordering::Less => Some((start + i as f64 * step).min(end)),
                std::cmp::Ordering::Equal if Self::uniform_has_end(start, step, n, end) => {
                    Some(end)
                }
                _ => None,
            },
        }
    }

    /// Whether this is a uniform grid that is finite, lies within `[t0, tf]` (`t0 < tf`) and
    /// is strictly increasing, decided in O(1) (a long run's grid has up to 10⁸ points): with
    /// `step ≥ 4 ulp` of the largest time, `start + i·step` rounds to strictly increasing
    /// values (two consecutive exact values differ by `step`, and each rounded value lies within
    /// 1.5 ulp of its exact one: half an ulp of `i·step ≤ 2·largest`, half of the sum), the capping at `end` keeps them increasing, and the appended
    /// `end` lies above the last of them by construction. `false` means "check point by point".
    pub(crate) fn is_uniform_within(&self, t0: f64, tf: f64) -> bool {
        let Self::Uniform {
            start,
            step,
            n,
            end,
        } = *self
        else {
            return false;
        };
        let largest = start.abs().max(end.abs());
        let last = (start + n as f64 * step).min(end);
        [start, step, end, last].iter().all(|v| v.is_finite())
            && t0 < tf
            && start >= t0
            && end <= tf
            && start <= end
            && step >= 4.0 * ulp(largest)
    }

    /// The output times later than `t` (of an integration going forward), for a run restarted
    /// at `t`. A uniform grid stays one: its first point is the first output time after `t`,
    /// so the later points may differ from the original grid's by a rounding.
    #[must_use]
    pub fn after(&self, t: f64) -> Self {
        match *self {
            Self::Points(ref p) => Self::Points(p.iter().copied().filter(|&x| x > t).collect()),
            Self::Uniform {
                start,
                step,
                n,
                end,
            } => {
                let len = self.len();
                // The first index past `t`, from an estimate corrected by the grid itself.
                let mut i = (((t - start) / step).floor().max(0.0) as usize).min(len);
                while i > 0 && self.get(i - 1).is_some_and(|x| x > t) {
                    i -= 1;
                }
                while self.get(i).is_some_and(|x| x <= t) {
                    i += 1;
                }
                match self.get(i) {
                    None => Self::Points(Vec::new()),
                    Some(first) if i > n => Self::Points(vec![first]),
                    Some(first) => Self::Uniform {
                        start: first,
                        step,
                        n: n - i,
                        end,
                    },
                }
            }
        }
    }

    /// The output times in order.
    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).filter_map(|i| self.get(i))
    }

    /// The output times as a list.
    #[must_use]
    pub fn to_vec(&self) -> Vec<f64> {
        self.iter().collect()
    }
}

impl From<Vec<f64>> for OutputTimes {
    fn from(points: Vec<f64>) -> Self {
        Self::Points(points)
    }
}

impl From<&[f64]> for OutputTimes {
    fn from(points: &[f64]) -> Self {
        Self::Points(points.to_vec())
    }
}

/// Options of the integrator, with scipy's names and defaults.
///
/// Build with [`SolveOptions::default`] and the builder methods, or with struct-update syntax:
///
/// ```
/// use auv_core::integrate::{SolveOptions, Tolerance};
/// let opts = SolveOptions::default().rtol(1e-9).atol(1e-12).max_step(0.1);
/// assert_eq!(opts.rtol, Tolerance::Scalar(1e-9));
/// // One tolerance per component, as scipy's array rtol and atol:
/// let opts = opts.rtol([1e-9, 1e-6]).atol([1e-12, 1e-9]);
/// let opts = SolveOptions { dense_output: true, ..SolveOptions::default() };
/// assert!(opts.dense_output);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SolveOptions {
    /// Relative tolerance, scalar or per component (default `1e-3`). Values below `100 ε` are
    /// raised to `100 ε`, as in scipy.
    pub rtol: Rtol,
    /// Absolute tolerance, scalar or per component (default `1e-6`).
    pub atol: Atol,
    /// Largest allowed step (default `∞`).
    pub max_step: f64,
    /// First step to try; `None` (default) selects it automatically (Hairer's algorithm).
    pub first_step: Option<f64>,
    /// Times at which to report the solution (interpolated with the dense output); `None`
    /// (default) reports every step. Must be sorted in the direction of integration and lie in
    /// `t_span`. A list of times or a uniform grid generated on the fly ([`OutputTimes`]).
    pub t_eval: Option<OutputTimes>,
    /// Whether to build a continuous [`OdeSolution`](super::OdeSolution) (default `false`).
    pub dense_output: bool,
    /// Limit on the number of accepted steps (default [`DEFAULT_MAX_STEPS`]); reaching it is
    /// the error [`IntegrationError::MaxSteps`](super::IntegrationError::MaxSteps).
    pub max_steps: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            rtol: Tolerance::Scalar(1e-3),
            atol: Atol::default(),
            max_step: f64::INFINITY,
            first_step: None,
            t_eval: None,
            dense_output: false,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason,
    }
}

impl SolveOptions {
    /// Sets [`rtol`](Self::rtol).
    #[must_use]
    pub fn rtol(mut self, rtol: impl Into<Rtol>) -> Self {
        self.rtol = rtol.into();
        self
    }

    /// Sets [`atol`](Self::atol) (a scalar, a `Vec<f64>` or an array).
    #[must_use]
    pub fn atol(mut self, atol: impl Into<Atol>) -> Self {
        self.atol = atol.into();
        self
    }

    /// Sets [`max_step`](Self::max_step).
    #[must_use]
    pub fn max_step(mut self, max_step: f64) -> Self {
        self.max_step = max_step;
        self
    }

    /// Sets [`first_step`](Self::first_step).
    #[must_use]
    pub fn first_step(mut self, first_step: f64) -> Self {
        self.first_step = Some(first_step);
        self
    }

    /// Sets [`t_eval`](Self::t_eval) to a list of times.
    #[must_use]
    pub fn t_eval(mut self, t_eval: Vec<f64>) -> Self {
        self.t_eval = Some(OutputTimes::Points(t_eval));
        self
    }

    /// Sets [`t_eval`](Self::t_eval) to any [`OutputTimes`], e.g. a uniform grid generated on
    /// the fly ([`OutputTimes::uniform`]).
    #[must_use]
    pub fn output_times(mut self, times: OutputTimes) -> Self {
        self.t_eval = Some(times);
        self
    }

    /// Sets [`dense_output`](Self::dense_output).
    #[must_use]
    pub fn dense_output(mut self, dense_output: bool) -> Self {
        self.dense_output = dense_output;
        self
    }

    /// Sets [`max_steps`](Self::max_steps).
    #[must_use]
    pub fn max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// `rtol` as used by the integrator, one value per component: raised to `100 ε` where
    /// smaller (scipy's rule).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`rtol`) if a per-component `rtol` has the wrong length.
    pub fn effective_rtol<D: Dim>(&self, dim: D) -> Result<OVector<f64, D>, Error>
    where
        DefaultAllocator: Allocator<D>,
    {
        Ok(self
            .rtol
            .to_named_vector(dim, "rtol")?
            .map(|r| r.max(100.0 * f64::EPSILON)))
    }

    /// Checks the options against a problem: time span `t_span = (t0, tf)` and initial state.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`], naming the offending option, when
    /// * `t_span` has a non-finite start or a NaN end (`name = "t_span"`); an infinite end is
    ///   allowed, as in scipy: the integration then runs until a terminal event or `max_steps`;
    /// * `y0` has a non-finite component (`"y0"`, value = the component's index);
    /// * `rtol` has a non-finite or non-positive entry, or the wrong length;
    /// * `atol` has a negative or non-finite entry, or the wrong length;
    /// * `max_step` is NaN or `≤ 0` (`∞` is allowed);
    /// * `first_step` is not finite, `≤ 0`, or longer than `|tf − t0|`;
    /// * `max_steps` is 0;
    /// * `t_eval` has a non-finite value, a value outside `t_span`, or is not strictly
    ///   monotone in the direction of integration.
    pub fn validate<D: Dim>(&self, t_span: (f64, f64), y0: &OVector<f64, D>) -> Result<(), Error>
    where
        DefaultAllocator: Allocator<D>,
    {
        self.validate_solver(t_span, y0)?;
        self.validate_output_times(t_span)
    }

    /// [`validate`](Self::validate) without the `t_eval` check: what the stepper itself reads
    /// (it ignores `t_eval`, which the driver checks once).
    pub(crate) fn validate_solver<D: Dim>(
        &self,
        t_span: (f64, f64),
        y0: &OVector<f64, D>,
    ) -> Result<(), Error>
    where
        DefaultAllocator: Allocator<D>,
    {
        let (t0, tf) = t_span;
        if !t0.is_finite() {
            return Err(invalid("t_span", t0, "the initial time must be finite"));
        }
        if tf.is_nan() {
            return Err(invalid("t_span", tf, "the final time must not be NaN"));
        }
        if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                "y0",
                i as f64,
                "the initial state must be finite (value = index of the first bad component)",
            ));
        }
        self.rtol.to_named_vector(y0.shape_generic().0, "rtol")?;
        for &r in self.rtol.values() {
            if !r.is_finite() || r <= 0.0 {
                return Err(invalid("rtol", r, "must be finite and positive"));
            }
        }
        self.atol.to_vector_generic(y0.shape_generic().0)?;
        for &a in self.atol.values() {
            if !a.is_finite() || a < 0.0 {
                return Err(invalid("atol", a, "must be finite and non-negative"));
            }
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(invalid("max_step", self.max_step, "must be positive"));
        }
        if let Some(h) = self.first_step {
            if !h.is_finite() || h <= 0.0 {
                return Err(invalid("first_step", h, "must be finite and positive"));
            }
            if h > (tf - t0).abs() {
                return Err(invalid("first_step", h, "exceeds the length of t_span"));
            }
        }
        if self.max_steps == 0 {
            return Err(invalid("max_steps", 0.0, "must be at least 1"));
        }
        Ok(())
    }

    /// The `t_eval` part of [`validate`](Self::validate).
    fn validate_output_times(&self, (t0, tf): (f64, f64)) -> Result<(), Error> {
        if let Some(te) = &self.t_eval {
            if te.is_uniform_within(t0, tf) {
                return Ok(());
            }
            let (lo, hi) = if t0 <= tf { (t0, tf) } else { (tf, t0) };
            let mut previous: Option<f64> = None;
            for t in te.iter() {
                if !t.is_finite() {
                    return Err(invalid("t_eval", t, "values must be finite"));
                }
                if t < lo || t > hi {
                    return Err(invalid("t_eval", t, "values must lie within t_span"));
                }
                if let Some(p) = previous {
                    let d = t - p;
                    if (tf > t0 && d <= 0.0) || (tf < t0 && d >= 0.0) {
                        return Err(invalid(
                            "t_eval",
                            t,
                            "values must be strictly monotone in the direction of integration",
                        ));
                    }
                }
                previous = Some(t);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    /// Whenever the O(1) check accepts a uniform grid, the point-by-point check accepts it too:
    /// grids with steps at and near the 4-ulp threshold, far from zero, across zero.
    #[test]
    fn the_constant_time_grid_check_implies_the_pointwise_one() {
        use super::*;
        let mut accepted = 0;
        for start in [0.0_f64, -3.0, 1.0, 1e6, -1e9, 1e12] {
            for ulps in [0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 8.0, 1e3, 1e6] {
                for n in [0_usize, 1, 7, 1000] {
                    let step = ulps * ulp(start.abs().max(1.0));
                    let end = start + n as f64 * step * 0.999_7;
                    let grid = OutputTimes::uniform(start, end, step);
                    let (t0, tf) = (start - 1.0, end + 1.0);
                    if grid.is_uniform_within(t0, tf) {
                        accepted += 1;
                        let times: Vec<f64> = grid.iter().collect();
                        assert!(
                            times.windows(2).all(|w| w[0] < w[1]),
                            "start {start}, step {step:e}, n {n}: {times:?}"
                        );
                        assert!(times.iter().all(|&t| t >= t0 && t <= tf));
                    }
                }
            }
        }
        assert!(accepted > 50, "{accepted}");
    }

    /// The uniform grid is the list the scenarios used to build: same values, same length.
    #[test]
    fn uniform_output_times_equal_the_listed_grid() {
        for (start, end, step) in [
            (0.0_f64, 10.0_f64, 0.01_f64),
            (0.0, 10.005, 0.01),
            (2.5, 3.0, 0.3),
            (-1.0, 1.0, 2.0),
            (0.0, 0.001, 0.01),
            (0.0, 3600.0, 0.01),
        ] {
            let n = ((end - start) / step).round() as usize;
            let mut listed: Vec<f64> = (0..=n)
                .map(|i| (start + i as f64 * step).min(end))
                .collect();
            if listed.last().is_some_and(|&l| l < end - 1e-12 * step) {
                listed.push(end);
            }
            let grid = OutputTimes::uniform(start, end, step);
            assert_eq!(grid.len(), listed.len(), "{start} {end} {step}");
            assert_eq!(grid.to_vec(), listed, "{start} {end} {step}");
            assert_eq!(grid.get(listed.len()), None);
            assert!(!grid.is_empty());
        }
        let points = OutputTimes::from(vec![0.0, 1.0]);
        assert_eq!(points.to_vec(), vec![0.0, 1.0]);
        assert_eq!(OutputTimes::from(&[2.0][..]).get(0), Some(2.0));
    }

    /// The times after a restart are the grid's later ones, each once.
    #[test]
    fn output_times_after_a_time_are_the_later_ones() {
        for (start, end, step) in [
            (0.0_f64, 10.0_f64, 0.5_f64),
            (0.0, 10.2, 0.5),
            (1.0, 1.001, 0.5),
        ] {
            let grid = OutputTimes::uniform(start, end, step);
            let all = grid.to_vec();
            for t in [-1.0, 0.0, 0.25, 0.5, 3.7, 9.5, 9.99, 10.0, 10.2, 11.0] {
                let later: Vec<f64> = all.iter().copied().filter(|&x| x > t).collect();
                let after = grid.after(t).to_vec();
                assert_eq!(after.len(), later.len(), "{start} {end} {step} after {t}");
                for (a, b) in after.iter().zip(&later) {
                    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
                }
            }
        }
        let points = OutputTimes::from(vec![0.0, 1.0, 2.0]);
        assert_eq!(points.after(1.0).to_vec(), vec![2.0]);
    }

    use super::*;
    use nalgebra::Vector2;

    fn name_of(r: Result<(), Error>) -> &'static str {
        match r {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
    }

    #[test]
    fn defaults_are_scipy() {
        let o = SolveOptions::default();
        assert_eq!(o.rtol, Tolerance::Scalar(1e-3));
        assert_eq!(o.atol, Atol::Scalar(1e-6));
        assert_eq!(o.max_step, f64::INFINITY);
        assert_eq!(o.first_step, None);
        assert!(o.validate((0.0, 1.0), &Vector2::new(1.0, 2.0)).is_ok());
    }

    #[test]
    fn each_bad_option_is_named() {
        let y = Vector2::new(1.0, 2.0);
        let s = (0.0, 1.0);
        let d = SolveOptions::default;
        assert_eq!(name_of(d().rtol(0.0).validate(s, &y)), "rtol");
        assert_eq!(name_of(d().rtol(f64::NAN).validate(s, &y)), "rtol");
        assert_eq!(name_of(d().atol(-1.0).validate(s, &y)), "atol");
        assert_eq!(name_of(d().atol(vec![1.0]).validate(s, &y)), "atol");
        assert_eq!(name_of(d().atol([1e-6, -1.0]).validate(s, &y)), "atol");
        assert_eq!(name_of(d().max_step(0.0).validate(s, &y)), "max_step");
        assert_eq!(name_of(d().max_step(f64::NAN).validate(s, &y)), "max_step");
        assert_eq!(name_of(d().first_step(0.0).validate(s, &y)), "first_step");
        assert_eq!(name_of(d().first_step(2.0).validate(s, &y)), "first_step");
        assert_eq!(
            name_of(d().t_eval(vec![0.5, 0.2]).validate(s, &y)),
            "t_eval"
        );
        assert_eq!(
            name_of(d().t_eval(vec![0.5, 0.5]).validate(s, &y)),
            "t_eval"
        );
        assert_eq!(
            name_of(d().t_eval(vec![0.5, 1.5]).validate(s, &y)),
            "t_eval"
        );
        assert_eq!(
            name_of(d().t_eval(vec![0.2, 0.5]).validate((1.0, 0.0), &y)),
            "t_eval"
        );
        assert_eq!(name_of(d().max_steps(0).validate(s, &y)), "max_steps");
        assert_eq!(name_of(d().validate((0.0, f64::NAN), &y)), "t_span");
        assert_eq!(name_of(d().validate((f64::INFINITY, 1.0), &y)), "t_span");
        assert!(d().validate((0.0, f64::INFINITY), &y).is_ok());
        assert!(d().validate((0.0, f64::NEG_INFINITY), &y).is_ok());
        assert_eq!(name_of(d().validate(s, &Vector2::new(1.0, f64::NAN))), "y0");
        assert!(d().t_eval(vec![0.5, 0.2]).validate((1.0, 0.0), &y).is_ok());
        assert!(d().atol([1e-6, 0.0]).validate(s, &y).is_ok());
    }
}
