//! [`sin_cos_slice`](super::sin_cos_slice) and [`atan_slice`](super::atan_slice) on eight lanes
//! of AVX-512 (the foundation instructions, `avx512f`): the scalar functions on registers
//! twice as wide as [`avx2`](super::avx2)'s, operation for operation, so that every lane is
//! bit for bit the scalar result. The sine and cosine are the four-lane kernel's steps; the
//! arctangent keeps a selection for each of the scalar code's branches, some of which the
//! four-lane `atan4` has since merged (this kernel could not be timed or tested on the AVX2
//! machine where that change was made).
//!
//! The per-lane conditions are mask registers instead of vectors of all-ones lanes, and the
//! selections masked blends; the arithmetic is the same `mul` and `add` in the scalar order
//! (no FMA). Only the batch slices use these kernels: `sin_cos4` takes four values, and the
//! batch loops around the kernels stay four lanes wide, which measured faster than eight on
//! an AVX-512 Skylake (docs/benchmarks.md).

use core::arch::x86_64::{
    __m512d, __m512i, __mmask8, _CMP_GE_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm512_add_epi64,
    _mm512_add_pd, _mm512_and_si512, _mm512_andnot_si512, _mm512_castpd_si512,
    _mm512_castpd512_pd256, _mm512_castsi512_pd, _mm512_cmp_pd_mask, _mm512_cmpgt_epi64_mask,
    _mm512_div_pd, _mm512_extractf64x4_pd, _mm512_mask_blend_pd, _mm512_maskz_and_epi64,
    _mm512_mul_pd, _mm512_set1_epi64, _mm512_set1_pd, _mm512_setr_pd, _mm512_slli_epi64,
    _mm512_srli_epi64, _mm512_sub_epi64, _mm512_sub_pd, _mm512_test_epi64_mask, _mm512_xor_si512,
};

use super::{
    C1, C2, C3, C4, C5, C6, INV_PIO2, MEDIUM_HIGH, PIO2_1, PIO2_1T, PIO2_2, PIO2_2T, PIO2_3,
    PIO2_3T, PIO4_HIGH, S1, S2, S3, S4, S5, S6, TINY_HIGH, TO_INT,
};

/// All eight lanes of a mask.
const ALL: __mmask8 = 0xff;

#[target_feature(enable = "avx512f")]
fn splat(x: f64) -> __m512d {
    _mm512_set1_pd(x)
}

#[target_feature(enable = "avx512f")]
fn add(a: __m512d, b: __m512d) -> __m512d {
    _mm512_add_pd(a, b)
}

#[target_feature(enable = "avx512f")]
fn sub(a: __m512d, b: __m512d) -> __m512d {
    _mm512_sub_pd(a, b)
}

#[target_feature(enable = "avx512f")]
fn mul(a: __m512d, b: __m512d) -> __m512d {
    _mm512_mul_pd(a, b)
}

/// `b` in the lanes of `m`, `a` in the others (`_mm256_blendv_pd(a, b, m)` of the four-lane
/// kernels).
#[target_feature(enable = "avx512f")]
fn select(m: __mmask8, a: __m512d, b: __m512d) -> __m512d {
    _mm512_mask_blend_pd(m, a, b)
}

/// The bits of `a` exclusive-or `bits`.
#[target_feature(enable = "avx512f")]
fn xor(a: __m512d, bits: __m512i) -> __m512d {
    _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), bits))
}

/// `kernel_sin` of the scalar code, lane by lane.
#[target_feature(enable = "avx512f")]
fn kernel_sin(x: __m512d, y: __m512d) -> __m512d {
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
#[target_feature(enable = "avx512f")]
fn kernel_cos(x: __m512d, y: __m512d) -> __m512d {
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
#[target_feature(enable = "avx512f")]
fn exponent(x: __m512d) -> __m512i {
    _mm512_and_si512(
        _mm512_srli_epi64::<52>(_mm512_castpd_si512(x)),
        _mm512_set1_epi64(0x7ff),
    )
}

/// The lanes of `v`.
#[target_feature(enable = "avx512f")]
fn lanes(v: __m512d) -> [f64; 8] {
    let [a, b, c, d] = super::avx2::lanes(_mm512_castpd512_pd256(v));
    let [e, f, g, h] = super::avx2::lanes(_mm512_extractf64x4_pd::<1>(v));
    [a, b, c, d, e, f, g, h]
}

/// The eight values as a register.
#[target_feature(enable = "avx512f")]
fn load(x: &[f64; 8]) -> __m512d {
    _mm512_setr_pd(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7])
}

/// One round of the Cody–Waite reduction after the first, as in the four-lane kernel.
#[target_feature(enable = "avx512f")]
fn next_round(f: __m512d, r: __m512d, part: f64, tail: f64) -> (__m512d, __m512d) {
    let t = r;
    let w = mul(f, splat(part));
    let r = sub(t, w);
    let w = sub(mul(f, splat(tail)), sub(sub(t, r), w));
    (r, w)
}

/// `(sin x, cos x)` of eight lanes, each bit for bit [`sin_cos`](super::sin_cos) of its lane:
/// the four-lane `sin_cos_lanes` of [`avx2`](super::avx2), step for step.
#[target_feature(enable = "avx512f")]
#[inline]
fn sin_cos_lanes(x8: &[f64; 8]) -> ([f64; 8], [f64; 8]) {
    let x = load(x8);
    let abs = _mm512_castsi512_pd(_mm512_and_si512(
        _mm512_castpd_si512(x),
        _mm512_set1_epi64(i64::MAX),
    ));
    let small = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(
        abs,
        splat(f64::from_bits(u64::from(PIO4_HIGH) << 32 | 0xffff_ffff)),
    );
    let tiny =
        _mm512_cmp_pd_mask::<_CMP_LT_OQ>(abs, splat(f64::from_bits(u64::from(TINY_HIGH) << 32)));
    let medium =
        _mm512_cmp_pd_mask::<_CMP_LT_OQ>(abs, splat(f64::from_bits(u64::from(MEDIUM_HIGH) << 32)));

    // All eight below π/4: no reduction (what the general path selects for such lanes).
    if small == ALL {
        let zero = splat(0.0);
        let s = select(tiny, kernel_sin(x, zero), x);
        let c = select(tiny, kernel_cos(x, zero), splat(1.0));
        return (lanes(s), lanes(c));
    }

    // The reduction (`rem_pio2_medium`), the second and third rounds only when a lane needs
    // them, selected per lane.
    let shifted = add(mul(x, splat(INV_PIO2)), splat(TO_INT));
    let f = sub(shifted, splat(TO_INT));
    let r1 = sub(x, mul(f, splat(PIO2_1)));
    let w1 = mul(f, splat(PIO2_1T));
    let y01 = sub(r1, w1);
    let ex = exponent(x);
    let second =
        _mm512_cmpgt_epi64_mask(_mm512_sub_epi64(ex, exponent(y01)), _mm512_set1_epi64(16));
    let (r, w, y0) = if second == 0 {
        (r1, w1, y01)
    } else {
        let (r2, w2) = next_round(f, r1, PIO2_2, PIO2_2T);
        let y02 = sub(r2, w2);
        let third = second
            & _mm512_cmpgt_epi64_mask(_mm512_sub_epi64(ex, exponent(y02)), _mm512_set1_epi64(49));
        let (r3, w3) = next_round(f, r2, PIO2_3, PIO2_3T);
        let y03 = sub(r3, w3);
        (
            select(third, select(second, r1, r2), r3),
            select(third, select(second, w1, w2), w3),
            select(third, select(second, y01, y02), y03),
        )
    };
    let y1 = sub(sub(r, y0), w);
    // Below π/4 there is no reduction: y₀ = x, y₁ = 0, n = 0.
    let y0 = select(small, y0, x);
    let y1 = select(small, y1, splat(0.0));
    // n mod 4 from the low bits of `shifted` = 1.5·2⁵² + n (zero in the small lanes).
    let n = _mm512_maskz_and_epi64(!small, _mm512_castpd_si512(shifted), _mm512_set1_epi64(3));

    let s = kernel_sin(y0, y1);
    let c = kernel_cos(y0, y1);
    let odd = _mm512_test_epi64_mask(n, _mm512_set1_epi64(1));
    let (s, c) = (select(odd, s, c), select(odd, c, s));
    let sign_s = _mm512_slli_epi64::<63>(_mm512_srli_epi64::<1>(n));
    let sign_c = _mm512_slli_epi64::<63>(_mm512_srli_epi64::<1>(_mm512_add_epi64(
        n,
        _mm512_set1_epi64(1),
    )));
    let s = xor(s, sign_s);
    let c = xor(c, sign_c);
    // Below 2⁻²⁷: (x, 1).
    let s = select(tiny, s, x);
    let c = select(tiny, c, splat(1.0));

    let (mut s, mut c) = (lanes(s), lanes(c));
    if medium != ALL {
        for (i, &xi) in x8.iter().enumerate() {
            if medium & (1 << i) == 0 {
                (s[i], c[i]) = xi.sin_cos();
            }
        }
    }
    (s, c)
}

/// [`sin_cos_slice`](super::sin_cos_slice): eight lanes at a time, the rest one by one.
#[target_feature(enable = "avx512f")]
pub(super) fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let (x8, rest) = x.as_chunks::<8>();
    let (s8, s_rest) = s.as_chunks_mut::<8>();
    let (c8, c_rest) = c.as_chunks_mut::<8>();
    for ((x, s), c) in x8.iter().zip(s8).zip(c8) {
        (*s, *c) = sin_cos_lanes(x);
    }
    for ((&x, s), c) in rest.iter().zip(s_rest).zip(c_rest) {
        (*s, *c) = super::sin_cos(x);
    }
}

/// `c₀ + w(c₁ + w(c₂ + … + w c₋₁))`, evaluated from the inside out exactly as the nested
/// scalar expression is.
#[target_feature(enable = "avx512f")]
#[inline]
fn horner(w: __m512d, c: &[f64]) -> __m512d {
    let (&last, rest) = c.split_last().unwrap_or((&0.0, &[]));
    rest.iter()
        .rev()
        .fold(splat(last), |acc, &ci| add(splat(ci), mul(w, acc)))
}

/// [`atan`](super::atan) of eight lanes, each bit for bit the scalar result: a selection for
/// each branch of the scalar code (tiny, small, the four reduced intervals, huge, NaN).
#[target_feature(enable = "avx512f")]
#[inline]
fn atan8(x: __m512d) -> __m512d {
    use super::{
        AT, ATAN_BOUND_0, ATAN_BOUND_1, ATAN_BOUND_2, ATAN_BOUND_3, ATAN_HI, ATAN_HUGE, ATAN_LO,
        ATAN_TINY,
    };
    let bound = |high: u32| splat(f64::from_bits(u64::from(high) << 32));
    let sign = _mm512_set1_epi64(i64::MIN);
    let bits = _mm512_castpd_si512(x);
    let a = _mm512_castsi512_pd(_mm512_andnot_si512(sign, bits));
    let negative = _mm512_and_si512(sign, bits);
    let lt = |high: u32| _mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, bound(high));
    let (small, tiny) = (lt(ATAN_BOUND_0), lt(ATAN_TINY));
    let (lt1, lt2, lt3) = (lt(ATAN_BOUND_1), lt(ATAN_BOUND_2), lt(ATAN_BOUND_3));
    let huge = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(a, bound(ATAN_HUGE));
    let nan = _mm512_cmp_pd_mask::<_CMP_UNORD_Q>(x, x);
    let one = splat(1.0);
    let num = select(
        lt2,
        select(lt3, splat(-1.0), sub(a, splat(1.5))),
        select(lt1, sub(a, one), sub(mul(splat(2.0), a), one)),
    );
    let den = select(
        lt2,
        select(lt3, a, add(one, mul(splat(1.5), a))),
        select(lt1, add(a, one), add(splat(2.0), a)),
    );
    let pick = |v: [f64; 4]| {
        select(
            lt2,
            select(lt3, splat(v[3]), splat(v[2])),
            select(lt1, splat(v[1]), splat(v[0])),
        )
    };
    let r = select(small, _mm512_div_pd(num, den), x);
    let z = mul(r, r);
    let w = mul(z, z);
    let s1 = mul(z, horner(w, &[AT[0], AT[2], AT[4], AT[6], AT[8], AT[10]]));
    let s2 = mul(w, horner(w, &[AT[1], AT[3], AT[5], AT[7], AT[9]]));
    let rs = mul(r, add(s1, s2));
    let reduced = xor(sub(pick(ATAN_HI), sub(sub(rs, pick(ATAN_LO)), r)), negative);
    let result = select(small, reduced, sub(r, rs));
    let result = select(tiny, result, x);
    let result = select(huge, result, xor(splat(ATAN_HI[3]), negative));
    select(nan, result, x)
}

/// [`atan_slice`](super::atan_slice): eight lanes at a time, the rest one by one.
#[target_feature(enable = "avx512f")]
pub(super) fn atan_slice(x: &[f64], out: &mut [f64]) {
    let (x8, rest) = x.as_chunks::<8>();
    let (y8, y_rest) = out.as_chunks_mut::<8>();
    for (x, y) in x8.iter().zip(y8) {
        *y = lanes(atan8(load(x)));
    }
    for (&x, y) in rest.iter().zip(y_rest) {
        *y = super::atan(x);
    }
}
