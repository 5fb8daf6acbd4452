//! The batch functions and their run-time dispatch: the widest kernel the CPU has (AVX-512,
//! AVX2), else the scalar loop.

use super::{atan, sin_cos};

/// `(sin xᵢ, cos xᵢ)` of every element of `x`, into `s` and `c`, each bit for bit
/// [`sin_cos`] of it.
///
/// On x86-64 CPUs with AVX-512 (detected at run time) eight elements at a time are evaluated
/// together in 512-bit registers, on CPUs with AVX2 four in 256-bit registers; elsewhere this
/// is the scalar loop. Either way the results are the same.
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
    sin_cos_slice_up_to(Width::Eight, x, s, c);
}

/// `atan xᵢ` of every element of `x`, into `out`: the batch form of [`atan`], each element
/// bit for bit equal to it (eight lanes of AVX-512 or four of AVX2 at a time where the CPU
/// has them, as [`sin_cos_slice`]).
///
/// # Panics
/// If `out` is shorter than `x`.
pub fn atan_slice(x: &[f64], out: &mut [f64]) {
    atan_slice_up_to(Width::Eight, x, out);
}

/// `(sin, cos)` of four values, each bit for bit [`sin_cos`] of its argument: on AVX2 one
/// pass of the four-lane kernel of [`sin_cos_slice`], with the arguments in registers.
///
/// For a few values that were just computed, as the half angles of one state: through
/// [`sin_cos_slice`] they would be stored to an array that the kernel loads at once, and that
/// load would wait until the separate stores have landed (a failed store-to-load forward).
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
        // SAFETY: `avx2::sin_cos4` needs AVX2 and nothing else; the CPU has it (checked just
        // above).
        #[allow(unsafe_code)]
        return unsafe { super::avx2::sin_cos4(a, b, c, d) };
    }
    let [(s0, c0), (s1, c1), (s2, c2), (s3, c3)] = [a, b, c, d].map(sin_cos);
    ([s0, s1, s2, s3], [c0, c1, c2, c3])
}

/// How many lanes a batch kernel may take at once (the slices take the widest the CPU has).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) enum Width {
    /// One element at a time: the scalar function.
    #[cfg_attr(not(test), allow(dead_code))]
    One,
    /// Four, on AVX2.
    Four,
    /// Eight, on AVX-512 (its foundation, `avx512f`).
    Eight,
}

impl Width {
    /// The widest kernel of at most `self` lanes that the CPU has.
    #[inline]
    pub(super) fn available(self) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if self >= Self::Eight && std::arch::is_x86_feature_detected!("avx512f") {
                return Self::Eight;
            }
            if self >= Self::Four && std::arch::is_x86_feature_detected!("avx2") {
                return Self::Four;
            }
        }
        Self::One
    }
}

/// [`sin_cos_slice`] by the widest kernel of at most `widest` lanes that the CPU has (the
/// tests run each).
pub(super) fn sin_cos_slice_up_to(widest: Width, x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let (s, c) = (&mut s[..x.len()], &mut c[..x.len()]);
    match widest.available() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `avx512::sin_cos_slice` needs AVX-512F (and AVX2, which it implies) and
        // nothing else; the CPU has it (`available`). One of the workspace's `unsafe` blocks
        // (see `unsafe_code` in the workspace's Cargo.toml).
        #[allow(unsafe_code)]
        Width::Eight => unsafe { super::avx512::sin_cos_slice(x, s, c) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `avx2::sin_cos_slice` needs AVX2 and nothing else; the CPU has it.
        #[allow(unsafe_code)]
        Width::Four => unsafe { super::avx2::sin_cos_slice(x, s, c) },
        _ => {
            for ((&x, s), c) in x.iter().zip(s).zip(c) {
                (*s, *c) = sin_cos(x);
            }
        }
    }
}

/// [`atan_slice`] by the widest kernel of at most `widest` lanes that the CPU has.
pub(super) fn atan_slice_up_to(widest: Width, x: &[f64], out: &mut [f64]) {
    let out = &mut out[..x.len()];
    match widest.available() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `sin_cos_slice_up_to`.
        #[allow(unsafe_code)]
        Width::Eight => unsafe { super::avx512::atan_slice(x, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `sin_cos_slice_up_to`.
        #[allow(unsafe_code)]
        Width::Four => unsafe { super::avx2::atan_slice(x, out) },
        _ => {
            for (&x, y) in x.iter().zip(out) {
                *y = atan(x);
            }
        }
    }
}
