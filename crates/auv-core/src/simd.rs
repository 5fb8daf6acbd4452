//! Run-time dispatch to code compiled for AVX2: the batch loops of
//! [`transforms::rows`](crate::transforms::rows) are written once in plain Rust, without
//! branches, and compiled twice, so that the compiler vectorizes them four lanes wide on CPUs
//! that have AVX2 and two wide (SSE2, the x86-64 baseline) elsewhere.
//!
//! Only vectorization changes: a floating-point operation gives the same bits in either
//! width, and no FMA is enabled (Rust never contracts `a * b + c` into one), so both versions
//! compute the same results.

/// Runs `f`, compiled with AVX2 enabled when the CPU has it (detected at run time; the check
/// is a cached load).
///
/// `f` and everything it calls that should be vectorized must be inlined into it (mark the
/// helpers `#[inline(always)]`): code the compiler keeps out of line is compiled for the
/// baseline.
#[inline(always)]
pub(crate) fn with_avx2<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: `avx2` needs AVX2 and nothing else, and the CPU has it (checked just above).
        #[allow(unsafe_code)]
        return unsafe { avx2(f) };
    }
    f()
}
