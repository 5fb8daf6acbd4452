//! The Frenet–Serret moving frame of a curve in ℝ³ (book §1.3.1).
//!
//! For a curve x(s) parameterized by arc length with unit tangent T, principal normal N and
//! binormal B = T × N,
//!
//! ```text
//! x' = T,   T' = κ N,   N' = −κ T + τ B,   B' = −τ N
//! ```
//!
//! and `g = [[T, N, B, x], [0, 0, 0, 1]] ∈ SE(3)` obeys the left-invariant system `g' = g·X`,
//!
//! ```text
//!     [ 0  −κ   0   1 ]
//! X = [ κ   0  −τ   0 ]  = hat([1, 0, 0; τ, 0, κ])   (unit speed along T, angular velocity
//!     [ 0   τ   0   0 ]                              (τ, 0, κ) in the frame (T, N, B))
//!     [ 0   0   0   0 ]
//! ```
//!
//! **Errata.** The book prints `N' = κ T + τ B` (the sign of κT is wrong; its own derivation
//! gives `−τ(N × T) + κ(B × N) = τB − κT`), and prints X with the τ entries swapped,
//! `X₂₃ = τ, X₃₂ = −τ`, which is the frame of torsion −τ (contradicting its own `B' = −τN`);
//! with its substitution `u₂ = −τ` the printed input form is then consistent only with
//! `u₂ = +τ`. With the correct X the Frenet system is the aircraft system with roll rate τ,
//! pitch rate 0, yaw rate κ and unit speed.
//!
//! Constant κ, τ give a circular helix of radius `κ/(κ² + τ²)` and pitch (rise per turn)
//! `2πτ/(κ² + τ²)`, right-handed for τ > 0; κ = τ = 0 gives a straight line.

use nalgebra::{Isometry3, Matrix3, Matrix4, Translation3, UnitQuaternion, Vector3, Vector6};

use super::check::finite;
use super::lie_group::{self, LeftInvariantSystem};
use super::se3::{self, Se3};
use super::so3;
use crate::{DomainError, Result};

/// The Frenet twist `[1, 0, 0, τ, 0, κ]` (unit speed, angular velocity `(τ, 0, κ)` in the
/// body frame (T, N, B)).
#[must_use]
pub fn frenet_twist(kappa: f64, tau: f64) -> Vector6<f64> {
    Vector6::new(1.0, 0.0, 0.0, tau, 0.0, kappa)
}

/// The Frenet–Serret generator X of the module doc, `se3::hat(frenet_twist(κ, τ))`.
#[must_use]
pub fn frenet_generator(kappa: f64, tau: f64) -> Matrix4<f64> {
    se3::hat(&frenet_twist(kappa, tau))
}

/// The Frenet–Serret equations as a left-invariant control system on SE(3) with arc length
/// as time: drift `X₀ = e₁` (unit speed along T) and inputs `u = [κ, τ]` on the fields
/// `e₆` (rotation about B) and `e₄` (rotation about T).
#[must_use]
pub fn system() -> LeftInvariantSystem<Se3, 2> {
    let e = lie_group::se3_basis();
    LeftInvariantSystem::new(e[0], [e[5], e[3]])
}

/// The frame `[[T, N, B, x], [0, 1]]` with `B = T × N`, after checking that `T`, `N` are
/// orthonormal within `tol`.
///
/// # Errors
/// `InvalidParameter` for non-finite input or tolerance; [`Error::Domain`](crate::Error::Domain)
/// if `T`, `N` are not orthonormal within `tol`.
///
/// # Example
/// ```
/// use auv_core::geometry::{frenet, MANIFOLD_TOLERANCE};
/// use nalgebra::Vector3;
/// let g = frenet::frame(&Vector3::zeros(), &Vector3::y(), &Vector3::z(), MANIFOLD_TOLERANCE)?;
/// let f = frenet::FrenetFrame::from_se3(&g);
/// assert!((f.binormal - Vector3::x()).norm() < 1e-15);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn frame(
    position: &Vector3<f64>,
    tangent: &Vector3<f64>,
    normal: &Vector3<f64>,
    tol: f64,
) -> Result<Se3> {
    finite("position", position.as_slice())?;
    let b = tangent.cross(normal);
    let m = Matrix3::from_columns(&[*tangent, *normal, b]);
    let r = so3::from_matrix(&m, tol)?;
    Ok(Isometry3::from_parts(
        Translation3::from(*position),
        UnitQuaternion::from_rotation_matrix(&r),
    ))
}

/// The moving frame and position stored in an SE(3) element `[[T, N, B, x], [0, 1]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrenetFrame {
    /// Position x(s).
    pub position: Vector3<f64>,
    /// Unit tangent T(s).
    pub tangent: Vector3<f64>,
    /// Principal normal N(s).
    pub normal: Vector3<f64>,
    /// Binormal B(s) = T × N.
    pub binormal: Vector3<f64>,
}

impl FrenetFrame {
    /// Reads the frame from `g`: the columns of its rotation and its translation.
    #[must_use]
    pub fn from_se3(g: &Se3) -> Self {
        let r = g.rotation.to_rotation_matrix();
        let m = r.matrix();
        Self {
            position: g.translation.vector,
            tangent: m.column(0).into_owned(),
            normal: m.column(1).into_owned(),
            binormal: m.column(2).into_owned(),
        }
    }
}

/// Integrates the Frenet–Serret equations from the frame `g0` at arc length `s0` to `s1` with
/// `steps` RKMK4 steps ([`lie_group`]), for curvature `kappa(s)` and torsion `tau(s)`.
/// Returns the trajectory `(s, g(s))`, `steps + 1` entries.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if `steps == 0`, `s0`/`s1` are
/// not finite or κ, τ return a non-finite value.
///
/// # Example
/// A circle of curvature 1 (τ = 0) closes after arc length 2π:
/// ```
/// use auv_core::geometry::{frenet, Se3};
/// use std::f64::consts::PI;
/// let path = frenet::trajectory(&Se3::identity(), |_| 1.0, |_| 0.0, 0.0, 2.0 * PI, 64)?;
/// let (_, end) = path.last().unwrap();
/// assert!(end.translation.vector.norm() < 1e-12);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn trajectory<K, T>(
    g0: &Se3,
    kappa: K,
    tau: T,
    s0: f64,
    s1: f64,
    steps: usize,
) -> Result<Vec<(f64, Se3)>>
where
    K: Fn(f64) -> f64,
    T: Fn(f64) -> f64,
{
    lie_group::trajectory(g0, |s| frenet_twist(kappa(s), tau(s)), s0, s1, steps)
}

/// As [`trajectory`], returning only the final frame `g(s1)`.
///
/// # Errors
/// As [`trajectory`].
pub fn integrate<K, T>(g0: &Se3, kappa: K, tau: T, s0: f64, s1: f64, steps: usize) -> Result<Se3>
where
    K: Fn(f64) -> f64,
    T: Fn(f64) -> f64,
{
    lie_group::integrate(g0, |s| frenet_twist(kappa(s), tau(s)), s0, s1, steps)
}

/// Radius and pitch of the helix with constant curvature and torsion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helix {
    /// `κ/(κ² + τ²)`.
    pub radius: f64,
    /// Rise per turn, `2πτ/(κ² + τ²)`.
    pub pitch: f64,
}

/// The helix traced by constant `κ`, `τ`: radius `κ/(κ² + τ²)`, pitch `2πτ/(κ² + τ²)`.
///
/// # Errors
/// `InvalidParameter` for non-finite κ or τ; [`Error::Domain`](crate::Error::Domain) if
/// κ = τ = 0 (a straight line, not a helix).
pub fn helix(kappa: f64, tau: f64) -> Result<Helix> {
    finite("κ, τ", &[kappa, tau])?;
    let d = kappa.mul_add(kappa, tau * tau);
    if d == 0.0 {
        return Err(DomainError {
            map: "helix",
            condition: "κ² + τ² > 0",
            quantity: "κ² + τ²",
            value: d,
        }
        .into());
    }
    Ok(Helix {
        radius: kappa / d,
        pitch: 2.0 * core::f64::consts::PI * tau / d,
    })
}
