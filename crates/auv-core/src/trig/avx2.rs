//! The batch kernels on four lanes of AVX2: the lane operations the kernels of
//! [`kernels`](super::kernels) are written in, for 256-bit registers, and the kernels
//! instantiated on them. A mask is a vector whose set lanes are all ones.

use core::arch::x86_64::{
    __m256d, __m256i, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm_cvtsd_f64, _mm_unpackhi_pd,
    _mm256_add_epi64, _mm256_add_pd, _mm256_and_pd, _mm256_and_si256, _mm256_andnot_pd,
    _mm256_andnot_si256, _mm256_blendv_pd, _mm256_castpd_si256, _mm256_castpd256_pd128,
    _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_cmpeq_epi64, _mm256_cmpgt_epi64, _mm256_div_pd,
    _mm256_extractf128_pd, _mm256_min_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_set1_epi64x,
    _mm256_set1_pd, _mm256_setr_pd, _mm256_slli_epi64, _mm256_srli_epi64, _mm256_sub_epi64,
    _mm256_sub_pd, _mm256_xor_pd,
};

/// The number of lanes.
const N: usize = 4;
/// Doubles.
type V = __m256d;
/// 64-bit integers.
type I = __m256i;
/// Flags.
type M = __m256d;

#[target_feature(enable = "avx2")]
fn splat(x: f64) -> V {
    _mm256_set1_pd(x)
}

#[target_feature(enable = "avx2")]
fn splat_int(x: u64) -> I {
    _mm256_set1_epi64x(x.cast_signed())
}

#[target_feature(enable = "avx2")]
fn load(x: [f64; N]) -> V {
    _mm256_setr_pd(x[0], x[1], x[2], x[3])
}

#[target_feature(enable = "avx2")]
pub(super) fn lanes(v: V) -> [f64; N] {
    let lo = _mm256_castpd256_pd128(v);
    let hi = _mm256_extractf128_pd::<1>(v);
    [
        _mm_cvtsd_f64(lo),
        _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
        _mm_cvtsd_f64(hi),
        _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
    ]
}

#[target_feature(enable = "avx2")]
fn add(a: V, b: V) -> V {
    _mm256_add_pd(a, b)
}

#[target_feature(enable = "avx2")]
fn sub(a: V, b: V) -> V {
    _mm256_sub_pd(a, b)
}

#[target_feature(enable = "avx2")]
fn mul(a: V, b: V) -> V {
    _mm256_mul_pd(a, b)
}

#[target_feature(enable = "avx2")]
fn div(a: V, b: V) -> V {
    _mm256_div_pd(a, b)
}

/// `a < b ? a : b` (`b` where `a` is NaN).
#[target_feature(enable = "avx2")]
fn min(a: V, b: V) -> V {
    _mm256_min_pd(a, b)
}

/// The sign bits of `a`.
#[target_feature(enable = "avx2")]
fn sign(a: V) -> I {
    _mm256_castpd_si256(_mm256_and_pd(a, splat(-0.0)))
}

/// `|a|`.
#[target_feature(enable = "avx2")]
fn abs(a: V) -> V {
    _mm256_andnot_pd(splat(-0.0), a)
}

/// The bits of `a` exclusive-or `bits`.
#[target_feature(enable = "avx2")]
fn xor(a: V, bits: I) -> V {
    _mm256_xor_pd(a, _mm256_castsi256_pd(bits))
}

/// `a < b` (false for NaN).
#[target_feature(enable = "avx2")]
fn lt(a: V, b: V) -> M {
    _mm256_cmp_pd::<_CMP_LT_OQ>(a, b)
}

/// `a ≤ b` (false for NaN).
#[target_feature(enable = "avx2")]
fn le(a: V, b: V) -> M {
    _mm256_cmp_pd::<_CMP_LE_OQ>(a, b)
}

/// Whether `a` is NaN.
#[target_feature(enable = "avx2")]
fn is_nan(a: V) -> M {
    _mm256_cmp_pd::<_CMP_UNORD_Q>(a, a)
}

/// `b` in the lanes of `m`, `a` in the others.
#[target_feature(enable = "avx2")]
fn select(m: M, a: V, b: V) -> V {
    _mm256_blendv_pd(a, b, m)
}

/// `a` and `b`.
#[target_feature(enable = "avx2")]
fn and(a: M, b: M) -> M {
    _mm256_and_pd(a, b)
}

/// `a` and not `b`.
#[target_feature(enable = "avx2")]
fn and_not(a: M, b: M) -> M {
    _mm256_andnot_pd(b, a)
}

/// Bit `i` of the result is lane `i` of `m`.
#[target_feature(enable = "avx2")]
fn bitmask(m: M) -> u32 {
    _mm256_movemask_pd(m).cast_unsigned()
}

/// The biased exponents of `a`.
#[target_feature(enable = "avx2")]
fn exponent(a: V) -> I {
    _mm256_and_si256(
        _mm256_srli_epi64::<52>(_mm256_castpd_si256(a)),
        splat_int(0x7ff),
    )
}

/// `a − b > d`.
#[target_feature(enable = "avx2")]
fn exceeds(a: I, b: I, d: u64) -> M {
    _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_sub_epi64(a, b), splat_int(d)))
}

/// `a` and `b`, zero in the lanes of `m`.
#[target_feature(enable = "avx2")]
fn and_unless(m: M, a: I, b: u64) -> I {
    _mm256_andnot_si256(_mm256_castpd_si256(m), _mm256_and_si256(a, splat_int(b)))
}

/// The bits of `a`.
#[target_feature(enable = "avx2")]
fn bits(a: V) -> I {
    _mm256_castpd_si256(a)
}

/// Whether bit 0 of `a` is set.
#[target_feature(enable = "avx2")]
fn odd(a: I) -> M {
    let one = splat_int(1);
    _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(a, one), one))
}

/// Bit 1 of `a` as the sign bit.
#[target_feature(enable = "avx2")]
fn bit1_as_sign(a: I) -> I {
    _mm256_slli_epi64::<63>(_mm256_srli_epi64::<1>(a))
}

#[target_feature(enable = "avx2")]
fn add_int(a: I, b: u64) -> I {
    _mm256_add_epi64(a, splat_int(b))
}

super::kernels::kernels!("avx2");

/// [`sin_cos4`](super::sin_cos4): one pass of the four-lane kernel, the arguments in
/// registers.
#[target_feature(enable = "avx2")]
pub(super) fn sin_cos4(a: f64, b: f64, c: f64, d: f64) -> ([f64; 4], [f64; 4]) {
    sin_cos_lanes::<1>([a, b, c, d])
}
