//! [`sin_cos_slice`](super::sin_cos_slice) and [`atan_slice`](super::atan_slice) on four lanes
//! of AVX2: the scalar [`sin_cos`](super::sin_cos) operation for operation, and the scalar
//! [`atan`](super::atan) with some of its branches merged into fewer selections (see `atan4`),
//! so that every lane is bit for bit the scalar result.
//!
//! Branch free: every lane takes the reduction's three rounds, and the per-lane conditions of
//! the scalar code (no reduction below π/4, `(x, 1)` below 2⁻²⁷, a second and third round
//! when the cancellation is large) select among the results. Lanes beyond the medium range
//! (huge, ±∞, NaN) are rare and go to the scalar function one by one. No FMA: `mul` then
//! `add`, in the scalar order.

use core::arch::x86_64::{
    __m256d, __m256i, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm_cvtsd_f64, _mm_unpackhi_pd,
    _mm256_add_epi64, _mm256_add_pd, _mm256_and_pd, _mm256_and_si256, _mm256_andnot_pd,
    _mm256_andnot_si256, _mm256_blendv_pd, _mm256_castpd_si256, _mm256_castpd256_pd128,
    _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_cmpeq_epi64, _mm256_cmpgt_epi64, _mm256_div_pd,
    _mm256_extractf128_pd, _mm256_min_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_set1_epi64x,
    _mm256_set1_pd, _mm256_setr_pd, _mm256_slli_epi64, _mm256_srli_epi64, _mm256_sub_epi64,
    _mm256_sub_pd, _mm256_xor_pd,
};

use super::{
    C1, C2, C3, C4, C5, C6, INV_PIO2, MEDIUM_HIGH, PIO2_1, PIO2_1T, PIO2_2, PIO2_2T, PIO2_3,
    PIO2_3T, PIO4_HIGH, S1, S2, S3, S4, S5, S6, TINY_HIGH, TO_INT,
};

#[target_feature(enable = "avx2")]
fn splat(x: f64) -> __m256d {
    _mm256_set1_pd(x)
}

#[target_feature(enable = "avx2")]
fn add(a: __m256d, b: __m256d) -> __m256d {
    _mm256_add_pd(a, b)
}

#[target_feature(enable = "avx2")]
fn sub(a: __m256d, b: __m256d) -> __m256d {
    _mm256_sub_pd(a, b)
}

#[target_feature(enable = "avx2")]
fn mul(a: __m256d, b: __m256d) -> __m256d {
    _mm256_mul_pd(a, b)
}

/// `kernel_sin` of the scalar code, lane by lane.
#[target_feature(enable = "avx2")]
fn kernel_sin(x: __m256d, y: __m256d) -> __m256d {
    let z = mul(x, x);
    let w = mul(z, z);
    let r = add(
        add(splat(S2), mul(z, add(splat(S3), mul(z, splat(S4))))),
        mul(mul(z, w), add(splat(S5), mul(z, splat(S6)))),
    );
    let v = mul(z, x);
    sub(
        x,
        sub(
            sub(mul(z, sub(mul(splat(0.5), y), mul(v, r))), y),
            mul(v, splat(S1)),
        ),
    )
}

/// `kernel_cos` of the scalar code, lane by lane.
#[target_feature(enable = "avx2")]
fn kernel_cos(x: __m256d, y: __m256d) -> __m256d {
    let z = mul(x, x);
    let w = mul(z, z);
    let r = add(
        mul(z, add(splat(C1), mul(z, add(splat(C2), mul(z, splat(C3)))))),
        mul(
            mul(w, w),
            add(splat(C4), mul(z, add(splat(C5), mul(z, splat(C6))))),
        ),
    );
    let hz = mul(splat(0.5), z);
    let w = sub(splat(1.0), hz);
    add(
        w,
        add(sub(sub(splat(1.0), w), hz), sub(mul(z, r), mul(x, y))),
    )
}

/// Biased exponents of the lanes, as 64-bit integers.
#[target_feature(enable = "avx2")]
fn exponent(x: __m256d) -> __m256i {
    _mm256_and_si256(
        _mm256_srli_epi64::<52>(_mm256_castpd_si256(x)),
        _mm256_set1_epi64x(0x7ff),
    )
}

/// The lanes of `v`.
#[target_feature(enable = "avx2")]
pub(super) fn lanes(v: __m256d) -> [f64; 4] {
    let lo = _mm256_castpd256_pd128(v);
    let hi = _mm256_extractf128_pd::<1>(v);
    [
        _mm_cvtsd_f64(lo),
        _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
        _mm_cvtsd_f64(hi),
        _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
    ]
}

/// One round of the Cody–Waite reduction after the first (`t = r`, `r = t − fP`,
/// `w = fPₜ − ((t − r) − fP)`): returns `(r, w)`.
#[target_feature(enable = "avx2")]
fn next_round(f: __m256d, r: __m256d, part: f64, tail: f64) -> (__m256d, __m256d) {
    let t = r;
    let w = mul(f, splat(part));
    let r = sub(t, w);
    let w = sub(mul(f, splat(tail)), sub(sub(t, r), w));
    (r, w)
}

/// `(sin x, cos x)` of four lanes, each bit for bit [`sin_cos`](super::sin_cos) of its lane.
///
/// The lanes come as four scalars (in registers when the call is not inlined), not as an
/// array in memory: a caller that has just stored the four values in pieces would have the
/// 32-byte load of the array wait for its stores to land (a failed store-to-load forward).
///
/// `CALLER` only makes one copy of the function per caller ([`sin_cos_slice`] and
/// [`sin_cos4`]), so that each copy has one call site and is inlined there: a target-feature
/// function cannot be `#[inline(always)]`, and with two call sites LLVM kept the kernel out of
/// line, which cost the batch loop a call and the constants' set-up per four values.
#[target_feature(enable = "avx2")]
#[inline]
fn sin_cos_lanes<const CALLER: u8>(a: f64, b: f64, c: f64, d: f64) -> ([f64; 4], [f64; 4]) {
    let x4 = [a, b, c, d];
    let x = _mm256_setr_pd(a, b, c, d);
    let abs = _mm256_and_pd(x, _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)));
    // The scalar code's tests on the high word `h` of |x|, as comparisons of |x|:
    // h ≤ PIO4_HIGH, h < TINY_HIGH, h < MEDIUM_HIGH.
    let small = _mm256_cmp_pd::<_CMP_LE_OQ>(
        abs,
        splat(f64::from_bits(u64::from(PIO4_HIGH) << 32 | 0xffff_ffff)),
    );
    let tiny = _mm256_cmp_pd::<_CMP_LT_OQ>(abs, splat(f64::from_bits(u64::from(TINY_HIGH) << 32)));
    let medium =
        _mm256_cmp_pd::<_CMP_LT_OQ>(abs, splat(f64::from_bits(u64::from(MEDIUM_HIGH) << 32)));

    // All four below π/4 (the half angles θ/2 and ψ/2 of a state in the chained form's domain
    // always are): no reduction, which is what the general path below selects for such lanes
    // (y₀ = x, y₁ = 0, n = 0), so no lane's result changes.
    if _mm256_movemask_pd(small) == 0b1111 {
        let zero = splat(0.0);
        let s = _mm256_blendv_pd(kernel_sin(x, zero), x, tiny);
        let c = _mm256_blendv_pd(kernel_cos(x, zero), splat(1.0), tiny);
        return (lanes(s), lanes(c));
    }

    // The reduction (`rem_pio2_medium`), all three rounds, selected per lane.
    let shifted = add(mul(x, splat(INV_PIO2)), splat(TO_INT));
    let f = sub(shifted, splat(TO_INT));
    let r1 = sub(x, mul(f, splat(PIO2_1)));
    let w1 = mul(f, splat(PIO2_1T));
    let y01 = sub(r1, w1);
    let ex = exponent(x);
    let second = _mm256_cmpgt_epi64(_mm256_sub_epi64(ex, exponent(y01)), _mm256_set1_epi64x(16));
    // The second and third rounds are rare (a reduced argument 2¹⁶ times smaller than x):
    // skipped when no lane needs them, which changes no lane's result.
    let (r, w, y0) = if _mm256_movemask_pd(_mm256_castsi256_pd(second)) == 0 {
        (r1, w1, y01)
    } else {
        let (r2, w2) = next_round(f, r1, PIO2_2, PIO2_2T);
        let y02 = sub(r2, w2);
        let third = _mm256_and_si256(
            second,
            _mm256_cmpgt_epi64(_mm256_sub_epi64(ex, exponent(y02)), _mm256_set1_epi64x(49)),
        );
        let (r3, w3) = next_round(f, r2, PIO2_3, PIO2_3T);
        let y03 = sub(r3, w3);
        let second = _mm256_castsi256_pd(second);
        let third = _mm256_castsi256_pd(third);
        (
            _mm256_blendv_pd(_mm256_blendv_pd(r1, r2, second), r3, third),
            _mm256_blendv_pd(_mm256_blendv_pd(w1, w2, second), w3, third),
            _mm256_blendv_pd(_mm256_blendv_pd(y01, y02, second), y03, third),
        )
    };
    let y1 = sub(sub(r, y0), w);
    // Below π/4 there is no reduction: y₀ = x, y₁ = 0, n = 0.
    let y0 = _mm256_blendv_pd(y0, x, small);
    let y1 = _mm256_blendv_pd(y1, splat(0.0), small);
    // n mod 4 from the low bits of `shifted` = 1.5·2⁵² + n.
    let n = _mm256_andnot_si256(
        _mm256_castpd_si256(small),
        _mm256_and_si256(_mm256_castpd_si256(shifted), _mm256_set1_epi64x(3)),
    );

    let s = kernel_sin(y0, y1);
    let c = kernel_cos(y0, y1);
    let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
        _mm256_and_si256(n, _mm256_set1_epi64x(1)),
        _mm256_set1_epi64x(1),
    ));
    let (s, c) = (_mm256_blendv_pd(s, c, odd), _mm256_blendv_pd(c, s, odd));
    let sign_s = _mm256_slli_epi64::<63>(_mm256_srli_epi64::<1>(n));
    let sign_c = _mm256_slli_epi64::<63>(_mm256_srli_epi64::<1>(_mm256_add_epi64(
        n,
        _mm256_set1_epi64x(1),
    )));
    let s = _mm256_xor_pd(s, _mm256_castsi256_pd(sign_s));
    let c = _mm256_xor_pd(c, _mm256_castsi256_pd(sign_c));
    // Below 2⁻²⁷: (x, 1).
    let s = _mm256_blendv_pd(s, x, tiny);
    let c = _mm256_blendv_pd(c, splat(1.0), tiny);

    let (mut s, mut c) = (lanes(s), lanes(c));
    let medium = _mm256_movemask_pd(medium);
    if medium != 0b1111 {
        for (i, &xi) in x4.iter().enumerate() {
            if medium & (1 << i) == 0 {
                (s[i], c[i]) = xi.sin_cos();
            }
        }
    }
    (s, c)
}

/// [`sin_cos4`](super::sin_cos4): one pass of the four-lane kernel.
#[target_feature(enable = "avx2")]
pub(super) fn sin_cos4(a: f64, b: f64, c: f64, d: f64) -> ([f64; 4], [f64; 4]) {
    sin_cos_lanes::<1>(a, b, c, d)
}

/// [`sin_cos_slice`](super::sin_cos_slice): four lanes at a time, the rest one by one.
#[target_feature(enable = "avx2")]
pub(super) fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let (x4, rest) = x.as_chunks::<4>();
    let (s4, s_rest) = s.as_chunks_mut::<4>();
    let (c4, c_rest) = c.as_chunks_mut::<4>();
    for ((x, s), c) in x4.iter().zip(s4).zip(c4) {
        (*s, *c) = sin_cos_lanes::<0>(x[0], x[1], x[2], x[3]);
    }
    for ((&x, s), c) in rest.iter().zip(s_rest).zip(c_rest) {
        (*s, *c) = super::sin_cos(x);
    }
}

/// `c₀ + w(c₁ + w(c₂ + … + w c₋₁))`, evaluated from the inside out exactly as the nested
/// scalar expression is.
#[target_feature(enable = "avx2")]
#[inline]
fn horner(w: __m256d, c: &[f64]) -> __m256d {
    let (&last, rest) = c.split_last().unwrap_or((&0.0, &[]));
    rest.iter()
        .rev()
        .fold(splat(last), |acc, &ci| add(splat(ci), mul(w, acc)))
}

/// [`atan`](super::atan) of four lanes, each bit for bit the scalar result.
///
/// The scalar code's branches become selections, with fewer operations than a selection per
/// branch (the kernel is bound by the number of its operations, docs/benchmarks.md). Each
/// rewrite gives the scalar code's bits:
///
/// - **The sign last, on every path.** The reduced intervals work on `|x|` and negate at the
///   end; so does the small interval here, where the scalar code works on `x`. With `a = |x|`,
///   `x − x·s` is `±(a − a·s)` exactly (rounding is symmetric), `s` depending on `x²` only.
/// - **No test for tiny `|x|` (< 2⁻²⁷)**, where the scalar code returns `x`: there
///   `a·s < a·2⁻⁵⁵` is below half an ulp of `a`, so `a − a·s = a`; for `a = 0`, `0 − 0 = +0`,
///   and the sign makes `±0`; for subnormal `a`, `a² = 0`.
/// - **No test for huge `|x|` (≥ 2⁶⁶)**, where the scalar code returns `±atan(∞)`: the last
///   interval gives it, `r = −1/a ∈ [−2⁻⁶⁶, 0]`, `|r·s| < 2⁻¹⁹⁰`, and
///   `hi − ((r·s − lo) − r) = hi + lo − |r|` rounds to `hi` (`lo − |r|` is positive and below
///   half an ulp of `hi`), also for `a = ∞` (`r = −0`).
/// - **One numerator and denominator**, `(a·k₁ − k₂) / (k₁ + a·k₂)` with `(k₁, k₂)` = (2, 1),
///   (1, 1), (1, 1.5), (0, 1) on the four intervals: the scalar `(2a − 1)/(2 + a)`,
///   `(a − 1)/(a + 1)`, `(a − 1.5)/(1 + 1.5a)` and `−1/a` exactly (a product by 1 is exact,
///   and so are the sums with 0). The numerator takes `min(a, 2⁶⁶)`, so that `∞·0` does not
///   make a NaN; in the last interval it is `−1` either way.
/// - NaN: returned as it came, as the scalar code does.
#[target_feature(enable = "avx2")]
#[inline]
fn atan4(x: __m256d) -> __m256d {
    use super::{
        AT, ATAN_BOUND_0, ATAN_BOUND_1, ATAN_BOUND_2, ATAN_BOUND_3, ATAN_HI, ATAN_HUGE, ATAN_LO,
    };
    let bound = |high: u32| splat(f64::from_bits(u64::from(high) << 32));
    let sign = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MIN));
    let a = _mm256_andnot_pd(sign, x);
    let negative = _mm256_and_pd(sign, x);
    // The scalar code's tests `ix < H` on the high word, as `|x| < H·2³²`; each interval
    // contains the ones before it.
    let lt = |high: u32| _mm256_cmp_pd::<_CMP_LT_OQ>(a, bound(high));
    let small = lt(ATAN_BOUND_0);
    let (lt1, lt2, lt3) = (lt(ATAN_BOUND_1), lt(ATAN_BOUND_2), lt(ATAN_BOUND_3));
    let nan = _mm256_cmp_pd::<_CMP_UNORD_Q>(x, x);
    // k₁ = 2, 1, 1, 0 and k₂ = 1, 1, 1.5, 1 on the intervals 0–3.
    let k1 = _mm256_blendv_pd(
        _mm256_blendv_pd(splat(0.0), splat(1.0), lt3),
        splat(2.0),
        lt1,
    );
    let k2 = _mm256_blendv_pd(splat(1.0), splat(1.5), _mm256_andnot_pd(lt2, lt3));
    let bounded = _mm256_min_pd(a, bound(ATAN_HUGE));
    let num = sub(mul(bounded, k1), k2);
    let den = add(k1, mul(a, k2));
    let pick = |v: [f64; 4]| {
        _mm256_blendv_pd(
            _mm256_blendv_pd(
                _mm256_blendv_pd(splat(v[3]), splat(v[2]), lt3),
                splat(v[1]),
                lt2,
            ),
            splat(v[0]),
            lt1,
        )
    };
    let r = _mm256_blendv_pd(_mm256_div_pd(num, den), a, small);
    let z = mul(r, r);
    let w = mul(z, z);
    // s₁ = z·(a₀ + w(a₂ + w(… + w a₁₀))), s₂ = w·(a₁ + w(a₃ + … + w a₉)), as the scalar code.
    let s1 = mul(z, horner(w, &[AT[0], AT[2], AT[4], AT[6], AT[8], AT[10]]));
    let s2 = mul(w, horner(w, &[AT[1], AT[3], AT[5], AT[7], AT[9]]));
    let rs = mul(r, add(s1, s2));
    let reduced = sub(pick(ATAN_HI), sub(sub(rs, pick(ATAN_LO)), r));
    let result = _mm256_xor_pd(_mm256_blendv_pd(reduced, sub(r, rs), small), negative);
    _mm256_blendv_pd(result, x, nan)
}

/// [`atan_slice`](super::atan_slice): four lanes at a time, the rest one by one.
#[target_feature(enable = "avx2")]
pub(super) fn atan_slice(x: &[f64], out: &mut [f64]) {
    let (x4, rest) = x.as_chunks::<4>();
    let (y4, y_rest) = out.as_chunks_mut::<4>();
    for (x, y) in x4.iter().zip(y4) {
        *y = lanes(atan4(_mm256_setr_pd(x[0], x[1], x[2], x[3])));
    }
    for (&x, y) in rest.iter().zip(y_rest) {
        *y = super::atan(x);
    }
}
