//! References from flat outputs (book §4.2, eqs. 4.1–4.6).
//!
//! The chained system (3.24) is differentially flat with outputs `(x₁, x₃, x₅, x₆)` = the
//! vehicle's position `(x, y, z)` and the chained roll coordinate `x₆`. From a smooth output
//! trajectory and its first two derivatives the whole reference follows (eqs. 4.2–4.3):
//!
//! ```text
//! x_d = [X, Ẏ/Ẋ, Y, Ż/Ẋ, Z, W]
//! u_d = [Ẋ, (ẊŸ − ẎẌ)/Ẋ², (ẊZ̈ − ŻẌ)/Ẋ², Ẇ]
//! ```
//!
//! with `(X, Y, Z, W) = (x_d1, x_d3, x_d5, x_d6)`; the original reference is
//! `q_d = T⁻¹(x_d)` and `v_d = F(q_d)⁻¹ u_d` (the exact inverses of
//! [`crate::transforms`]). The reference is singular where `Ẋ = u_d1 = 0`: the vehicle stops,
//! or its yaw turns through ±90°.

use nalgebra::{Vector4, Vector6};

use crate::Result;
use crate::error::{SINGULARITY_TOL, SingularityError, SingularityKind};
use crate::geometry::so2::wrap_angle;
use crate::models::check_finite;
use crate::simd::with_avx2;
use crate::transforms::chained_form::{
    from_atans, from_chained_with_half_angles, is_moderate, moderate_half_angles,
    tangents_and_cosines,
};
use crate::transforms::chained_input::{body_inputs_given, body_inputs_with};
use crate::transforms::rows::all_finite;
use crate::trig::atan_slice;

/// The flat outputs `(x, y, z, x₆)` of a reference and their first two time derivatives at one
/// instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatOutputs {
    /// `(x_d1, x_d3, x_d5, x_d6)` = `(x, y, z, x₆)`.
    pub value: Vector4<f64>,
    /// First time derivative.
    pub rate: Vector4<f64>,
    /// Second time derivative.
    pub accel: Vector4<f64>,
}

impl FlatOutputs {
    /// Flat outputs from their value and derivatives.
    #[must_use]
    pub const fn new(value: Vector4<f64>, rate: Vector4<f64>, accel: Vector4<f64>) -> Self {
        Self { value, rate, accel }
    }

    /// The flat outputs of a chained state `x` driven by the input `u` whose first and last
    /// components change at the rates `u1_rate = u̇₁` and `u4_rate = u̇₄`: the inverse of
    /// [`chained`](Self::chained). Differentiating `X = x₁`, `Y = x₃`, `Z = x₅`, `W = x₆`
    /// along the chained system (3.24) twice:
    ///
    /// ```text
    /// rate  = [u₁, x₂u₁, x₄u₁, u₄]
    /// accel = [u̇₁, u₂u₁ + x₂u̇₁, u₃u₁ + x₄u̇₁, u̇₄]
    /// ```
    ///
    /// so that [`chained`](Self::chained) returns `(x, u)` again wherever `u₁ ≠ 0`. With `u₁`
    /// and `u₄` as states (the dynamic extension of §4.4, here of both), this is the forward
    /// map of the flat system python-control's `flatsys` plans with.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a non-finite argument.
    pub fn from_chained(
        x: &Vector6<f64>,
        u: &Vector4<f64>,
        u1_rate: f64,
        u4_rate: f64,
    ) -> Result<Self> {
        check_finite("chained state", x.as_slice())?;
        check_finite("chained input", u.as_slice())?;
        check_finite("input rates", &[u1_rate, u4_rate])?;
        let u1 = u[0];
        Ok(Self {
            value: Vector4::new(x[0], x[2], x[4], x[5]),
            rate: Vector4::new(u1, x[1] * u1, x[3] * u1, u[3]),
            accel: Vector4::new(
                u1_rate,
                u[1].mul_add(u1, x[1] * u1_rate),
                u[2].mul_add(u1, x[3] * u1_rate),
                u4_rate,
            ),
        })
    }

    /// The chained reference `(x_d, u_d)` of eqs. (4.2)–(4.3).
    ///
    /// # Errors
    /// [`SingularityKind::StoppedReference`] when `|ẋ_d1| <` [`SINGULARITY_TOL`];
    /// [`crate::Error::InvalidParameter`] for non-finite outputs.
    // Always inlined into the closed loop's right-hand side, so that `(x_d, u_d)` stay in
    // registers.
    #[inline(always)]
    pub fn chained(&self) -> Result<(Vector6<f64>, Vector4<f64>)> {
        check_finite("flat outputs", self.value.as_slice())?;
        check_finite("flat output rates", self.rate.as_slice())?;
        check_finite("flat output accelerations", self.accel.as_slice())?;
        if self.rate[0].abs() < SINGULARITY_TOL {
            return Err(self.stopped());
        }
        Ok(self.chained_unchecked())
    }

    /// [`chained`](Self::chained) without its checks (without branches, for the batches of
    /// reference points).
    #[inline(always)]
    fn chained_unchecked(&self) -> (Vector6<f64>, Vector4<f64>) {
        let (p, d, dd) = (&self.value, &self.rate, &self.accel);
        let xdot = d[0];
        let x = Vector6::new(p[0], d[1] / xdot, p[1], d[2] / xdot, p[2], p[3]);
        let xdot2 = xdot * xdot;
        let u = Vector4::new(
            xdot,
            (xdot * dd[1] - d[1] * dd[0]) / xdot2,
            (xdot * dd[2] - d[2] * dd[0]) / xdot2,
            d[3],
        );
        (x, u)
    }

    /// Whether [`chained`](Self::chained) passes its checks (all finite, `|ẋ| ≥ tol`; false
    /// for NaN), without branches.
    #[inline(always)]
    fn chained_regular(&self) -> bool {
        all_finite(self.value.as_slice())
            & all_finite(self.rate.as_slice())
            & all_finite(self.accel.as_slice())
            & (self.rate[0].abs() >= SINGULARITY_TOL)
    }

    /// The error of [`chained`](Self::chained) for a stopped reference (out of line: `chained`
    /// runs on every right-hand side).
    #[cold]
    fn stopped(&self) -> crate::Error {
        let state = [self.value.as_slice(), self.rate.as_slice()].concat();
        SingularityError::new(
            SingularityKind::StoppedReference,
            "u_d1 = ẋ_d",
            self.rate[0],
            &state,
        )
        .into()
    }

    /// The full reference point at time `t`: chained `(x_d, u_d)` and original `(q_d, v_d)`.
    ///
    /// # Errors
    /// As [`chained`](Self::chained), or the chained form's singularity at `q_d` (a pitch
    /// reference at ±π/2: `|Ż/Ẋ|` unbounded).
    #[inline]
    pub fn reference_point(&self, t: f64) -> Result<ReferencePoint> {
        let (x, u, q, v) = self.reference_parts(t)?;
        Ok(ReferencePoint {
            t,
            flat: *self,
            x,
            u,
            q,
            v,
        })
    }

    /// [`reference_point`](Self::reference_point) written into `out` field by field (the
    /// recorded samples fill one point in place, not a copy a sample). On an error `out` is
    /// left as it was.
    ///
    /// # Errors
    /// As [`reference_point`](Self::reference_point).
    #[inline]
    pub(crate) fn reference_point_into(&self, t: f64, out: &mut ReferencePoint) -> Result<()> {
        let (x, u, q, v) = self.reference_parts(t)?;
        out.t = t;
        out.flat = *self;
        out.x = x;
        out.u = u;
        out.q = q;
        out.v = v;
        Ok(())
    }

    /// `(x_d, u_d, q_d, v_d)` of [`reference_point`](Self::reference_point).
    #[inline(always)]
    fn reference_parts(&self, t: f64) -> Result<ReferenceParts> {
        let with_t = |e: crate::Error| match e {
            crate::Error::Singularity(s) => s.at_time(t).into(),
            other => other,
        };
        let (x, u) = self.chained().map_err(with_t)?;
        let (q, h) = from_chained_with_half_angles(&x)?;
        let v = body_inputs_given(&q, &u, h).map_err(with_t)?;
        Ok((x, u, q, v))
    }
}

/// `(x_d, u_d, q_d, v_d)` of a reference point.
type ReferenceParts = (Vector6<f64>, Vector4<f64>, Vector6<f64>, Vector4<f64>);

/// A reference trajectory given by its flat outputs (book §4.2).
///
/// Implemented by the built-in trajectories of [`crate::reference`] and by any closure
/// `Fn(f64) -> FlatOutputs` through [`FlatFn`].
pub trait FlatTrajectory: Send + Sync {
    /// The flat outputs and their first two derivatives at time `t`.
    ///
    /// # Errors
    /// Implementations that can fail (user callbacks) return their error here.
    fn flat_outputs(&self, t: f64) -> Result<FlatOutputs>;

    /// `ẋ_d(t)`: the rate of the first flat output, which is the chained input `u_d1` of
    /// eq. (4.3) and must not vanish (a stopped reference). The terminal event of a run
    /// watches it at every accepted step. The default reads it from
    /// [`flat_outputs`](Self::flat_outputs); a trajectory that knows it more cheaply
    /// overrides this, with the same value bit for bit.
    ///
    /// # Errors
    /// As [`flat_outputs`](Self::flat_outputs).
    fn forward_speed(&self, t: f64) -> Result<f64> {
        Ok(self.flat_outputs(t)?.rate[0])
    }

    /// The reference point at time `t`: `flat_outputs(t)?.reference_point(t)`, which is how
    /// the closed loops compute it (an override is not called by them; the reference is what
    /// [`flat_outputs`](Self::flat_outputs) says).
    ///
    /// # Errors
    /// See [`FlatOutputs::reference_point`].
    fn reference_point(&self, t: f64) -> Result<ReferencePoint> {
        self.flat_outputs(t)?.reference_point(t)
    }

    /// Whether a closed-loop run may evaluate this trajectory at output times it has not
    /// reached yet, 16 at a time through [`flat_outputs_into`](Self::flat_outputs_into), for
    /// the reference points of its recorded samples (default `true`; about twice as fast a
    /// point). A run then calls [`flat_outputs`](Self::flat_outputs) up to 15 times past its
    /// last sample, and a second time at a time where it failed (the sample there meets the
    /// error in its place). A trajectory whose evaluation has effects a caller watches (a
    /// Python callable, in the Python module) says `false`, and is called only where and when
    /// a run needs it.
    fn evaluate_ahead(&self) -> bool {
        true
    }

    /// The flat outputs at each of `times`, into `out`, with `ok[i]` telling whether the one
    /// at `times[i]` was computed (`false` where [`flat_outputs`](Self::flat_outputs) fails);
    /// entries beyond the times are left alone. By default `flat_outputs` at each time; the
    /// built-in trajectories take the sines and cosines of all the times at once, with the
    /// same values bit for bit.
    ///
    /// # Panics
    /// If `out` or `ok` is shorter than `times`.
    fn flat_outputs_into(&self, times: &[f64], out: &mut [FlatOutputs], ok: &mut [bool]) {
        let (out, ok) = (&mut out[..times.len()], &mut ok[..times.len()]);
        for ((&t, out), ok) in times.iter().zip(out).zip(ok) {
            match self.flat_outputs(t) {
                Ok(flat) => (*out, *ok) = (flat, true),
                Err(_) => *ok = false,
            }
        }
    }
}

/// The most reference points that [`reference_points_into`] computes in one call.
pub(crate) const POINTS_AHEAD: usize = 16;

/// The reference points of `r` at the first [`POINTS_AHEAD`] (at most) of `times`, into `out`,
/// with `ok[i]` telling whether the point at `times[i]` was computed: `false` where
/// [`FlatTrajectory::reference_point`] fails (the caller then computes that point alone and
/// meets the error). Returns how many times it took.
///
/// Each point is [`FlatOutputs::reference_point_into`]'s bit for bit: after the flat outputs,
/// the points are taken in passes over arrays of one quantity each, as the batch transforms
/// take their rows ([`crate::transforms::rows`]): the chained reference,
/// the tangents of the inverse map and its half angles, the body inputs and whether every
/// check of the one-point computation passes, in loops without branches that the compiler
/// vectorizes (for AVX2 where the CPU has it), and the arctangents by [`atan_slice`]. A point
/// whose checks do not all pass is computed by the one-point code.
///
/// # Panics
/// If `out` or `ok` is shorter than the times taken.
pub(crate) fn reference_points_into(
    r: &dyn FlatTrajectory,
    times: &[f64],
    out: &mut [ReferencePoint],
    ok: &mut [bool],
) -> usize {
    let n = times.len().min(POINTS_AHEAD);
    let (out, ok) = (&mut out[..n], &mut ok[..n]);
    let mut flat_ok = [false; POINTS_AHEAD];
    let mut flat =
        [FlatOutputs::new(Vector4::zeros(), Vector4::zeros(), Vector4::zeros()); POINTS_AHEAD];
    r.flat_outputs_into(&times[..n], &mut flat, &mut flat_ok);
    for ((point, flat), &t) in out.iter_mut().zip(&flat).zip(times) {
        (point.t, point.flat) = (t, *flat);
    }
    with_avx2(
        #[inline(always)]
        || points_in_lanes(&flat, &flat_ok, out, ok),
    );
    for ((point, ok), &flat_ok) in out.iter_mut().zip(ok.iter_mut()).zip(&flat_ok) {
        if flat_ok && !*ok {
            let flat = point.flat;
            *ok = flat.reference_point_into(point.t, point).is_ok();
        }
    }
    n
}

/// The passes of [`reference_points_into`] after the flat outputs `flat` (computed where
/// `flat_ok`; the entries beyond the points are zeros, computed and ignored), compiled in the
/// caller's target features: fills each point's `x`, `u`, `q`, `v` and `ok` where every check
/// passes, and sets `ok` false elsewhere.
#[inline(always)]
fn points_in_lanes(
    flat: &[FlatOutputs; POINTS_AHEAD],
    flat_ok: &[bool],
    out: &mut [ReferencePoint],
    ok: &mut [bool],
) {
    const N: usize = POINTS_AHEAD;
    let n = out.len();
    let mut x = [Vector6::zeros(); N];
    let mut u = [Vector4::zeros(); N];
    let mut tangent = [[0.0; N]; 3];
    let mut cosines = [(1.0, 1.0); N];
    let mut regular = [false; N];
    for k in 0..N {
        (x[k], u[k]) = flat[k].chained_unchecked();
        let xk = &x[k];
        let t = tangents_and_cosines(xk[1], xk[3], xk[5]);
        (tangent[0][k], tangent[1][k], tangent[2][k]) = (t.0[0], t.0[1], t.0[2]);
        cosines[k] = t.1;
        // (A point that is not moderate is singular anyway, with ψ or θ within 1e-100 of ±π/2
        // or x₆ = q₁/q₀ past 1e100, a rotation by π, and fails below too: the check only keeps
        // to the one-point code's path.)
        regular[k] = flat[k].chained_regular()
            & all_finite(xk.as_slice())
            & is_moderate(xk[1], xk[3], xk[5]);
    }
    let mut atans = [[0.0; N]; 3];
    for (t, a) in tangent.iter().zip(&mut atans) {
        atan_slice(&t[..n], &mut a[..n]);
    }
    let mut q = [Vector6::zeros(); N];
    let mut v = [Vector4::zeros(); N];
    for k in 0..N {
        q[k] = from_atans(&x[k], [atans[0][k], atans[1][k], atans[2][k]]);
        let h = moderate_half_angles(&x[k], cosines[k]);
        v[k] = body_inputs_with(&h, &u[k]);
        regular[k] &= all_finite(q[k].as_slice())
            & h.regular()
            & all_finite(u[k].as_slice())
            & all_finite(v[k].as_slice());
    }
    for (k, (p, ok)) in out.iter_mut().zip(ok.iter_mut()).enumerate() {
        *ok = flat_ok[k] & regular[k];
        if *ok {
            (p.x, p.u, p.q, p.v) = (x[k], u[k], q[k], v[k]);
        }
    }
}

/// The reference at one instant, in chained and in original coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePoint {
    /// Time.
    pub t: f64,
    /// The flat outputs `z_d = (x_d1, x_d3, x_d5, x_d6)` and their derivatives.
    pub flat: FlatOutputs,
    /// Chained reference state `x_d` (eq. 4.2).
    pub x: Vector6<f64>,
    /// Chained reference input `u_d` (eq. 4.3).
    pub u: Vector4<f64>,
    /// Reference configuration `q_d = T⁻¹(x_d)` (the corrected eq. 4.4).
    pub q: Vector6<f64>,
    /// Reference body inputs `v_d = F(q_d)⁻¹ u_d` (eq. 4.5).
    pub v: Vector4<f64>,
}

impl ReferencePoint {
    /// A point of NaN, to be filled in place.
    pub(crate) fn blank() -> Self {
        let nan4 = Vector4::repeat(f64::NAN);
        Self {
            t: f64::NAN,
            flat: FlatOutputs::new(nan4, nan4, nan4),
            x: Vector6::repeat(f64::NAN),
            u: nan4,
            q: Vector6::repeat(f64::NAN),
            v: nan4,
        }
    }

    /// The configuration error `q − q_d`, with the angle errors (φ, θ, ψ) wrapped to (−π, π].
    #[must_use]
    pub fn q_error(&self, q: &Vector6<f64>) -> Vector6<f64> {
        let mut e = q - self.q;
        for i in 3..6 {
            e[i] = wrap_angle(e[i]);
        }
        e
    }

    /// The chained-state error `x − x_d`.
    #[must_use]
    pub fn x_error(&self, x: &Vector6<f64>) -> Vector6<f64> {
        x - self.x
    }

    /// The chained-input error `u − u_d`.
    #[must_use]
    pub fn u_error(&self, u: &Vector4<f64>) -> Vector4<f64> {
        u - self.u
    }
}

/// A user-supplied trajectory: a closure returning the flat outputs at `t`.
///
/// # Example
/// ```
/// use auv_core::reference::{FlatFn, FlatOutputs, FlatTrajectory};
/// use nalgebra::Vector4;
/// // A dive along x at 1 m/s, descending at 0.1 m/s.
/// let dive = FlatFn::new(|t| {
///     FlatOutputs::new(Vector4::new(t, 0.0, 0.1 * t, 0.0), Vector4::new(1.0, 0.0, 0.1, 0.0), Vector4::zeros())
/// });
/// let r = dive.reference_point(2.0)?;
/// assert!((r.q[4] + 0.1f64.atan()).abs() < 1e-15); // pitched nose-down (θ < 0) to descend
/// # Ok::<(), auv_core::Error>(())
/// ```
pub struct FlatFn<F>(F);

impl<F: Fn(f64) -> FlatOutputs + Send + Sync> FlatFn<F> {
    /// Wraps the closure.
    pub const fn new(f: F) -> Self {
        Self(f)
    }
}

impl<F: Fn(f64) -> FlatOutputs + Send + Sync> FlatTrajectory for FlatFn<F> {
    fn flat_outputs(&self, t: f64) -> Result<FlatOutputs> {
        Ok((self.0)(t))
    }
}

impl<F> std::fmt::Debug for FlatFn<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FlatFn(..)")
    }
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{Helix, Sinusoid, StraightLine};
    use nalgebra::Vector3;
    use proptest::prelude::*;

    proptest! {
        /// `from_chained` inverts `chained`, and is the derivative of the outputs along the
        /// chained system (a finite difference of a short Euler step of it, to first order).
        #[test]
        fn from_chained_inverts_chained(
            x in proptest::array::uniform6(-2.0..2.0f64),
            u in proptest::array::uniform4(-2.0..2.0f64),
            rates in proptest::array::uniform2(-2.0..2.0f64),
        ) {
            prop_assume!(u[0].abs() > 0.1);
            let (x, u) = (Vector6::from(x), Vector4::from(u));
            let f = FlatOutputs::from_chained(&x, &u, rates[0], rates[1]).unwrap();
            let (x2, u2) = f.chained().unwrap();
            prop_assert!((x2 - x).norm() < 1e-12 * (1.0 + x.norm()), "{x2} vs {x}");
            prop_assert!((u2 - u).norm() < 1e-11 * (1.0 + u.norm()), "{u2} vs {u}");
            let h = 1e-7;
            let xdot = Vector6::new(u[0], u[1], x[1] * u[0], u[2], x[3] * u[0], u[3]);
            let udot = Vector4::new(rates[0], 0.0, 0.0, rates[1]);
            let g = FlatOutputs::from_chained(&(x + xdot * h), &(u + udot * h), rates[0], rates[1])
                .unwrap();
            let rate = (g.value - f.value) / h;
            prop_assert!((rate - f.rate).norm() < 1e-5, "{rate} vs {}", f.rate);
            let accel = (g.rate - f.rate) / h;
            prop_assert!((accel - f.accel).norm() < 1e-5, "{accel} vs {}", f.accel);
        }
    }

    #[test]
    fn from_chained_rejects_non_finite_input() {
        let r = FlatOutputs::from_chained(&Vector6::zeros(), &Vector4::zeros(), f64::NAN, 0.0);
        assert!(matches!(r, Err(crate::Error::InvalidParameter { .. })));
    }

    /// The outcome of `reference_points_into` and of `reference_point` at each time, as text
    /// (bit for bit, NaN included); the batch's entry is `None` where it says not `ok`.
    fn both(r: &dyn FlatTrajectory, times: &[f64]) -> (Vec<Option<String>>, Vec<Option<String>>) {
        let mut out = [ReferencePoint::blank(); POINTS_AHEAD];
        let mut ok = [true; POINTS_AHEAD];
        let n = reference_points_into(r, times, &mut out, &mut ok);
        assert_eq!(n, times.len().min(POINTS_AHEAD));
        let batch = (0..n)
            .map(|i| ok[i].then(|| format!("{:?}", out[i])))
            .collect();
        let each = times[..n]
            .iter()
            .map(|&t| r.reference_point(t).ok().map(|p| format!("{p:?}")))
            .collect();
        (batch, each)
    }

    /// Flat outputs from eight numbers spread over many orders of magnitude (signed), some of
    /// them zero, huge or not finite: the forward speed, the lateral and vertical rates and
    /// accelerations, the roll coordinate and its rate.
    fn wild(c: [f64; 8]) -> FlatOutputs {
        FlatOutputs::new(
            Vector4::new(1.0, -2.0, 3.0, c[6]),
            Vector4::new(c[0], c[1], c[2], c[7]),
            Vector4::new(c[5], c[3], c[4], 0.0),
        )
    }

    fn magnitude() -> impl Strategy<Value = f64> {
        prop_oneof![
            4 => (-12.0f64..12.0, any::<bool>())
                .prop_map(|(e, neg)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) }),
            1 => Just(0.0),
            1 => prop_oneof![Just(1e-300), Just(1e120), Just(-3e130), Just(1e200), Just(f64::INFINITY), Just(f64::NAN)],
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1_000))]

        /// The batch of reference points is `reference_point` at each time bit for bit, and
        /// fails at the same times, for the built-in trajectories (whose flat outputs come
        /// from one `sin_cos_slice`) at any times, and for flat outputs anywhere: moderate and
        /// huge chained coordinates (the inverse map's two paths, and sizes from 1e100, where it switches, to where the squares overflow), a stopped reference (ẋ = 0
        /// or below the tolerance), a pitch reference at ±π/2, NaN and infinities.
        #[test]
        fn reference_points_are_reference_point_bit_for_bit(
            t0 in -1e4f64..1e4,
            dt in prop_oneof![Just(0.0), 1e-6f64..10.0],
            len in 0usize..=20,
            points in prop::collection::vec(prop::array::uniform8(magnitude()), POINTS_AHEAD),
        ) {
            let times: Vec<f64> = (0..len).map(|i| t0 + dt * i as f64).collect();
            let origin = Vector3::new(0.5, -1.0, 2.0);
            let builtin: [&dyn FlatTrajectory; 4] = [
                &Sinusoid::book(),
                &Sinusoid::new(2.0, 0.3, -1.5, origin).unwrap(),
                &Helix::new(1.5, 2.0, 0.7, origin).unwrap(),
                &StraightLine::new(origin, Vector3::new(1.2, -0.3, 0.4)).unwrap(),
            ];
            for r in builtin {
                let (batch, each) = both(r, &times);
                prop_assert_eq!(batch, each);
            }
            // The i-th time gives the i-th of the wild flat outputs (by the time's index).
            let steps: Vec<f64> = (0..POINTS_AHEAD).map(|i| i as f64).collect();
            let wild_ref = FlatFn::new(|t: f64| wild(points[(t as usize).min(POINTS_AHEAD - 1)]));
            let (batch, each) = both(&wild_ref, &steps);
            prop_assert_eq!(batch, each);
        }
    }

    /// A trajectory that fails (a user callback's error) at some times: the batch says not
    /// `ok` there and computes the others.
    #[test]
    fn a_failing_time_is_not_ok_and_the_others_are() {
        struct FailsAtTwo;
        impl FlatTrajectory for FailsAtTwo {
            fn flat_outputs(&self, t: f64) -> Result<FlatOutputs> {
                if t == 2.0 {
                    return Err(crate::Error::InvalidParameter {
                        name: "t",
                        value: t,
                        reason: "test",
                    });
                }
                Sinusoid::book().flat_outputs(t)
            }
        }
        let times = [0.0, 1.0, 2.0, 3.0];
        let (batch, each) = both(&FailsAtTwo, &times);
        assert_eq!(batch, each);
        assert_eq!(
            batch.iter().map(Option::is_some).collect::<Vec<_>>(),
            [true, true, false, true]
        );
    }
}
