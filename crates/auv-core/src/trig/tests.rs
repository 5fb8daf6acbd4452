//! The scalar functions against the standard library, and every batch kernel against them, bit
//! for bit.

use super::arctan::{ATAN_BOUND_0, ATAN_BOUND_1, ATAN_BOUND_2, ATAN_BOUND_3, ATAN_HUGE, ATAN_TINY};
use super::sincos::{MEDIUM_HIGH, PIO4_HIGH, TINY_HIGH};
use super::slices::{Width, atan_slice_up_to, sin_cos_slice_up_to};
use super::{atan, sin_cos, sin_cos4};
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
/// that entry runs the next narrower one; `each_kernel_the_cpu_has_is_dispatched` checks
/// which run).
const KERNELS: [Width; 3] = [Width::One, Width::Four, Width::Eight];

/// Whether `a` and `b` have the same bits.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}

/// Every element of [`sin_cos_slice`] by each kernel, and of [`sin_cos4`] of each group of
/// four, is bit for bit [`sin_cos`] of it.
fn check_lanes(x: &[f64]) {
    for kernel in KERNELS {
        let (mut s, mut c) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        sin_cos_slice_up_to(kernel, x, &mut s, &mut c);
        check_each(&format!("{kernel:?}"), x, &s, &c);
    }
    for x in x.chunks_exact(4) {
        let (s, c) = sin_cos4(x[0], x[1], x[2], x[3]);
        check_each("sin_cos4", x, &s, &c);
    }
}

fn check_each(kernel: &str, x: &[f64], s: &[f64], c: &[f64]) {
    for i in 0..x.len() {
        let (s0, c0) = sin_cos(x[i]);
        assert!(
            same(s[i], s0),
            "sin, {kernel}, lane {i} of {x:?}: {:e} against {s0:e}",
            s[i]
        );
        assert!(
            same(c[i], c0),
            "cos, {kernel}, lane {i} of {x:?}: {:e} against {c0:e}",
            c[i]
        );
    }
}

/// On x86-64, the slices' dispatch takes each kernel the CPU has, so that the tests above run
/// every one of them.
#[test]
fn each_kernel_the_cpu_has_is_dispatched() {
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = std::arch::is_x86_feature_detected!("avx2");
        let avx512 = std::arch::is_x86_feature_detected!("avx512f");
        let four = if avx2 { Width::Four } else { Width::One };
        assert_eq!(Width::Four.available(), four);
        assert_eq!(
            Width::Eight.available(),
            if avx512 { Width::Eight } else { four }
        );
    }
    assert_eq!(Width::One.available(), Width::One);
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

/// Every element of [`atan_slice`] by each kernel is bit for bit [`atan`] of it.
fn check_atan_slice(x: &[f64]) {
    for kernel in KERNELS {
        let mut y = vec![0.0; x.len()];
        atan_slice_up_to(kernel, x, &mut y);
        for (&x, &y) in x.iter().zip(&y) {
            let a = atan(x);
            assert!(
                same(a, y),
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
