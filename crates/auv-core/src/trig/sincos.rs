//! The scalar sine and cosine: fdlibm's `__rem_pio2` (medium case), `__sin` and `__cos` as
//! written in musl.

/// `2/π`
pub(super) const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// First 33 bits of π/2.
pub(super) const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// π/2 − `PIO2_1`.
pub(super) const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
/// Second 33 bits of π/2.
pub(super) const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// π/2 − `PIO2_1` − `PIO2_2`.
pub(super) const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
/// Third 33 bits of π/2.
pub(super) const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// π/2 − `PIO2_1` − `PIO2_2` − `PIO2_3`.
pub(super) const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
/// Adding and subtracting 1.5·2⁵² rounds to the nearest integer.
pub(super) const TO_INT: f64 = 1.5 / f64::EPSILON;

/// High word of π/4 (`|x| ≤ π/4` needs no reduction).
pub(super) const PIO4_HIGH: u32 = 0x3FE9_21FB;
/// High word of 2⁻²⁷·√2: below it, `sin x = x` and `cos x = 1` to rounding.
pub(super) const TINY_HIGH: u32 = 0x3E46_A09E;
/// High word of 2²⁰·π/2: the medium-range reduction is exact below it.
pub(super) const MEDIUM_HIGH: u32 = 0x4139_21FB;

/// fdlibm: -1.66666666666666324348e-01
pub(super) const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
/// fdlibm: 8.33333333332248946124e-03
pub(super) const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
/// fdlibm: -1.98412698298579493134e-04
pub(super) const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
/// fdlibm: 2.75573137070700676789e-06
pub(super) const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
/// fdlibm: -2.50507602534068634195e-08
pub(super) const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
/// fdlibm: 1.58969099521155010221e-10
pub(super) const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);

/// fdlibm: 4.16666666666666019037e-02
pub(super) const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
/// fdlibm: -1.38888888888741095749e-03
pub(super) const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
/// fdlibm: 2.48015872894767294178e-05
pub(super) const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
/// fdlibm: -2.75573143513906633035e-07
pub(super) const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
/// fdlibm: 2.08757232129817482790e-09
pub(super) const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
/// fdlibm: -1.13596475577881948265e-11
pub(super) const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

/// `sin(x + y)` for `|x| ≤ π/4`, `|y|` ≤ half an ulp of `x` (fdlibm `__kernel_sin`, iy = 1).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// `cos(x + y)` for `|x| ≤ π/4` (fdlibm `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// A round of the reduction after the first, by the next 33 bits `part` of π/2 and the rest
/// `tail`: from the previous `r`, the new `(r, w)` (`x − f·π/2 = r − w`, 33 bits more exact).
#[inline(always)]
fn next_round(f: f64, r: f64, part: f64, tail: f64) -> (f64, f64) {
    let t = r;
    let w = f * part;
    let r = t - w;
    let w = f * tail - ((t - r) - w);
    (r, w)
}

/// Biased exponent of `x`.
#[inline(always)]
fn exponent(x: f64) -> i32 {
    ((x.to_bits() >> 52) & 0x7ff) as i32
}

/// `x = n·π/2 + y₀ + y₁` for `π/4 < |x| < 2²⁰·π/2`: returns `(n, y₀, y₁)` (musl
/// `__rem_pio2`, medium case, round-to-nearest).
#[inline(always)]
fn rem_pio2_medium(x: f64, high: u32) -> (i32, f64, f64) {
    let f = (x * INV_PIO2 + TO_INT) - TO_INT;
    #[allow(clippy::cast_possible_truncation)]
    let n = f as i32;
    // First round, good to 85 bits.
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = (high >> 20) as i32;
    if ex - exponent(y0) > 16 {
        // A large cancellation: the second round, good to 118 bits.
        (r, w) = next_round(f, r, PIO2_2, PIO2_2T);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // The third, good to 151 bits: covers every double below 2²⁰·π/2.
            (r, w) = next_round(f, r, PIO2_3, PIO2_3T);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// `(sin x, cos x)`, each within 1 ulp; see the [module documentation](super).
///
/// Equal to [`f64::sin_cos`] within 2 ulp for every finite `x` (identical for
/// `|x| ≥ 2²⁰·π/2`, which goes to it); `sin_cos(±0) = (±0, 1)`; NaN and ±∞ give NaN.
///
/// ```
/// let (s, c) = auv_core::trig::sin_cos(0.5);
/// assert!((s - 0.5f64.sin()).abs() <= 2.0 * f64::EPSILON * s.abs());
/// assert!((c - 0.5f64.cos()).abs() <= 2.0 * f64::EPSILON * c.abs());
/// ```
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[allow(clippy::cast_possible_truncation)]
    let high = ((x.to_bits() >> 32) as u32) & 0x7fff_ffff;
    if high <= PIO4_HIGH {
        if high < TINY_HIGH {
            return (x, 1.0);
        }
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if high >= MEDIUM_HIGH {
        // Huge arguments, ±∞ and NaN.
        return x.sin_cos();
    }
    let (n, y0, y1) = rem_pio2_medium(x, high);
    let s = kernel_sin(y0, y1);
    let c = kernel_cos(y0, y1);
    // The quadrant n mod 4 (the low two bits, negative n too) without branches, which would
    // be unpredictable along a trajectory: swap on odd n, then flip the sine's sign for
    // n = 2, 3 and the cosine's for n = 1, 2.
    let n = n.cast_unsigned() & 3;
    let (s, c) = if n & 1 == 0 { (s, c) } else { (c, s) };
    let sign_s = u64::from(n >> 1) << 63;
    let sign_c = u64::from(((n + 1) >> 1) & 1) << 63;
    (
        f64::from_bits(s.to_bits() ^ sign_s),
        f64::from_bits(c.to_bits() ^ sign_c),
    )
}

/// `sin x` within 1 ulp ([`sin_cos`]'s first half; the cost is the same).
#[inline]
#[must_use]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// `cos x` within 1 ulp ([`sin_cos`]'s second half; the cost is the same).
#[inline]
#[must_use]
pub fn cos(x: f64) -> f64 {
    sin_cos(x).1
}
