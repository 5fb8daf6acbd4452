//! The chained form (3.23) and its input maps (3.25) over many states at once: the rows of a
//! row-major buffer, as a numpy `(N, 6)` array holds them.
//!
//! Each function writes the result of the one-state map for row `i` of its input into row `i`
//! of its output, in row order, and stops at the first failing row, which it returns with the
//! one-state map's error ([`RowFailure`]); every result is bit for bit the one-state map's.
//!
//! A block of [`BLOCK`] rows is taken in three passes over arrays of one quantity each
//! (structure of arrays):
//!
//! 1. the trigonometry: the half angles of all its rows by [`sin_cos_slice`], or the three
//!    arctangents of the inverse by [`atan_slice`] (four lanes at a time with AVX2, eight with
//!    AVX-512);
//! 2. the rest of the map for every row, in a loop without branches that the compiler
//!    vectorizes (compiled for AVX2 where the CPU has it, by the crate's `simd` module): the
//!    same inlined code as the one-state map, so the same operations in the same order, and a
//!    flag for each row saying whether the one-state map's checks would all pass (for the
//!    inverse, the tangents come before the arctangents, the angles and the flag after them);
//! 3. the results in row order, written straight into the output: a flagged row's value as
//!    computed, any other row (outside the domain, at a singularity, not finite) through the
//!    one-state map, which gives its value or its error.
//!
//! [`in_ranges`] shares a large batch over rayon's pool in ranges of rows; the Python module
//! runs its contiguous batch maps through it.

use nalgebra::{Vector4, Vector6};

use super::from_chained;

use super::chained_form::{HalfAngles, angles_from_atans, is_moderate, tangents, to_chained_given};
use super::chained_input::{
    body_inputs_given, body_inputs_with, chained_inputs_given, input_matrix_with,
};
use crate::Result;
use crate::simd::with_avx2;
use crate::trig::{atan_slice, sin_cos_slice};
use rayon::prelude::*;

/// Rows whose half angles are evaluated together (small enough for the buffers to stay in L1).
pub const BLOCK: usize = 64;

/// The half angles of a block of at most [`BLOCK`] rows, as a structure of arrays: `s[j][k]`
/// and `c[j][k]` are the sine and cosine of half the angle `j` (φ, θ, ψ) of row `k`.
struct HalfAngleBlock {
    half: [[f64; BLOCK]; 3],
    s: [[f64; BLOCK]; 3],
    c: [[f64; BLOCK]; 3],
    /// Whether the position (the first three values) of row `k` is finite.
    finite_position: [bool; BLOCK],
}

impl HalfAngleBlock {
    fn new() -> Self {
        Self {
            half: [[0.0; BLOCK]; 3],
            s: [[0.0; BLOCK]; 3],
            c: [[0.0; BLOCK]; 3],
            finite_position: [false; BLOCK],
        }
    }

    /// Evaluates the half angles of `rows` (at most [`BLOCK`] rows of 6 values: the angles are
    /// the last three), and whether their positions are finite; entries beyond them keep their
    /// values.
    #[inline(always)]
    fn fill(&mut self, rows: &[f64]) {
        let n = rows.len() / 6;
        for (k, r) in rows.chunks_exact(6).enumerate() {
            self.half[0][k] = 0.5 * r[3];
            self.half[1][k] = 0.5 * r[4];
            self.half[2][k] = 0.5 * r[5];
            self.finite_position[k] = r[0].is_finite() & r[1].is_finite() & r[2].is_finite();
        }
        for ((a, s), c) in self.half.iter().zip(&mut self.s).zip(&mut self.c) {
            sin_cos_slice(&a[..n], s, c);
        }
    }

    /// The half angles of row `k`.
    #[inline(always)]
    fn row(&self, k: usize) -> HalfAngles {
        HalfAngles {
            phi: (self.s[0][k], self.c[0][k]),
            th: (self.s[1][k], self.c[1][k]),
            psi: (self.s[2][k], self.c[2][k]),
        }
    }
}

/// A failed row of a batch: its index and the one-state map's error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("row {row}: {error}")]
pub struct RowFailure {
    /// The index of the row (the first failing one).
    pub row: usize,
    /// What the one-state map says of that row.
    #[source]
    pub error: crate::Error,
}

impl RowFailure {
    /// The failure of row `row`, from the one-state map's error.
    #[inline]
    fn at(row: usize) -> impl FnOnce(crate::Error) -> Self {
        move |error| Self { row, error }
    }
}

/// [`to_chained`](super::to_chained) of each row of `q` (row-major, 6 values per row), written
/// into the same row of `x`, in order, up to the first failing row; rows beyond the shorter of
/// `q` and `x` are ignored. The rows before a failing one are written, it and those after it
/// are not.
///
/// # Errors
/// The first failing row, with the one-state map's error.
///
/// # Example
/// ```
/// use auv_core::transforms::{rows::to_chained_into, to_chained};
/// use nalgebra::Vector6;
/// let q = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 1.0, 2.0, 3.0, -0.1, 0.4, -0.3];
/// let mut x = [0.0; 12];
/// to_chained_into(&q, &mut x)?;
/// assert_eq!(x[6..], *to_chained(&Vector6::from_column_slice(&q[6..]))?.as_slice());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn to_chained_into(q: &[f64], x: &mut [f64]) -> core::result::Result<(), RowFailure> {
    with_avx2(
        #[inline(always)]
        || to_chained_blocks(q, x),
    )
}

/// [`to_chained_into`], to be compiled in the caller's target features.
#[inline(always)]
fn to_chained_blocks(q: &[f64], out: &mut [f64]) -> core::result::Result<(), RowFailure> {
    let rows = (q.len() / 6).min(out.len() / 6);
    let mut h = HalfAngleBlock::new();
    let mut x = [[0.0; BLOCK]; 3];
    let mut regular = [false; BLOCK];
    for (b, (block, out)) in q[..6 * rows]
        .chunks(6 * BLOCK)
        .zip(out[..6 * rows].chunks_mut(6 * BLOCK))
        .enumerate()
    {
        h.fill(block);
        // The angular coordinates of all the rows first, in a loop without branches (which the
        // compiler vectorizes); entries beyond the block's rows are computed and ignored.
        for k in 0..BLOCK {
            let t = h.row(k).chained_tangents();
            regular[k] = h.row(k).regular() & all_finite(&t) & h.finite_position[k];
            (x[0][k], x[1][k], x[2][k]) = (t[0], t[1], t[2]);
        }
        // What `to_chained_given` returns for a row that passes its checks.
        let value = |r: &[f64; 6], k: usize| [r[0], x[0][k], r[1], x[1][k], r[2], x[2][k]];
        let (rows, out) = (block.as_chunks::<6>().0, out.as_chunks_mut::<6>().0);
        if all(&regular[..rows.len()]) {
            // The usual block: every row as computed, in a loop without branches.
            for (k, (r, o)) in rows.iter().zip(out).enumerate() {
                *o = value(r, k);
            }
            continue;
        }
        for (k, (r, o)) in rows.iter().zip(out).enumerate() {
            *o = if regular[k] {
                value(r, k)
            } else {
                to_chained_given(&Vector6::from(*r), h.row(k))
                    .map_err(RowFailure::at(b * BLOCK + k))?
                    .0
                    .into()
            };
        }
    }
    Ok(())
}

/// [`chained_inputs`](super::chained_inputs) of each pair of rows of `q` (6 values per row)
/// and `v` (4 per row), written into the same row of `u` (4 per row), in order, up to the
/// first failing row; rows beyond the shortest of the three are ignored (see
/// [`to_chained_into`]).
///
/// # Errors
/// The first failing row, with the one-state map's error.
pub fn chained_inputs_into(
    q: &[f64],
    v: &[f64],
    u: &mut [f64],
) -> core::result::Result<(), RowFailure> {
    with_avx2(
        #[inline(always)]
        || pairs_into(q, v, u, chained_inputs_lanes, chained_inputs_given),
    )
}

/// [`body_inputs`](super::body_inputs) of each pair of rows of `q` (6 values per row) and `u`
/// (4 per row), written into the same row of `v` (4 per row), in order, up to the first
/// failing row; rows beyond the shortest of the three are ignored (see [`to_chained_into`]).
///
/// # Errors
/// The first failing row, with the one-state map's error.
pub fn body_inputs_into(
    q: &[f64],
    u: &[f64],
    v: &mut [f64],
) -> core::result::Result<(), RowFailure> {
    with_avx2(
        #[inline(always)]
        || pairs_into(q, u, v, body_inputs_lanes, body_inputs_given),
    )
}

/// `map(qᵢ, wᵢ, half angles of qᵢ)` for the pairs of rows of `q` (6 values per row) and `w`
/// (4 per row), written into the rows of `out` (4 per row), in order, rows beyond the shortest
/// of the three ignored.
///
/// `lanes(h, w)` is the map without its checks, and whether the checked `map` returns that
/// value (`false` also for NaN: `map` then gives the error); it is evaluated for a whole block
/// of rows in a loop without branches. Rows where `lanes` says no, or whose position is not
/// finite, take `map`.
#[inline(always)]
fn pairs_into(
    q: &[f64],
    w: &[f64],
    out: &mut [f64],
    lanes: impl Fn(&HalfAngles, &Vector4<f64>) -> (Vector4<f64>, bool),
    map: impl Fn(&Vector6<f64>, &Vector4<f64>, HalfAngles) -> Result<Vector4<f64>>,
) -> core::result::Result<(), RowFailure> {
    let rows = (q.len() / 6).min(w.len() / 4).min(out.len() / 4);
    let mut h = HalfAngleBlock::new();
    let mut wb = [[0.0; BLOCK]; 4];
    // The results by row, read whole below (assembled there from four arrays, each result was
    // reloaded before its stores had left the store buffer, which cost a third of the batch).
    let mut y = [[0.0; 4]; BLOCK];
    let mut valid = [false; BLOCK];
    for (b, ((block, w), out)) in q[..6 * rows]
        .chunks(6 * BLOCK)
        .zip(w[..4 * rows].chunks(4 * BLOCK))
        .zip(out[..4 * rows].chunks_mut(4 * BLOCK))
        .enumerate()
    {
        h.fill(block);
        for (k, w) in w.chunks_exact(4).enumerate() {
            (wb[0][k], wb[1][k], wb[2][k], wb[3][k]) = (w[0], w[1], w[2], w[3]);
        }
        // Entries beyond the block's rows are computed and ignored.
        for k in 0..BLOCK {
            let wk = Vector4::new(wb[0][k], wb[1][k], wb[2][k], wb[3][k]);
            let (o, ok) = lanes(&h.row(k), &wk);
            y[k] = o.into();
            valid[k] = ok & h.finite_position[k];
        }
        let out = out.as_chunks_mut::<4>().0;
        if all(&valid[..out.len()]) {
            out.copy_from_slice(&y[..out.len()]);
            continue;
        }
        let rows = block.as_chunks::<6>().0.iter().zip(w.as_chunks::<4>().0);
        for (k, ((r, w), o)) in rows.zip(out).enumerate() {
            *o = if valid[k] {
                y[k]
            } else {
                let (r, w) = (Vector6::from(*r), Vector4::from(*w));
                map(&r, &w, h.row(k))
                    .map_err(RowFailure::at(b * BLOCK + k))?
                    .into()
            };
        }
    }
    Ok(())
}

/// `chained_inputs` at half angles `h` without its checks, and whether `chained_inputs_given`
/// returns that value: F·v where v, F and F·v are finite and the attitude in the domain.
#[inline(always)]
fn chained_inputs_lanes(h: &HalfAngles, v: &Vector4<f64>) -> (Vector4<f64>, bool) {
    let m = input_matrix_with(h);
    let u = m * v;
    let finite = all_finite(v.as_slice()) & all_finite(m.as_slice()) & all_finite(u.as_slice());
    (u, h.regular() & finite)
}

/// `body_inputs` at half angles `h` without its checks, and whether `body_inputs_given`
/// returns that value: F⁻¹u where u and F⁻¹u are finite and the attitude in the domain.
#[inline(always)]
fn body_inputs_lanes(h: &HalfAngles, u: &Vector4<f64>) -> (Vector4<f64>, bool) {
    let v = body_inputs_with(h, u);
    (
        v,
        h.regular() & all_finite(u.as_slice()) & all_finite(v.as_slice()),
    )
}

/// Whether every flag is set (without branches).
#[inline(always)]
fn all(flags: &[bool]) -> bool {
    flags.iter().fold(true, |all, &f| all & f)
}

/// Whether every value is finite (without branches).
#[inline(always)]
pub(crate) fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, v| ok & v.is_finite())
}

/// [`from_chained`] of each row of `x` (row-major, 6 values per row), written into the same
/// row of `q`, in order, up to the first failing row; rows beyond the shorter of `x` and `q`
/// are ignored (see [`to_chained_into`]).
///
/// # Errors
/// The first failing row, with the one-state map's error.
pub fn from_chained_into(x: &[f64], q: &mut [f64]) -> core::result::Result<(), RowFailure> {
    with_avx2(
        #[inline(always)]
        || from_chained_blocks(x, q),
    )
}

/// [`from_chained_into`], to be compiled in the caller's target features.
#[inline(always)]
fn from_chained_blocks(x: &[f64], out: &mut [f64]) -> core::result::Result<(), RowFailure> {
    let rows = (x.len() / 6).min(out.len() / 6);
    let mut angular = [[0.0; BLOCK]; 3];
    let mut tangent = [[0.0; BLOCK]; 3];
    let mut atans = [[0.0; BLOCK]; 3];
    let mut q = [[0.0; BLOCK]; 3];
    let mut positions_finite = [false; BLOCK];
    let mut regular = [false; BLOCK];
    for (b, (block, out)) in x[..6 * rows]
        .chunks(6 * BLOCK)
        .zip(out[..6 * rows].chunks_mut(6 * BLOCK))
        .enumerate()
    {
        let n = block.len() / 6;
        for (k, r) in block.chunks_exact(6).enumerate() {
            (angular[0][k], angular[1][k], angular[2][k]) = (r[1], r[3], r[5]);
            positions_finite[k] = r[0].is_finite() & r[2].is_finite() & r[4].is_finite();
        }
        // Without branches (vectorized); entries beyond the block's rows are computed and
        // ignored, and so are the tangents of rows that are not moderate.
        for k in 0..BLOCK {
            let (x2, x4, x6) = (angular[0][k], angular[1][k], angular[2][k]);
            let t = tangents(x2, x4, x6);
            (tangent[0][k], tangent[1][k], tangent[2][k]) = (t[0], t[1], t[2]);
        }
        for (t, a) in tangent.iter().zip(&mut atans) {
            atan_slice(&t[..n], a);
        }
        // The angles of `from_atans`, and whether `from_chained` returns them (a finite,
        // moderate row whose result is finite), again without branches.
        for k in 0..BLOCK {
            let (x2, x4, x6) = (angular[0][k], angular[1][k], angular[2][k]);
            let a = [atans[0][k], atans[1][k], atans[2][k]];
            let [phi, th, psi] = angles_from_atans(a);
            (q[0][k], q[1][k], q[2][k]) = (phi, th, psi);
            regular[k] = is_moderate(x2, x4, x6)
                & positions_finite[k]
                & phi.is_finite()
                & th.is_finite()
                & psi.is_finite();
        }
        // What `from_chained` returns for a row that passes its checks.
        let value = |r: &[f64; 6], k: usize| [r[0], r[2], r[4], q[0][k], q[1][k], q[2][k]];
        let (rows, out) = (block.as_chunks::<6>().0, out.as_chunks_mut::<6>().0);
        if all(&regular[..n]) {
            for (k, (r, o)) in rows.iter().zip(out).enumerate() {
                *o = value(r, k);
            }
            continue;
        }
        for (k, (r, o)) in rows.iter().zip(out).enumerate() {
            *o = if regular[k] {
                value(r, k)
            } else {
                from_chained(&Vector6::from(*r))
                    .map_err(RowFailure::at(b * BLOCK + k))?
                    .into()
            };
        }
    }
    Ok(())
}

/// Batches with at least this many rows are shared over the cores by [`in_ranges`].
const PARALLEL_ROWS: usize = 32_768;

/// Rows of a range of [`in_ranges`].
const RANGE_ROWS: usize = 8192;

/// `write(x_range, y_range, first_row)` over the rows of `x` (`n_in` values a row) and `y`
/// (`n_out` a row), rows beyond the shorter of the two ignored: in one call below 32,768
/// rows, else in ranges of 8192 rows over rayon's pool, each range's first row given. A range stops at its
/// first failing row, `Err((row in the range, error))`; the result is the first failing row
/// of the whole batch, `Err((row in the batch, error))`.
///
/// `write` is a batch map of this module (e.g. [`to_chained_into`]) or any row loop.
///
/// # Errors
/// The first failing row, with `write`'s error.
///
/// # Example
/// ```
/// use auv_core::transforms::rows::{in_ranges, to_chained_into};
/// let q = vec![0.1; 6 * 100_000];
/// let mut x = vec![0.0; 6 * 100_000];
/// in_ranges(&q, 6, &mut x, 6, |q, x, _| to_chained_into(q, x).map_err(|f| (f.row, f.error)))?;
/// assert_eq!(x[..6], x[6 * 99_999..]);
/// # Ok::<(), (usize, auv_core::Error)>(())
/// ```
pub fn in_ranges<E: Send>(
    x: &[f64],
    n_in: usize,
    y: &mut [f64],
    n_out: usize,
    write: impl Fn(&[f64], &mut [f64], usize) -> core::result::Result<(), (usize, E)> + Sync,
) -> core::result::Result<(), (usize, E)> {
    let rows = (x.len() / n_in.max(1)).min(y.len() / n_out.max(1));
    let (x, y) = (&x[..rows * n_in], &mut y[..rows * n_out]);
    // Rows without values (a zero width) cannot be split; they are one call.
    if rows < PARALLEL_ROWS || n_in == 0 || n_out == 0 {
        return write(x, y, 0);
    }
    x.par_chunks(RANGE_ROWS * n_in)
        .zip(y.par_chunks_mut(RANGE_ROWS * n_out))
        .enumerate()
        .filter_map(|(k, (x, y))| {
            let first = k * RANGE_ROWS;
            write(x, y, first).err().map(|(i, e)| (first + i, e))
        })
        .min_by_key(|(row, _)| *row)
        .map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `write` for [`in_ranges`]: `y = x₀ + x₁` per row of two values, failing at the rows
    /// `bad` (indices in the batch).
    fn sum_failing_at(
        bad: Vec<usize>,
    ) -> impl Fn(&[f64], &mut [f64], usize) -> core::result::Result<(), (usize, usize)> + Sync {
        move |x, y, first| {
            for (i, (x, y)) in x.chunks_exact(2).zip(y.iter_mut()).enumerate() {
                if bad.contains(&(first + i)) {
                    return Err((i, first + i));
                }
                *y = x[0] + x[1];
            }
            Ok(())
        }
    }

    /// Every row is computed once, and the error is the first failing row of the whole
    /// batch, wherever the failing rows are; a small batch is one call.
    #[test]
    fn in_ranges_covers_every_row_and_reports_the_first_failing_one() {
        let rows = 3 * PARALLEL_ROWS + 7;
        let x: Vec<f64> = (0..rows * 2).map(|i| i as f64).collect();
        let mut y = vec![-1.0; rows];
        assert!(in_ranges(&x, 2, &mut y, 1, sum_failing_at(vec![])).is_ok());
        assert!(y.iter().enumerate().all(|(i, &v)| v == (4 * i + 1) as f64));
        for bad in [
            vec![rows - 1],
            vec![2 * PARALLEL_ROWS, rows - 1],
            vec![rows - 1, 5],
            vec![6 * RANGE_ROWS + 3],
            vec![10 * RANGE_ROWS, 3 * RANGE_ROWS + 1, 9 * RANGE_ROWS + 2],
            vec![RANGE_ROWS - 1, RANGE_ROWS],
        ] {
            let first = *bad.iter().min().unwrap();
            let result = in_ranges(&x, 2, &mut y, 1, sum_failing_at(bad.clone()));
            // The row in the batch, and the error `write` gave for it (its own row index).
            assert_eq!(result, Err((first, first)), "{bad:?}");
        }
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let small = vec![1.0; 2 * (PARALLEL_ROWS - 1)];
        let mut out = vec![0.0; PARALLEL_ROWS - 1];
        let counted = |x: &[f64], y: &mut [f64], first| {
            calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            sum_failing_at(vec![])(x, y, first)
        };
        assert!(in_ranges(&small, 2, &mut out, 1, counted).is_ok());
        assert_eq!(calls.into_inner(), 1);
        assert!(out.iter().all(|&v| v == 2.0));
    }
}
