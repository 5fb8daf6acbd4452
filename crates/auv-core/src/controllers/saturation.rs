//! A smooth saturation function for the time-varying stabilizer (book eq. 4.40).

use crate::scalar::Real;
use crate::{Error, Result};

/// A smooth, odd, nondecreasing saturation `σ: ℝ → (−δ, δ)` that is the identity on `[−ε, ε]`
/// (book §4.5.3, conditions after eq. 4.40).
///
/// For `|z| > ε`: `σ(z) = sign(z)·(ε + (δ − ε)·h((|z| − ε)/(δ − ε)))` with
/// `h(s) = s / (1 + s⁴)^{1/4}`. Since `h(s) = s − s⁵/4 + …`, σ joins the identity with equal
/// first four derivatives (C⁴, more than the C³ the book asks for), and `h′(s) = (1 + s⁴)^{−5/4} > 0`
/// makes it strictly increasing with `|σ| < δ`.
///
/// # Example
/// ```
/// use auv_core::controllers::Saturation;
/// let sat = Saturation::new(0.25, 0.5)?;
/// assert_eq!(sat.eval(0.1), 0.1);
/// assert!(sat.eval(100.0) < 0.5 && sat.eval(100.0) > 0.49);
/// assert_eq!(sat.eval(-3.0), -sat.eval(3.0));
/// # Ok::<(), auv_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    epsilon: f64,
    delta: f64,
}

impl Saturation {
    /// σ with linear range `ε` and bound `δ`, `0 < ε < δ`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `0 < ε < δ` and both are finite.
    pub fn new(epsilon: f64, delta: f64) -> Result<Self> {
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(Error::InvalidParameter {
                name: "epsilon",
                value: epsilon,
                reason: "the linear range ε must be finite and positive",
            });
        }
        if !(delta.is_finite() && delta > epsilon) {
            return Err(Error::InvalidParameter {
                name: "delta",
                value: delta,
                reason: "the bound δ must be finite and larger than ε",
            });
        }
        Ok(Self { epsilon, delta })
    }

    /// The linear range ε.
    #[must_use]
    pub const fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The bound δ.
    #[must_use]
    pub const fn delta(&self) -> f64 {
        self.delta
    }

    /// σ(z).
    #[must_use]
    pub fn eval(&self, z: f64) -> f64 {
        self.eval_generic(z)
    }

    /// σ(z) over a generic scalar, so that derivatives of laws using σ are exact (dual
    /// numbers): the branch is chosen on the real part.
    #[must_use]
    pub fn eval_generic<T: Real>(&self, z: T) -> T {
        let zr = z.re();
        if zr.abs() <= self.epsilon {
            return z;
        }
        let sign = T::from(1.0_f64.copysign(zr));
        let a = z * sign;
        let w = self.delta - self.epsilon;
        let s = (a - self.epsilon) / w;
        let s2 = s * s;
        let h = s / (s2 * s2 + 1.0).sqrt().sqrt();
        (h * w + self.epsilon) * sign
    }
}
