//! The batch kernels, written once: [`kernels!`] expands them in the module of an instruction
//! set ([`avx2`](super::avx2), [`avx512`](super::avx512)), on that module's lane operations.
//!
//! Each lane is bit for bit the scalar result: the kernels are the scalar code operation for
//! operation (`mul` then `add` in the scalar order, no FMA), branch free. Where the scalar code
//! branches on its argument, every lane computes each side and a selection takes the side its
//! argument would have taken; the arctangent merges some of its branches into fewer
//! selections that give the same bits (see `atan_lanes`).
//!
//! The expanding module defines `N` (lanes), the types `V` (`N` doubles), `I` (`N` 64-bit
//! integers) and `M` (`N` flags), and, each a `#[target_feature]` function of its instruction
//! set: `splat`, `splat_int`, `load`, `lanes`, `add`, `sub`, `mul`, `div`, `min`, `abs`,
//! `sign`, `xor`, `bits`, `lt`, `le`, `is_nan`, `and`, `and_not`, `select`, `bitmask`,
//! `exponent`, `exceeds`, `and_unless`, `odd`, `bit1_as_sign`, `add_int` (documented there).
//! A macro rather than generic functions over a trait: the operations are safe to call only
//! from functions compiled for their instruction set, which a trait's methods cannot be.

/// Defines `sin_cos_lanes`, `sin_cos_slice`, `atan_lanes` and `atan_slice` in the expanding
/// module, compiled with `#[target_feature(enable = $feature)]` (see the module
/// documentation).
macro_rules! kernels {
    ($feature:literal) => {
        use super::arctan::{
            AT, ATAN_BOUND_0, ATAN_BOUND_1, ATAN_BOUND_2, ATAN_BOUND_3, ATAN_HI, ATAN_HUGE, ATAN_LO,
        };
        use super::sincos::{
            C1, C2, C3, C4, C5, C6, INV_PIO2, MEDIUM_HIGH, PIO2_1, PIO2_1T, PIO2_2, PIO2_2T,
            PIO2_3, PIO2_3T, PIO4_HIGH, S1, S2, S3, S4, S5, S6, TINY_HIGH, TO_INT,
        };

        /// The smallest double whose high word is `high`, in every lane.
        #[target_feature(enable = $feature)]
        fn at_high(high: u32) -> V {
            splat(f64::from_bits(u64::from(high) << 32))
        }

        /// `kernel_sin` of the scalar code, lane by lane.
        #[target_feature(enable = $feature)]
        fn kernel_sin(x: V, y: V) -> V {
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
        #[target_feature(enable = $feature)]
        fn kernel_cos(x: V, y: V) -> V {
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

        /// `next_round` of the scalar code, lane by lane.
        #[target_feature(enable = $feature)]
        fn next_round(f: V, r: V, part: f64, tail: f64) -> (V, V) {
            let t = r;
            let w = mul(f, splat(part));
            let r = sub(t, w);
            let w = sub(mul(f, splat(tail)), sub(sub(t, r), w));
            (r, w)
        }

        /// `(sin xᵢ, cos xᵢ)` of the lanes, each bit for bit
        /// [`sin_cos`](super::sin_cos) of its lane.
        ///
        /// Every lane takes the reduction, and the scalar code's conditions select per lane:
        /// no reduction at or below π/4, `(x, 1)` below 2⁻²⁷. Lanes at or beyond 2²⁰·π/2
        /// (huge, ±∞, NaN) go to [`f64::sin_cos`] one by one, as in the scalar code.
        ///
        /// `CALLER` makes one copy per caller, so that each has a single call site and is
        /// inlined into it (a target-feature function cannot be `#[inline(always)]`).
        #[target_feature(enable = $feature)]
        #[inline]
        fn sin_cos_lanes<const CALLER: u8>(x: [f64; N]) -> ([f64; N], [f64; N]) {
            let v = load(x);
            let a = abs(v);
            // The scalar code's tests of the high word `h` of |x|, as comparisons of |x|:
            // h ≤ PIO4_HIGH, h < TINY_HIGH, h < MEDIUM_HIGH.
            let small = le(
                a,
                splat(f64::from_bits(u64::from(PIO4_HIGH) << 32 | 0xffff_ffff)),
            );
            let tiny = lt(a, at_high(TINY_HIGH));
            let medium = lt(a, at_high(MEDIUM_HIGH));
            let all = (1 << N) - 1;

            // Every lane at most π/4 (as the half angles of a state in the chained form's
            // domain): what the selections below would give each lane.
            if bitmask(small) == all {
                let zero = splat(0.0);
                let s = select(tiny, kernel_sin(v, zero), v);
                let c = select(tiny, kernel_cos(v, zero), splat(1.0));
                return (lanes(s), lanes(c));
            }

            // The reduction (`rem_pio2_medium`).
            let shifted = add(mul(v, splat(INV_PIO2)), splat(TO_INT));
            let f = sub(shifted, splat(TO_INT));
            let r1 = sub(v, mul(f, splat(PIO2_1)));
            let w1 = mul(f, splat(PIO2_1T));
            let y01 = sub(r1, w1);
            let ex = exponent(v);
            let second = exceeds(ex, exponent(y01), 16);
            // The later rounds are rare (a reduced argument 2¹⁶ times smaller than x):
            // skipped when no lane needs them.
            let (r, w, y0) = if bitmask(second) == 0 {
                (r1, w1, y01)
            } else {
                let (r2, w2) = next_round(f, r1, PIO2_2, PIO2_2T);
                let y02 = sub(r2, w2);
                let third = and(second, exceeds(ex, exponent(y02), 49));
                let (r3, w3) = next_round(f, r2, PIO2_3, PIO2_3T);
                let y03 = sub(r3, w3);
                (
                    select(third, select(second, r1, r2), r3),
                    select(third, select(second, w1, w2), w3),
                    select(third, select(second, y01, y02), y03),
                )
            };
            let y1 = sub(sub(r, y0), w);
            // At or below π/4, no reduction: y₀ = x, y₁ = 0, n = 0.
            let y0 = select(small, y0, v);
            let y1 = select(small, y1, splat(0.0));
            // n mod 4: the low bits of `shifted` = 1.5·2⁵² + n.
            let n = and_unless(small, bits(shifted), 3);

            let s = kernel_sin(y0, y1);
            let c = kernel_cos(y0, y1);
            // The quadrant, as in the scalar code.
            let swap = odd(n);
            let (s, c) = (select(swap, s, c), select(swap, c, s));
            let s = xor(s, bit1_as_sign(n));
            let c = xor(c, bit1_as_sign(add_int(n, 1)));
            let s = select(tiny, s, v);
            let c = select(tiny, c, splat(1.0));

            let (mut s, mut c) = (lanes(s), lanes(c));
            let medium = bitmask(medium);
            if medium != all {
                for (i, &xi) in x.iter().enumerate() {
                    if medium & (1 << i) == 0 {
                        (s[i], c[i]) = xi.sin_cos();
                    }
                }
            }
            (s, c)
        }

        /// [`sin_cos_slice`](super::sin_cos_slice): `N` lanes at a time, the rest one by
        /// one.
        #[target_feature(enable = $feature)]
        pub(super) fn sin_cos_slice(x: &[f64], s: &mut [f64], c: &mut [f64]) {
            let (xn, rest) = x.as_chunks::<N>();
            let (sn, s_rest) = s.as_chunks_mut::<N>();
            let (cn, c_rest) = c.as_chunks_mut::<N>();
            for ((x, s), c) in xn.iter().zip(sn).zip(cn) {
                (*s, *c) = sin_cos_lanes::<0>(*x);
            }
            for ((&x, s), c) in rest.iter().zip(s_rest).zip(c_rest) {
                (*s, *c) = super::sin_cos(x);
            }
        }

        /// `c₀ + w(c₁ + w(c₂ + … + w c₋₁))`, evaluated from the inside out as the nested
        /// scalar expression is.
        #[target_feature(enable = $feature)]
        #[inline]
        fn horner(w: V, c: &[f64]) -> V {
            let (&last, rest) = c.split_last().unwrap_or((&0.0, &[]));
            rest.iter()
                .rev()
                .fold(splat(last), |acc, &ci| add(splat(ci), mul(w, acc)))
        }

        /// [`atan`](super::atan) of the lanes, each bit for bit the scalar result.
        ///
        /// The scalar code's branches become fewer selections than one per branch, each
        /// rewrite giving the scalar code's bits:
        ///
        /// - **The sign last, on every path.** The reduced intervals work on `a = |x|` and
        ///   negate at the end; so does the small interval here, where the scalar code works
        ///   on `x`: `x − x·s` is `±(a − a·s)` exactly (rounding is symmetric), `s`
        ///   depending on `x²` only.
        /// - **No test for tiny `a` (< 2⁻²⁷)**, where the scalar code returns `x`: there
        ///   `a·s < a·2⁻⁵⁵` is below half an ulp of `a`, so `a − a·s = a`; for `a = 0`,
        ///   `0 − 0 = +0`, and the sign makes `±0`; for subnormal `a`, `a² = 0`.
        /// - **No test for huge `a` (≥ 2⁶⁶)**, where the scalar code returns `±atan(∞)`: the
        ///   last interval gives it, `r = −1/a ∈ [−2⁻⁶⁶, 0]`, `|r·s| < 2⁻¹⁹⁰`, and
        ///   `hi − ((r·s − lo) − r) = hi + lo − |r|` rounds to `hi` (`lo − |r|` is positive
        ///   and below half an ulp of `hi`), also for `a = ∞` (`r = −0`).
        /// - **One numerator and denominator**, `(a·k₁ − k₂) / (k₁ + a·k₂)` with
        ///   `(k₁, k₂)` = (2, 1), (1, 1), (1, 1.5), (0, 1) on the four intervals: the scalar
        ///   `(2a − 1)/(2 + a)`, `(a − 1)/(a + 1)`, `(a − 1.5)/(1 + 1.5a)` and `−1/a`
        ///   exactly (a product by 1 is exact, and so are the sums with 0). The numerator
        ///   takes `min(a, 2⁶⁶)`, so that `∞·0` does not make a NaN; in the last interval it
        ///   is `−1` either way.
        /// - NaN: returned as it came, as the scalar code does.
        #[target_feature(enable = $feature)]
        #[inline]
        fn atan_lanes(x: V) -> V {
            let a = abs(x);
            let negative = sign(x);
            // The scalar code's tests `ix < H` of the high word, as `a < H·2³²`; each
            // interval contains the ones before it.
            let small = lt(a, at_high(ATAN_BOUND_0));
            let lt1 = lt(a, at_high(ATAN_BOUND_1));
            let lt2 = lt(a, at_high(ATAN_BOUND_2));
            let lt3 = lt(a, at_high(ATAN_BOUND_3));
            // k₁ = 2, 1, 1, 0 and k₂ = 1, 1, 1.5, 1 on the intervals 0–3.
            let k1 = select(lt1, select(lt3, splat(0.0), splat(1.0)), splat(2.0));
            let k2 = select(and_not(lt3, lt2), splat(1.0), splat(1.5));
            let num = sub(mul(min(a, at_high(ATAN_HUGE)), k1), k2);
            let den = add(k1, mul(a, k2));
            let pick = |t: [f64; 4]| {
                select(
                    lt1,
                    select(lt2, select(lt3, splat(t[3]), splat(t[2])), splat(t[1])),
                    splat(t[0]),
                )
            };
            let r = select(small, div(num, den), a);
            let z = mul(r, r);
            let w = mul(z, z);
            // s₁ = z·(a₀ + w(a₂ + w(… + w a₁₀))), s₂ = w·(a₁ + w(a₃ + … + w a₉)), as the
            // scalar `atan_poly`.
            let s1 = mul(z, horner(w, &[AT[0], AT[2], AT[4], AT[6], AT[8], AT[10]]));
            let s2 = mul(w, horner(w, &[AT[1], AT[3], AT[5], AT[7], AT[9]]));
            let rs = mul(r, add(s1, s2));
            let reduced = sub(pick(ATAN_HI), sub(sub(rs, pick(ATAN_LO)), r));
            let result = xor(select(small, reduced, sub(r, rs)), negative);
            select(is_nan(x), result, x)
        }

        /// [`atan_slice`](super::atan_slice): `N` lanes at a time, the rest one by one.
        #[target_feature(enable = $feature)]
        pub(super) fn atan_slice(x: &[f64], out: &mut [f64]) {
            let (xn, rest) = x.as_chunks::<N>();
            let (yn, y_rest) = out.as_chunks_mut::<N>();
            for (x, y) in xn.iter().zip(yn) {
                *y = lanes(atan_lanes(load(*x)));
            }
            for (&x, y) in rest.iter().zip(y_rest) {
                *y = super::atan(x);
            }
        }
    };
}

pub(super) use kernels;
