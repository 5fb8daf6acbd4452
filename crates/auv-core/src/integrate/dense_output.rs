//! Dense output: a continuous extension of the discrete Runge–Kutta solution.
//!
//! Over one accepted step `[t_old, t_old + h]` the solution is approximated by the quartic
//! `y(t_old + x h) ≈ y_old + h Σ_{j=1..4} q_j x^j`, with `Q = K P` built from the seven stages
//! `K` of the step and the matrix [`DormandPrince54::P`](super::DormandPrince54::P)
//! (Shampine 1986; scipy's `RkDenseOutput`). The interpolant is exact at both ends of the step
//! (to rounding) and fourth-order accurate inside it, so its error is `O(h⁵)` per step like
//! the error of the method itself. [`OdeSolution`] chains the interpolants of all steps, as
//! scipy's `OdeSolution`.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

use super::tableau::DormandPrince54;
use crate::Error;

/// The interpolant over one step (scipy's `RkDenseOutput`).
///
/// A step of length zero (integration over an empty span) gives a constant interpolant.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseSegment<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    t_old: f64,
    t: f64,
    h: f64,
    y_old: OVector<f64, D>,
    q: [OVector<f64, D>; 4],
}

impl<D: Dim> DenseSegment<D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The interpolant of a Dormand–Prince step from `(t_old, y_old)` to `t` with stages `k`.
    #[must_use]
    pub fn from_stages(
        t_old: f64,
        t: f64,
        y_old: OVector<f64, D>,
        k: &[OVector<f64, D>; 7],
    ) -> Self {
        let q = std::array::from_fn(|j| {
            let mut acc = &k[0] * DormandPrince54::P[0][j];
            for (i, ki) in k.iter().enumerate().skip(1) {
                acc += ki * DormandPrince54::P[i][j];
            }
            acc
        });
        Self {
            t_old,
            t,
            h: t - t_old,
            y_old,
            q,
        }
    }

    /// A constant interpolant (for a step of length zero).
    #[must_use]
    pub fn constant(t_old: f64, t: f64, y: OVector<f64, D>) -> Self {
        let dim = y.shape_generic().0;
        Self {
            t_old,
            t,
            h: t - t_old,
            y_old: y,
            q: std::array::from_fn(|_| OVector::zeros_generic(dim, U1)),
        }
    }

    /// An interpolant from its parts, as returned by [`y_old`](Self::y_old) and
    /// [`q`](Self::q): `y(t_old + x h) = y_old + h Σ_j q_j x^j` with `h = t − t_old`.
    #[must_use]
    pub fn from_parts(t_old: f64, t: f64, y_old: OVector<f64, D>, q: [OVector<f64, D>; 4]) -> Self {
        Self {
            t_old,
            t,
            h: t - t_old,
            y_old,
            q,
        }
    }

    /// The state at the start of the step.
    #[must_use]
    pub fn y_old(&self) -> &OVector<f64, D> {
        &self.y_old
    }

    /// The coefficients `q_1 … q_4` of the quartic (zero for a constant interpolant).
    #[must_use]
    pub fn q(&self) -> &[OVector<f64, D>; 4] {
        &self.q
    }

    /// Start of the step.
    #[must_use]
    pub fn t_old(&self) -> f64 {
        self.t_old
    }

    /// End of the step.
    #[must_use]
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Evaluates the interpolant at `t` (meant for `t` in the step; extrapolates outside).
    #[must_use]
    pub fn evaluate(&self, t: f64) -> OVector<f64, D> {
        if self.h == 0.0 {
            return self.y_old.clone();
        }
        let x = (t - self.t_old) / self.h;
        // p = cumprod([x, x, x, x]) as in scipy.
        let p1 = x;
        let p2 = p1 * x;
        let p3 = p2 * x;
        let p4 = p3 * x;
        let qp = &self.q[0] * p1 + &self.q[1] * p2 + &self.q[2] * p3 + &self.q[3] * p4;
        qp * self.h + &self.y_old
    }
}

/// A continuous solution: the chain of the per-step interpolants (scipy's `OdeSolution`).
///
/// Segment `i` is used on `[ts[i], ts[i+1]]`; at a breakpoint the segment with the lower index
/// is chosen, as in scipy.
#[derive(Debug, Clone, PartialEq)]
pub struct OdeSolution<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    ts: Vec<f64>,
    segments: Vec<DenseSegment<D>>,
}

impl<D: Dim> Default for OdeSolution<D>
where
    DefaultAllocator: Allocator<D>,
{
    fn default() -> Self {
        Self {
            ts: Vec::new(),
            segments: Vec::new(),
        }
    }
}

impl<D: Dim> OdeSolution<D>
where
    DefaultAllocator: Allocator<D>,
{
    /// An empty solution starting at `t0` (no segment yet).
    #[must_use]
    pub fn new(t0: f64) -> Self {
        Self {
            ts: vec![t0],
            segments: Vec::new(),
        }
    }

    /// A solution from its breakpoints and interpolants (as returned by [`ts`](Self::ts) and
    /// [`segments`](Self::segments)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`ts`) unless there is one more breakpoint than segments.
    pub fn from_parts(ts: Vec<f64>, segments: Vec<DenseSegment<D>>) -> Result<Self, Error> {
        if ts.len() != segments.len() + 1 {
            return Err(Error::InvalidParameter {
                name: "ts",
                value: ts.len() as f64,
                reason: "there must be one more breakpoint than interpolants (value = breakpoints)",
            });
        }
        Ok(Self { ts, segments })
    }

    /// Appends the interpolant of the next step, valid up to `t_end` (the end of the step, or
    /// the time of a terminal event inside it).
    pub fn push(&mut self, segment: DenseSegment<D>, t_end: f64) {
        if self.ts.is_empty() {
            self.ts.push(segment.t_old);
        }
        self.ts.push(t_end);
        self.segments.push(segment);
    }

    /// The breakpoints `t0, t1, …` (one more than the segments).
    #[must_use]
    pub fn ts(&self) -> &[f64] {
        &self.ts
    }

    /// The per-step interpolants.
    #[must_use]
    pub fn segments(&self) -> &[DenseSegment<D>] {
        &self.segments
    }

    /// Smallest time covered.
    #[must_use]
    pub fn t_min(&self) -> f64 {
        self.bounds().0
    }

    /// Largest time covered.
    #[must_use]
    pub fn t_max(&self) -> f64 {
        self.bounds().1
    }

    fn bounds(&self) -> (f64, f64) {
        match (self.ts.first(), self.ts.last()) {
            (Some(&a), Some(&b)) => (a.min(b), a.max(b)),
            _ => (f64::NAN, f64::NAN),
        }
    }

    /// Evaluates the solution at `t`, which must lie in `[t_min, t_max]`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`name = "t"`) if `t` is NaN or outside the span, or if the
    /// solution has no segment.
    pub fn evaluate(&self, t: f64) -> Result<OVector<f64, D>, Error> {
        let (lo, hi) = self.bounds();
        if self.segments.is_empty() {
            return Err(Error::InvalidParameter {
                name: "t",
                value: t,
                reason: "the dense solution has no step",
            });
        }
        if t.is_nan() || t < lo || t > hi {
            return Err(Error::InvalidParameter {
                name: "t",
                value: t,
                reason: "outside the time span of the dense solution",
            });
        }
        Ok(self.evaluate_unchecked(t))
    }

    /// Evaluates the solution at `t` without checking the span: outside it the first or last
    /// interpolant is extrapolated (no accuracy guarantee, as in scipy). Returns zeros if there
    /// is no segment.
    #[must_use]
    pub fn evaluate_unchecked(&self, t: f64) -> OVector<f64, D> {
        let n = self.segments.len();
        if n == 0 {
            // No step: zeros of the static dimension (an empty vector for a dynamic one).
            return OVector::zeros_generic(D::from_usize(D::try_to_usize().unwrap_or(0)), U1);
        }
        let ascending = self.ts[self.ts.len() - 1] >= self.ts[0];
        let segment = if ascending {
            // searchsorted(ts, t, side="left")
            let ind = self.ts.partition_point(|&s| s < t);
            ind.saturating_sub(1).min(n - 1)
        } else {
            // searchsorted(ts[::-1], t, side="right") on the reversed (ascending) breakpoints.
            let m = self.ts.len();
            let ind = m - self.ts.partition_point(|&s| s > t);
            n - 1 - ind.saturating_sub(1).min(n - 1)
        };
        self.segments[segment].evaluate(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    fn linear(t_old: f64, t: f64) -> DenseSegment<nalgebra::U1> {
        // y' = 1: every stage is 1, so the interpolant is y_old + (t - t_old).
        let k = [Vector1::new(1.0); 7];
        DenseSegment::from_stages(t_old, t, Vector1::new(t_old), &k)
    }

    #[test]
    fn segment_reproduces_linear_solution() {
        let s = linear(1.0, 1.5);
        for &t in &[1.0, 1.1, 1.25, 1.5] {
            assert!((s.evaluate(t)[0] - t).abs() < 1e-15);
        }
    }

    #[test]
    fn segment_selection_both_directions() {
        let mut f = OdeSolution::new(0.0);
        f.push(linear(0.0, 1.0), 1.0);
        f.push(DenseSegment::constant(1.0, 2.0, Vector1::new(7.0)), 2.0);
        assert!((f.evaluate(0.5).unwrap()[0] - 0.5).abs() < 1e-15);
        // The lower segment is used at a breakpoint.
        assert!((f.evaluate(1.0).unwrap()[0] - 1.0).abs() < 1e-15);
        assert_eq!(f.evaluate(1.5).unwrap()[0], 7.0);
        assert!(f.evaluate(2.5).is_err());
        assert!(f.evaluate(f64::NAN).is_err());

        let mut b = OdeSolution::new(0.0);
        b.push(DenseSegment::constant(0.0, -1.0, Vector1::new(3.0)), -1.0);
        b.push(DenseSegment::constant(-1.0, -2.0, Vector1::new(4.0)), -2.0);
        assert_eq!(b.evaluate(-0.5).unwrap()[0], 3.0);
        assert_eq!(b.evaluate(-1.0).unwrap()[0], 3.0);
        assert_eq!(b.evaluate(-1.5).unwrap()[0], 4.0);
        assert_eq!((b.t_min(), b.t_max()), (-2.0, 0.0));
    }
}
