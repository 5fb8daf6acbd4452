//! Disturbances and input uncertainty θ(t) (book ch. 6): constant bias, sinusoid and a seeded,
//! band-limited random signal, and where they enter the closed loop.
//!
//! One signal model, [`InputDisturbance`], serves every entry point of chapter 6:
//!
//! | entry point | model | book | how |
//! |---|---|---|---|
//! | body inputs `v = [v_x, ω_x, ω_y, ω_z]` | `q̇ = G(q)(v + θ)` | — | [`ClosedLoop::with_disturbance`](crate::simulate::ClosedLoop::with_disturbance) |
//! | chained / power-form inputs `u` | `ẏ = g(y)(u + θ)` | (6.5), (6.29) | [`UncertainInputs`] around any controller |
//! | generalized force `ū` of the reduced dynamics | `M u̇ = ū + θ` | (6.45) | [`Backstepping::with_force_disturbance`](crate::controllers::Backstepping::with_force_disturbance) |
//!
//! Every model has a known bound `‖θ(t)‖ ≤ ρ` ([`InputDisturbance::norm_bound`]), which is what
//! the robust designs of chapter 6 ([`crate::controllers::RedesignBound`]) need.

use nalgebra::{SVector, Vector4, Vector6};

use crate::controllers::{Controller, SingularSet};
use crate::models::check_finite;
use crate::reference::ReferencePoint;
use crate::{Error, Result};

/// A seeded, smooth, band-limited random signal on four channels with a hard bound.
///
/// Each channel is a uniform cubic B-spline through knots `c_j = a·(2U_j − 1)`, `U_j` uniform on
/// `[0, 1)`, spaced `h = H/ω_c` apart (`H` = [`KNOT_SPACING_HALF_POWER`]). The spline is C² (the
/// integrator's error control stays happy), a convex combination of four knots (so
/// `|θᵢ(t)| ≤ aᵢ` exactly, and the RMS value is ≈ 0.4·aᵢ), and its power spectrum is that of
/// white knots times `sinc⁸(ωh/2π)`, which is half its low-frequency value at `ω = ω_c`. The
/// knots are a pure function of `(seed, channel, j)` (a SplitMix64 hash), so the signal is
/// defined for every `t` without storage, identical on every machine and thread count, and two
/// seeds give independent signals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandLimitedNoise {
    amplitude: Vector4<f64>,
    cutoff: f64,
    knot_spacing: f64,
    seed: u64,
}

/// `H` in the knot spacing `h = H/ω_c` of [`BandLimitedNoise`]: the root of
/// `sinc⁸(H/2π) = 1/2` (`sinc x = sin(πx)/(πx)`), so the spline's power spectrum is halved at the
/// cutoff `ω_c`.
pub const KNOT_SPACING_HALF_POWER: f64 = 1.429_499_790_045_056_8;

impl BandLimitedNoise {
    /// Noise with per-channel bounds `amplitude` (≥ 0), half-power frequency `cutoff` (rad/s,
    /// > 0) and `seed`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite amplitude or a non-positive or
    /// non-finite cutoff.
    pub fn new(amplitude: Vector4<f64>, cutoff: f64, seed: u64) -> Result<Self> {
        check_finite("disturbance.random.amplitude", amplitude.as_slice())?;
        if let Some(&value) = amplitude.iter().find(|a| **a < 0.0) {
            return Err(Error::InvalidParameter {
                name: "disturbance.random.amplitude",
                value,
                reason: "the bounds of the random disturbance must be nonnegative",
            });
        }
        if !(cutoff.is_finite() && cutoff > 0.0) {
            return Err(Error::InvalidParameter {
                name: "disturbance.random.cutoff",
                value: cutoff,
                reason: "the cutoff frequency must be finite and positive (rad/s)",
            });
        }
        Ok(Self {
            amplitude,
            cutoff,
            knot_spacing: KNOT_SPACING_HALF_POWER / cutoff,
            seed,
        })
    }

    /// The per-channel bounds `a`.
    #[must_use]
    pub const fn amplitude(&self) -> &Vector4<f64> {
        &self.amplitude
    }

    /// The half-power frequency `ω_c` (rad/s).
    #[must_use]
    pub const fn cutoff(&self) -> f64 {
        self.cutoff
    }

    /// The seed.
    #[must_use]
    pub const fn seed(&self) -> u64 {
        self.seed
    }

    /// The same noise with another seed.
    #[must_use]
    pub const fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Knot `j` of `channel`, in `[−1, 1)`.
    fn knot(&self, channel: u64, j: i64) -> f64 {
        let h = splitmix64(
            self.seed
                ^ splitmix64(channel.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15))
                ^ splitmix64(j as u64),
        );
        // 53 random bits → [0, 1), then to [−1, 1).
        ((h >> 11) as f64).mul_add(2.0 / (1u64 << 53) as f64, -1.0)
    }

    /// `θ(t)`.
    #[must_use]
    pub fn at(&self, t: f64) -> Vector4<f64> {
        let s = t / self.knot_spacing;
        let j = s.floor();
        let tau = s - j;
        let j = j as i64;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let one_minus = 1.0 - tau;
        let basis = [
            one_minus * one_minus * one_minus / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * tau + 1.0) / 6.0,
            t3 / 6.0,
        ];
        Vector4::from_fn(|c, _| {
            if self.amplitude[c] == 0.0 {
                return 0.0;
            }
            let sum: f64 = (0..4)
                .map(|k| basis[k] * self.knot(c as u64, j - 1 + k as i64))
                .sum();
            self.amplitude[c] * sum
        })
    }
}

/// The SplitMix64 finalizer (Steele, Lea & Flood 2014): a bijective 64-bit mix used as a
/// counter-based random number generator.
#[must_use]
pub const fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// An additive disturbance on four input channels,
/// `θ(t) = bias + amplitude ⊙ sin(ω t + phase) + noise(t)`.
///
/// On the body inputs `[v_x, ω_x, ω_y, ω_z]` it models actuator bias and periodic (e.g.
/// wave-induced) errors of the inner velocity loops that the kinematic model assumes perfect; on
/// the chained inputs or on the generalized force it is the input uncertainty θ of chapter 6
/// (see the [module](self) table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputDisturbance {
    bias: Vector4<f64>,
    amplitude: Vector4<f64>,
    omega: f64,
    phase: Vector4<f64>,
    noise: Option<BandLimitedNoise>,
}

impl InputDisturbance {
    /// A validated disturbance (bias and sinusoid; add noise with [`with_noise`](Self::with_noise)).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a non-finite value.
    pub fn new(
        bias: Vector4<f64>,
        amplitude: Vector4<f64>,
        omega: f64,
        phase: Vector4<f64>,
    ) -> Result<Self> {
        check_finite("disturbance.bias", bias.as_slice())?;
        check_finite("disturbance.amplitude", amplitude.as_slice())?;
        check_finite("disturbance.omega", &[omega])?;
        check_finite("disturbance.phase", phase.as_slice())?;
        Ok(Self {
            bias,
            amplitude,
            omega,
            phase,
            noise: None,
        })
    }

    /// A constant disturbance `θ = bias`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn constant(bias: Vector4<f64>) -> Result<Self> {
        Self::new(bias, Vector4::zeros(), 0.0, Vector4::zeros())
    }

    /// The same disturbance plus band-limited random noise.
    #[must_use]
    pub const fn with_noise(mut self, noise: Option<BandLimitedNoise>) -> Self {
        self.noise = noise;
        self
    }

    /// The random part, if any.
    #[must_use]
    pub const fn noise(&self) -> Option<&BandLimitedNoise> {
        self.noise.as_ref()
    }

    /// `θ(t)`.
    #[must_use]
    pub fn at(&self, t: f64) -> Vector4<f64> {
        let mut d = Vector4::from_fn(|i, _| {
            self.bias[i] + self.amplitude[i] * (self.omega * t + self.phase[i]).sin()
        });
        if let Some(n) = &self.noise {
            d += n.at(t);
        }
        d
    }

    /// Per-channel bounds: `|θᵢ(t)| ≤ |biasᵢ| + |amplitudeᵢ| + aᵢ` for all t.
    #[must_use]
    pub fn bound(&self) -> Vector4<f64> {
        let noise = self.noise.map_or_else(Vector4::zeros, |n| n.amplitude);
        self.bias.abs() + self.amplitude.abs() + noise
    }

    /// A bound on the Euclidean norm: `‖θ(t)‖ ≤ ‖bound()‖` for all t (the ρ of eq. 6.10).
    #[must_use]
    pub fn norm_bound(&self) -> f64 {
        self.bound().norm()
    }
}

/// A controller whose chained (power-form) inputs reach the vehicle with an additive error θ(t):
/// the uncertain kinematic model `ẏ = g(y)(u + θ)` of eqs. (6.5) and (6.29).
///
/// The wrapped controller computes `u` as if there were no error; the vehicle receives
/// `u + θ(t)`, which is what the closed loop records as the sample's `u` (the applied input).
/// The controller's compensator is not disturbed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UncertainInputs<C> {
    controller: C,
    theta: InputDisturbance,
}

impl<C> UncertainInputs<C> {
    /// `controller` with the input error `theta` on its chained inputs.
    pub const fn new(controller: C, theta: InputDisturbance) -> Self {
        Self { controller, theta }
    }

    /// The controller that computes the nominal inputs.
    pub const fn controller(&self) -> &C {
        &self.controller
    }

    /// The input error θ.
    pub const fn theta(&self) -> &InputDisturbance {
        &self.theta
    }
}

impl<const NC: usize, C: Controller<NC>> Controller<NC> for UncertainInputs<C> {
    const NAME: &'static str = C::NAME;
    const TRACKS_REFERENCE: bool = C::TRACKS_REFERENCE;
    const SINGULAR_SET: Option<SingularSet<NC>> = C::SINGULAR_SET;

    fn initial_compensator(
        &self,
        t0: f64,
        x0: &Vector6<f64>,
        r0: Option<&ReferencePoint>,
    ) -> Result<SVector<f64, NC>> {
        self.controller.initial_compensator(t0, x0, r0)
    }

    fn control(
        &self,
        t: f64,
        x: &Vector6<f64>,
        zeta: &SVector<f64, NC>,
        r: Option<&ReferencePoint>,
    ) -> Result<(Vector4<f64>, SVector<f64, NC>)> {
        let (u, zeta_dot) = self.controller.control(t, x, zeta, r)?;
        Ok((u + self.theta.at(t), zeta_dot))
    }
}
