//! The scalar arctangent: fdlibm's `atan` as written in musl.

/// fdlibm `atan(0.5)`, `atan(1)`, `atan(1.5)`, `atan(∞)`: high parts.
pub(super) const ATAN_HI: [f64; 4] = [
    f64::from_bits(0x3FDD_AC67_0561_BB4F),
    f64::from_bits(0x3FE9_21FB_5444_2D18),
    f64::from_bits(0x3FEF_730B_D281_F69B),
    f64::from_bits(0x3FF9_21FB_5444_2D18),
];
/// The low parts of [`ATAN_HI`].
pub(super) const ATAN_LO: [f64; 4] = [
    f64::from_bits(0x3C7A_2B7F_222F_65E2),
    f64::from_bits(0x3C81_A626_3314_5C07),
    f64::from_bits(0x3C70_0788_7AF0_CBBD),
    f64::from_bits(0x3C91_A626_3314_5C07),
];
/// fdlibm's coefficients of atan on the reduced interval.
pub(super) const AT: [f64; 11] = [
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
pub(super) const ATAN_HUGE: u32 = 0x4410_0000;
pub(super) const ATAN_BOUND_0: u32 = 0x3FDC_0000;
pub(super) const ATAN_TINY: u32 = 0x3E40_0000;
pub(super) const ATAN_BOUND_1: u32 = 0x3FE6_0000;
pub(super) const ATAN_BOUND_2: u32 = 0x3FF3_0000;
pub(super) const ATAN_BOUND_3: u32 = 0x4003_8000;

/// `x·(s₁ + s₂)`, with `s₁` and `s₂` the odd and even parts of fdlibm's atan polynomial at
/// the reduced `x`.
#[inline(always)]
fn atan_poly(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    x * (s1 + s2)
}

/// `atan x` within 1 ulp (fdlibm's `atan` as written in musl; see the
/// [module documentation](super) for the licence).
///
/// `atan(±0) = ±0`, `atan(±∞) = ±π/2`, `atan(NaN)` is NaN. [`atan_slice`](super::atan_slice)
/// evaluates many at once, bit for bit equal to this.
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
        return x - atan_poly(x);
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
    let z = ATAN_HI[id] - ((atan_poly(r) - ATAN_LO[id]) - r);
    if negative { -z } else { z }
}
