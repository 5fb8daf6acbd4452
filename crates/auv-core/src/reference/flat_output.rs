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
use crate::transforms::chained_form::from_chained_with_half_angles;
use crate::transforms::chained_input::body_inputs_given;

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

    /// The chained reference `(x_d, u_d)` of eqs. (4.2)–(4.3).
    ///
    /// # Errors
    /// [`SingularityKind::StoppedReference`] when `|ẋ_d1| <` [`SINGULARITY_TOL`];
    /// [`crate::Error::InvalidParameter`] for non-finite outputs.
    // Always inlined: out of line, `(x_d, u_d)` came back through memory, stored in scalars and
    // reloaded in pairs at once (a store-forwarding stall on every right-hand side;
    // book-4.3/4.4 integrations −7 %).
    #[inline(always)]
    pub fn chained(&self) -> Result<(Vector6<f64>, Vector4<f64>)> {
        check_finite("flat outputs", self.value.as_slice())?;
        check_finite("flat output rates", self.rate.as_slice())?;
        check_finite("flat output accelerations", self.accel.as_slice())?;
        let (p, d, dd) = (&self.value, &self.rate, &self.accel);
        let xdot = d[0];
        if xdot.abs() < SINGULARITY_TOL {
            return Err(self.stopped());
        }
        let x = Vector6::new(p[0], d[1] / xdot, p[1], d[2] / xdot, p[2], p[3]);
        let xdot2 = xdot * xdot;
        let u = Vector4::new(
            xdot,
            (xdot * dd[1] - d[1] * dd[0]) / xdot2,
            (xdot * dd[2] - d[2] * dd[0]) / xdot2,
            d[3],
        );
        Ok((x, u))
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
    /// recorded samples fill one point in place: built and moved, the 264 bytes were a
    /// `memcpy` a sample). On an error `out` is left as it was.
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
