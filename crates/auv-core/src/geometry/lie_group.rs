//! Left-invariant control systems `ġ = g·X(u(t))` on matrix Lie groups, and a fourth-order
//! Runge–Kutta–Munthe-Kaas (RKMK4) integrator that stays on the group (book §1.3.1, §1.4).
//!
//! `X(u) = Σ uᵢ Xᵢ` is a Lie-algebra element written in the basis `Xᵢ = hat(eᵢ)` of the
//! algebra (so the twist in coordinates *is* the input vector):
//!
//! * **Unicycle on SE(2)**: `X = v·X₁ + ω·X₃`, twist `[v, 0, ω]` — forward speed v and turn
//!   rate ω ([`unicycle_twist`]); the book's form (after the aircraft example) is the special
//!   case v = 1, `ġ = g·[[0, −u₂, 1], [u₂, 0, 0], [0, 0, 0]]`.
//! * **Aircraft on SE(3)** (book, §1.3.1): `ġ = g·[[0, −u₃, u₂, u₄], [u₃, 0, −u₁, 0],
//!   [−u₂, u₁, 0, 0], [0, 0, 0, 0]]`, i.e. body angular velocity `ω = [u₁, u₂, u₃]` (roll,
//!   pitch, yaw rates) and forward speed u₄ along body x: twist `[u₄, 0, 0, u₁, u₂, u₃]`
//!   ([`aircraft_twist`]). The printed matrix is consistent (checked by a test).
//!
//! ## The integrator
//!
//! One step from `g(t)` is `g(t + h) = g(t)·exp(Ω)`, where Ω solves
//! `Ω̇ = dexp⁻¹_{−Ω}(X) = X + ½[Ω, X] + (1/12)[Ω, [Ω, X]] + O(Ω⁴)` (the sign of the first
//! bracket is `+` because the system is `ġ = g·X`, right multiplication) and is approximated
//! by the classical RK4 tableau in the algebra (Munthe-Kaas 1998):
//!
//! ```text
//! K₁ = h·X(t)
//! K₂ = h·dexp⁻¹(K₁/2, X(t + h/2))
//! K₃ = h·dexp⁻¹(K₂/2, X(t + h/2))
//! K₄ = h·dexp⁻¹(K₃,   X(t + h))
//! Ω  = (K₁ + 2K₂ + 2K₃ + K₄)/6
//! ```
//!
//! Truncating dexp⁻¹ after the double bracket keeps order 4 (the dropped terms are O(h⁵)
//! per step). The update `g·exp(Ω)` is in the group in exact arithmetic; in floating point
//! the unit quaternion / unit complex number is renormalized after every step, a
//! rounding-level correction (|‖q‖ − 1| ~ 1e-16) that keeps `RᵀR = I` to ~1e-15 over
//! millions of steps. For constant X the method is exact: `g(t) = g₀·exp((t − t₀)X)`.

use core::ops::{Add, Mul};

use nalgebra::{Isometry2, Isometry3, UnitQuaternion, Vector3, Vector6};

use super::check::{finite, no_overflow};
use super::{se2, se3, so3};
use crate::{Error, Result};

/// A matrix Lie group with its Lie algebra in coordinates, as needed by [`rkmk4_step`].
///
/// Implemented for SO(3) as [`UnitQuaternion<f64>`] (algebra ω ∈ ℝ³, bracket `a × b`),
/// SE(2) as [`Isometry2<f64>`] (algebra `[v_x, v_y, ω]`) and SE(3) as [`Isometry3<f64>`]
/// (algebra `[v; ω]`).
pub trait LieGroup: Copy {
    /// The Lie algebra in coordinates.
    type Algebra: Copy
        + core::fmt::Debug
        + PartialEq
        + Add<Output = Self::Algebra>
        + Mul<f64, Output = Self::Algebra>;
    /// The exponential map, without validation of the argument.
    fn exp_algebra(xi: &Self::Algebra) -> Self;
    /// The group product `self · other`.
    fn compose(&self, other: &Self) -> Self;
    /// The Lie bracket `[a, b] = vee(â b̂ − b̂ â)`.
    fn bracket(a: &Self::Algebra, b: &Self::Algebra) -> Self::Algebra;
    /// Removes rounding drift from the stored representation (unit-norm projection).
    fn renormalize(&mut self);
    /// The coordinates of an algebra element (for validation).
    fn components(xi: &Self::Algebra) -> &[f64];
    /// Whether every stored number of the element is finite.
    fn is_finite(&self) -> bool;
}

impl LieGroup for UnitQuaternion<f64> {
    type Algebra = Vector3<f64>;
    fn exp_algebra(xi: &Vector3<f64>) -> Self {
        so3::exp_quaternion_unchecked(xi)
    }
    fn compose(&self, other: &Self) -> Self {
        self * other
    }
    fn bracket(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
        a.cross(b)
    }
    fn renormalize(&mut self) {
        UnitQuaternion::renormalize(self);
    }
    fn components(xi: &Vector3<f64>) -> &[f64] {
        xi.as_slice()
    }
    fn is_finite(&self) -> bool {
        self.coords.iter().all(|x| x.is_finite())
    }
}

impl LieGroup for Isometry2<f64> {
    type Algebra = Vector3<f64>;
    fn exp_algebra(xi: &Vector3<f64>) -> Self {
        se2::exp_unchecked(xi)
    }
    fn compose(&self, other: &Self) -> Self {
        self * other
    }
    /// `[ξ₁, ξ₂] = [ω₂ v₁y − ω₁ v₂y, ω₁ v₂x − ω₂ v₁x, 0]` (so(2) is abelian).
    fn bracket(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(b.z * a.y - a.z * b.y, a.z * b.x - b.z * a.x, 0.0)
    }
    fn renormalize(&mut self) {
        self.rotation.renormalize();
    }
    fn components(xi: &Vector3<f64>) -> &[f64] {
        xi.as_slice()
    }
    fn is_finite(&self) -> bool {
        let c = self.rotation.complex();
        [c.re, c.im, self.translation.x, self.translation.y]
            .iter()
            .all(|x| x.is_finite())
    }
}

impl LieGroup for Isometry3<f64> {
    type Algebra = Vector6<f64>;
    fn exp_algebra(xi: &Vector6<f64>) -> Self {
        se3::exp_unchecked(xi)
    }
    fn compose(&self, other: &Self) -> Self {
        self * other
    }
    /// `[[v₁; ω₁], [v₂; ω₂]] = [ω₁ × v₂ − ω₂ × v₁; ω₁ × ω₂]`.
    fn bracket(a: &Vector6<f64>, b: &Vector6<f64>) -> Vector6<f64> {
        let (va, wa) = (se3::linear(a), se3::angular(a));
        let (vb, wb) = (se3::linear(b), se3::angular(b));
        se3::twist(&(wa.cross(&vb) - wb.cross(&va)), &wa.cross(&wb))
    }
    fn renormalize(&mut self) {
        self.rotation.renormalize();
    }
    fn components(xi: &Vector6<f64>) -> &[f64] {
        xi.as_slice()
    }
    fn is_finite(&self) -> bool {
        self.rotation
            .coords
            .iter()
            .chain(self.translation.vector.iter())
            .all(|x| x.is_finite())
    }
}

/// `dexp⁻¹_{−Ω}(A)` truncated after the double bracket (module doc).
fn dexpinv<G: LieGroup>(omega: &G::Algebra, a: &G::Algebra) -> G::Algebra {
    let b1 = G::bracket(omega, a);
    let b2 = G::bracket(omega, &b1);
    *a + b1 * 0.5 + b2 * (1.0 / 12.0)
}

fn eval<G: LieGroup, F: FnMut(f64) -> G::Algebra>(x: &mut F, t: f64) -> Result<G::Algebra> {
    let v = x(t);
    finite("X(u(t)) component", G::components(&v))?;
    Ok(v)
}

/// One RKMK4 step of `ġ = g·X(t)` from `(t, g)` with step `h` (module doc). The result is
/// renormalized.
///
/// # Errors
/// [`Error::InvalidParameter`] if `t`, `h` or a component of `X` is not finite (reason
/// [`NOT_FINITE`](super::NOT_FINITE)), or the step overflows (reason
/// [`OVERFLOW`](super::OVERFLOW)).
pub fn rkmk4_step<G, F>(g: &G, t: f64, h: f64, x: &mut F) -> Result<G>
where
    G: LieGroup,
    F: FnMut(f64) -> G::Algebra,
{
    finite("t", &[t])?;
    finite("h", &[h])?;
    let a1 = eval::<G, F>(x, t)?;
    let a2 = eval::<G, F>(x, t + 0.5 * h)?;
    let a4 = eval::<G, F>(x, t + h)?;
    let k1 = a1 * h;
    let k2 = dexpinv::<G>(&(k1 * 0.5), &a2) * h;
    let k3 = dexpinv::<G>(&(k2 * 0.5), &a2) * h;
    let k4 = dexpinv::<G>(&k3, &a4) * h;
    let omega = (k1 + (k2 + k3) * 2.0 + k4) * (1.0 / 6.0);
    let mut next = g.compose(&G::exp_algebra(&omega));
    next.renormalize();
    if !(G::components(&omega).iter().all(|x| x.is_finite()) && next.is_finite()) {
        // finite inputs but a non-finite step: the inputs (times h) are too large
        let amax = |v: &G::Algebra| G::components(v).iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let size = amax(&a1).max(amax(&a2)).max(amax(&a4)) * h.abs();
        no_overflow("h·X(u(t))", size, &[f64::NAN])?;
    }
    Ok(next)
}

/// Integrates `ġ = g·X(t)` from `g(t0) = g0` to `t1` with `steps` equal RKMK4 steps, calling
/// `observer(t, &g)` at `t0` and after every step; returns `g(t1)`.
///
/// # Errors
/// [`Error::InvalidParameter`] if `steps == 0`, `t0`/`t1` are not finite, or `X` returns a
/// non-finite component.
pub fn integrate_with<G, F, O>(
    g0: &G,
    mut x: F,
    t0: f64,
    t1: f64,
    steps: usize,
    mut observer: O,
) -> Result<G>
where
    G: LieGroup,
    F: FnMut(f64) -> G::Algebra,
    O: FnMut(f64, &G),
{
    finite("t0", &[t0])?;
    finite("t1", &[t1])?;
    if steps == 0 {
        return Err(Error::InvalidParameter {
            name: "steps",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    #[allow(clippy::cast_precision_loss)]
    let n = steps as f64;
    let h = (t1 - t0) / n;
    let mut g = *g0;
    observer(t0, &g);
    for k in 0..steps {
        #[allow(clippy::cast_precision_loss)]
        let t = t0 + (k as f64) * h;
        g = rkmk4_step(&g, t, h, &mut x)?;
        observer(t + h, &g);
    }
    Ok(g)
}

/// [`integrate_with`] without an observer: `g(t1)`.
///
/// # Errors
/// As [`integrate_with`].
///
/// # Example
/// A unicycle with speed 1 and turn rate 1 drives a unit circle and is back after 2π:
/// ```
/// use auv_core::geometry::{lie_group, Se2};
/// use std::f64::consts::PI;
/// let g0 = Se2::identity();
/// let g = lie_group::integrate(&g0, |_t| lie_group::unicycle_twist(1.0, 1.0), 0.0, 2.0 * PI, 100)?;
/// assert!(g.translation.vector.norm() < 1e-13);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn integrate<G, F>(g0: &G, x: F, t0: f64, t1: f64, steps: usize) -> Result<G>
where
    G: LieGroup,
    F: FnMut(f64) -> G::Algebra,
{
    integrate_with(g0, x, t0, t1, steps, |_, _| {})
}

/// [`integrate_with`] collecting the trajectory: `steps + 1` pairs `(t, g(t))`.
///
/// # Errors
/// As [`integrate_with`].
pub fn trajectory<G, F>(g0: &G, x: F, t0: f64, t1: f64, steps: usize) -> Result<Vec<(f64, G)>>
where
    G: LieGroup,
    F: FnMut(f64) -> G::Algebra,
{
    let mut out = Vec::with_capacity(steps.saturating_add(1));
    integrate_with(g0, x, t0, t1, steps, |t, g| out.push((t, *g)))?;
    Ok(out)
}

/// A left-invariant control system `ġ = g·X(u)`, `X(u) = X₀ + Σᵢ uᵢ·Xᵢ`, with drift `X₀`
/// (zero for a driftless system) and `M` input fields `Xᵢ`, all in algebra coordinates.
///
/// # Example
/// The book's aircraft with constant inputs is `g(t) = exp(t·X(u))`:
/// ```
/// use auv_core::geometry::{lie_group, se3, Se3};
/// let aircraft = lie_group::aircraft();
/// let u = [0.1, -0.2, 0.3, 2.0]; // roll, pitch, yaw rates, forward speed
/// let g = aircraft.integrate(&Se3::identity(), |_| u, 0.0, 1.0, 10)?;
/// let exact = se3::exp(&aircraft.twist(&u))?;
/// assert!((se3::to_matrix(&g) - se3::to_matrix(&exact)).amax() < 1e-14);
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeftInvariantSystem<G: LieGroup, const M: usize> {
    /// The drift `X₀`.
    pub drift: G::Algebra,
    /// The input fields `X₁ … X_M`.
    pub fields: [G::Algebra; M],
}

impl<G: LieGroup, const M: usize> LeftInvariantSystem<G, M> {
    /// The system with drift `drift` and input fields `fields`.
    #[must_use]
    pub const fn new(drift: G::Algebra, fields: [G::Algebra; M]) -> Self {
        Self { drift, fields }
    }

    /// `X(u) = X₀ + Σᵢ uᵢ·Xᵢ`.
    #[must_use]
    pub fn twist(&self, u: &[f64; M]) -> G::Algebra {
        self.fields
            .iter()
            .zip(u)
            .fold(self.drift, |acc, (x, &ui)| acc + *x * ui)
    }

    /// Integrates `ġ = g·X(u(t))` from `g(t0) = g0` to `t1` with `steps` RKMK4 steps.
    ///
    /// # Errors
    /// As [`integrate_with`].
    pub fn integrate<U>(&self, g0: &G, mut u: U, t0: f64, t1: f64, steps: usize) -> Result<G>
    where
        U: FnMut(f64) -> [f64; M],
    {
        integrate(g0, |t| self.twist(&u(t)), t0, t1, steps)
    }

    /// As [`integrate`](Self::integrate), returning the `steps + 1` pairs `(t, g(t))`.
    ///
    /// # Errors
    /// As [`integrate_with`].
    pub fn trajectory<U>(
        &self,
        g0: &G,
        mut u: U,
        t0: f64,
        t1: f64,
        steps: usize,
    ) -> Result<Vec<(f64, G)>>
    where
        U: FnMut(f64) -> [f64; M],
    {
        trajectory(g0, |t| self.twist(&u(t)), t0, t1, steps)
    }
}

/// The unicycle on SE(2), driftless, inputs `u = [v, ω]` (forward speed, turn rate):
/// fields `X₁` (translation along body x) and `X₃` (rotation).
#[must_use]
pub fn unicycle() -> LeftInvariantSystem<Isometry2<f64>, 2> {
    LeftInvariantSystem::new(Vector3::zeros(), [Vector3::x(), Vector3::z()])
}

/// The book's unicycle (§1.3.1), `ġ = g·[[0, −u₂, 1], [u₂, 0, 0], [0, 0, 0]]`: unit forward
/// speed as drift `X₁` and the single input `u₂` (turn rate) on `X₃`.
#[must_use]
pub fn book_unicycle() -> LeftInvariantSystem<Isometry2<f64>, 1> {
    LeftInvariantSystem::new(Vector3::x(), [Vector3::z()])
}

/// The book's aircraft (§1.3.1) on SE(3), driftless, inputs `u = [u₁, u₂, u₃, u₄]`: roll,
/// pitch and yaw rates (rotations about body x, y, z) and forward speed along body x.
#[must_use]
pub fn aircraft() -> LeftInvariantSystem<Isometry3<f64>, 4> {
    let e = se3_basis();
    LeftInvariantSystem::new(Vector6::zeros(), [e[3], e[4], e[5], e[0]])
}

/// The unicycle twist `X = v·X₁ + ω·X₃ = [v, 0, ω]` on SE(2): forward speed `v` along the body
/// x axis, turn rate `ω`. With constant inputs the unicycle drives a circle of radius `v/ω`.
#[must_use]
pub fn unicycle_twist(speed: f64, turn_rate: f64) -> Vector3<f64> {
    Vector3::new(speed, 0.0, turn_rate)
}

/// The book's aircraft twist on SE(3): `[u₄, 0, 0, u₁, u₂, u₃]`, i.e. roll, pitch and yaw rates
/// `u₁, u₂, u₃` (body angular velocity) and forward speed `u₄` (module doc).
#[must_use]
pub fn aircraft_twist(roll_rate: f64, pitch_rate: f64, yaw_rate: f64, speed: f64) -> Vector6<f64> {
    Vector6::new(speed, 0.0, 0.0, roll_rate, pitch_rate, yaw_rate)
}

/// The basis `Xᵢ = hat(eᵢ)` of se(2) in coordinates: `e₁, e₂` (translations), `e₃` (rotation).
#[must_use]
pub fn se2_basis() -> [Vector3<f64>; 3] {
    [Vector3::x(), Vector3::y(), Vector3::z()]
}

/// The basis `Xᵢ = hat(eᵢ)` of se(3) in coordinates: `e₁, e₂, e₃` (translations along body
/// x, y, z), `e₄, e₅, e₆` (rotations about body x, y, z).
#[must_use]
pub fn se3_basis() -> [Vector6<f64>; 6] {
    core::array::from_fn(|i| {
        let mut e = Vector6::zeros();
        e[i] = 1.0;
        e
    })
}
