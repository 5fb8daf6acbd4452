//! Sine and cosine of an `f64` together, to within 1 ulp, several times faster than the
//! platform's `sin_cos`; the arctangent to within 1 ulp; and both over many arguments at once.
//!
//! The hot paths of the closed loop — the chained form's half angles (eq. 3.23), the input
//! map (3.25), the reference trajectories (4.7) and the terminal events — spend much of their
//! time in `sin_cos`, and the platform's saves and restores the floating-point environment on
//! every call (`cargo bench -p auv-core --bench kinematics -- sin_cos_x64` compares them).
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
//! # Many at a time
//! [`sin_cos_slice`] and [`atan_slice`] evaluate many arguments at once: on x86-64 CPUs with
//! AVX2 (detected at run time) four lanes of a 256-bit register at a time, with AVX-512 eight
//! of a 512-bit register, branch free, and every lane bit for bit the scalar result. The
//! kernels are written once (`kernels.rs`) and expanded for each instruction set on its lane
//! operations (`avx2.rs`, `avx512.rs`). This pays where many independent arguments wait, as
//! in a batch of states (`cargo bench -p auv-core --bench kinematics -- '_x64|rows_'`).
//! [`sin_cos4`] takes four values in registers, for the half angles of one state.

mod arctan;
#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
mod kernels;
mod sincos;
mod slices;
#[cfg(test)]
mod tests;

pub use arctan::atan;
pub use sincos::{cos, sin, sin_cos};
pub use slices::{atan_slice, sin_cos_slice, sin_cos4};
