//! [`ClosedLoop`]: a kinematic controller driving the AUV kinematics `q̇ = G(q)v` (eq. 3.13)
//! through the inverse input map `v = F(q)⁻¹u` (eq. 3.25), integrated by RK45.

use nalgebra::{SVector, Vector4, Vector6};

use super::driver::{Loop, collect, drive};
use super::errors::{check_reference, with_time};
use super::start::initial_compensator;
use super::{Run, RunSummary, Sample, SimulationOptions, TerminalEvents};
use crate::controllers::Controller;
use crate::disturbance::InputDisturbance;
use crate::reference::{FlatTrajectory, ReferencePoint};
use crate::transforms::chained_form::{HalfAngles, to_chained_with_half_angles};
use crate::transforms::chained_input::{body_inputs_with, configuration_rate_with};
use crate::{Failed, Result};

/// The reference of the last right-hand side of a run ([`ClosedLoop::rhs_reusing`]) and the
/// time it is at (`None` before the first).
#[derive(Default)]
struct LastReference {
    at: Option<f64>,
    point: Option<ReferencePoint>,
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
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) when a tracking controller gets no reference.
    pub fn new(controller: &'a C, reference: Option<&'a dyn FlatTrajectory>) -> Result<Self> {
        let () = Self::DIMENSIONS_MATCH;
        check_reference::<C, NC>(reference)?;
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

    /// The reference as the right-hand side needs it: the flat outputs and the chained
    /// `(x_d, u_d)` (eqs. 4.2–4.3), with the errors of [`FlatTrajectory::reference_point`].
    /// The original-coordinate `q_d = T⁻¹(x_d)` and `v_d = F(q_d)⁻¹u_d`, which no feedback law
    /// reads and which cost two thirds of a reference point, are computed for the recorded
    /// samples only (see [`rhs`](Self::rhs)); here they are NaN.
    ///
    /// Written into `slot` in place (left as it was on an error), so that the point is not
    /// moved through a `Result` on every right-hand side.
    #[inline]
    fn rhs_reference_into(&self, t: f64, slot: &mut Option<ReferencePoint>) -> Result<()> {
        let Some(r) = self.reference else {
            *slot = None;
            return Ok(());
        };
        // The outputs are read in place, and copied into the slot only after `chained` has
        // read them, so that their stores have landed.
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
        let zeta0 = initial_compensator(self.controller, self.reference, t0, q0)?;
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
        self.write_sample(t, s, None, &mut sample)?;
        Ok(sample)
    }

    /// [`sample`](Self::sample) written into `out` (a run reuses one for all its samples, so
    /// none is copied); on an error `out` is partly overwritten. `prepared` is the reference
    /// point at `t` when the run computed it ahead.
    fn write_sample(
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
    /// vector to rounding, and cheaper). An input disturbance acts on the body inputs, so with
    /// one `q̇ = G(q)(F(q)⁻¹u + d(t))`.
    ///
    /// # Errors
    /// A singular reference or controller.
    pub fn rhs(&self, t: f64, s: &SVector<f64, N>) -> Result<SVector<f64, N>> {
        self.rhs_reusing(t, s, &mut LastReference::default())
    }

    /// The right-hand side as a run evaluates it: [`rhs`](Self::rhs), except that a call at
    /// the same time as the call before it takes that call's reference instead of computing it
    /// again. The sixth and seventh stages of every Dormand–Prince step are both at `t + h`,
    /// so one reference in six is reused. The values are those of `rhs`, bit for bit.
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
        // The half angles after the reference, so that the point's stores land while they are
        // computed.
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
    /// On invalid options, a singularity or an integrator failure, the error with the partial
    /// summary; every sample up to the failure has been delivered.
    #[allow(clippy::result_large_err)]
    pub fn run_streaming(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        options: &SimulationOptions,
        on_sample: impl FnMut(&Sample<NC>),
    ) -> Result<RunSummary, Failed<RunSummary>> {
        drive(
            self,
            t_span,
            options,
            || self.initial_state(t_span.0, q0),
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
        collect(
            options.solve.t_eval.as_ref(),
            |on_sample| self.run_streaming(t_span, q0, options, on_sample),
            Run::new,
        )
    }
}

impl<C: Controller<NC>, const N: usize, const NC: usize> Loop<N, NC> for ClosedLoop<'_, C, N, NC> {
    type Controller = C;
    type Sample = Sample<NC>;

    /// ζ at entries `6..`.
    fn terminal(&self) -> TerminalEvents<'_, C, NC> {
        TerminalEvents::new(self.reference, 6)
    }

    fn reference_ahead(&self) -> Option<&dyn FlatTrajectory> {
        self.reference
    }

    fn rhs_fn(&self) -> impl FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>> {
        Self::rhs_fn(self)
    }

    fn sample_into(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        prepared: Option<&ReferencePoint>,
        out: &mut Option<Sample<NC>>,
    ) -> Result<()> {
        self.write_sample(t, s, prepared, out.get_or_insert_with(Sample::blank))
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

/// `FlatTrajectory::reference_point` at `t`, with its concrete half inlined, into `point`.
#[inline]
fn reference_point_at(r: &dyn FlatTrajectory, t: f64, point: &mut ReferencePoint) -> Result<()> {
    r.flat_outputs(t)?.reference_point_into(t, point)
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

    /// The reference points computed a few output times ahead (`PointsAhead`) give the
    /// samples and end of the run that computes each in its sample, bit for bit: for the
    /// built-in trajectories, and for a reference that fails at one output time only (the same
    /// samples before it, then the same error, which the run meets in the sample at that time).
    #[test]
    fn reference_points_ahead_change_nothing() {
        use crate::controllers::{ApproxLinearization, ApproxLinearizationGains};
        use crate::integrate::SolveOptions;
        use crate::reference::{FlatFn, FlatOutputs, Helix, Sinusoid};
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
            let run = |reference: &dyn FlatTrajectory| -> Outcome {
                let lp = ClosedLoop::<_, 6, 0>::new(&controller, Some(reference)).unwrap();
                let options = SimulationOptions {
                    solve: SolveOptions::default()
                        .rtol(1e-6)
                        .atol(1e-9)
                        .t_eval(t_eval.clone()),
                    ..SimulationOptions::default()
                };
                let mut samples = Vec::new();
                let end = lp.run_streaming((0.0, 10.0), &q0, &options, |s| {
                    samples.push(format!("{s:?}"));
                });
                let end = end.map_err(|f| (f.error.to_string(), format!("{:?}", f.partial)));
                (samples, format!("{end:?}"))
            };
            let each = run(&NotAhead(reference));
            if name == "fails at t = 5" {
                assert_eq!(each.0.len(), 200, "the samples before t = 5");
                assert!(each.1.contains("`flat outputs` = NaN"), "{}", each.1);
            } else {
                assert_eq!(each.0.len(), 401, "{name}: {}", each.1);
            }
            assert!(run(reference) == each, "{name}");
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
