//! The batch kernels on eight lanes of AVX-512 (its foundation, `avx512f`): the lane
//! operations the kernels of [`kernels`](super::kernels) are written in, for 512-bit
//! registers, and the kernels instantiated on them. A mask is a mask register, one bit a lane.
//! The foundation has no logical operations on doubles: those go through the integer ones.

use core::arch::x86_64::{
    __m512d, __m512i, __mmask8, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm512_add_epi64,
    _mm512_add_pd, _mm512_and_si512, _mm512_andnot_si512, _mm512_castpd_si512,
    _mm512_castpd512_pd256, _mm512_castsi512_pd, _mm512_cmp_pd_mask, _mm512_cmpgt_epi64_mask,
    _mm512_div_pd, _mm512_extractf64x4_pd, _mm512_mask_blend_pd, _mm512_maskz_and_epi64,
    _mm512_min_pd, _mm512_mul_pd, _mm512_set1_epi64, _mm512_set1_pd, _mm512_setr_pd,
    _mm512_slli_epi64, _mm512_srli_epi64, _mm512_sub_epi64, _mm512_sub_pd, _mm512_test_epi64_mask,
    _mm512_xor_si512,
};

/// The number of lanes.
const N: usize = 8;
/// Doubles.
type V = __m512d;
/// 64-bit integers.
type I = __m512i;
/// Flags.
type M = __mmask8;

#[target_feature(enable = "avx512f")]
fn splat(x: f64) -> V {
    _mm512_set1_pd(x)
}

#[target_feature(enable = "avx512f")]
fn splat_int(x: u64) -> I {
    _mm512_set1_epi64(x.cast_signed())
}

#[target_feature(enable = "avx512f")]
fn load(x: [f64; N]) -> V {
    _mm512_setr_pd(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7])
}

#[target_feature(enable = "avx512f")]
fn lanes(v: V) -> [f64; N] {
    let [a, b, c, d] = super::avx2::lanes(_mm512_castpd512_pd256(v));
    let [e, f, g, h] = super::avx2::lanes(_mm512_extractf64x4_pd::<1>(v));
    [a, b, c, d, e, f, g, h]
}

#[target_feature(enable = "avx512f")]
fn add(a: V, b: V) -> V {
    _mm512_add_pd(a, b)
}

#[target_feature(enable = "avx512f")]
fn sub(a: V, b: V) -> V {
    _mm512_sub_pd(a, b)
}

#[target_feature(enable = "avx512f")]
fn mul(a: V, b: V) -> V {
    _mm512_mul_pd(a, b)
}

#[target_feature(enable = "avx512f")]
fn div(a: V, b: V) -> V {
    _mm512_div_pd(a, b)
}

/// `a < b ? a : b` (`b` where `a` is NaN).
#[target_feature(enable = "avx512f")]
fn min(a: V, b: V) -> V {
    _mm512_min_pd(a, b)
}

/// The sign bits of `a`.
#[target_feature(enable = "avx512f")]
fn sign(a: V) -> I {
    _mm512_and_si512(bits(a), splat_int(1 << 63))
}

/// `|a|`.
#[target_feature(enable = "avx512f")]
fn abs(a: V) -> V {
    _mm512_castsi512_pd(_mm512_andnot_si512(splat_int(1 << 63), bits(a)))
}

/// The bits of `a` exclusive-or `bits`.
#[target_feature(enable = "avx512f")]
fn xor(a: V, b: I) -> V {
    _mm512_castsi512_pd(_mm512_xor_si512(bits(a), b))
}

/// `a < b` (false for NaN).
#[target_feature(enable = "avx512f")]
fn lt(a: V, b: V) -> M {
    _mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, b)
}

/// `a ≤ b` (false for NaN).
#[target_feature(enable = "avx512f")]
fn le(a: V, b: V) -> M {
    _mm512_cmp_pd_mask::<_CMP_LE_OQ>(a, b)
}

/// Whether `a` is NaN.
#[target_feature(enable = "avx512f")]
fn is_nan(a: V) -> M {
    _mm512_cmp_pd_mask::<_CMP_UNORD_Q>(a, a)
}

/// `b` in the lanes of `m`, `a` in the others.
#[target_feature(enable = "avx512f")]
fn select(m: M, a: V, b: V) -> V {
    _mm512_mask_blend_pd(m, a, b)
}

/// `a` and `b`.
#[target_feature(enable = "avx512f")]
fn and(a: M, b: M) -> M {
    a & b
}

/// `a` and not `b`.
#[target_feature(enable = "avx512f")]
fn and_not(a: M, b: M) -> M {
    a & !b
}

/// Bit `i` of the result is lane `i` of `m`.
#[target_feature(enable = "avx512f")]
fn bitmask(m: M) -> u32 {
    u32::from(m)
}

/// The biased exponents of `a`.
#[target_feature(enable = "avx512f")]
fn exponent(a: V) -> I {
    _mm512_and_si512(_mm512_srli_epi64::<52>(bits(a)), splat_int(0x7ff))
}

/// `a − b > d`.
#[target_feature(enable = "avx512f")]
fn exceeds(a: I, b: I, d: u64) -> M {
    _mm512_cmpgt_epi64_mask(_mm512_sub_epi64(a, b), splat_int(d))
}

/// `a` and `b`, zero in the lanes of `m`.
#[target_feature(enable = "avx512f")]
fn and_unless(m: M, a: I, b: u64) -> I {
    _mm512_maskz_and_epi64(!m, a, splat_int(b))
}

/// The bits of `a`.
#[target_feature(enable = "avx512f")]
fn bits(a: V) -> I {
    _mm512_castpd_si512(a)
}

/// Whether bit 0 of `a` is set.
#[target_feature(enable = "avx512f")]
fn odd(a: I) -> M {
    _mm512_test_epi64_mask(a, splat_int(1))
}

/// Bit 1 of `a` as the sign bit.
#[target_feature(enable = "avx512f")]
fn bit1_as_sign(a: I) -> I {
    _mm512_slli_epi64::<63>(_mm512_srli_epi64::<1>(a))
}

#[target_feature(enable = "avx512f")]
fn add_int(a: I, b: u64) -> I {
    _mm512_add_epi64(a, splat_int(b))
}

super::kernels::kernels!("avx512f");
