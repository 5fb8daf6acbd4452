//! Lyapunov redesign for matched input uncertainty (book §6.1.2, eqs. 6.9–6.25), in its
//! standard, well-posed form (Khalil, *Nonlinear Systems*, §14.2), with a smooth redesign term.
//!
//! For a system `ẋ = f(t, x) + G(t, x)[u + θ]` with a nominal law `u = ψ(t, x)` and a Lyapunov
//! function V of the nominal loop, and an uncertainty bounded by
//! `‖θ‖ ≤ ρ(t, x) + κ₀‖v‖` with `0 ≤ κ₀ < 1`, the redesigned law is `u = ψ + v` with
//!
//! ```text
//! w = (∂V/∂x · G)ᵀ,   v = −(η/(1−κ₀)) · η w / √(η²‖w‖² + ε²),   η ≥ ρ,
//! ```
//!
//! a smooth (C^∞) version of Khalil's `v = −η/(1−κ₀) · w/‖w‖`. Whatever θ within the bound,
//!
//! ```text
//! wᵀ(v + θ) ≤ η‖w‖ (1 − η‖w‖/√(η²‖w‖² + ε²)) ≤ φ^{−5/2} ε ≈ 0.3003 ε     (φ the golden ratio)
//! ```
//!
//! (the maximum of `s(1 − s/√(s²+ε²))` over `s ≥ 0`, at `s = ε sinh τ*`, `tanh τ* = 1/φ`), so
//! along the uncertain loop `V̇ ≤ V̇_nominal + φ^{−5/2} ε`: the disturbance's effect on V is
//! cancelled up to a constant that ε sets. With a strict Lyapunov function
//! (`c₁‖x‖² ≤ V ≤ c₂‖x‖²`, `V̇_nominal ≤ −c₃‖x‖²`) this gives the ultimate bound
//! `‖x‖ ≤ √(c₂ φ^{−5/2} ε /(c₁ c₃))`.
//!
//! What the book prints instead (see `docs/errata.md`, chapter 6): `κ = y₁²` and
//! `v = −η/(1−κ)·w` (6.23), which blows up at `|y₁| = 1` and changes sign beyond; the claimed
//! identity (6.24) does not hold for a `w` that is not normalized; and the Lyapunov function
//! V = ½yᵀy (6.8) of the time-varying point stabilizer is not one (its derivative takes positive
//! values along the nominal loop). This module therefore provides
//!
//! * [`PointStabilizerRedesign`]: the book's design (6.25) made well-posed, on V = ½yᵀy. The
//!   inequality above holds exactly, but as V̇_nominal is not negative definite it yields no
//!   ultimate bound; the benefit is measured (`docs/robustness.md`).
//! * [`TrackingRedesign`]: the redesign of the dynamic-feedback-linearizing tracker (§4.4),
//!   whose error dynamics are exactly linear, so V = ξᵀPξ is a strict Lyapunov function and the
//!   ultimate bound is a theorem ([`TrackingRedesign::ultimate_bound`]).

use nalgebra::{Matrix2, SVector, Vector2, Vector4, Vector6};

use super::dynamic_linearization::{DynamicLinearization, check_zeta1};
use super::time_varying::TimeVaryingStabilizer;
use super::{Controller, SingularSet, power_form_control, require_reference};
use crate::reference::ReferencePoint;
use crate::scalar::Real;
use crate::{Error, Result};

/// `φ^{−5/2}`: the largest value of `wᵀ(v + θ)/ε` under the smooth redesign term.
pub const REDESIGN_RESIDUAL: f64 = 0.300_283_106_000_777_6;

/// The uncertainty bound and the smoothing of a Lyapunov redesign (eq. 6.10, well-posed):
/// `‖θ‖ ≤ ρ + κ₀‖v‖`, `0 ≤ κ₀ < 1`, smoothing `ε > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RedesignBound {
    rho: f64,
    kappa0: f64,
    epsilon: f64,
}

impl RedesignBound {
    /// A validated bound.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `ρ ≥ 0`, `0 ≤ κ₀ < 1` and `ε > 0`, all finite.
    pub fn new(rho: f64, kappa0: f64, epsilon: f64) -> Result<Self> {
        if !(rho.is_finite() && rho >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "rho",
                value: rho,
                reason: "the uncertainty bound ρ must be finite and nonnegative",
            });
        }
        if !(kappa0.is_finite() && (0.0..1.0).contains(&kappa0)) {
            return Err(Error::InvalidParameter {
                name: "kappa0",
                value: kappa0,
                reason: "κ₀ must lie in [0, 1) (the book's κ = y₁² violates this for |y₁| ≥ 1)",
            });
        }
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(Error::InvalidParameter {
                name: "epsilon",
                value: epsilon,
                reason: "the smoothing ε must be finite and positive",
            });
        }
        Ok(Self {
            rho,
            kappa0,
            epsilon,
        })
    }

    /// `ρ`.
    #[must_use]
    pub const fn rho(&self) -> f64 {
        self.rho
    }

    /// `κ₀`.
    #[must_use]
    pub const fn kappa0(&self) -> f64 {
        self.kappa0
    }

    /// `ε`.
    #[must_use]
    pub const fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The bound `φ^{−5/2} ε` on `wᵀ(v + θ)`.
    #[must_use]
    pub fn residual(&self) -> f64 {
        REDESIGN_RESIDUAL * self.epsilon
    }

    /// The redesign term `v = −(η/(1−κ₀)) η w/√(η²‖w‖² + ε²)` for a gain `η ≥ ρ(t, x)`, over a
    /// generic scalar (so that backstepping can differentiate it exactly).
    #[must_use]
    pub fn term<T: Real, const D: usize>(&self, eta: T, w: &[T; D]) -> [T; D] {
        let w2 = w.iter().fold(T::from(0.0), |acc, &wi| acc + wi * wi);
        let scale = -(eta * eta) * (1.0 / (1.0 - self.kappa0))
            / (eta * eta * w2 + self.epsilon * self.epsilon).sqrt();
        w.map(|wi| wi * scale)
    }
}

/// `g(y)ᵀy` of the power form (eq. 4.38): `[y₁, y₂ + y₁z₁, y₃ + y₁z₂, y₄]` — the `w` of
/// eq. (6.21) for V = ½yᵀy.
pub(crate) fn power_form_w<T: Real>(p: &[T; 6]) -> [T; 4] {
    [p[0], p[1] + p[0] * p[4], p[2] + p[0] * p[5], p[3]]
}

/// The time-varying point stabilizer (4.40, corrected) with the Lyapunov redesign term on
/// V = ½yᵀy (eqs. 6.9–6.25, well-posed):
///
/// ```text
/// u = H(y, t) + v,   w = g(y)ᵀy,   v = −(ρ/(1−κ₀)) ρ w/√(ρ²‖w‖² + ε²)
/// ```
///
/// for the uncertain kinematics `ẏ = g(y)(u + θ)`, `‖θ‖ ≤ ρ + κ₀‖v‖` (6.5). Along the uncertain
/// loop, `V̇ ≤ yᵀg(y)H + φ^{−5/2}ε` exactly; as V is not a strict Lyapunov function of this
/// loop, that is all the theory gives (no ultimate bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointStabilizerRedesign {
    nominal: TimeVaryingStabilizer,
    bound: RedesignBound,
}

impl PointStabilizerRedesign {
    /// The redesign of `nominal` for uncertainties within `bound`.
    #[must_use]
    pub const fn new(nominal: TimeVaryingStabilizer, bound: RedesignBound) -> Self {
        Self { nominal, bound }
    }

    /// The nominal stabilizer.
    #[must_use]
    pub const fn nominal(&self) -> &TimeVaryingStabilizer {
        &self.nominal
    }

    /// The bound.
    #[must_use]
    pub const fn bound(&self) -> &RedesignBound {
        &self.bound
    }

    /// `w = g(y)ᵀy` (6.21).
    #[must_use]
    pub fn w(p: &Vector6<f64>) -> Vector4<f64> {
        Vector4::from(power_form_w(&p.data.0[0]))
    }

    /// The redesign term `v` at power-form state `p`.
    #[must_use]
    pub fn redesign(&self, p: &Vector6<f64>) -> Vector4<f64> {
        Vector4::from(self.bound.term(self.bound.rho, &power_form_w(&p.data.0[0])))
    }

    /// `u = H(y, t) + v` at power-form state `p`.
    #[must_use]
    pub fn law(&self, t: f64, p: &Vector6<f64>) -> Vector4<f64> {
        self.nominal.law(t, p) + self.redesign(p)
    }
}

impl Controller<0> for PointStabilizerRedesign {
    const NAME: &'static str = "lyapunov-redesign-point-stabilization";
    const TRACKS_REFERENCE: bool = false;

    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        _zeta: &SVector<f64, 0>,
        _r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, 0>)> {
        power_form_control(x, |p| self.law(t, p))
    }
}

/// The solution P of `AᵀP + PA = −I` for one chain `ë = −k_v ė − k_p e`,
/// `A = [[0, 1], [−k_p, −k_v]]`.
fn chain_lyapunov(kv: f64, kp: f64) -> Matrix2<f64> {
    let p12 = 1.0 / (2.0 * kp);
    let p22 = (kp + 1.0) / (2.0 * kp * kv);
    let p11 = (kp + 1.0) / (2.0 * kv) + kv / (2.0 * kp);
    Matrix2::new(p11, p12, p12, p22)
}

/// Lyapunov redesign of the dynamic-feedback-linearizing tracker (§4.4, eqs. 4.24–4.30).
///
/// With the outputs `z = (x₁, x₃, x₅, x₆)` and the error `ξᵢ = (eᵢ, ėᵢ)`, `e = z − z_d`, the
/// nominal loop is four chains `ëᵢ = −k_vᵢ ėᵢ − k_pᵢ eᵢ`, so `V = Σ ξᵢᵀPᵢξᵢ` with
/// `AᵢᵀPᵢ + PᵢAᵢ = −I` is a strict, global Lyapunov function (`V̇ = −‖ξ‖²`). An error θ on the
/// chained inputs u₂, u₃ (`ẋ₂ = u₂ + θ₂`, `ẋ₄ = u₃ + θ₃`) enters the error dynamics as
/// `ë = … + (0, ζ₁θ₂, ζ₁θ₃, 0)`: matched to the linearizing input r. The redesign
///
/// ```text
/// wᵢ = 2(Pᵢ,₁₂ eᵢ + Pᵢ,₂₂ ėᵢ),   r = r_nominal + v(η, w),   η = |ζ₁| ρ
/// ```
///
/// gives `V̇ ≤ −‖ξ‖² + φ^{−5/2}ε` and the ultimate bound
/// `‖ξ‖ ≤ √(λ_max φ^{−5/2} ε / λ_min)` ([`ultimate_bound`](Self::ultimate_bound)), where `ρ`
/// bounds `‖(θ₂, θ₃)‖`. Errors on u₁ and u₄ enter one integrator earlier than r (they are
/// unmatched for this design) and are not covered by the bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingRedesign {
    nominal: DynamicLinearization,
    bound: RedesignBound,
    p: [Matrix2<f64>; 4],
}

impl TrackingRedesign {
    /// The redesign of `nominal` for errors on u₂, u₃ with `‖(θ₂, θ₃)‖ ≤ ρ` (`bound.rho()`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `bound.kappa0() ≠ 0`: the error `ζ₁θ` does not depend on
    /// the redesign term.
    pub fn new(nominal: DynamicLinearization, bound: RedesignBound) -> Result<Self> {
        if bound.kappa0 != 0.0 {
            return Err(Error::InvalidParameter {
                name: "kappa0",
                value: bound.kappa0,
                reason: "the tracking redesign takes κ₀ = 0 (the input error does not depend on v)",
            });
        }
        let (kv, kp) = (nominal.gains().kv(), nominal.gains().kp());
        let p = std::array::from_fn(|i| chain_lyapunov(kv[i], kp[i]));
        Ok(Self { nominal, bound, p })
    }

    /// The nominal tracker.
    #[must_use]
    pub const fn nominal(&self) -> &DynamicLinearization {
        &self.nominal
    }

    /// The bound.
    #[must_use]
    pub const fn bound(&self) -> &RedesignBound {
        &self.bound
    }

    /// `P = diag(P₁ … P₄)` of the chains (`AᵢᵀPᵢ + PᵢAᵢ = −I`).
    #[must_use]
    pub const fn lyapunov_matrices(&self) -> &[Matrix2<f64>; 4] {
        &self.p
    }

    /// The error `ξ` as `[(e₁, ė₁), …, (e₄, ė₄)]` at a state, from the compensator's model of ż.
    #[must_use]
    pub fn error(
        x: &Vector6<f64>,
        zeta: &SVector<f64, 2>,
        r: &ReferencePoint,
    ) -> [Vector2<f64>; 4] {
        let (z, zdot) = DynamicLinearization::outputs(x, zeta);
        std::array::from_fn(|i| Vector2::new(z[i] - r.flat.value[i], zdot[i] - r.flat.rate[i]))
    }

    /// `V = Σ ξᵢᵀPᵢξᵢ`.
    #[must_use]
    pub fn lyapunov(&self, xi: &[Vector2<f64>; 4]) -> f64 {
        (0..4).map(|i| xi[i].dot(&(self.p[i] * xi[i]))).sum()
    }

    /// The ultimate bound on `‖ξ‖` that the redesign guarantees: `√(λ_max φ^{−5/2} ε/λ_min)`.
    #[must_use]
    pub fn ultimate_bound(&self) -> f64 {
        let (lo, hi) = self.eigen_range();
        (hi * self.bound.residual() / lo).sqrt()
    }

    /// The ultimate bound of the nominal tracker under `‖(θ₂, θ₃)‖ ≤ ρ` and `|ζ₁| ≤ ζ_max`:
    /// from `V̇ ≤ −‖ξ‖² + 2λ_max ζ_max ρ ‖ξ‖`, `‖ξ‖ ≤ 2λ_max ζ_max ρ √(λ_max/λ_min)`.
    #[must_use]
    pub fn nominal_ultimate_bound(&self, zeta1_max: f64) -> f64 {
        let (lo, hi) = self.eigen_range();
        2.0 * hi * zeta1_max * self.bound.rho * (hi / lo).sqrt()
    }

    fn eigen_range(&self) -> (f64, f64) {
        self.p.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), p| {
            let e = p.symmetric_eigenvalues();
            (lo.min(e.min()), hi.max(e.max()))
        })
    }

    /// The redesign term added to the linearizing input r.
    fn redesign(&self, xi: &[Vector2<f64>; 4], zeta1: f64) -> Vector4<f64> {
        let w: [f64; 4] = std::array::from_fn(|i| {
            2.0 * (self.p[i][(0, 1)] * xi[i][0] + self.p[i][(1, 1)] * xi[i][1])
        });
        Vector4::from(self.bound.term(zeta1.abs() * self.bound.rho, &w))
    }
}

impl Controller<2> for TrackingRedesign {
    const NAME: &'static str = "lyapunov-redesign-tracking";
    const TRACKS_REFERENCE: bool = true;
    const SINGULAR_SET: Option<SingularSet<2>> = DynamicLinearization::SINGULAR_SET;

    fn initial_compensator(
        &self,
        t0: f64,
        x0: &Vector6<f64>,
        r0: Option<&ReferencePoint>,
    ) -> Result<SVector<f64, 2>> {
        self.nominal.initial_compensator(t0, x0, r0)
    }

    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        zeta: &SVector<f64, 2>,
        r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, 2>)> {
        let reference = require_reference(r)?;
        check_zeta1(t, x, zeta)?;
        let xi = Self::error(x, zeta, reference);
        let rr = self.nominal.linearizing_input(x, zeta, reference) + self.redesign(&xi, zeta[0]);
        let rr = self.nominal.hold(zeta[0], rr);
        Ok(DynamicLinearization::inputs(x, zeta, &rr))
    }
}
