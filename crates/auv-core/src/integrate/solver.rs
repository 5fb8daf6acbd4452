//! The adaptive Dormand–Prince 5(4) stepper, a port of scipy's `RungeKutta._step_impl`.
//!
//! Each call of [`Rk45::step`] makes one accepted step (retrying with smaller steps after
//! rejections). The state lives in `OVector<f64, D>` and the seven stages in an array
//! allocated with the stepper: for a static dimension (`D = Const<N>`, i.e. `SVector`) a step
//! allocates nothing on the heap; for a dynamic one (`D = Dyn`) the arithmetic allocates
//! temporaries, with the same floating-point operations in the same order.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::dense_output::DenseSegment;
use super::error::IntegrationError;
use super::options::SolveOptions;
use super::step_control::{scaled_error_norm, select_initial_step, step_factor};
use super::tableau::{DormandPrince54 as Dp, Tableau};
use crate::Error;

/// `k₀ c₀ + k₁ c₁ + …`, summed from the left (the order of the loops it replaced, whose step
/// sequences matched scipy's), written out term by term.
macro_rules! combination {
    ($k0:ident $([$i0:expr])? * $c0:expr $(, $k:ident $([$i:expr])? * $c:expr)* $(,)?) => {{
        #[allow(unused_mut)]
        let mut acc = &$k0$([$i0])? * $c0;
        $(acc += &$k$([$i])? * $c;)*
        acc
    }};
}

/// Status of the stepper after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepStatus {
    /// `t_bound` not yet reached: call [`Rk45::step`] again.
    Running,
    /// `t_bound` reached.
    Finished,
}

/// Counters of the work done, with scipy's meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Stats {
    /// Number of evaluations of the right-hand side, including `f(t0, y0)` and the one made
    /// by the initial-step selection (as scipy's `nfev`).
    pub nfev: usize,
    /// Number of accepted steps.
    pub naccept: usize,
    /// Number of rejected step attempts.
    pub nreject: usize,
}

/// Index of the first non-finite component, if any.
pub(crate) fn first_non_finite<D: Dim>(v: &OVector<f64, D>) -> Option<usize>
where
    DefaultAllocator: Allocator<D>,
{
    v.iter().position(|x| !x.is_finite())
}

/// Evaluates the right-hand side, counting the call and checking the result.
///
/// Each stage is checked right after its evaluation, while its values are fresh in the store
/// buffer in the widths the right-hand side wrote them.
#[inline(always)]
fn eval<D: Dim, F>(
    rhs: &mut F,
    nfev: &mut usize,
    t: f64,
    y: &OVector<f64, D>,
) -> Result<OVector<f64, D>, IntegrationError>
where
    DefaultAllocator: Allocator<D>,
    F: FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>,
{
    *nfev += 1;
    let f = rhs(t, y).map_err(|e| IntegrationError::Rhs {
        t,
        source: Box::new(e),
    })?;
    if let Some(component) = first_non_finite(&f) {
        return Err(IntegrationError::NonFinite {
            t,
            what: "derivative",
            component,
        });
    }
    Ok(f)
}

/// The adaptive Dormand–Prince 5(4) stepper (scipy's `RK45` solver object).
///
/// `F` is the right-hand side `f(t, y) -> Result<ẏ, Error>`. Use [`solve_ivp`](super::solve_ivp())
/// for a whole integration; use the stepper directly to drive the integration step by step.
///
/// ```
/// use auv_core::integrate::{Rk45, SolveOptions, StepStatus};
/// use nalgebra::Vector1;
/// let opts = SolveOptions::default().rtol(1e-8).atol(1e-10);
/// let mut s = Rk45::new(|_t, y: &Vector1<f64>| Ok(-y), 0.0, Vector1::new(1.0), 1.0, &opts)?;
/// while s.step()? == StepStatus::Running {}
/// assert!((s.y()[0] - (-1.0f64).exp()).abs() < 1e-8);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Rk45<D: Dim, F>
where
    DefaultAllocator: Allocator<D>,
{
    rhs: F,
    t: f64,
    y: OVector<f64, D>,
    f: OVector<f64, D>,
    t_old: Option<f64>,
    y_old: OVector<f64, D>,
    t_bound: f64,
    direction: f64,
    h_abs: f64,
    rtol: OVector<f64, D>,
    atol: OVector<f64, D>,
    max_step: f64,
    max_steps: usize,
    /// Two sets of seven stages: `k[accepted]` those of the last accepted step (for the dense
    /// output), the other the trial step's, computed in place; accepting a step swaps the
    /// roles instead of copying the stages.
    k: [[OVector<f64, D>; 7]; 2],
    accepted: usize,
    stats: Stats,
    status: Option<StepStatus>,
    failure: Option<IntegrationError>,
    /// Whether the last step was the degenerate step of an empty span (constant dense output).
    degenerate: bool,
}

impl<D: Dim, F> Rk45<D, F>
where
    DefaultAllocator: Allocator<D>,
    F: FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>,
{
    /// Prepares the integration of `y' = rhs(t, y)` from `(t0, y0)` towards `t_bound`.
    ///
    /// Evaluates `f(t0, y0)` and, unless `options.first_step` is set, once more to select the
    /// first step. `options.t_eval` and `options.dense_output` are ignored here (they are
    /// handled by the driver).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for invalid options (see [`SolveOptions::validate`]; `t_eval`,
    /// which the stepper ignores, is not checked here);
    /// [`Error::Integration`] if the right-hand side fails or is non-finite at the start.
    pub fn new(
        rhs: F,
        t0: f64,
        y0: OVector<f64, D>,
        t_bound: f64,
        options: &SolveOptions,
    ) -> Result<Self, Error> {
        Self::new_counted(rhs, t0, y0, t_bound, options).map_err(|(e, _)| e)
    }

    /// [`Rk45::new`], returning with an error the evaluations made before it.
    pub(crate) fn new_counted(
        rhs: F,
        t0: f64,
        y0: OVector<f64, D>,
        t_bound: f64,
        options: &SolveOptions,
    ) -> Result<Self, (Error, Stats)> {
        let none = Stats::default();
        options
            .validate_solver((t0, t_bound), &y0)
            .map_err(|e| (e, none))?;
        let dim = y0.shape_generic().0;
        let atol = options.atol.to_vector_generic(dim).map_err(|e| (e, none))?;
        let rtol = options.effective_rtol(dim).map_err(|e| (e, none))?;
        let mut s = Self {
            rhs,
            t: t0,
            y: y0.clone(),
            f: OVector::zeros_generic(dim, U1),
            t_old: None,
            y_old: y0.clone(),
            t_bound,
            direction: if t_bound != t0 {
                (t_bound - t0).signum()
            } else {
                1.0
            },
            h_abs: 0.0,
            rtol,
            atol,
            max_step: options.max_step,
            max_steps: options.max_steps,
            k: std::array::from_fn(|_| std::array::from_fn(|_| OVector::zeros_generic(dim, U1))),
            accepted: 0,
            stats: Stats::default(),
            status: Some(StepStatus::Running),
            failure: None,
            degenerate: false,
        };
        s.f = eval(&mut s.rhs, &mut s.stats.nfev, t0, &y0).map_err(|e| (e.into(), s.stats))?;
        s.h_abs = match options.first_step {
            Some(h) => h,
            None => {
                let (rhs, nfev) = (&mut s.rhs, &mut s.stats.nfev);
                select_initial_step(
                    |t, y| eval(rhs, nfev, t, y),
                    t0,
                    &y0,
                    t_bound,
                    s.max_step,
                    &s.f,
                    s.direction,
                    Dp::ERROR_ORDER,
                    &s.rtol,
                    &s.atol,
                )
                .map_err(|e| (e.into(), s.stats))?
            }
        };
        Ok(s)
    }

    /// Current time.
    #[must_use]
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    #[must_use]
    pub fn y(&self) -> &OVector<f64, D> {
        &self.y
    }

    /// Derivative at the current point (the FSAL stage).
    #[must_use]
    pub fn f(&self) -> &OVector<f64, D> {
        &self.f
    }

    /// Start of the last accepted step (`None` before the first step).
    #[must_use]
    pub fn t_old(&self) -> Option<f64> {
        self.t_old
    }

    /// The end of the integration.
    #[must_use]
    pub fn t_bound(&self) -> f64 {
        self.t_bound
    }

    /// `+1` forwards, `−1` backwards in time.
    #[must_use]
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// The step size the next step will try first (absolute value).
    #[must_use]
    pub fn h_abs(&self) -> f64 {
        self.h_abs
    }

    /// Work counters.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The right-hand side (for instance to recover state kept in a closure).
    pub fn rhs_mut(&mut self) -> &mut F {
        &mut self.rhs
    }

    /// Makes one accepted step and returns the status after it.
    ///
    /// After [`StepStatus::Finished`] further calls do nothing and return `Finished`; after an
    /// error they return the same error again.
    ///
    /// # Errors
    /// * [`IntegrationError::StepSizeTooSmall`] when the step would have to fall below
    ///   `10 · |nextafter(t) − t|` (as scipy);
    /// * [`IntegrationError::NonFinite`] when the right-hand side returns a NaN or an infinity
    ///   (even at a trial stage: scipy would reject such a step and retry, this stepper
    ///   reports it), or the new state is not finite;
    /// * [`IntegrationError::Rhs`] when the right-hand side returns an error;
    /// * [`IntegrationError::MaxSteps`] when `max_steps` steps have already been accepted.
    ///
    /// The state is left at the last accepted step.
    pub fn step(&mut self) -> Result<StepStatus, IntegrationError> {
        if let Some(e) = &self.failure {
            return Err(e.clone());
        }
        if self.status == Some(StepStatus::Finished) {
            return Ok(StepStatus::Finished);
        }
        if self.y.is_empty() || self.t == self.t_bound {
            // scipy's corner case: empty system or empty span.
            self.t_old = Some(self.t);
            self.t = self.t_bound;
            self.y_old = self.y.clone();
            self.degenerate = true;
            self.status = Some(StepStatus::Finished);
            return Ok(StepStatus::Finished);
        }
        if self.stats.naccept >= self.max_steps {
            let e = IntegrationError::MaxSteps {
                t: self.t,
                steps: self.max_steps,
            };
            self.failure = Some(e.clone());
            return Err(e);
        }
        match self.step_impl() {
            Ok(()) => {
                let finished = self.direction * (self.t - self.t_bound) >= 0.0;
                let status = if finished {
                    StepStatus::Finished
                } else {
                    StepStatus::Running
                };
                self.status = Some(status);
                Ok(status)
            }
            Err(e) => {
                self.failure = Some(e.clone());
                Err(e)
            }
        }
    }

    fn step_impl(&mut self) -> Result<(), IntegrationError> {
        let t = self.t;
        let y = self.y.clone();
        let exponent = -1.0 / (Dp::ERROR_ORDER as f64 + 1.0);
        let next = if self.direction > 0.0 {
            t.next_up()
        } else {
            t.next_down()
        };
        let min_step = 10.0 * (next - t).abs();

        let mut h_abs = if self.h_abs > self.max_step {
            self.max_step
        } else if self.h_abs < min_step {
            min_step
        } else {
            self.h_abs
        };

        let mut step_rejected = false;
        loop {
            if h_abs < min_step {
                return Err(IntegrationError::StepSizeTooSmall { t, h: h_abs });
            }
            let mut h = h_abs * self.direction;
            let mut t_new = t + h;
            if self.direction * (t_new - self.t_bound) > 0.0 {
                t_new = self.t_bound;
            }
            h = t_new - t;
            h_abs = h.abs();

            let y_new = self.rk_step(t, &y, h)?;
            let k = &self.k[1 - self.accepted];
            let e = &Dp::E;
            let err = combination!(
                k[0] * e[0],
                k[1] * e[1],
                k[2] * e[2],
                k[3] * e[3],
                k[4] * e[4],
                k[5] * e[5],
                k[6] * e[6]
            );
            let error_norm = scaled_error_norm(&err, h, &y, &y_new, &self.rtol, &self.atol);

            let factor = step_factor(error_norm, exponent, step_rejected);
            h_abs *= factor;
            if error_norm < 1.0 {
                self.stats.naccept += 1;
                self.t_old = Some(t);
                self.y_old = y;
                self.t = t_new;
                self.y = y_new;
                self.h_abs = h_abs;
                self.f = k[Dp::N_STAGES].clone();
                self.accepted = 1 - self.accepted;
                self.degenerate = false;
                return Ok(());
            }
            self.stats.nreject += 1;
            step_rejected = true;
        }
    }

    /// One Runge–Kutta step of size `h` from `(t, y)` (scipy's `rk_step`): the new state, with
    /// the seven stages in the trial set `self.k[1 − accepted]`, the last being the derivative
    /// at the new state (FSAL).
    ///
    /// The combinations are written out, in the order of the loops over the stages they
    /// replace, so every result is bit for bit the same without the loops' iterator
    /// bookkeeping. Only an accepted step makes its stages the accepted set, so a failed step
    /// leaves the last accepted step's interpolant intact.
    #[inline(always)]
    fn rk_step(
        &mut self,
        t: f64,
        y: &OVector<f64, D>,
        h: f64,
    ) -> Result<OVector<f64, D>, IntegrationError> {
        let a = &Dp::A;
        let (rhs, nfev) = (&mut self.rhs, &mut self.stats.nfev);
        let [first, second] = &mut self.k;
        let k = if self.accepted == 0 { second } else { first };
        k[0] = self.f.clone();
        macro_rules! stage {
            ($s:expr, $dy:expr) => {
                k[$s] = eval(rhs, nfev, t + Dp::C[$s] * h, &(y + $dy * h))?;
            };
        }
        stage!(1, combination!(k[0] * a[1][0]));
        stage!(2, combination!(k[0] * a[2][0], k[1] * a[2][1]));
        stage!(
            3,
            combination!(k[0] * a[3][0], k[1] * a[3][1], k[2] * a[3][2])
        );
        stage!(
            4,
            combination!(
                k[0] * a[4][0],
                k[1] * a[4][1],
                k[2] * a[4][2],
                k[3] * a[4][3]
            )
        );
        stage!(
            5,
            combination!(
                k[0] * a[5][0],
                k[1] * a[5][1],
                k[2] * a[5][2],
                k[3] * a[5][3],
                k[4] * a[5][4]
            )
        );
        let b = &Dp::B;
        let y_new = y + combination!(
            k[0] * b[0],
            k[1] * b[1],
            k[2] * b[2],
            k[3] * b[3],
            k[4] * b[4],
            k[5] * b[5]
        ) * h;
        if let Some(component) = first_non_finite(&y_new) {
            return Err(IntegrationError::NonFinite {
                t: t + h,
                what: "state",
                component,
            });
        }
        k[6] = eval(rhs, nfev, t + h, &y_new)?;
        Ok(y_new)
    }

    /// The interpolant over the last accepted step (`None` before the first step).
    #[must_use]
    pub fn dense_output(&self) -> Option<DenseSegment<D>> {
        let t_old = self.t_old?;
        if self.degenerate || self.t == t_old {
            Some(DenseSegment::constant(t_old, self.t, self.y.clone()))
        } else {
            Some(DenseSegment::from_stages(
                t_old,
                self.t,
                self.y_old.clone(),
                &self.k[self.accepted],
            ))
        }
    }
}

#[cfg(test)]
#[path = "solver_tests.rs"]
mod tests;
