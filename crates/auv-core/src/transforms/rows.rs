//! The chained form (3.23) and its input maps (3.25) over many states at once: the rows of a
//! row-major buffer, as a numpy `(N, 6)` array holds them.
//!
//! Each function hands `f(i, result)` the result of the one-state map for row `i`, in row
//! order, and stops at the first error `f` returns; every result is bit for bit the one-state
//! map's, errors included. What the batch form saves is the trigonometry: the half angles of
//! a block of [`BLOCK`] rows are evaluated together by [`sin_cos_slice`], the four
//! arctangents of the inverse by [`atan_slice`] (four lanes at a time on CPUs with AVX2),
//! which halves the cost of a row of [`to_chained`](super::to_chained).

use nalgebra::{Vector4, Vector6};

use super::from_chained;

use super::chained_form::{HalfAngles, from_atans, moderate_tangents, to_chained_given};
use super::chained_input::{body_inputs_given, chained_inputs_given};
use crate::Result;
use crate::models::{check_finite, check_result};
use crate::trig::{atan_slice, sin_cos_slice};

/// Rows whose half angles are evaluated together (small enough for the buffers to stay in L1).
pub const BLOCK: usize = 64;

/// Calls `f(i, qᵢ, half angles of qᵢ)` for the rows of `q` (6 values each, a trailing partial
/// row ignored), in order, stopping at the first error of `f`.
fn each_with_half_angles<E>(
    q: &[f64],
    mut f: impl FnMut(usize, &Vector6<f64>, HalfAngles) -> core::result::Result<(), E>,
) -> core::result::Result<(), E> {
    let mut angles = [0.0; 3 * BLOCK];
    let mut sin = [0.0; 3 * BLOCK];
    let mut cos = [0.0; 3 * BLOCK];
    for (b, block) in q.chunks(6 * BLOCK).enumerate() {
        let rows = block.chunks_exact(6);
        let n = rows.len();
        for (a, r) in angles.chunks_exact_mut(3).zip(rows.clone()) {
            a.copy_from_slice(&[0.5 * r[3], 0.5 * r[4], 0.5 * r[5]]);
        }
        sin_cos_slice(&angles[..3 * n], &mut sin, &mut cos);
        for (i, ((r, s), c)) in rows
            .zip(sin.chunks_exact(3))
            .zip(cos.chunks_exact(3))
            .enumerate()
        {
            f(
                b * BLOCK + i,
                &Vector6::from_column_slice(r),
                HalfAngles::from_sin_cos(s, c),
            )?;
        }
    }
    Ok(())
}

/// `f(i, to_chained(qᵢ))` for each row `qᵢ` of `q` (row-major, 6 values per row), in order,
/// stopping at the first error of `f`.
///
/// # Errors
/// The first error `f` returns.
///
/// # Example
/// ```
/// use auv_core::transforms::{rows::to_chained_each, to_chained};
/// use nalgebra::Vector6;
/// let q = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 1.0, 2.0, 3.0, -0.1, 0.4, -0.3];
/// let mut x = Vec::new();
/// to_chained_each(&q, |_, r| r.map(|r| x.push(r)))?;
/// assert_eq!(x[1], to_chained(&Vector6::from_column_slice(&q[6..]))?);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn to_chained_each<E>(
    q: &[f64],
    mut f: impl FnMut(usize, Result<Vector6<f64>>) -> core::result::Result<(), E>,
) -> core::result::Result<(), E> {
    each_with_half_angles(q, |i, q, h| f(i, to_chained_given(q, h).map(|(x, _)| x)))
}

/// `f(i, chained_inputs(qᵢ, vᵢ))` for each pair of rows of `q` (6 values per row) and `v` (4
/// per row), in order, stopping at the first error of `f`; rows beyond the shorter of the two
/// are ignored.
///
/// # Errors
/// The first error `f` returns.
pub fn chained_inputs_each<E>(
    q: &[f64],
    v: &[f64],
    f: impl FnMut(usize, Result<Vector4<f64>>) -> core::result::Result<(), E>,
) -> core::result::Result<(), E> {
    each_pair_with_half_angles(q, v, chained_inputs_given, f)
}

/// `f(i, body_inputs(qᵢ, uᵢ))` for each pair of rows of `q` (6 values per row) and `u` (4 per
/// row), in order, stopping at the first error of `f`; rows beyond the shorter of the two are
/// ignored.
///
/// # Errors
/// The first error `f` returns.
pub fn body_inputs_each<E>(
    q: &[f64],
    u: &[f64],
    f: impl FnMut(usize, Result<Vector4<f64>>) -> core::result::Result<(), E>,
) -> core::result::Result<(), E> {
    each_pair_with_half_angles(q, u, body_inputs_given, f)
}

/// `f(i, map(qᵢ, wᵢ, half angles of qᵢ))` for the pairs of rows of `q` (6 values per row) and
/// `w` (4 per row), in order, rows beyond the shorter of the two ignored.
fn each_pair_with_half_angles<E>(
    q: &[f64],
    w: &[f64],
    map: impl Fn(&Vector6<f64>, &Vector4<f64>, HalfAngles) -> Result<Vector4<f64>>,
    mut f: impl FnMut(usize, Result<Vector4<f64>>) -> core::result::Result<(), E>,
) -> core::result::Result<(), E> {
    let rows = (q.len() / 6).min(w.len() / 4);
    let mut w = w.chunks_exact(4);
    each_with_half_angles(&q[..6 * rows], |i, q, h| {
        let wi = Vector4::from_column_slice(w.next().unwrap_or(&[0.0; 4]));
        f(i, map(q, &wi, h))
    })
}

/// `f(i, from_chained(xᵢ))` for each row `xᵢ` of `x` (row-major, 6 values per row), in order,
/// stopping at the first error of `f`.
///
/// # Errors
/// The first error `f` returns.
pub fn from_chained_each<E>(
    x: &[f64],
    mut f: impl FnMut(usize, Result<Vector6<f64>>) -> core::result::Result<(), E>,
) -> core::result::Result<(), E> {
    let mut tangents = [0.0; 4 * BLOCK];
    let mut atans = [0.0; 4 * BLOCK];
    let mut moderate = [false; BLOCK];
    for (b, block) in x.chunks(6 * BLOCK).enumerate() {
        let rows = block.chunks_exact(6);
        let n = rows.len();
        for ((t, m), r) in tangents
            .chunks_exact_mut(4)
            .zip(&mut moderate)
            .zip(rows.clone())
        {
            let tan = moderate_tangents(&Vector6::from_column_slice(r));
            *m = tan.is_some();
            t.copy_from_slice(&tan.unwrap_or([0.0; 4]));
        }
        atan_slice(&tangents[..4 * n], &mut atans);
        for (i, ((r, a), &m)) in rows.zip(atans.chunks_exact(4)).zip(&moderate).enumerate() {
            let x = Vector6::from_column_slice(r);
            let q = if m {
                // `from_chained`: the finiteness check, then the map and its result check.
                check_finite("x", x.as_slice())
                    .and_then(|()| check_result("x", from_atans(&x, [a[0], a[1], a[2], a[3]])))
            } else {
                from_chained(&x)
            };
            f(b * BLOCK + i, q)?;
        }
    }
    Ok(())
}
