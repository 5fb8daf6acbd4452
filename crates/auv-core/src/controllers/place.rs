//! Pole placement for the chained-form tracking error (book eqs. 4.16–4.19).

use crate::{Error, Result};

/// A closed-loop pole: real, or a complex-conjugate pair `re ± i·im`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pole {
    /// A real pole.
    Real(f64),
    /// A complex-conjugate pair `re ± i·im`.
    Pair {
        /// Real part.
        re: f64,
        /// Imaginary part (its sign does not matter).
        im: f64,
    },
}

/// Gains `k₁ … k₆` of the chained tracking law (4.17) that place the closed-loop poles.
///
/// With the error feedback of (4.17) the linearized closed loop has the characteristic
/// polynomial `(s + k₁)(s² + k₂s + k₃)(s² + k₄s + k₅)(s + k₆)` — `u_d1` cancels, which is the
/// point of dividing k₃, k₅ by it. So `k₁ = −p₁` and `k₆ = −p₆` for real poles of the x₁ and x₆
/// chains, and the (x₂, x₃) and (x₄, x₅) chains each take two poles (two real, or one
/// conjugate pair): `k₂ = −(p + p̄)`, `k₃ = p·p̄`.
///
/// `chain1` is the pole of x₁, `chain23` the poles of (x₂, x₃), `chain45` those of (x₄, x₅),
/// `chain6` the pole of x₆. The book's six poles at −2 give `k₁ = k₆ = 2`, `k₂ … k₅ = 4`.
///
/// # Errors
/// [`Error::InvalidParameter`] when a pole is not finite or not in the open left half-plane.
///
/// # Example
/// ```
/// use auv_core::controllers::{Pole, place_chained};
/// let k = place_chained(-2.0, &[Pole::Real(-2.0), Pole::Real(-2.0)], &[Pole::Pair { re: -2.0, im: 0.0 }], -2.0)?;
/// assert_eq!(k, [2.0, 4.0, 4.0, 4.0, 4.0, 2.0]);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn place_chained(
    chain1: f64,
    chain23: &[Pole],
    chain45: &[Pole],
    chain6: f64,
) -> Result<[f64; 6]> {
    let k1 = -stable_real("chain1", chain1)?;
    let k6 = -stable_real("chain6", chain6)?;
    let (k2, k3) = quadratic("chain23", chain23)?;
    let (k4, k5) = quadratic("chain45", chain45)?;
    Ok([k1, k2, k3, k4, k5, k6])
}

fn stable_real(name: &'static str, p: f64) -> Result<f64> {
    if !p.is_finite() || p >= 0.0 {
        return Err(Error::InvalidParameter {
            name,
            value: p,
            reason: "closed-loop poles must be finite and in the open left half-plane",
        });
    }
    Ok(p)
}

/// `(k, k')` with `s² + k s + k'` having the given poles (two real, or one pair).
fn quadratic(name: &'static str, poles: &[Pole]) -> Result<(f64, f64)> {
    match poles {
        [Pole::Real(a), Pole::Real(b)] => {
            let (a, b) = (stable_real(name, *a)?, stable_real(name, *b)?);
            Ok((-(a + b), a * b))
        }
        [Pole::Pair { re, im }] => {
            let re = stable_real(name, *re)?;
            if !im.is_finite() {
                return Err(Error::InvalidParameter {
                    name,
                    value: *im,
                    reason: "must be finite",
                });
            }
            Ok((-2.0 * re, re * re + im * im))
        }
        _ => Err(Error::InvalidParameter {
            name,
            value: poles.len() as f64,
            reason: "a two-state chain takes two real poles or one complex-conjugate pair",
        }),
    }
}
