//! Step-size control: error norm, step-size factors and the initial step.
//!
//! The controller is the classical one of Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4,
//! in the exact form of scipy's `scipy/integrate/_ivp/rk.py` and `common.py`:
//!
//! * the local error estimate `err = h Σ E_i k_i` is measured in the RMS norm
//!   `‖err / scale‖_rms` with `scale_i = atol_i + rtol_i · max(|y_i|, |y_new,i|)`;
//! * a step is accepted when that norm is `< 1`; the next step is multiplied by
//!   `min(MAX_FACTOR, SAFETY · norm^(−1/(q+1)))` (`q` the order of the error estimator, so
//!   `−1/5` for Dormand–Prince), by `MAX_FACTOR` when the norm is exactly zero, and by at most
//!   1 right after a rejection; a rejected step is multiplied by
//!   `max(MIN_FACTOR, SAFETY · norm^(−1/(q+1)))`;
//! * the first step is chosen by [`select_initial_step`] (HNW §II.4, "starting step size").

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

/// Safety factor applied to the asymptotically optimal step-size ratio.
pub const SAFETY: f64 = 0.9;
/// Smallest allowed ratio between a rejected step and its retry.
pub const MIN_FACTOR: f64 = 0.2;
/// Largest allowed ratio between consecutive steps.
pub const MAX_FACTOR: f64 = 10.0;

/// The RMS norm `sqrt(Σ x_i² / N)`, as scipy's `common.norm`.
///
/// For `N = 0` this returns NaN (0/0), like numpy; the integrator never calls it then.
#[must_use]
pub fn rms_norm<D: Dim>(x: &OVector<f64, D>) -> f64
where
    DefaultAllocator: Allocator<D>,
{
    let mut s = 0.0;
    for v in x.iter() {
        s += v * v;
    }
    s.sqrt() / (x.len() as f64).sqrt()
}

/// The error scale `atol_i + rtol_i · max(|y_i|, |y_new,i|)`.
#[must_use]
pub fn error_scale<D: Dim>(
    y: &OVector<f64, D>,
    y_new: &OVector<f64, D>,
    rtol: &OVector<f64, D>,
    atol: &OVector<f64, D>,
) -> OVector<f64, D>
where
    DefaultAllocator: Allocator<D>,
{
    OVector::from_fn_generic(y.shape_generic().0, U1, |i, _| {
        scale_of(atol[i], y[i], y_new[i], rtol[i])
    })
}

/// One component of [`error_scale`]: `atol + rtol · max(|y|, |y_new|)`.
#[inline(always)]
fn scale_of(atol: f64, y: f64, y_new: f64, rtol: f64) -> f64 {
    atol + y.abs().max(y_new.abs()) * rtol
}

/// The error norm of a step, `‖h · err / scale‖_rms` with `scale` of [`error_scale`], in an
/// order of operations chosen for its latency.
///
/// It is on the critical path of an integration (the next step cannot start before its size,
/// which depends on it, is known) and only `err` waits for the step's last stage. So `h /
/// scale_i` is formed without it (a division less on the path), the squares are summed in two
/// interleaved partial sums (`⌈N/2⌉ + 1` dependent additions instead of `N − 1`) and the mean
/// is a multiplication by `1/N` before one square root. The value differs from scipy's
/// `norm(err * h / scale)` (the same formula, operation by operation, as [`rms_norm`] of
/// `err · h ⊘ scale`) by rounding only, a few ulp; the step sequences of the parity tests with
/// scipy are unchanged.
#[inline(always)]
#[must_use]
pub fn scaled_error_norm<D: Dim>(
    err: &OVector<f64, D>,
    h: f64,
    y: &OVector<f64, D>,
    y_new: &OVector<f64, D>,
    rtol: &OVector<f64, D>,
    atol: &OVector<f64, D>,
) -> f64
where
    DefaultAllocator: Allocator<D>,
{
    let mut sums = [0.0; 2];
    for i in 0..err.len() {
        let scale = scale_of(atol[i], y[i], y_new[i], rtol[i]);
        let ratio = h / scale;
        // `h / scale` overflows only for absurd tolerances (a scale near the smallest
        // doubles): then as scipy, the division last.
        let x = if ratio.abs() < f64::INFINITY {
            err[i] * ratio
        } else {
            err[i] * h / scale
        };
        sums[i % 2] += x * x;
    }
    ((sums[0] + sums[1]) * (1.0 / err.len() as f64)).sqrt()
}

/// Factor by which the step is multiplied after a step with error norm `error_norm`.
///
/// `exponent` is `−1/(q+1)`; `after_rejection` caps the factor at 1 for an accepted step that
/// follows a rejection. For `error_norm ≥ 1` (a rejected step), the factor is at least
/// [`MIN_FACTOR`] and at most [`SAFETY`]; a non-finite norm also gives [`MIN_FACTOR`].
#[inline(always)]
#[must_use]
pub fn step_factor(error_norm: f64, exponent: f64, after_rejection: bool) -> f64 {
    if error_norm < 1.0 {
        let mut factor = if error_norm == 0.0 {
            MAX_FACTOR
        } else {
            MAX_FACTOR.min(SAFETY * norm_power(error_norm, exponent))
        };
        if after_rejection {
            factor = factor.min(1.0);
        }
        factor
    } else {
        // Python's max(MIN_FACTOR, nan) is MIN_FACTOR too.
        let f = SAFETY * norm_power(error_norm, exponent);
        if f > MIN_FACTOR { f } else { MIN_FACTOR }
    }
}

/// `error_norm^exponent`; for Dormand–Prince's `−1/5` (the double `−0.2`) by
/// [`inverse_fifth_root`](super::fifth_root::inverse_fifth_root), within 1 ulp of libm's `pow`
/// and with two thirds of its latency, which is on the critical path of a step.
#[inline]
fn norm_power(error_norm: f64, exponent: f64) -> f64 {
    if exponent == -0.2 {
        super::fifth_root::inverse_fifth_root(error_norm)
    } else {
        error_norm.powf(exponent)
    }
}

/// Hairer's empirical choice of the first step, exactly as scipy's `select_initial_step`.
///
/// `f0 = f(t0, y0)`; `f1` evaluates the right-hand side once more, at
/// `(t0 + h0·direction, y0 + h0·direction·f0)`. `error_order` is the order of the error
/// estimator (4 for Dormand–Prince). Returns the absolute value of the suggested step:
/// `min(100 h0, h1, |t_bound − t0|, max_step)` with `h0 = 0.01 d0/d1` (or `10⁻⁶` when `d0` or
/// `d1` is below `10⁻⁵`) and `h1 = (0.01 / max(d1, d2))^(1/(q+1))`, where
/// `d0 = ‖y0/scale‖`, `d1 = ‖f0/scale‖`, `d2 = ‖(f1 − f0)/scale‖ / h0` and
/// `scale = atol + |y0| ⊙ rtol`.
///
/// # Errors
/// Whatever `f1` returns.
#[allow(clippy::too_many_arguments)]
pub fn select_initial_step<D: Dim, E>(
    mut f1: impl FnMut(f64, &OVector<f64, D>) -> Result<OVector<f64, D>, E>,
    t0: f64,
    y0: &OVector<f64, D>,
    t_bound: f64,
    max_step: f64,
    f0: &OVector<f64, D>,
    direction: f64,
    error_order: usize,
    rtol: &OVector<f64, D>,
    atol: &OVector<f64, D>,
) -> Result<f64, E>
where
    DefaultAllocator: Allocator<D>,
{
    if y0.is_empty() {
        return Ok(f64::INFINITY);
    }
    let interval_length = (t_bound - t0).abs();
    if interval_length == 0.0 {
        return Ok(0.0);
    }
    let scale = OVector::<f64, D>::from_fn_generic(y0.shape_generic().0, U1, |i, _| {
        atol[i] + y0[i].abs() * rtol[i]
    });
    let d0 = rms_norm(&y0.component_div(&scale));
    let d1 = rms_norm(&f0.component_div(&scale));
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(interval_length);
    let y1 = y0 + f0 * (h0 * direction);
    let f1v = f1(t0 + h0 * direction, &y1)?;
    let d2 = rms_norm(&(f1v - f0).component_div(&scale)) / h0;
    let order_exp = 1.0 / (error_order as f64 + 1.0);
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        1e-6_f64.max(h0 * 1e-3)
    } else {
        (0.01 / d1.max(d2)).powf(order_exp)
    };
    Ok((100.0 * h0).min(h1).min(interval_length).min(max_step))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn rms_norm_matches_definition() {
        let x = Vector2::new(3.0, 4.0);
        assert!((rms_norm(&x) - (12.5_f64).sqrt()).abs() < 1e-15);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(5000))]

        /// The step's error norm is scipy's `norm(err * h / scale)` up to rounding.
        #[test]
        fn scaled_error_norm_is_the_rms_norm_of_the_scaled_error(
            v in proptest::collection::vec((-1e3..1e3f64, -1e3..1e3f64, -1e-2..1e-2f64), 8),
            h in 1e-6..10.0f64,
            rtol in 1e-12..1e-2f64,
            atol in 1e-14..1e-3f64,
        ) {
            let y = nalgebra::SVector::<f64, 8>::from_fn(|i, _| v[i].0);
            let y_new = nalgebra::SVector::<f64, 8>::from_fn(|i, _| v[i].1);
            let err = nalgebra::SVector::<f64, 8>::from_fn(|i, _| v[i].2);
            let atol = nalgebra::SVector::<f64, 8>::repeat(atol);
            let rtol = nalgebra::SVector::<f64, 8>::repeat(rtol);
            let scale = error_scale(&y, &y_new, &rtol, &atol);
            let scipy = rms_norm(&(err * h).component_div(&scale));
            let ours = scaled_error_norm(&err, h, &y, &y_new, &rtol, &atol);
            proptest::prop_assert!((ours - scipy).abs() <= 8.0 * f64::EPSILON * scipy, "{ours} vs {scipy}");
        }
    }

    #[test]
    fn scaled_error_norm_when_h_over_the_scale_overflows() {
        // A scale of 1e-310 (a subnormal atol, the state at zero): h / scale overflows, the
        // norm does not.
        let z = Vector2::zeros();
        let atol = Vector2::repeat(1e-310);
        let err = Vector2::new(1e-300, 0.0);
        let rtol = Vector2::repeat(1e-3);
        let n = scaled_error_norm(&err, 1.0, &z, &z, &rtol, &atol);
        let scipy = rms_norm(&err.component_div(&error_scale(&z, &z, &rtol, &atol)));
        assert!(
            n.is_finite() && (n - scipy).abs() <= 4.0 * f64::EPSILON * scipy,
            "{n} vs {scipy}"
        );
    }

    #[test]
    fn factors() {
        let e = -0.2;
        assert_eq!(step_factor(0.0, e, false), MAX_FACTOR);
        assert_eq!(step_factor(0.0, e, true), 1.0);
        assert_eq!(step_factor(1e-12, e, false), MAX_FACTOR);
        let f = step_factor(0.5, e, false);
        assert!((f - 0.9 * 0.5_f64.powf(-0.2)).abs() < 1e-15 && f > 1.0);
        assert_eq!(step_factor(0.5, e, true), 1.0);
        assert_eq!(step_factor(1e9, e, false), MIN_FACTOR);
        assert_eq!(step_factor(f64::NAN, e, false), MIN_FACTOR);
        assert_eq!(step_factor(f64::INFINITY, e, false), MIN_FACTOR);
        assert!((step_factor(2.0, e, false) - 0.9 * 2.0_f64.powf(-0.2)).abs() < 1e-15);
    }

    #[test]
    fn initial_step_exponential() {
        // y' = -y, y0 = 1, rtol 1e-3, atol 1e-6: compare with a hand evaluation of the formula.
        let y0 = nalgebra::Vector1::new(1.0);
        let f0 = -y0;
        let atol = nalgebra::Vector1::new(1e-6);
        let h = select_initial_step(
            |_t, y: &nalgebra::Vector1<f64>| Ok::<_, ()>(-y),
            0.0,
            &y0,
            10.0,
            f64::INFINITY,
            &f0,
            1.0,
            4,
            &nalgebra::Vector1::new(1e-3),
            &atol,
        )
        .unwrap();
        let scale = 1e-6 + 1e-3;
        let d0 = 1.0 / scale;
        let d1 = 1.0 / scale;
        let h0: f64 = 0.01 * d0 / d1;
        let f1 = -(1.0 - h0);
        let d2 = ((f1 + 1.0) / scale).abs() / h0;
        let h1 = (0.01 / d1.max(d2)).powf(0.2);
        assert!((h - (100.0 * h0).min(h1)).abs() < 1e-15);
    }

    #[test]
    fn initial_step_zero_interval() {
        let y0 = nalgebra::Vector1::new(1.0);
        let h = select_initial_step(
            |_t, y: &nalgebra::Vector1<f64>| Ok::<_, ()>(-y),
            1.0,
            &y0,
            1.0,
            f64::INFINITY,
            &y0,
            1.0,
            4,
            &nalgebra::Vector1::new(1e-3),
            &y0,
        )
        .unwrap();
        assert_eq!(h, 0.0);
    }
}
