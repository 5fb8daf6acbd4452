//! The driver: scipy's `solve_ivp(method="RK45")`, collecting or streaming.
//!
//! [`solve_ivp_observe`] is the one core loop: it steps [`Rk45`], handles events and `t_eval`,
//! and hands every output point (and, with `dense_output`, every step interpolant) to an
//! [`Observer`]. [`solve_ivp_streaming`] wraps a closure as the observer, so memory stays flat
//! however long the run; [`solve_ivp`] collects everything into a [`Solution`].

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

use super::dense_output::{DenseSegment, OdeSolution};
use super::error::IntegrationError;
use super::events::{Event, brentq, is_active};
use super::failed::Failed;
use super::options::SolveOptions;
use super::solver::{Rk45, Stats, StepStatus};
use crate::Error;

/// How an integration ended (scipy's `status` 0, 1, −1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// The end of the time span was reached (scipy `status = 0`).
    Finished,
    /// A terminal event stopped the integration (scipy `status = 1`).
    TerminalEvent,
    /// The integration failed (scipy `status = −1`); only in [`Failed::partial`].
    Failed,
}

/// scipy's message for a successful integration.
pub const MESSAGE_FINISHED: &str =
    "The solver successfully reached the end of the integration interval.";
/// scipy's message for an integration stopped by a terminal event.
pub const MESSAGE_TERMINAL_EVENT: &str = "A termination event occurred.";

/// Receives the output of [`solve_ivp_observe`].
pub trait Observer<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// An output point: the initial point and each step end (without `t_eval`, as scipy's
    /// `sol.t`), or each `t_eval` time, in order; a terminal event gives a last point at the
    /// event time (without `t_eval`).
    fn point(&mut self, t: f64, y: &OVector<f64, D>);

    /// The interpolant of an accepted step, valid up to `t_end` (the step end or the time of a
    /// terminal event). Called only with `dense_output`, before the step's points.
    fn segment(&mut self, segment: &DenseSegment<D>, t_end: f64) {
        let _ = (segment, t_end);
    }

    /// Whether the integration is to go on, asked every [`KEEP_GOING_EVERY`] accepted steps
    /// with the time reached (default: always). Saying no ends it with
    /// [`IntegrationError::Interrupted`] at the last accepted step, every point up to it
    /// delivered: how a caller stops a run that takes too long (Ctrl-C), even one whose step
    /// size has collapsed and that delivers no output points any more.
    fn keep_going(&mut self, t: f64) -> bool {
        let _ = t;
        true
    }
}

/// Accepted steps between two calls of [`Observer::keep_going`]: rare enough to cost nothing
/// on the book's runs (a few hundred steps), often enough to stop within milliseconds.
pub const KEEP_GOING_EVERY: usize = 1024;

/// Outcome of a streaming integration: everything but the output points.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Time reached (`tf`, the terminal event time, or the last accepted step on failure).
    pub t: f64,
    /// State at `t`.
    pub y: OVector<f64, D>,
    /// Work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// scipy's message, or the error message on failure.
    pub message: String,
    /// Times of the occurrences of each event (one list per event, as scipy's `t_events`).
    pub t_events: Vec<Vec<f64>>,
    /// States at those times (as scipy's `y_events`).
    pub y_events: Vec<Vec<OVector<f64, D>>>,
}

/// Result of [`solve_ivp`] (scipy's `OdeResult`).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Output times: `t0` and every step end, or the `t_eval` times reached.
    pub t: Vec<f64>,
    /// States at those times.
    pub y: Vec<OVector<f64, D>>,
    /// Work counters (`nfev` as scipy's).
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// scipy's message, or the error message on failure.
    pub message: String,
    /// Times of the occurrences of each event.
    pub t_events: Vec<Vec<f64>>,
    /// States at those times.
    pub y_events: Vec<Vec<OVector<f64, D>>>,
    /// The continuous solution, when `dense_output` was requested (scipy's `sol`).
    pub sol: Option<OdeSolution<D>>,
}

impl<D: Dim> Solution<D>
where
    DefaultAllocator: Allocator<D>,
{
    /// `true` unless the integration failed (scipy's `success`).
    #[must_use]
    pub fn success(&self) -> bool {
        self.status != Status::Failed
    }
}

/// Wraps an infallible right-hand side `f(t, y) -> ẏ` into the fallible form the integrator
/// takes.
pub fn infallible<D: Dim>(
    mut f: impl FnMut(f64, &OVector<f64, D>) -> OVector<f64, D>,
) -> impl FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>
where
    DefaultAllocator: Allocator<D>,
{
    move |t, y| Ok(f(t, y))
}

struct Collector<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    t: Vec<f64>,
    y: Vec<OVector<f64, D>>,
    sol: Option<OdeSolution<D>>,
}

impl<D: Dim> Observer<D> for Collector<D>
where
    DefaultAllocator: Allocator<D>,
{
    fn point(&mut self, t: f64, y: &OVector<f64, D>) {
        self.t.push(t);
        self.y.push(y.clone());
    }

    fn segment(&mut self, segment: &DenseSegment<D>, t_end: f64) {
        if let Some(sol) = &mut self.sol {
            sol.push(segment.clone(), t_end);
        }
    }
}

/// An [`Observer`] of the points only, by a closure `(t, y)`.
pub(crate) struct PointFn<G>(pub(crate) G);

impl<D: Dim, G: FnMut(f64, &OVector<f64, D>)> Observer<D> for PointFn<G>
where
    DefaultAllocator: Allocator<D>,
{
    fn point(&mut self, t: f64, y: &OVector<f64, D>) {
        (self.0)(t, y);
    }
}

/// Solves the initial value problem `y' = rhs(t, y)`, `y(t0) = y0` on `t_span = (t0, tf)`
/// with the adaptive Dormand–Prince 5(4) method, as scipy's `solve_ivp(method="RK45")`.
///
/// `tf < t0` integrates backwards. `events` may be empty (`&mut []`). The step sequence,
/// `nfev`, the events and the `t_eval` output follow scipy (see the module docs of
/// [`integrate`](super) for the known differences).
///
/// # Errors
/// `Err(Failed { error, partial })` with `partial` holding the output up to the last accepted
/// step: [`Error::InvalidParameter`] for invalid options (empty partial), or
/// [`Error::Integration`] with an [`IntegrationError`].
///
/// # Example
/// ```
/// use auv_core::integrate::{Event, SolveOptions, Status, solve_ivp};
/// use nalgebra::Vector2;
///
/// // Harmonic oscillator x'' = -x, stopping when x crosses zero for the second time.
/// let rhs = |_t: f64, y: &Vector2<f64>| Ok(Vector2::new(y[1], -y[0]));
/// let opts = SolveOptions::default().rtol(1e-10).atol(1e-12);
/// let mut events = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal_after(2)];
/// let sol = solve_ivp(rhs, (0.0, 10.0), Vector2::new(1.0, 0.0), &opts, &mut events)?;
/// assert_eq!(sol.status, Status::TerminalEvent);
/// let t_end = *sol.t.last().unwrap();
/// assert!((t_end - 1.5 * std::f64::consts::PI).abs() < 1e-9);
/// assert_eq!(sol.t_events[0].len(), 2);
/// # Ok::<(), auv_core::Error>(())
/// ```
// The failure path is cold and returns the partial solution by value (the API), so the large
// `Err` variant is intended.
#[allow(clippy::result_large_err)]
pub fn solve_ivp<D: Dim, F>(
    rhs: F,
    t_span: (f64, f64),
    y0: OVector<f64, D>,
    options: &SolveOptions,
    events: &mut [Event<'_, D>],
) -> Result<Solution<D>, Failed<Solution<D>>>
where
    DefaultAllocator: Allocator<D>,
    F: FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>,
{
    let capacity = options.t_eval.as_ref().map_or(64, super::OutputTimes::len);
    let mut c = Collector {
        t: Vec::with_capacity(capacity),
        y: Vec::with_capacity(capacity),
        sol: options.dense_output.then(|| OdeSolution::new(t_span.0)),
    };
    let result = solve_ivp_observe(rhs, t_span, y0, options, events, &mut c);
    let assemble = |s: Summary<D>, c: Collector<D>| Solution {
        t: c.t,
        y: c.y,
        stats: s.stats,
        status: s.status,
        message: s.message,
        t_events: s.t_events,
        y_events: s.y_events,
        sol: c.sol,
    };
    match result {
        Ok(s) => Ok(assemble(s, c)),
        Err(Failed { error, partial }) => Err(Failed {
            error,
            partial: assemble(partial, c),
        }),
    }
}

/// Like [`solve_ivp`], but calls `on_point(t, y)` for each output point instead of storing
/// it, so memory stays flat on arbitrarily long runs. `dense_output` has no effect here (use
/// [`solve_ivp_observe`] to receive the interpolants).
///
/// # Errors
/// As [`solve_ivp`], with the partial [`Summary`].
#[allow(clippy::result_large_err)]
pub fn solve_ivp_streaming<D: Dim, F, G>(
    rhs: F,
    t_span: (f64, f64),
    y0: OVector<f64, D>,
    options: &SolveOptions,
    events: &mut [Event<'_, D>],
    on_point: G,
) -> Result<Summary<D>, Failed<Summary<D>>>
where
    DefaultAllocator: Allocator<D>,
    F: FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>,
    G: FnMut(f64, &OVector<f64, D>),
{
    solve_ivp_observe(rhs, t_span, y0, options, events, &mut PointFn(on_point))
}

#[allow(clippy::result_large_err)]
fn fail<D: Dim>(mut summary: Summary<D>, error: Error) -> Result<Summary<D>, Failed<Summary<D>>>
where
    DefaultAllocator: Allocator<D>,
{
    summary.status = Status::Failed;
    summary.message = error.to_string();
    Err(Failed {
        error,
        partial: summary,
    })
}

fn event_value<D: Dim>(
    event: &mut Event<'_, D>,
    index: usize,
    t: f64,
    y: &OVector<f64, D>,
) -> Result<f64, Error>
where
    DefaultAllocator: Allocator<D>,
{
    let g = event.value(t, y);
    if g.is_finite() {
        Ok(g)
    } else {
        Err(IntegrationError::NonFinite {
            t,
            what: "event function",
            component: index,
        }
        .into())
    }
}

/// The interpolant of the step just made (a constant one if, impossibly, there is none).
fn step_segment<D: Dim, F>(solver: &Rk45<D, F>, t_old: f64) -> DenseSegment<D>
where
    DefaultAllocator: Allocator<D>,
    F: FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>,
{
    solver
        .dense_output()
        .unwrap_or_else(|| DenseSegment::constant(t_old, solver.t(), solver.y().clone()))
}

/// The core driver: [`solve_ivp`] with the output handed to `observer`.
///
/// # Errors
/// As [`solve_ivp`], with the partial [`Summary`].
#[allow(clippy::result_large_err)]
pub fn solve_ivp_observe<D: Dim, F, O>(
    rhs: F,
    t_span: (f64, f64),
    y0: OVector<f64, D>,
    options: &SolveOptions,
    events: &mut [Event<'_, D>],
    observer: &mut O,
) -> Result<Summary<D>, Failed<Summary<D>>>
where
    DefaultAllocator: Allocator<D>,
    F: FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, Error>,
    O: Observer<D> + ?Sized,
{
    let (t0, tf) = t_span;
    let n_events = events.len();
    let mut summary = Summary {
        t: t0,
        y: y0.clone(),
        stats: Stats::default(),
        status: Status::Failed,
        message: String::new(),
        t_events: vec![Vec::new(); n_events],
        y_events: vec![Vec::new(); n_events],
    };
    if let Err(e) = options.validate(t_span, &y0) {
        return fail(summary, e);
    }
    let t_eval = options.t_eval.as_ref();
    let dense = options.dense_output;

    // Event values at the start (before the solver, as scipy evaluates them after it; the
    // order does not matter, both only read (t0, y0)).
    let mut g = Vec::with_capacity(n_events);
    for (i, ev) in events.iter_mut().enumerate() {
        match event_value(ev, i, t0, &y0) {
            Ok(v) => g.push(v),
            Err(e) => return fail(summary, e),
        }
    }
    let mut g_new = g.clone();
    let mut event_count = vec![0_usize; n_events];
    let mut active: Vec<(usize, f64)> = Vec::with_capacity(n_events);

    if t_eval.is_none() {
        observer.point(t0, &y0);
    }
    let mut solver = match Rk45::new_counted(rhs, t0, y0, tf, options) {
        Ok(s) => s,
        Err((e, stats)) => {
            summary.stats = stats;
            return fail(summary, e);
        }
    };
    let direction = solver.direction();
    let mut points = usize::from(t_eval.is_none());
    let mut last_point_t = t0;
    let mut last_segment_end: Option<f64> = None;
    let mut te_i = 0_usize;

    let status = loop {
        let step_status = match solver.step() {
            Ok(s) => s,
            Err(e) => {
                summary.t = solver.t();
                summary.y = solver.y().clone();
                summary.stats = solver.stats();
                return fail(summary, e.into());
            }
        };
        let (t_step, y_step) = (solver.t(), solver.y().clone());
        let t_old = solver.t_old().unwrap_or(t0);
        let mut segment = if dense {
            Some(step_segment(&solver, t_old))
        } else {
            None
        };
        let (mut t, mut y) = (t_step, y_step.clone());
        let mut terminate = false;

        if n_events > 0 {
            for (i, ev) in events.iter_mut().enumerate() {
                match event_value(ev, i, t_step, &y_step) {
                    Ok(v) => g_new[i] = v,
                    Err(e) => {
                        summary.t = t_step;
                        summary.y = y_step;
                        summary.stats = solver.stats();
                        return fail(summary, e);
                    }
                }
            }
            active.clear();
            for (i, ev) in events.iter().enumerate() {
                if is_active(g[i], g_new[i], ev.crossing_direction()) {
                    active.push((i, f64::NAN));
                }
            }
            if !active.is_empty() {
                let seg = &*segment.get_or_insert_with(|| step_segment(&solver, t_old));
                let mut any_limit = false;
                for (i, root) in active.iter_mut() {
                    event_count[*i] += 1;
                    let ev = &mut events[*i];
                    let mut bad = false;
                    let r = brentq(
                        |tt| {
                            let v = ev.value(tt, &seg.evaluate(tt));
                            bad |= !v.is_finite();
                            v
                        },
                        t_old,
                        t_step,
                        4.0 * f64::EPSILON,
                        4.0 * f64::EPSILON,
                        100,
                    );
                    if bad || !r.x.is_finite() {
                        summary.t = t_step;
                        summary.y = y_step;
                        summary.stats = solver.stats();
                        let e = IntegrationError::NonFinite {
                            t: t_old,
                            what: "event function",
                            component: *i,
                        };
                        return fail(summary, e.into());
                    }
                    *root = r.x;
                    if ev.max_events().is_some_and(|m| event_count[*i] >= m) {
                        any_limit = true;
                    }
                }
                if any_limit {
                    // Order the roots along the direction of integration and stop at the first
                    // event that reached its count.
                    if t_step > t_old {
                        active.sort_by(|a, b| a.1.total_cmp(&b.1));
                    } else {
                        active.sort_by(|a, b| b.1.total_cmp(&a.1));
                    }
                    if let Some(p) = active.iter().position(|&(i, _)| {
                        events[i].max_events().is_some_and(|m| event_count[i] >= m)
                    }) {
                        active.truncate(p + 1);
                    }
                    terminate = true;
                }
                for &(i, r) in &active {
                    summary.t_events[i].push(r);
                    summary.y_events[i].push(seg.evaluate(r));
                }
                if terminate && let Some(&(_, r)) = active.last() {
                    t = r;
                    y = seg.evaluate(r);
                }
            }
            std::mem::swap(&mut g, &mut g_new);
        }

        match t_eval {
            None => {
                let skip = dense && points > 1 && last_point_t == t;
                if !skip {
                    if let Some(seg) = segment.as_ref().filter(|_| dense) {
                        observer.segment(seg, t);
                    }
                    observer.point(t, &y);
                    points += 1;
                    last_point_t = t;
                }
            }
            Some(te) => {
                if dense && last_segment_end != Some(t) {
                    if let Some(seg) = segment.as_ref() {
                        observer.segment(seg, t);
                    }
                    last_segment_end = Some(t);
                }
                let first = te_i;
                while te
                    .get(te_i)
                    .is_some_and(|t_out| direction * (t_out - t) <= 0.0)
                {
                    te_i += 1;
                }
                if te_i > first {
                    // The interpolant as built for the events, or else built now.
                    let seg = segment.get_or_insert_with(|| step_segment(&solver, t_old));
                    for t_out in (first..te_i).filter_map(|i| te.get(i)) {
                        observer.point(t_out, &seg.evaluate(t_out));
                    }
                }
            }
        }

        if terminate {
            summary.t = t;
            summary.y = y;
            break Status::TerminalEvent;
        }
        if step_status == StepStatus::Finished {
            summary.t = t;
            summary.y = y;
            break Status::Finished;
        }
        let stats = solver.stats();
        if stats.naccept.is_multiple_of(KEEP_GOING_EVERY) && !observer.keep_going(t) {
            summary.t = t;
            summary.y = y;
            summary.stats = stats;
            return fail(summary, IntegrationError::Interrupted { t }.into());
        }
    };
    summary.stats = solver.stats();
    summary.status = status;
    summary.message = match status {
        Status::TerminalEvent => MESSAGE_TERMINAL_EVENT,
        _ => MESSAGE_FINISHED,
    }
    .to_string();
    Ok(summary)
}
