//! Sine and cosine of an `f64` together, to within 1 ulp, several times faster than the
//! platform's `sin_cos`; the arctangent to within 1 ulp; and both over many arguments at once.
//!
//! The hot paths of the closed loop — the chained form's half angles (eq. 3.23), the input
//! map (3.25), the reference trajectories (4.7) and the terminal events — spend most of their
//! time in `sin_cos`. glibc's `sincos` costs ≈ 20–28 ns on this project's machines, much of it
//! in saving and restoring the floating-point environment; [`sin_cos`] here costs a few ns.
//!
//! # Method
//! The fdlibm algorithm as written in musl (`__rem_pio2`, `__sin`, `__cos`; fdlibm is
//! © Sun Microsystems, "Permission to use, copy, modify, and distribute this software is
//! freely granted, provided that this notice is preserved"; musl is MIT-licensed):
//!
//! 1. Reduce `x = n·π/2 + r`, `|r| ≤ π/4`, with `n = round(2x/π)` and π/2 split into three
//!    33-bit parts plus tails (Cody–Waite), so that `r = y₀ + y₁` is exact to 118 bits or
//!    more for `|x| < 2²⁰·π/2` (≈ 1.6·10⁶). Larger arguments, infinities and NaN go to the
//!    standard library (Payne–Hanek reduction there).
//! 2. Evaluate the minimax polynomials of sin and cos on `[−π/4, π/4]` (error < 2⁻⁵⁸ relative)
//!    with the tail `y₁` as a first-order correction.
//! 3. Swap and negate by the quadrant `n mod 4`.
//!
//! The error is below 1 ulp (fdlibm's bound), so the result differs from a correctly rounded
//! one by at most 1 ulp and from glibc's by at most 2; the tests check ≤ 2 ulp against the
//! standard library on millions of arguments, the signs of zeros, and every special value.
//! Results are deterministic (no FMA contraction: plain `*` and `+` in a fixed order), and
//! identical on every platform.
//!
//! [`atan`] is fdlibm's as well (the same licence), about as fast as glibc's: it is here so
//! that [`atan_slice`] can equal it bit for bit (the inverse chained map takes three).
//!
//! # Four or eight at a time
//! [`sin_cos_slice`] and [`atan_slice`] evaluate many arguments at once. On x86-64 CPUs with
//! AVX2 (detected at run time) they run the same operations on four lanes of a 256-bit
//! register, and on CPUs with AVX-512 on eight lanes of a 512-bit register, branch free, so
//! every lane is bit for bit the scalar result (tested on every boundary of the scalar code,
//! in every binade for the arctangent, and on random doubles, for each kernel). The four-lane
//! arctangent merges some of the scalar code's branches into fewer selections, which give the
//! same bits. This pays where many independent angles wait, as in a batch of states: `sin_cos_slice` costs about half of the scalar loop
//! per angle on four lanes (`cargo bench --bench kinematics -- sin_cos_x64`), and eight lanes
//! a third less again (760 → 510 ns for that bench's 64 angles on an AVX-512 Skylake; the
//! arctangent 853 → 456 ns, and the batch inverse chained map 18 % less a row;
//! docs/benchmarks.md). Inside one right-hand side the three half angles of a state in one
//! four-lane call gain little over three scalar calls, which the processor already overlaps:
//! no gain while the four-lane kernel always reduced its arguments, 1.5–2 % of a book-4.3
//! integration since it skips the reduction for small lanes (docs/benchmarks.md), and 2–3 %
//! more since [`sin_cos4`] takes them in registers instead of an array that was just stored.

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;

/// `2/π`
const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
/// First 33 bits of π/2.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// π/2 − `PIO2_1`.
const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
/// Second 33 bits of π/2.
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// π/2 − `PIO2_1` − `PIO2_2`.
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
/// Third 33 bits of π/2.
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
/// π/2 − `PIO2_1` − `PIO2_2` − `PIO2_3`.
const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
/// Adding and subtracting 1.5·2⁵² rounds to the nearest integer.
const TO_INT: f64 = 1.5 / f64::EPSILON;

/// High word of π/4 (`|x| ≤ π/4` needs no reduction).
const PIO4_HIGH: u32 = 0x3FE9_21FB;
/// High word of 2⁻²⁷·√2: below it, `sin x = x` and `cos x = 1` to rounding.
const TINY_HIGH: u32 = 0x3E46_A09E;
/// High word of 2²⁰·π/2: the medium-range reduction is exact below it.
const MEDIUM_HIGH: u32 = 0x4139_21FB;

/// fdlibm: -1.66666666666666324348e-01
const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
/// fdlibm: 8.33333333332248946124e-03
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
/// fdlibm: -1.98412698298579493134e-04
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
/// fdlibm: 2.75573137070700676789e-06
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
/// fdlibm: -2.50507602534068634195e-08
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
/// fdlibm: 1.58969099521155010221e-10
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);

/// fdlibm: 4.16666666666666019037e-02
const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
/// fdlibm: -1.38888888888741095749e-03
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
/// fdlibm: 2.48015872894767294178e-05
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
/// fdlibm: -2.75573143513906633035e-07
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
/// fdlibm: 2.08757232129817482790e-09
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
/// fdlibm: -1.13596475577881948265e-11
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);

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
    let mut r = x - f * PIO2_1;
    // First round, good to 85 bits.
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = (high >> 20) as i32;
    if ex - exponent(y0) > 16 {
        // Second round, good to 118 bits (the cancellation was large).
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // Third round, good to 151 bits: covers every double below 2²⁰·π/2.
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    (n, y0, y1)
}

/// `(sin x, cos x)`, each within 1 ulp; see the [module documentation](self).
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
    // Quadrant n mod 4 without branches (unpredictable along a trajectory through several
    // quadrants): swap on odd n, then flip the sine's sign for n = 2, 3 and the cosine's for
    // n = 1, 2.
    // (n mod 4 in two's complement: the low two bits, for negative n too.)
    let n = n.cast_unsigned() & 3;
    let (s, c) = if n & 1 == 0 { (s, c) } else { (c, s) };
    let sign_s = u64::from(n >> 1) << 63;
    let sign_c = u64::from(((n + 1) >> 1) & 1) << 63;
    (
        f64::from_bits(s.to_bits() ^ sign_s),
        f64::from_bits(c.to_bits() ^ sign_c),
    )
}

/// `(sin xᵢ, cos xᵢ)` of every element of `x`, into `s` and `c`, each bit for bit
/// [`sin_cos`] of it.
///
/// On x86-64 CPUs with AVX-512 (detected at run time) eight elements at a time are evaluated
/// together in 512-bit registers, on CPUs with AVX2 four in 256-bit registers, at about a
/// quarter and half the cost per element of the scalar loop; elsewhere it is that loop.
/// Either way the results are the same.
///
/// ```
/// let x = [0.1, -2.0, 3e5, f64::NAN, 7.0];
/// let (mut s, mut c) = ([0.0; 5], [0.0; 5]);
/// auv_core::trig::sin_cos_slice(&x, &mut s, &mut c);
/// assert_eq!((s[1], c[1]), auv_core::trig::sin_cos(-2.0));
/// assert!(s[3].is_nan() && c[3].is_nan());
/// ```
///
/// # Panics
/// If `s` or `c` is shorter than `x`.
pub fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    sin_cos_slice_up_to(Lanes::Eight, x, s, c);
}

/// How many lanes a batch kernel may take at once (the slices take the widest the CPU has).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
enum Lanes {
    /// One element at a time: the scalar function.
    #[cfg_attr(not(test), allow(dead_code))]
    One,
    /// Four, on AVX2.
    Four,
    /// Eight, on AVX-512 (its foundation, `avx512f`).
    Eight,
}

/// [`sin_cos_slice`] by the widest kernel of at most `widest` lanes that the CPU has (the
/// tests run each).
fn sin_cos_slice_up_to(widest: Lanes, x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let (s, c) = (&mut s[..x.len()], &mut c[..x.len()]);
    #[cfg(target_arch = "x86_64")]
    {
        if widest >= Lanes::Eight && std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: `avx512::sin_cos_slice` needs AVX-512F (and AVX2, which it implies) and
            // nothing else; the CPU has it (checked just above). One of the workspace's six
            // `unsafe` blocks (see `unsafe_code` in the workspace's Cargo.toml).
            #[allow(unsafe_code)]
            return unsafe { avx512::sin_cos_slice(x, s, c) };
        }
        if widest >= Lanes::Four && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `avx2::sin_cos_slice` needs AVX2 and nothing else; the CPU has it
            // (checked just above).
            #[allow(unsafe_code)]
            return unsafe { avx2::sin_cos_slice(x, s, c) };
        }
    }
    let _ = widest;
    for ((&x, s), c) in x.iter().zip(s).zip(c) {
        (*s, *c) = sin_cos(x);
    }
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

/// fdlibm `atan(0.5)`, `atan(1)`, `atan(1.5)`, `atan(∞)`: high parts.
const ATAN_HI: [f64; 4] = [
    f64::from_bits(0x3FDD_AC67_0561_BB4F),
    f64::from_bits(0x3FE9_21FB_5444_2D18),
    f64::from_bits(0x3FEF_730B_D281_F69B),
    f64::from_bits(0x3FF9_21FB_5444_2D18),
];
/// The low parts of [`ATAN_HI`].
const ATAN_LO: [f64; 4] = [
    f64::from_bits(0x3C7A_2B7F_222F_65E2),
    f64::from_bits(0x3C81_A626_3314_5C07),
    f64::from_bits(0x3C70_0788_7AF0_CBBD),
    f64::from_bits(0x3C91_A626_3314_5C07),
];
/// fdlibm's coefficients of atan on the reduced interval.
const AT: [f64; 11] = [
    f64::from_bits(0x3FD5_5555_5555_550D),
    f64::from_bits(0xBFC9_9999_9998_EBC4),
    f64::from_bits(0x3FC2_4924_9200_83FF),
    f64::from_bits(0xBFBC_71C6_FE23_1671),
    f64::from_bits(0x3FB7_45CD_C54C_206E),
    f64::from_bits(0xBFB3_B0F2_AF74_9A6D),
    f64::from_bits(0x3FB1_0D66_A0D0_3D51),
    f64::from_bits(0xBFAD_DE2D_52DE_FD9A),
    f64::from_bits(0x3FA9_7B4B_2476_0DEB),
    f64::from_bits(0xBFA2_B444_2C6A_6C2F),
    f64::from_bits(0x3F90_AD3A_E322_DA11),
];
/// High words of the bounds of atan's reduction intervals: 2⁶⁶, 0.4375, 2⁻²⁷, 0.6875, 1.1875,
/// 2.4375.
const ATAN_HUGE: u32 = 0x4410_0000;
const ATAN_BOUND_0: u32 = 0x3FDC_0000;
const ATAN_TINY: u32 = 0x3E40_0000;
const ATAN_BOUND_1: u32 = 0x3FE6_0000;
const ATAN_BOUND_2: u32 = 0x3FF3_0000;
const ATAN_BOUND_3: u32 = 0x4003_8000;

/// The odd and even parts `(s₁, s₂)` of fdlibm's atan polynomial at the reduced `x`.
#[inline(always)]
fn atan_poly(x: f64) -> (f64, f64) {
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    (s1, s2)
}

/// `atan x` within 1 ulp (fdlibm's `atan` as written in musl; see the
/// [module documentation](self) for the licence).
///
/// `atan(±0) = ±0`, `atan(±∞) = ±π/2`, `atan(NaN)` is NaN. [`atan_slice`] evaluates many at
/// once, bit for bit equal to this.
///
/// ```
/// let a = auv_core::trig::atan(0.5);
/// assert!((a - 0.5f64.atan()).abs() <= f64::EPSILON * a);
/// ```
#[inline]
#[must_use]
pub fn atan(x: f64) -> f64 {
    #[allow(clippy::cast_possible_truncation)]
    let high = (x.to_bits() >> 32) as u32;
    let negative = high >> 31 != 0;
    let ix = high & 0x7fff_ffff;
    if ix >= ATAN_HUGE {
        if x.is_nan() {
            return x;
        }
        return if negative { -ATAN_HI[3] } else { ATAN_HI[3] };
    }
    let (id, r) = if ix < ATAN_BOUND_0 {
        if ix < ATAN_TINY {
            return x;
        }
        let (s1, s2) = atan_poly(x);
        return x - x * (s1 + s2);
    } else {
        let a = x.abs();
        if ix < ATAN_BOUND_2 {
            if ix < ATAN_BOUND_1 {
                (0, (2.0 * a - 1.0) / (2.0 + a))
            } else {
                (1, (a - 1.0) / (a + 1.0))
            }
        } else if ix < ATAN_BOUND_3 {
            (2, (a - 1.5) / (1.0 + 1.5 * a))
        } else {
            (3, -1.0 / a)
        }
    };
    let (s1, s2) = atan_poly(r);
    let z = ATAN_HI[id] - ((r * (s1 + s2) - ATAN_LO[id]) - r);
    if negative { -z } else { z }
}

/// `(sin, cos)` of four values, each bit for bit [`sin_cos`] of its argument: on AVX2 one
/// pass of the four-lane kernel of [`sin_cos_slice`], with the arguments in registers.
///
/// For a few values that were just computed, as the half angles of one state: through
/// [`sin_cos_slice`] they would be stored to an array that the kernel loads at once, and that
/// load waits until the separate stores have landed (a failed store-to-load forward, ≈ 2.5 %
/// of a book-4.3 integration, whose right-hand side takes the half angles every time).
///
/// ```
/// let (s, c) = auv_core::trig::sin_cos4(0.1, -2.0, 3e5, 0.0);
/// assert_eq!((s[1], c[1]), auv_core::trig::sin_cos(-2.0));
/// assert_eq!((s[3], c[3]), (0.0, 1.0));
/// ```
#[inline]
#[must_use]
pub fn sin_cos4(a: f64, b: f64, c: f64, d: f64) -> ([f64; 4], [f64; 4]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: as in `sin_cos_slice`.
        #[allow(unsafe_code)]
        return unsafe { avx2::sin_cos4(a, b, c, d) };
    }
    let [(s0, c0), (s1, c1), (s2, c2), (s3, c3)] = [a, b, c, d].map(sin_cos);
    ([s0, s1, s2, s3], [c0, c1, c2, c3])
}

/// `atan xᵢ` of every element of `x`, into `out`: the batch form of [`atan`], each element
/// bit for bit equal to it (eight lanes of AVX-512 or four of AVX2 at a time where the CPU
/// has them, as [`sin_cos_slice`]).
///
/// # Panics
/// If `out` is shorter than `x`.
pub fn atan_slice(x: &[f64], out: &mut [f64]) {
    atan_slice_up_to(Lanes::Eight, x, out);
}

/// [`atan_slice`] by the widest kernel of at most `widest` lanes that the CPU has.
fn atan_slice_up_to(widest: Lanes, x: &[f64], out: &mut [f64]) {
    let out = &mut out[..x.len()];
    #[cfg(target_arch = "x86_64")]
    {
        if widest >= Lanes::Eight && std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: as in `sin_cos_slice_up_to`.
            #[allow(unsafe_code)]
            return unsafe { avx512::atan_slice(x, out) };
        }
        if widest >= Lanes::Four && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: as in `sin_cos_slice_up_to`.
            #[allow(unsafe_code)]
            return unsafe { avx2::atan_slice(x, out) };
        }
    }
    let _ = widest;
    for (&x, y) in x.iter().zip(out) {
        *y = atan(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Distance in units in the last place between two doubles of the same sign (or zero).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |x: f64| {
            let b = x.to_bits() as i64;
            if b < 0 { i64::MIN - b } else { b }
        };
        key(a).abs_diff(key(b))
    }

    fn check(x: f64) {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        assert!(ulps(s, s0) <= 2, "sin({x:e}) = {s:e}, std {s0:e}");
        assert!(ulps(c, c0) <= 2, "cos({x:e}) = {c:e}, std {c0:e}");
    }

    #[test]
    fn special_values() {
        let (s, c) = sin_cos(0.0);
        assert_eq!((s.to_bits(), c), (0.0f64.to_bits(), 1.0));
        let (s, c) = sin_cos(-0.0);
        assert_eq!((s.to_bits(), c), ((-0.0f64).to_bits(), 1.0));
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
        for x in [
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            1e-300,
            1e-9,
            f64::MAX,
            -f64::MAX,
            1e300,
        ] {
            check(x);
        }
    }

    #[test]
    fn quadrant_boundaries_and_multiples_of_half_pi() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        for k in -5000i32..=5000 {
            let x = f64::from(k) * FRAC_PI_2;
            for d in [-3i64, -2, -1, 0, 1, 2, 3] {
                let y = f64::from_bits((x.to_bits() as i64 + d) as u64);
                check(y);
                check(y + FRAC_PI_4);
            }
        }
        // Near multiples of π/2 at the top of the medium range (large cancellation: the
        // second and third rounds of the reduction).
        for k in [1e5, 3e5, 6e5, 1e6] {
            let n = (k / FRAC_PI_2).round();
            check(n * FRAC_PI_2);
        }
    }

    #[test]
    fn reduction_is_exact_where_cancellation_is_worst() {
        // The doubles nearest to multiples of π/2 are where the reduced argument is smallest
        // and the cancellation of the reduction largest: check every multiple up to
        // 10⁶·π/2 (most of the medium range).
        use std::f64::consts::FRAC_PI_2;
        let mut k = 1.0f64;
        while k < 1.0e6 {
            check(k * FRAC_PI_2);
            k += 1.0;
        }
    }

    #[test]
    fn range_boundary() {
        let edge = f64::from_bits(u64::from(MEDIUM_HIGH) << 32);
        for d in -4i64..=4 {
            let x = f64::from_bits((edge.to_bits() as i64 + d) as u64);
            check(x);
            check(-x);
        }
        let quarter = f64::from_bits(u64::from(PIO4_HIGH) << 32 | 0xffff_ffff);
        check(quarter);
        check(f64::from_bits(quarter.to_bits() + 1));
        let tiny = f64::from_bits(u64::from(TINY_HIGH) << 32);
        check(tiny);
        check(f64::from_bits(tiny.to_bits() - 1));
    }

    /// Zeros, non-finite values, the ends of the doubles and the subnormals.
    const SPECIAL: [f64; 12] = [
        0.0,
        -0.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        1e-300,
        -1e300,
        f64::MAX,
        -f64::MAX,
    ];

    /// Every kernel of the slices, narrowest first (on a CPU without a kernel's instructions
    /// that entry runs the next narrower one).
    const KERNELS: [Lanes; 3] = [Lanes::One, Lanes::Four, Lanes::Eight];

    /// Every element of [`sin_cos_slice`] by each kernel, and of [`sin_cos4`] of each group of
    /// four, is bit for bit [`sin_cos`] of it (NaN: both NaN).
    fn check_lanes(x: &[f64]) {
        for kernel in KERNELS {
            let (mut s, mut c) = (vec![0.0; x.len()], vec![0.0; x.len()]);
            sin_cos_slice_up_to(kernel, x, &mut s, &mut c);
            check_each(x, &s, &c);
        }
        for x in x.chunks_exact(4) {
            let (s, c) = sin_cos4(x[0], x[1], x[2], x[3]);
            check_each(x, &s, &c);
        }
    }

    fn check_each(x: &[f64], s: &[f64], c: &[f64]) {
        for i in 0..x.len() {
            let (s0, c0) = sin_cos(x[i]);
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
            assert!(
                same(s[i], s0),
                "sin lane {i} of {x:?}: {:e} against {s0:e}",
                s[i]
            );
            assert!(
                same(c[i], c0),
                "cos lane {i} of {x:?}: {:e} against {c0:e}",
                c[i]
            );
        }
    }

    #[test]
    fn the_lanes_equal_the_scalar_at_every_boundary() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
        let mut special = SPECIAL.to_vec();
        for high in [PIO4_HIGH, TINY_HIGH, MEDIUM_HIGH] {
            let edge = f64::from_bits(u64::from(high) << 32);
            for d in -3i64..=3 {
                for base in [edge, f64::from_bits(u64::from(high) << 32 | 0xffff_ffff)] {
                    let y = f64::from_bits((base.to_bits() as i64 + d) as u64);
                    special.extend([y, -y]);
                }
            }
        }
        for k in -2000i32..=2000 {
            let x = f64::from(k) * FRAC_PI_2;
            for d in [-1i64, 0, 1] {
                let y = f64::from_bits((x.to_bits() as i64 + d) as u64);
                special.extend([y, y + FRAC_PI_4]);
            }
        }
        for k in [1e5, 3e5, 6e5, 1e6] {
            special.push((k / FRAC_PI_2).round() * FRAC_PI_2);
        }
        // Each value in each lane of four and of eight, beside values of the other paths, and
        // beside values below π/4 only (four or eight of them take the path without
        // reduction).
        let others = [
            [0.3, 1e-10, 2.5e5, f64::NAN, -3.0, 1e-300, 7e5, -0.0],
            [0.3, 1e-10, -0.7, -0.0, 0.5, -1e-9, 0.78, 1e-300],
        ];
        for others in others {
            for &x in &special {
                for lane in 0..8 {
                    let mut v = others;
                    v[lane] = x;
                    check_lanes(&v);
                }
            }
        }
        // Where the cancellation is worst, eight multiples of π/2 at a time.
        let mut k = 1.0f64;
        while k < 1.0e6 {
            let v: [f64; 8] = core::array::from_fn(|i| {
                let m = k + i as f64;
                if i % 3 == 2 { -m } else { m }
            });
            check_lanes(&v.map(|k| k * FRAC_PI_2));
            k += 8.0;
        }
    }

    /// `atan` within 2 ulp of the standard library's (glibc's is correctly rounded in
    /// practice, fdlibm's within 1 ulp of the truth); NaN for NaN.
    fn check_atan(x: f64) {
        let (a, a0) = (atan(x), x.atan());
        if x.is_nan() {
            assert!(a.is_nan(), "atan(NaN) = {a}");
        } else {
            assert!(ulps(a, a0) <= 2, "atan({x:e}) = {a:e}, std {a0:e}");
        }
    }

    /// Every element of [`atan_slice`] by each kernel is bit for bit [`atan`] of it (NaN: both
    /// NaN).
    fn check_atan_slice(x: &[f64]) {
        for kernel in KERNELS {
            let mut y = vec![0.0; x.len()];
            atan_slice_up_to(kernel, x, &mut y);
            for (&x, &y) in x.iter().zip(&y) {
                let a = atan(x);
                assert!(
                    a.to_bits() == y.to_bits() || (a.is_nan() && y.is_nan()),
                    "atan_slice ({kernel:?}) at {x:e}: {y:e} against {a:e}"
                );
            }
        }
    }

    #[test]
    fn atan_at_every_interval_boundary_and_special_value() {
        let mut xs = SPECIAL.to_vec();
        xs.extend([1.0, -1.0, 0.5, 1.5]);
        for high in [
            ATAN_HUGE,
            ATAN_BOUND_0,
            ATAN_TINY,
            ATAN_BOUND_1,
            ATAN_BOUND_2,
            ATAN_BOUND_3,
        ] {
            let edge = f64::from_bits(u64::from(high) << 32);
            for d in -3i64..=3 {
                let y = f64::from_bits((edge.to_bits() as i64 + d) as u64);
                xs.extend([y, -y]);
            }
        }
        for &x in &xs {
            check_atan(x);
        }
        // Each value in each lane of a group of eight (two of four), and tails of one to
        // seven.
        let others = [0.3, 1e-10, 2.0, f64::NAN, -0.6, 1.3, -1e300, 0.45];
        for &x in &xs {
            for lane in 0..8 {
                let mut v = others;
                v[lane] = x;
                check_atan_slice(&v);
            }
        }
        check_atan_slice(&xs);
        for n in 0..8 {
            check_atan_slice(&xs[..n]);
        }
    }

    /// Every binade of the doubles, subnormal to the largest, both signs, with mantissas at
    /// both ends and in between; and NaNs of either sign and several payloads: where the
    /// kernels' selections differ from the scalar code's branches (tiny and huge arguments
    /// take no branch of their own there), every lane must still be its bits.
    #[test]
    fn atan_slice_equals_atan_in_every_binade() {
        let mantissas = [
            0,
            1,
            2,
            0x8_0000_0000_0000,
            0x5_5555_5555_5555,
            0xA_AAAA_AAAA_AAAA,
            0xF_FFFF_FFFF_FFFE,
            0xF_FFFF_FFFF_FFFF,
        ];
        let mut xs = Vec::new();
        for exponent in 0u64..0x7ff {
            for m in mantissas {
                let x = f64::from_bits(exponent << 52 | m);
                xs.extend([x, -x]);
            }
        }
        for payload in [1u64, 0x8_0000_0000_0000, 0xF_FFFF_FFFF_FFFF, 0x1234_5678] {
            let nan = f64::from_bits(0x7ff << 52 | payload);
            xs.extend([nan, -nan, f64::INFINITY, f64::NEG_INFINITY]);
        }
        // The same values again, shifted lane by lane to meet every position of eight lanes.
        for shift in 0..8 {
            check_atan_slice(&xs[shift..]);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn within_two_ulp_of_std_on_angles(x in -20.0f64..20.0) {
            check(x);
        }

        #[test]
        fn within_two_ulp_of_std_on_the_medium_range(x in -2.0e6f64..2.0e6) {
            check(x);
        }

        #[test]
        fn within_two_ulp_of_std_on_any_double(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            if x.is_finite() {
                check(x);
            }
        }

        #[test]
        fn the_lanes_equal_the_scalar_on_any_doubles(bits in any::<[u64; 8]>()) {
            check_lanes(&bits.map(f64::from_bits));
        }

        #[test]
        fn the_lanes_equal_the_scalar_on_angles(
            x in proptest::array::uniform8(-20.0f64..20.0),
            y in proptest::array::uniform8(-2.0e6f64..2.0e6),
            small in proptest::array::uniform8(-0.8f64..0.8),
        ) {
            check_lanes(&x);
            check_lanes(&y);
            check_lanes(&small);
        }

        #[test]
        fn atan_within_two_ulp_of_std(x in -40.0f64..40.0, bits in any::<u64>()) {
            check_atan(x);
            check_atan(f64::from_bits(bits));
        }

        #[test]
        fn atan_slice_equals_atan(
            bits in proptest::collection::vec(any::<u64>(), 0..19),
            x in proptest::collection::vec(-40.0f64..40.0, 0..19),
        ) {
            check_atan_slice(&bits.into_iter().map(f64::from_bits).collect::<Vec<_>>());
            check_atan_slice(&x);
        }

        #[test]
        fn pythagorean_identity(x in -1.0e4f64..1.0e4) {
            let (s, c) = sin_cos(x);
            prop_assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON);
        }
    }
}
