//! The closed loop on the nonlinear vehicle: kinematic controller + AUV kinematics + RK45.
//!
//! The integrated state is `s = [q; ζ]`: the configuration `q = [x, y, z, φ, θ, ψ]` of the
//! real vehicle and the controller's compensator `ζ` (`NC` states). At every evaluation the
//! controller sees the chained coordinates `x = T(q)` (3.23) and returns chained inputs `u`;
//! the vehicle is driven by the body inputs `v = F(q)⁻¹u` (inverse of 3.25) through
//! `q̇ = G(q)v` (3.13). Nothing is linearized or decoupled: this is the system the book's
//! MATLAB listings approximate.
//!
//! Terminal events stop a run before a singularity — `cos ψ cos θ` or `(1 + tr R)/4` falling
//! to the margin, a controller's own singular set (ζ₁ → 0), or the reference stopping
//! (`|u_d1|` → margin) — and the run returns a typed [`SingularityError`] naming it, with every
//! sample computed up to that moment ([`Failed::partial`]).

use nalgebra::{Const, SVector, Vector4, Vector6};

use crate::controllers::Controller;
use crate::disturbance::InputDisturbance;
use crate::error::{SingularityError, SingularityKind};
use crate::integrate::solve_ivp::PointFn;
use crate::integrate::{
    DenseSegment, Direction, Event, IntegrationError, Observer, OutputTimes, SolveOptions, Stats,
    Status, StepInterpolant, solve_ivp_observe,
};
use crate::reference::{FlatTrajectory, POINTS_AHEAD, ReferencePoint, reference_points_into};
use crate::transforms::chained_form::{
    HalfAngles, rotation_by_pi_indicator, to_chained_with_half_angles,
};
use crate::transforms::chained_input::{body_inputs_with, configuration_rate_with};
use crate::transforms::to_chained;
use crate::trig::cos;
use crate::{Error, Failed, Result};
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, SyncSender, TryRecvError};

/// The reference of the last right-hand side of a run ([`ClosedLoop::rhs_reusing`]) and the
/// time it is at (`None` before the first).
#[derive(Default)]
struct LastReference {
    at: Option<f64>,
    point: Option<ReferencePoint>,
}

/// Options of a closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOptions {
    /// Integrator settings (`rtol`, `atol`, `t_eval` = the output grid, `max_step`, …).
    pub solve: SolveOptions,
    /// Distance to a singular set at which a run stops (default `1e-6`): the terminal events
    /// fire when `cos ψ cos θ`, `(1 + tr R)/4`, `|u_d1|` or a controller's singularity
    /// indicator (e.g. `|ζ₁|`) fall to it.
    pub singularity_margin: f64,
    /// Integrate on a second thread (a worker of rayon's pool) while the calling thread
    /// computes the recorded samples (default `false`). The samples, the summary and the
    /// errors are the same, bit for bit; on an idle machine with two cores the run takes
    /// about the longer of the two halves instead of their sum (docs/benchmarks.md). Leave it
    /// off where the cores are already busy (batches of runs: [`crate::monte_carlo`] and
    /// `simulate_many` run one sequential run per core), and on a rayon worker thread whose
    /// pool has no other thread to run the integration.
    pub parallel_samples: bool,
    /// Asked now and then whether to stop the run (default: never): every
    /// [`KEEP_GOING_EVERY`](crate::integrate::KEEP_GOING_EVERY) accepted steps, and with
    /// [`parallel_samples`](Self::parallel_samples) also by the sampling thread while it
    /// waits. When it says yes the run ends with [`IntegrationError::Interrupted`] and the
    /// samples computed so far, even if its step size has collapsed and no sample is due for
    /// hours: how the command-line tool and the Python module honour Ctrl-C.
    pub interrupt: Option<Interrupt>,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            solve: SolveOptions::default(),
            singularity_margin: 1e-6,
            parallel_samples: false,
            interrupt: None,
        }
    }
}

/// A caller's request to stop a run, [`SimulationOptions::interrupt`]: a function saying
/// whether to stop (a Ctrl-C flag, say), shared by the threads of the run.
///
/// ```
/// use auv_core::simulate::Interrupt;
/// use std::sync::Arc;
/// use std::sync::atomic::{AtomicBool, Ordering};
/// let stop = Arc::new(AtomicBool::new(false));
/// let flag = Arc::clone(&stop);
/// let interrupt = Interrupt::new(move || flag.load(Ordering::Relaxed));
/// assert!(!interrupt.requested());
/// stop.store(true, Ordering::Relaxed);
/// assert!(interrupt.requested());
/// ```
#[derive(Clone)]
pub struct Interrupt(std::sync::Arc<dyn Fn() -> bool + Send + Sync>);

impl Interrupt {
    /// The request that `requested` makes.
    pub fn new(requested: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        Self(std::sync::Arc::new(requested))
    }

    /// Whether the run is to stop now.
    #[must_use]
    pub fn requested(&self) -> bool {
        (self.0)()
    }
}

impl std::fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Interrupt(..)")
    }
}

/// The same request (one function, shared), as options compare.
impl PartialEq for Interrupt {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

/// The closed loop at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const NC: usize> {
    /// Time.
    pub t: f64,
    /// Vehicle configuration `q`.
    pub q: Vector6<f64>,
    /// Body inputs `v = F(q)⁻¹u` applied to the vehicle.
    pub v: Vector4<f64>,
    /// Chained coordinates `x = T(q)`.
    pub x: Vector6<f64>,
    /// Chained inputs `u` from the controller.
    pub u: Vector4<f64>,
    /// Compensator state ζ.
    pub zeta: SVector<f64, NC>,
    /// The reference at `t` (tracking controllers).
    pub reference: Option<ReferencePoint>,
}

impl<const NC: usize> Sample<NC> {
    /// A sample of NaN without a reference, to be filled in place.
    fn blank() -> Self {
        Self {
            t: f64::NAN,
            q: Vector6::repeat(f64::NAN),
            v: Vector4::repeat(f64::NAN),
            x: Vector6::repeat(f64::NAN),
            u: Vector4::repeat(f64::NAN),
            zeta: SVector::repeat(f64::NAN),
            reference: None,
        }
    }

    /// `q − q_d`, with the angle errors wrapped to (−π, π] ([`ReferencePoint::q_error`]).
    #[must_use]
    pub fn q_error(&self) -> Option<Vector6<f64>> {
        self.reference.as_ref().map(|r| r.q_error(&self.q))
    }

    /// `x − x_d` in chained coordinates.
    #[must_use]
    pub fn x_error(&self) -> Option<Vector6<f64>> {
        self.reference.as_ref().map(|r| r.x_error(&self.x))
    }

    /// `u − u_d` in chained inputs.
    #[must_use]
    pub fn u_error(&self) -> Option<Vector4<f64>> {
        self.reference.as_ref().map(|r| r.u_error(&self.u))
    }
}

/// How a run went, without its samples (the streaming result).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Time reached.
    pub t: f64,
    /// Number of samples delivered.
    pub samples: usize,
    /// Integrator work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// A human-readable message.
    pub message: String,
}

/// A run with all its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Run<const NC: usize> {
    /// The samples at the output grid (or at every step without `t_eval`).
    pub samples: Vec<Sample<NC>>,
    /// Integrator work counters.
    pub stats: Stats,
    /// How the integration ended.
    pub status: Status,
    /// A human-readable message.
    pub message: String,
}

/// The closed loop: a controller, an optional reference, the AUV kinematics.
///
/// `N` is the dimension of the integrated state, `N = 6 + NC` (checked at compile time).
pub struct ClosedLoop<'a, C, const N: usize, const NC: usize> {
    controller: &'a C,
    reference: Option<&'a dyn FlatTrajectory>,
    disturbance: Option<InputDisturbance>,
}

impl<'a, C: Controller<NC>, const N: usize, const NC: usize> ClosedLoop<'a, C, N, NC> {
    const DIMENSIONS_MATCH: () = assert!(N == 6 + NC, "closed-loop state must be [q; ζ]");

    /// The closed loop of `controller` tracking `reference` (or stabilizing, with `None`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when a tracking controller gets no reference.
    pub fn new(controller: &'a C, reference: Option<&'a dyn FlatTrajectory>) -> Result<Self> {
        let () = Self::DIMENSIONS_MATCH;
        if controller.tracks_reference() && reference.is_none() {
            return Err(Error::InvalidParameter {
                name: "reference",
                value: f64::NAN,
                reason: "this controller tracks a reference trajectory; none was given",
            });
        }
        Ok(Self {
            controller,
            reference,
            disturbance: None,
        })
    }

    /// The same loop with an additive disturbance on the body inputs: the vehicle moves with
    /// `q̇ = G(q)(v + d(t))` while the controller commands `v` (recorded in [`Sample::v`]).
    #[must_use]
    pub fn with_disturbance(mut self, disturbance: Option<InputDisturbance>) -> Self {
        self.disturbance = disturbance;
        self
    }

    fn split(s: &SVector<f64, N>) -> (Vector6<f64>, SVector<f64, NC>) {
        (
            s.fixed_rows::<6>(0).into_owned(),
            SVector::from_fn(|i, _| s[6 + i]),
        )
    }

    fn reference_at(&self, t: f64) -> Result<Option<ReferencePoint>> {
        match self.reference {
            Some(r) => Ok(Some(r.flat_outputs(t)?.reference_point(t)?)),
            None => Ok(None),
        }
    }

    /// The reference as the right-hand side needs it: the flat outputs and the chained
    /// `(x_d, u_d)` (eqs. 4.2–4.3), with the errors of [`FlatTrajectory::reference_point`].
    /// The original-coordinate `q_d = T⁻¹(x_d)` and `v_d = F(q_d)⁻¹u_d`, which no feedback law
    /// reads and which cost two thirds of a reference point, are computed for the recorded
    /// samples only (see [`rhs`](Self::rhs)); here they are NaN.
    ///
    /// Written into `slot` (left as it was on an error): returned in a `Result` and moved
    /// there, the point was reloaded in pairs before its scalar stores had landed (a
    /// store-forwarding stall on every right-hand side).
    #[inline]
    fn rhs_reference_into(&self, t: f64, slot: &mut Option<ReferencePoint>) -> Result<()> {
        let Some(r) = self.reference else {
            *slot = None;
            return Ok(());
        };
        // The outputs are read in place, and copied into the slot only after `chained` has
        // read them: copied at once, they too were reloaded before their stores had landed.
        let flat = r.flat_outputs(t);
        let Ok(outputs) = &flat else {
            return flat.map(|_| ());
        };
        // (`chained` knows no time: its singularities get this one.)
        let (x, u) = outputs.chained().map_err(|e| with_time(e, t))?;
        *slot = Some(ReferencePoint {
            t,
            flat: *outputs,
            x,
            u,
            q: Vector6::repeat(f64::NAN),
            v: Vector4::repeat(f64::NAN),
        });
        Ok(())
    }

    /// The initial closed-loop state `[q₀; ζ₀]` at `t0`.
    ///
    /// # Errors
    /// A singular `q₀`, reference or compensator at `t0`.
    pub fn initial_state(&self, t0: f64, q0: &Vector6<f64>) -> Result<SVector<f64, N>> {
        let x0 = to_chained(q0)?;
        let r0 = self.reference_at(t0)?;
        let zeta0 = self.controller.initial_compensator(t0, &x0, r0.as_ref())?;
        Ok(SVector::from_fn(
            |i, _| if i < 6 { q0[i] } else { zeta0[i - 6] },
        ))
    }

    /// The closed loop at `(t, s)`: every recorded quantity.
    ///
    /// # Errors
    /// A singular state, reference or controller.
    pub fn sample(&self, t: f64, s: &SVector<f64, N>) -> Result<Sample<NC>> {
        let mut sample = Sample::blank();
        self.sample_into(t, s, None, &mut sample)?;
        Ok(sample)
    }

    /// [`sample`](Self::sample) written into `out` (a run reuses one for all its samples):
    /// built and returned, the 592 bytes of a sample, its reference point among them, were
    /// copied once more a sample. On an error `out` is partly overwritten. `prepared` is the
    /// reference point at `t` when the run computed it already, with those of the next few
    /// output times ([`PointsAhead`]).
    fn sample_into(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        prepared: Option<&ReferencePoint>,
        out: &mut Sample<NC>,
    ) -> Result<()> {
        let (q, zeta) = Self::split(s);
        let (x, h) = to_chained_with_half_angles(&q)?;
        match self.reference {
            Some(r) => {
                let point = out.reference.get_or_insert_with(ReferencePoint::blank);
                match prepared {
                    Some(p) => *point = *p,
                    None => reference_point_at(r, t, point)?,
                }
            }
            None => out.reference = None,
        }
        let (u, _) = self
            .controller
            .control(t, &x, &zeta, out.reference.as_ref())?;
        out.t = t;
        out.q = q;
        out.v = body_inputs_with(&h, &u);
        out.x = x;
        out.u = u;
        out.zeta = zeta;
        Ok(())
    }

    /// The right-hand side `ṡ = [G(q)F(q)⁻¹u; ζ̇]`.
    ///
    /// The maps are evaluated without the domain check: a trial stage of the integrator may
    /// land just across a singular surface, where the formulas are still finite and the step is
    /// rejected by the error control; real crossings are caught by the terminal events on
    /// accepted steps.
    ///
    /// The controller receives the reference's time, flat outputs, `x_d` and `u_d`; its
    /// original-coordinate fields `q_d` and `v_d` are NaN here (they are computed, with their
    /// domain check, for every recorded [`sample`](Self::sample), where they are needed). The
    /// half angles of `q` are evaluated once for both `T(q)` and `F(q)⁻¹u`.
    ///
    /// Without a disturbance `q̇ = G(q)F(q)⁻¹u` is evaluated without the body inputs: the
    /// position rates are the chained system's `u₁, x₂u₁, x₄u₁` and the angle rates the Euler
    /// rates inside `F⁻¹`, which `G` would otherwise get back from the body rates (the same
    /// vector to rounding, 5 % faster a book-4.3 integration). An input disturbance acts on
    /// the body inputs, so with one `q̇ = G(q)(F(q)⁻¹u + d(t))`.
    ///
    /// # Errors
    /// A singular reference or controller.
    pub fn rhs(&self, t: f64, s: &SVector<f64, N>) -> Result<SVector<f64, N>> {
        self.rhs_reusing(t, s, &mut LastReference::default())
    }

    /// The right-hand side as a run evaluates it: [`rhs`](Self::rhs), except that a call at
    /// the same time as the call before it takes that call's reference instead of computing it
    /// again. The sixth and seventh stages of every Dormand–Prince step are both at `t + h`,
    /// so one reference in six is reused (3–4 % of a book-4.3 integration). The values are
    /// those of `rhs`, bit for bit.
    pub fn rhs_fn(&self) -> impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>> + Send {
        let mut last = LastReference::default();
        move |t, s| self.rhs_reusing(t, s, &mut last)
    }

    /// [`rhs`](Self::rhs), taking the reference from `last` when it was computed at this `t`
    /// (and leaving this one there; see [`rhs_fn`](Self::rhs_fn)).
    fn rhs_reusing(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        last: &mut LastReference,
    ) -> Result<SVector<f64, N>> {
        if last.at.map(f64::to_bits) != Some(t.to_bits()) {
            // On an error both stay as they were: the previous point and its time.
            self.rhs_reference_into(t, &mut last.point)?;
            last.at = Some(t);
        }
        // The half angles after the reference: the controller reads the point in pieces that
        // straddle the stores which wrote it, so it must wait for them to land; this work
        // (independent of the point) gives them the time.
        let (q, zeta) = Self::split(s);
        let h = HalfAngles::new(&q);
        let x = h.chained(&q);
        let reference = last.point.as_ref();
        let (u, zeta_dot) = self.controller.control(t, &x, &zeta, reference)?;
        let qdot = match &self.disturbance {
            None => configuration_rate_with(&h, &x, &u),
            // The disturbance acts on the body inputs.
            Some(d) => kinematics(&h, &(body_inputs_with(&h, &u) + d.at(t))),
        };
        Ok(SVector::from_fn(|i, _| {
            if i < 6 { qdot[i] } else { zeta_dot[i - 6] }
        }))
    }

    /// Runs the closed loop from `q0` over `t_span`, handing each sample to `on_sample` as it
    /// is computed (memory stays flat however long the run).
    ///
    /// # Errors
    /// On a singularity or an integrator failure, the error with the partial summary; every
    /// sample up to the failure has been delivered.
    #[allow(clippy::result_large_err)]
    pub fn run_streaming(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        options: &SimulationOptions,
        on_sample: impl FnMut(&Sample<NC>),
    ) -> Result<RunSummary, Failed<RunSummary>> {
        let summary = RunSummary::start(t_span.0);
        let margin = options.singularity_margin;
        if let Err(e) = check_margin(margin) {
            return failed(summary, e);
        }
        let s0 = match self.initial_state(t_span.0, q0) {
            Ok(s0) => s0,
            Err(e) => return failed(summary, with_time(e, t_span.0)),
        };
        drive(
            &self.terminal(),
            self.rhs_fn(),
            |t, s, prepared: Option<&ReferencePoint>, out: &mut Option<Sample<NC>>| {
                self.sample_into(t, s, prepared, out.get_or_insert_with(Sample::blank))
            },
            self.reference,
            (t_span, s0),
            options,
            summary,
            on_sample,
        )
    }

    /// Runs the closed loop and collects every sample.
    ///
    /// # Errors
    /// As [`run_streaming`](Self::run_streaming), with the partial [`Run`].
    #[allow(clippy::result_large_err)]
    pub fn run(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        options: &SimulationOptions,
    ) -> Result<Run<NC>, Failed<Run<NC>>> {
        let mut samples = Vec::with_capacity(
            options
                .solve
                .t_eval
                .as_ref()
                .map_or(256, crate::integrate::OutputTimes::len),
        );
        let result = self.run_streaming(t_span, q0, options, |s| samples.push(*s));
        match result {
            Ok(s) => Ok(Run {
                samples,
                stats: s.stats,
                status: s.status,
                message: s.message,
            }),
            Err(Failed { error, partial }) => Err(Failed {
                error,
                partial: Run {
                    samples,
                    stats: partial.stats,
                    status: partial.status,
                    message: partial.message,
                },
            }),
        }
    }

    /// The terminal events of this loop (ζ at entries `6..`).
    fn terminal(&self) -> TerminalEvents<'_, C, NC> {
        TerminalEvents {
            controller: self.controller,
            reference: self.reference,
            zeta_at: 6,
        }
    }
}

/// The terminal singularity events shared by the closed loops (kinematic here, 6-DOF in
/// [`crate::simulate_dynamic`]): the state holds the attitude `(φ, θ, ψ)` at entries 3–5 and the
/// compensator ζ at `zeta_at..`.
pub(crate) struct TerminalEvents<'a, C, const NC: usize> {
    pub(crate) controller: &'a C,
    pub(crate) reference: Option<&'a dyn FlatTrajectory>,
    pub(crate) zeta_at: usize,
}

impl<C: Controller<NC>, const NC: usize> TerminalEvents<'_, C, NC> {
    fn zeta<const N: usize>(&self, s: &SVector<f64, N>) -> SVector<f64, NC> {
        SVector::from_fn(|i, _| s[self.zeta_at + i])
    }

    /// Kind of each event (`None`: the attitude event, classified when it fires).
    pub(crate) fn kinds(&self) -> Vec<Option<SingularityKind>> {
        let mut kinds = vec![None, Some(SingularityKind::RotationByPi)];
        if let Some(kind) = self.controller.singularity() {
            kinds.push(Some(kind));
        }
        if self.reference.is_some() {
            kinds.push(Some(SingularityKind::StoppedReference));
        }
        kinds
    }

    /// The terminal events, in the order of [`kinds`](Self::kinds). Indicators that may change
    /// sign (ζ₁, u_d1) are oriented by their sign at the start, so a step that jumps across
    /// zero is still detected.
    ///
    /// The two attitude events skip their trigonometry where the attitude is certainly far
    /// from their singular set, and return `margin` there, a lower bound of their value: only
    /// the sign of an event at the end of a step is used to detect a crossing, and its time is
    /// the zero of the function, where the function is evaluated in full (see
    /// [`attitude_screens`]).
    pub(crate) fn events<const N: usize>(
        &self,
        t0: f64,
        s0: &SVector<f64, N>,
        margin: f64,
    ) -> Vec<Event<'_, Const<N>>> {
        let (attitude_far, by_pi_far) = attitude_screens(margin);
        let attitude = Event::new(move |_t, s: &SVector<f64, N>| {
            if s[4].abs() + s[5].abs() < attitude_far {
                margin
            } else {
                cos(s[4]) * cos(s[5]) - margin
            }
        });
        let by_pi = Event::new(move |_t, s: &SVector<f64, N>| {
            if s[3].abs() + s[4].abs() + s[5].abs() < by_pi_far {
                margin
            } else {
                quaternion_w2(s) - margin
            }
        });
        let mut events = vec![attitude, by_pi];
        if self.controller.singularity().is_some() {
            let sign = self
                .controller
                .singularity_indicator(&self.zeta(s0))
                .signum();
            events.push(Event::new(move |_t, s: &SVector<f64, N>| {
                sign * self.controller.singularity_indicator(&self.zeta(s)) - margin
            }));
        }
        if let Some(r) = self.reference {
            let sign = r.forward_speed(t0).map_or(1.0, f64::signum);
            events.push(Event::new(move |t, _s: &SVector<f64, N>| {
                r.forward_speed(t).map_or(f64::NAN, |u| sign * u - margin)
            }));
        }
        events
            .into_iter()
            .map(|e| e.terminal().direction(Direction::Decreasing))
            .collect()
    }

    /// The quantity that reached the margin for an event of `kind`, and its value.
    pub(crate) fn indicator<const N: usize>(
        &self,
        kind: SingularityKind,
        t: f64,
        s: &SVector<f64, N>,
    ) -> (&'static str, f64) {
        match kind {
            SingularityKind::PitchGimbalLock => ("cos θ", s[4].cos()),
            SingularityKind::CosPsiCosThetaZero => ("cos ψ cos θ", s[4].cos() * s[5].cos()),
            SingularityKind::RotationByPi => ("(1 + tr R)/4", quaternion_w2(s)),
            SingularityKind::StoppedReference => (
                "u_d1 = ẋ_d",
                self.reference
                    .and_then(|r| r.forward_speed(t).ok())
                    .unwrap_or(f64::NAN),
            ),
            SingularityKind::Zeta1Zero | SingularityKind::SteeringJammed => {
                ("ζ₁", self.controller.singularity_indicator(&self.zeta(s)))
            }
        }
    }
}

/// `q̇ = G(q)v` (eq. 3.13, [`AuvKinematic`](crate::models::AuvKinematic)) of the disturbed body
/// inputs `v`, from the half angles of `q` that the right-hand side has already evaluated for
/// `T(q)` and `F(q)⁻¹u`: the full-angle sines and cosines come from the double-angle formulas
/// instead of three more `sin_cos` calls. Equal to `AuvKinematic.input_matrix_unchecked(q) * v`
/// to rounding (tested).
#[inline]
fn kinematics(h: &HalfAngles, v: &Vector4<f64>) -> Vector6<f64> {
    let (sphi, cphi) = h.phi();
    let (sth, cth) = h.theta();
    let (spsi, cpsi) = h.psi();
    let tth = sth / cth;
    Vector6::new(
        cth * cpsi * v[0],
        cth * spsi * v[0],
        -sth * v[0],
        v[1] + sphi * tth * v[2] + cphi * tth * v[3],
        cphi * v[2] - sphi * v[3],
        sphi / cth * v[2] + cphi / cth * v[3],
    )
}

/// The bounds below which the attitude events are certainly at least `margin` above zero:
/// `(b₁, b₂)` with
///
/// * `|θ| + |ψ| < b₁ ⇒ cos θ cos ψ ≥ 2·margin`: `cos θ cos ψ = ½(cos(θ − ψ) + cos(θ + ψ))`
///   and both `|θ ± ψ| ≤ |θ| + |ψ|`, so for `|θ| + |ψ| ≤ π` the product is at least
///   `cos(|θ| + |ψ|)`;
/// * `|φ| + |θ| + |ψ| < b₂ ⇒ q₀² ≥ 2·margin`: the angle `α ∈ [0, π]` of `R = R_z(ψ) R_y(θ)
///   R_x(φ)` is its geodesic distance from `I`, which the triangle inequality of the
///   bi-invariant metric bounds by `|ψ| + |θ| + |φ|`, and `q₀² = cos²(α/2)`.
///
/// `2·margin + 10⁻⁹` rather than `margin` leaves room for the rounding of the sums and of the
/// indicators themselves (a few 10⁻¹⁶), whatever the margin.
pub(crate) fn attitude_screens(margin: f64) -> (f64, f64) {
    let level = 2.0 * margin + 1e-9;
    (level.acos(), 2.0 * level.sqrt().acos())
}

/// `(1 + tr R)/4` of the attitude in `s[3..6]`.
pub(crate) fn quaternion_w2<const N: usize>(s: &SVector<f64, N>) -> f64 {
    rotation_by_pi_indicator(&s.fixed_rows::<6>(0).into_owned())
}

impl RunSummary {
    /// The summary of a run that has not started (at `t0`, no samples, failed until told).
    pub(crate) fn start(t0: f64) -> Self {
        Self {
            t: t0,
            samples: 0,
            stats: Stats::default(),
            status: Status::Failed,
            message: String::new(),
        }
    }
}

/// The run ended with `error`: the summary so far, marked failed.
#[allow(clippy::result_large_err)]
pub(crate) fn failed(
    mut summary: RunSummary,
    error: Error,
) -> std::result::Result<RunSummary, Failed<RunSummary>> {
    summary.status = Status::Failed;
    summary.message = error.to_string();
    Err(Failed {
        error,
        partial: summary,
    })
}

/// [`SimulationOptions::singularity_margin`] must be in (0, 0.5).
pub(crate) fn check_margin(margin: f64) -> Result<()> {
    if margin.is_finite() && margin > 0.0 && margin < 0.5 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: "singularity_margin",
            value: margin,
            reason: "must be in (0, 0.5)",
        })
    }
}

/// What the kinematic and the 6-DOF closed loops share once their initial state `s0` is built:
/// integrate `rhs` over `t_span` with the terminal singularity events, hand each sample to
/// `on_sample` as it is computed, and turn the integrator's end into the run's summary or its
/// typed failure (every sample up to it delivered).
#[allow(clippy::result_large_err, clippy::too_many_arguments)]
pub(crate) fn drive<C: Controller<NC>, S, const N: usize, const NC: usize>(
    terminal: &TerminalEvents<'_, C, NC>,
    rhs: impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>> + Send,
    sample: impl Fn(f64, &SVector<f64, N>, Option<&ReferencePoint>, &mut Option<S>) -> Result<()>,
    reference: Option<&dyn FlatTrajectory>,
    (t_span, s0): ((f64, f64), SVector<f64, N>),
    options: &SimulationOptions,
    mut summary: RunSummary,
    mut on_sample: impl FnMut(&S),
) -> std::result::Result<RunSummary, Failed<RunSummary>> {
    let margin = options.singularity_margin;
    let kinds = terminal.kinds();
    let mut sample_error: Option<Error> = None;
    let mut count = 0usize;
    let mut ahead = reference
        .filter(|r| r.evaluate_ahead())
        .zip(options.solve.t_eval.as_ref())
        .map(|(r, t_eval)| PointsAhead::new(r, t_eval));
    // Evaluates the samples in order into one slot, in place, and delivers them; after the
    // first that fails, none (the run then ends with that error).
    let mut slot: Option<S> = None;
    let mut deliver = |t: f64, s: &SVector<f64, N>| {
        if sample_error.is_some() {
            return;
        }
        let prepared = ahead.as_mut().and_then(|a| a.at(t));
        match sample(t, s, prepared, &mut slot) {
            Ok(()) => {
                if let Some(sample) = &slot {
                    count += 1;
                    on_sample(sample);
                }
            }
            Err(e) => sample_error = Some(sample_failed(e, t)),
        }
    };
    let integrate = |observer: &mut dyn Observer<Const<N>>| {
        let mut events = terminal.events(t_span.0, &s0, margin);
        solve_ivp_observe(rhs, t_span, s0, &options.solve, &mut events, observer)
    };
    let interrupt = options.interrupt.as_ref();
    let result = if options.parallel_samples {
        integrate_beside(
            integrate,
            options.solve.t_eval.as_ref(),
            interrupt,
            &mut deliver,
        )
    } else {
        integrate(&mut Interruptible {
            points: PointFn(&mut deliver),
            interrupt,
        })
    };
    summary.samples = count;
    match result {
        Ok(end) => {
            summary.t = end.t;
            summary.stats = end.stats;
            summary.status = end.status;
            summary.message = end.message;
            if let Some(e) = sample_error {
                return failed(summary, e);
            }
            if end.status == Status::TerminalEvent {
                let fired = end
                    .t_events
                    .iter()
                    .position(|ts| !ts.is_empty())
                    .unwrap_or(0);
                let kind = kinds[fired].unwrap_or_else(|| classify_attitude(&end.y));
                let (quantity, value) = terminal.indicator(kind, end.t, &end.y);
                let e =
                    SingularityError::new(kind, quantity, value, end.y.as_slice()).at_time(end.t);
                return failed(summary, e.into());
            }
            Ok(summary)
        }
        Err(integration) => {
            summary.t = integration.partial.t;
            summary.stats = integration.partial.stats;
            failed(summary, unwrap_rhs(integration.error))
        }
    }
}

/// The reference points of a run's next output times, computed a few at a time
/// ([`reference_points_into`]) for the samples at those times, which then need not compute
/// their own: the samples come in the order of the output times, and a reference point
/// depends on its time only.
struct PointsAhead<'a> {
    reference: &'a dyn FlatTrajectory,
    t_eval: &'a OutputTimes,
    /// The index in `t_eval` of the next sample's time.
    next: usize,
    /// The index in `t_eval` of `points[0]`, and how many points there are.
    start: usize,
    len: usize,
    points: [ReferencePoint; POINTS_AHEAD],
    ok: [bool; POINTS_AHEAD],
}

impl<'a> PointsAhead<'a> {
    fn new(reference: &'a dyn FlatTrajectory, t_eval: &'a OutputTimes) -> Self {
        Self {
            reference,
            t_eval,
            next: 0,
            start: 0,
            len: 0,
            points: [ReferencePoint::blank(); POINTS_AHEAD],
            ok: [false; POINTS_AHEAD],
        }
    }

    /// The reference point at the time `t` of the next sample, if it is the next output time
    /// and its point could be computed ahead (else the sample computes its own).
    fn at(&mut self, t: f64) -> Option<&ReferencePoint> {
        let i = self.next;
        if self.t_eval.get(i) != Some(t) {
            return None;
        }
        self.next = i + 1;
        if !(self.start..self.start + self.len).contains(&i) {
            let mut times = [0.0; POINTS_AHEAD];
            let n = POINTS_AHEAD.min(self.t_eval.len() - i);
            for (k, time) in times[..n].iter_mut().enumerate() {
                *time = self.t_eval.get(i + k).unwrap_or(f64::NAN);
            }
            self.start = i;
            self.len =
                reference_points_into(self.reference, &times[..n], &mut self.points, &mut self.ok);
        }
        let k = i - self.start;
        self.ok[k].then_some(&self.points[k])
    }
}

/// An observer that also asks the run's [`Interrupt`] whether to go on.
struct Interruptible<'a, O> {
    points: O,
    interrupt: Option<&'a Interrupt>,
}

impl<const N: usize, O: Observer<Const<N>>> Observer<Const<N>> for Interruptible<'_, O> {
    fn point(&mut self, t: f64, y: &SVector<f64, N>) {
        self.points.point(t, y);
    }

    fn segment(&mut self, segment: &DenseSegment<Const<N>>, t_end: f64) {
        self.points.segment(segment, t_end);
    }

    fn points_in_step(
        &mut self,
        interpolant: &StepInterpolant<'_, Const<N>>,
        t_eval: &OutputTimes,
        indices: Range<usize>,
    ) {
        self.points.points_in_step(interpolant, t_eval, indices);
    }

    fn keep_going(&mut self, _t: f64) -> bool {
        !self.interrupt.is_some_and(Interrupt::requested)
    }
}

/// Output points handed from the integrating thread to the sampling one per message.
const STATES_PER_BATCH: usize = 32;
/// Batches the sampling thread takes between two questions to the run's [`Interrupt`].
const INTERRUPT_EVERY_BATCHES: usize = 32;
/// How long the sleeping sampling thread waits for a batch before it asks the [`Interrupt`].
const INTERRUPT_POLL: std::time::Duration = std::time::Duration::from_millis(20);
/// Polls of an empty channel before the sampling thread sleeps (a few ms).
const SPINS_BEFORE_SLEEP: u32 = 200_000;
/// Polls between two yields of the spinning sampling thread to the scheduler.
const YIELD_EVERY: u32 = 64;

/// Output of the integration, as the sampling thread receives it.
enum Output<const N: usize> {
    /// An output point.
    Point(f64, SVector<f64, N>),
    /// A step's interpolant and the indices of the output times (`t_eval`) that the step
    /// reached: the sampling thread interpolates them.
    Segment(DenseSegment<Const<N>>, Range<usize>),
    /// The same, the interpolant still as the step's `(t_old, t, y_old, k)`: the sampling
    /// thread builds it too.
    Stages(Stages<N>, Range<usize>),
}

/// An accepted step's `(t_old, t, y_old, k)` ([`StepInterpolant::Stages`], owned).
type Stages<const N: usize> = (f64, f64, SVector<f64, N>, [SVector<f64, N>; 7]);

/// The sampling thread's delivery of an output point `(t, s)`.
type Deliver<'a, const N: usize> = dyn FnMut(f64, &SVector<f64, N>) + 'a;

/// What the integrating thread sends to the sampling one.
enum Handoff<const N: usize, R> {
    /// Output, in order.
    Output(Vec<Output<N>>),
    /// The integration's end.
    Done(R),
}

/// The integrating thread's [`Observer`]: collects the output into batches of about
/// [`STATES_PER_BATCH`] points and sends each batch to the sampling thread.
struct Handing<'a, const N: usize, R> {
    batch: Vec<Output<N>>,
    points: usize,
    to_sampler: SyncSender<Handoff<N, R>>,
    /// Set by the sampling thread when the run's [`Interrupt`] asked it to stop.
    stop: &'a AtomicBool,
    interrupt: Option<&'a Interrupt>,
}

impl<const N: usize, R> Handing<'_, N, R> {
    fn added(&mut self, points: usize) {
        self.points += points;
        if self.points >= STATES_PER_BATCH {
            self.send();
        }
    }

    /// Sends the batch.
    fn send(&mut self) {
        if !self.batch.is_empty() {
            let full = std::mem::replace(&mut self.batch, Vec::with_capacity(STATES_PER_BATCH));
            let _ = self.to_sampler.send(Handoff::Output(full));
        }
        self.points = 0;
    }
}

impl<const N: usize, R> Observer<Const<N>> for Handing<'_, N, R> {
    fn point(&mut self, t: f64, y: &SVector<f64, N>) {
        self.batch.push(Output::Point(t, *y));
        self.added(1);
    }

    fn points_in_step(
        &mut self,
        interpolant: &StepInterpolant<'_, Const<N>>,
        _t_eval: &OutputTimes,
        indices: Range<usize>,
    ) {
        let points = indices.len();
        self.batch.push(match *interpolant {
            StepInterpolant::Built(segment) => Output::Segment(segment.clone(), indices),
            StepInterpolant::Stages { t_old, t, y_old, k } => {
                Output::Stages((t_old, t, *y_old, *k), indices)
            }
        });
        self.added(points);
    }

    fn keep_going(&mut self, _t: f64) -> bool {
        !self.stop.load(Ordering::Relaxed) && !self.interrupt.is_some_and(Interrupt::requested)
    }
}

/// Runs `integrate` on a rayon worker and hands its output, in batches through a bounded
/// channel, to `deliver` on this thread, in order ([`SimulationOptions::parallel_samples`]).
///
/// The points at the output times `t_eval` are interpolated on this thread: the integrating
/// thread, the longer of the two, only sends the stages of each step that reached one, and
/// this thread builds the step's interpolant and evaluates it. Doing both on the integrating
/// thread made it 13 % slower than the integration alone on book-4.3; moving them here took
/// 9 % of its instructions (callgrind) and 7 % of the run's wall time (`call_latency`).
///
/// The sampling thread waits by spinning (up to [`SPINS_BEFORE_SLEEP`] polls, then it sleeps):
/// the next batch is usually microseconds away, and a sleep and wake-up through the kernel
/// costs tens of microseconds on a virtual machine. It yields to the scheduler every
/// [`YIELD_EVERY`] polls: the kernel may wake the pool's sleeping worker on this thread's own
/// CPU, and a thread that only spins there keeps it off until the next timer tick (without
/// the yield, 6–16 % of back-to-back runs of book-4.3 with two output points took 4 ms, one
/// tick, instead of 0.23 ms; with it, 0–3 in 3000). The end comes through the channel too, so
/// the scope closes without another wake-up.
///
/// Measured and not kept (docs/benchmarks.md): the integrating thread evaluating some of the
/// samples itself when the sampling thread lags (no faster on book-4.3, slower when it took
/// every other batch); the integrating thread computing the reference points of the next
/// batch when the sampling thread lags (no faster since this thread computes them a few at a
/// time itself, [`PointsAhead`]); and the calling thread integrating while it and the worker
/// share the samples (slower: every sample then crosses to the calling thread's cache to be
/// handed over, 592 bytes each).
fn integrate_beside<const N: usize, R: Send>(
    integrate: impl FnOnce(&mut dyn Observer<Const<N>>) -> R + Send,
    t_eval: Option<&OutputTimes>,
    interrupt: Option<&Interrupt>,
    deliver: &mut Deliver<'_, N>,
) -> R {
    let (to_sampler, handoffs) = std::sync::mpsc::sync_channel::<Handoff<N, R>>(8);
    let stop = AtomicBool::new(false);
    let mut done = None;
    // Asked by this thread between batches and while it sleeps (where a request that only
    // this thread can see, Python's Ctrl-C, is seen), and by the integrating thread itself.
    let mut batches = 0usize;
    let check_interrupt = || {
        if interrupt.is_some_and(Interrupt::requested) {
            stop.store(true, Ordering::Relaxed);
        }
    };
    rayon::in_place_scope(|scope| {
        let stop = &stop;
        scope.spawn(move |_| {
            let mut handing = Handing {
                batch: Vec::with_capacity(STATES_PER_BATCH),
                points: 0,
                to_sampler,
                stop,
                interrupt,
            };
            // The sampler receives until `Done`.
            let r = integrate(&mut handing);
            handing.send();
            let _ = handing.to_sampler.send(Handoff::Done(r));
        });
        loop {
            let mut next = handoffs.try_recv();
            let mut spins = 0u32;
            while matches!(next, Err(TryRecvError::Empty)) && spins < SPINS_BEFORE_SLEEP {
                std::hint::spin_loop();
                spins += 1;
                if spins.is_multiple_of(YIELD_EVERY) {
                    std::thread::yield_now();
                }
                next = handoffs.try_recv();
            }
            let handoff = match next {
                Ok(h) => h,
                Err(TryRecvError::Empty) => loop {
                    match handoffs.recv_timeout(INTERRUPT_POLL) {
                        Ok(h) => break h,
                        Err(RecvTimeoutError::Timeout) => check_interrupt(),
                        Err(RecvTimeoutError::Disconnected) => return,
                    }
                },
                // The integration ended without `Done`: it panicked, and the scope re-raises
                // that panic here when it closes.
                Err(TryRecvError::Disconnected) => break,
            };
            match handoff {
                Handoff::Output(batch) => {
                    batches += 1;
                    if batches.is_multiple_of(INTERRUPT_EVERY_BATCHES) {
                        check_interrupt();
                    }
                    // The points of a step as the integrator's default observer would give
                    // them (`Observer::points_in_step`), here on this thread.
                    let mut points = PointFn(&mut *deliver);
                    for output in &batch {
                        let (interpolant, indices) = match output {
                            Output::Point(t, s) => {
                                points.point(*t, s);
                                continue;
                            }
                            Output::Segment(segment, indices) => {
                                (StepInterpolant::Built(segment), indices)
                            }
                            Output::Stages((t_old, t, y_old, k), indices) => (
                                StepInterpolant::Stages {
                                    t_old: *t_old,
                                    t: *t,
                                    y_old,
                                    k,
                                },
                                indices,
                            ),
                        };
                        // Steps are sent only with output times.
                        if let Some(t_eval) = t_eval {
                            points.points_in_step(&interpolant, t_eval, indices.clone());
                        }
                    }
                }
                Handoff::Done(r) => {
                    done = Some(r);
                    break;
                }
            }
        }
    });
    done.expect("the integration sends Done, or its panic is re-raised by the scope")
}

/// `FlatTrajectory::reference_point` at `t` with its concrete half inlined, into `point`: the
/// one computation of a sample's reference point, on whichever thread computes it.
#[inline]
fn reference_point_at(r: &dyn FlatTrajectory, t: f64, point: &mut ReferencePoint) -> Result<()> {
    r.flat_outputs(t)?.reference_point_into(t, point)
}

/// Which factor of `cos ψ cos θ` vanished.
pub(crate) fn classify_attitude<const N: usize>(s: &SVector<f64, N>) -> SingularityKind {
    if s[4].cos().abs() <= s[5].cos().abs() {
        SingularityKind::PitchGimbalLock
    } else {
        SingularityKind::CosPsiCosThetaZero
    }
}

pub(crate) fn with_time(e: Error, t: f64) -> Error {
    match e {
        Error::Singularity(s) if s.t.is_none() => s.at_time(t).into(),
        other => other,
    }
}

/// An error of the closed loop's right-hand side at time `t` of a run: a singularity gets the
/// time; an invalid value, which knows no time (non-finite flat outputs from a user's
/// reference, say), is reported as the right-hand side's failure at `t` with that value as its
/// source, so that the run fails there like any integrator failure, with its time and its
/// partial result, rather than like a bad argument before the start.
pub(crate) fn during_run(e: Error, t: f64) -> Error {
    match e {
        Error::InvalidParameter { .. } => IntegrationError::Rhs {
            t,
            source: Box::new(e),
        }
        .into(),
        other => with_time(other, t),
    }
}

/// [`during_run`] for the sample at output time `t`: an invalid value is the sample's failure
/// ([`IntegrationError::Sample`]), not the right-hand side's.
pub(crate) fn sample_failed(e: Error, t: f64) -> Error {
    match e {
        Error::InvalidParameter { .. } => IntegrationError::Sample {
            t,
            source: Box::new(e),
        }
        .into(),
        other => with_time(other, t),
    }
}

/// A right-hand-side failure that is a singularity is reported as the singularity itself; a
/// trial stage that stepped across a singular surface (out of the chained form's domain, θ or ψ
/// past ±π/2) is reported as that singularity; an invalid value stays the right-hand side's
/// failure at its time ([`during_run`]).
pub(crate) fn unwrap_rhs(e: Error) -> Error {
    match e {
        Error::Integration(IntegrationError::Rhs { t, source }) => match *source {
            Error::Domain(d) if d.quantity == "θ" || d.quantity == "ψ" => {
                let kind = if d.quantity == "θ" {
                    SingularityKind::PitchGimbalLock
                } else {
                    SingularityKind::CosPsiCosThetaZero
                };
                let quantity = if d.quantity == "θ" {
                    "cos θ"
                } else {
                    "cos ψ"
                };
                SingularityError::new(kind, quantity, d.value.cos(), &[])
                    .at_time(t)
                    .into()
            }
            other => during_run(other, t),
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::{AuvKinematic, DriftlessSystem};
    use nalgebra::Vector3;

    /// The `i`-th of a deterministic spread of configurations and inputs: positions in
    /// [−5, 5), the angles `(φ, θ, ψ)` in [−a, a) for `a = half_widths`, inputs in
    /// [−2, 2) × [−½, ½)³.
    fn spread(i: u32, half_widths: [f64; 3]) -> (Vector6<f64>, Vector4<f64>) {
        let f = |k: u32| (f64::from(i * 7919 + k * 104_729) * 0.618_033_988_75).fract();
        let angle = |k: u32, a: f64| (f(k) * 2.0 - 1.0) * a;
        let q = Vector6::new(
            f(1) * 10.0 - 5.0,
            f(2) * 10.0 - 5.0,
            f(3) * 10.0 - 5.0,
            angle(4, half_widths[0]),
            angle(5, half_widths[1]),
            angle(6, half_widths[2]),
        );
        let w = Vector4::new(f(7) * 4.0 - 2.0, f(8) - 0.5, f(9) - 0.5, f(10) - 0.5);
        (q, w)
    }

    /// The right-hand side's `G(q)v` from the half angles is the model's `G(q)v` to rounding,
    /// over the domain of the chained form (|θ|, |ψ| < π/2) and beyond it.
    #[test]
    fn kinematics_from_half_angles_is_the_models() {
        let mut worst: f64 = 0.0;
        for i in 0..20_000_u32 {
            let (q, v) = spread(i, [4.0, 1.5, 3.0]);
            let model = AuvKinematic.input_matrix_unchecked(&q) * v;
            let ours = kinematics(&HalfAngles::new(&q), &v);
            let scale = 1.0 + v.norm() / q[4].cos().abs();
            worst = worst.max((ours - model).norm() / scale);
        }
        assert!(worst < 1e-14, "largest scaled difference {worst:e}");
    }

    /// The right-hand side's `q̇` straight from the chained inputs (`configuration_rate_with`)
    /// is `G(q)·F(q)⁻¹u` of the model and the inverse input map to rounding, over the domain of
    /// the chained form; so is the path through the body inputs that a disturbance takes.
    #[test]
    fn configuration_rate_is_g_of_the_body_inputs() {
        use crate::transforms::chained_input::body_inputs_unchecked;
        let mut worst: f64 = 0.0;
        for i in 0..20_000_u32 {
            let (q, u) = spread(i, [3.1, 1.5, 1.5]);
            let h = HalfAngles::new(&q);
            let model = AuvKinematic.input_matrix_unchecked(&q) * body_inputs_unchecked(&q, &u);
            let direct = configuration_rate_with(&h, &h.chained(&q), &u);
            let through_v = kinematics(&h, &body_inputs_with(&h, &u));
            // F⁻¹ and G grow as 1/(cos ψ cos θ)²; so do their rounding errors.
            let c = (q[4].cos() * q[5].cos()).abs();
            let scale = (1.0 + u.norm()) / (c * c);
            worst = worst
                .max((direct - model).norm() / scale)
                .max((through_v - model).norm() / scale);
        }
        assert!(worst < 1e-14, "largest scaled difference {worst:e}");
    }

    /// Below the bounds of `attitude_screens` both attitude indicators are at least twice the
    /// margin (so the events' value there, `margin`, is a lower bound of their true value and
    /// has its sign), for margins over the whole allowed range and states right up to the
    /// bounds, the sum split between the angles in every way and with either sign.
    #[test]
    fn attitude_screens_keep_the_indicators_above_twice_the_margin() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let f = |i: u32, k: u32| (f64::from(i * 7919 + k * 104_729) * 0.618_033_988_75).fract();
        let sign = |x: f64| if x < 0.5 { -1.0 } else { 1.0 };
        for margin in [1e-300, 1e-12, 1e-6, 1e-3, 0.1, 0.3, 0.45, 0.499_999] {
            let (b1, b2) = attitude_screens(margin);
            assert!(
                b1 > 0.0 && b1 < FRAC_PI_2 && b2 > 0.0 && b2 < PI,
                "{margin}: {b1}, {b2}"
            );
            let mut closest = f64::INFINITY;
            for i in 0..20_000_u32 {
                // The sum of the absolute angles in (1 − 10⁻⁶, 1) of the bound for most states.
                let reach = 1.0 - 1e-6 * f(i, 1).powi(4) - 0.5 * f64::from(u8::from(i % 8 == 0));
                // One angle zero in one state of sixteen: the attitude bound is sharp there.
                let w1 = if i % 16 == 1 { 0.0 } else { f(i, 2) };
                let w2 = f(i, 3);
                let (a, b) = (w1, 1.0 - w1);
                let (theta, psi) = (
                    sign(f(i, 4)) * a * b1 * reach,
                    sign(f(i, 5)) * b * b1 * reach,
                );
                let attitude = cos(theta) * cos(psi);
                assert!(attitude >= 2.0 * margin, "{margin}: θ = {theta}, ψ = {psi}");
                let (c1, c2) = (w1 * w2, (1.0 - w1) * w2);
                let q = SVector::<f64, 6>::new(
                    0.0,
                    0.0,
                    0.0,
                    sign(f(i, 6)) * c1 * b2 * reach,
                    sign(f(i, 7)) * c2 * b2 * reach,
                    sign(f(i, 8)) * (1.0 - c1 - c2) * b2 * reach,
                );
                let by_pi = quaternion_w2(&q);
                assert!(by_pi >= 2.0 * margin, "{margin}: q = {q:?}");
                closest = closest.min(attitude / margin).min(by_pi / margin);
            }
            // The bounds are not loose for the attitude event: some state comes near 2·margin.
            assert!(
                closest < 2.0 + 1e-9 / margin + 1e-3,
                "{margin}: closest {closest}"
            );
        }
    }

    /// A trajectory as `inner`, but not to be evaluated ahead of the samples.
    struct NotAhead<'a>(&'a dyn FlatTrajectory);

    impl FlatTrajectory for NotAhead<'_> {
        fn flat_outputs(&self, t: f64) -> Result<crate::reference::FlatOutputs> {
            self.0.flat_outputs(t)
        }

        fn evaluate_ahead(&self) -> bool {
            false
        }
    }

    /// The samples and end of a run, as text (bit for bit, NaN included).
    type Outcome = (Vec<String>, String);

    /// The reference points computed a few output times ahead ([`PointsAhead`]) give the
    /// samples and end of the run that computes each in its sample, bit for bit, on one thread
    /// and with parallel samples: for the built-in trajectories, and for a reference that
    /// fails at one output time only (the same samples before it, then the same error, which
    /// the run meets in the sample at that time). The book's tracking scenarios give the same
    /// with and without parallel samples.
    #[test]
    fn reference_points_ahead_change_nothing() {
        use crate::controllers::{ApproxLinearization, ApproxLinearizationGains};
        use crate::reference::{FlatFn, FlatOutputs, Helix, Sinusoid};
        use crate::scenario::{RunOverrides, Scenario};
        for name in [
            "book-4.3-approximate-linearization",
            "book-4.4-dynamic-feedback",
        ] {
            let scenario = Scenario::builtin(name).unwrap();
            let run = |parallel: bool| {
                let o = RunOverrides {
                    parallel_samples: parallel,
                    ..RunOverrides::default()
                };
                let mut samples = Vec::new();
                let end = scenario.run_streaming_with(&o, |s| samples.push(format!("{s:?}")));
                (samples, format!("{end:?}"))
            };
            let sequential = run(false);
            assert!(sequential.0.len() > 1000, "{name}");
            assert!(run(true) == sequential, "{name}");
        }
        let gains = ApproxLinearizationGains::new([2.0, 4.0, 4.0, 4.0, 4.0, 2.0]).unwrap();
        let controller = ApproxLinearization::new(gains);
        // Not finite at the output time t = 5 only (the right-hand side never meets it).
        let fails = FlatFn::new(|t: f64| {
            let y = if t == 5.0 { f64::NAN } else { 0.2 * t.sin() };
            FlatOutputs::new(
                Vector4::new(t, y, 0.0, 0.0),
                Vector4::new(1.0, 0.2 * t.cos(), 0.0, 0.0),
                Vector4::new(0.0, -0.2 * t.sin(), 0.0, 0.0),
            )
        });
        let sinusoid = Sinusoid::new(0.5, 1.3, 1.0, Vector3::new(0.0, 0.2, 1.0)).unwrap();
        let helix = Helix::new(0.8, 0.7, 1.2, Vector3::new(0.0, 0.1, -0.5)).unwrap();
        let q0 = Vector6::new(0.0, 0.1, 0.0, 0.1, -0.05, 0.2);
        // 401 output times: the last batch ahead holds one point.
        let t_eval: Vec<f64> = (0..=400).map(|i| f64::from(i) / 40.0).collect();
        for (name, reference) in [
            ("fails at t = 5", &fails as &dyn FlatTrajectory),
            ("sinusoid", &sinusoid),
            ("helix", &helix),
        ] {
            let run = |reference: &dyn FlatTrajectory, parallel: bool| -> Outcome {
                let lp = ClosedLoop::<_, 6, 0>::new(&controller, Some(reference)).unwrap();
                let options = SimulationOptions {
                    solve: SolveOptions::default()
                        .rtol(1e-6)
                        .atol(1e-9)
                        .t_eval(t_eval.clone()),
                    parallel_samples: parallel,
                    ..SimulationOptions::default()
                };
                let mut samples = Vec::new();
                let end = lp.run_streaming((0.0, 10.0), &q0, &options, |s| {
                    samples.push(format!("{s:?}"));
                });
                let end = end.map_err(|f| (f.error.to_string(), format!("{:?}", f.partial)));
                (samples, format!("{end:?}"))
            };
            let each = run(&NotAhead(reference), false);
            if name == "fails at t = 5" {
                assert_eq!(each.0.len(), 200, "the samples before t = 5");
                assert!(each.1.contains("`flat outputs` = NaN"), "{}", each.1);
            } else {
                assert_eq!(each.0.len(), 401, "{name}: {}", each.1);
            }
            for parallel in [false, true] {
                assert!(
                    run(reference, parallel) == each,
                    "{name}, parallel {parallel}"
                );
                assert!(
                    run(&NotAhead(reference), parallel) == each,
                    "{name}, parallel {parallel}, not ahead"
                );
            }
        }
    }

    /// The reference reused from the previous right-hand side (`rhs_reusing`) gives the
    /// one-call `rhs` bit for bit, at a repeated time, at a new one and back; a failed
    /// reference is not kept (the next call at that time fails again).
    #[test]
    fn reused_reference_is_the_one_at_that_time() {
        use crate::controllers::{ApproxLinearization, ApproxLinearizationGains};
        use crate::reference::{FlatFn, FlatOutputs, Sinusoid};
        let gains = ApproxLinearizationGains::new([2.0, 4.0, 4.0, 4.0, 4.0, 2.0]).unwrap();
        let controller = ApproxLinearization::new(gains);
        let sinusoid = Sinusoid::book();
        // Stopped (ẋ_d = 0) at t = 0.5 only.
        let stops = FlatFn::new(|t: f64| {
            let rate = if t == 0.5 { 0.0 } else { 1.0 + t };
            FlatOutputs::new(
                Vector4::new(t, 0.1 * t, 0.0, 0.0),
                Vector4::new(rate, 0.1, 0.0, 0.0),
                Vector4::zeros(),
            )
        });
        let state = |k: u32| {
            let k = f64::from(k);
            Vector6::new(0.1 * k, -0.2, 0.3, 0.05 * k, -0.1, 0.02 * k)
        };
        for reference in [&sinusoid as &dyn FlatTrajectory, &stops] {
            let lp = ClosedLoop::<_, 6, 0>::new(&controller, Some(reference)).unwrap();
            let mut last = LastReference::default();
            for (k, t) in [0.1, 0.1, 0.2, 0.1, 0.5, 0.5, 0.3, 0.3, 0.1]
                .into_iter()
                .enumerate()
            {
                let s = state(u32::try_from(k).unwrap());
                match (lp.rhs_reusing(t, &s, &mut last), lp.rhs(t, &s)) {
                    (Ok(reused), Ok(fresh)) => assert_eq!(reused, fresh, "t = {t}, call {k}"),
                    (Err(reused), Err(fresh)) => {
                        assert_eq!(reused.to_string(), fresh.to_string(), "t = {t}, call {k}");
                    }
                    (reused, fresh) => panic!("t = {t}, call {k}: {reused:?} against {fresh:?}"),
                }
            }
        }
    }
}
