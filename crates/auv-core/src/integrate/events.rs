//! Events: zero crossings of functions `g(t, y)` located on the dense output.
//!
//! As in scipy's `solve_ivp`: after every accepted step each event function is evaluated at
//! the new point; a sign change (or a zero) between the old and the new value, in the allowed
//! [`Direction`], marks the event as active in the step; its time is then found by Brent's
//! method (`brentq`, with `xtol = rtol = 4ε`) applied to `t ↦ g(t, y(t))` with `y(t)` the
//! step's quartic interpolant. An event with a count limit ([`Event::terminal`],
//! [`Event::terminal_after`]) stops the integration at its time once it has occurred that many
//! times; the final state is the interpolated state there.
//!
//! References: R. P. Brent, *Algorithms for Minimization without Derivatives*, ch. 4 (1973);
//! scipy's `scipy/optimize/Zeros/brentq.c` (ported here line by line) and
//! `scipy/integrate/_ivp/ivp.py` (`find_active_events`, `handle_events`).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector};

/// Which zero crossings of an event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Direction {
    /// From negative to positive only (scipy `direction > 0`).
    Increasing,
    /// From positive to negative only (scipy `direction < 0`).
    Decreasing,
    /// Both (scipy `direction = 0`, the default).
    #[default]
    Either,
}

/// A boxed event function.
type EventFn<'a, D> = Box<dyn FnMut(f64, &OVector<f64, D>) -> f64 + 'a>;

/// An event function `g(t, y)` whose zeros are located during the integration.
///
/// ```
/// use auv_core::integrate::{Direction, Event};
/// use nalgebra::Vector2;
/// // Stop when the height y[0] reaches 0 while falling.
/// let hit_ground = Event::new(|_t, y: &Vector2<f64>| y[0]).terminal().direction(Direction::Decreasing);
/// assert_eq!(hit_ground.max_events(), Some(1));
/// ```
pub struct Event<'a, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    g: EventFn<'a, D>,
    max_events: Option<usize>,
    direction: Direction,
}

impl<D: Dim> std::fmt::Debug for Event<'_, D>
where
    DefaultAllocator: Allocator<D>,
{
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("max_events", &self.max_events)
            .field("direction", &self.direction)
            .finish_non_exhaustive()
    }
}

impl<'a, D: Dim> Event<'a, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// A non-terminal event counting crossings in either direction.
    pub fn new(g: impl FnMut(f64, &OVector<f64, D>) -> f64 + 'a) -> Self {
        Self {
            g: Box::new(g),
            max_events: None,
            direction: Direction::Either,
        }
    }

    /// Makes the event terminal: the integration stops at its first occurrence
    /// (scipy `terminal = True`).
    #[must_use]
    pub fn terminal(self) -> Self {
        self.terminal_after(1)
    }

    /// Stops the integration at the `count`-th occurrence (scipy `terminal = count`);
    /// `count = 0` makes the event non-terminal again (scipy `terminal = 0`).
    #[must_use]
    pub fn terminal_after(mut self, count: usize) -> Self {
        self.max_events = if count == 0 { None } else { Some(count) };
        self
    }

    /// Sets the direction of the crossings that count.
    #[must_use]
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// The occurrence count at which the integration stops (`None`: never).
    #[must_use]
    pub fn max_events(&self) -> Option<usize> {
        self.max_events
    }

    /// The direction of the crossings that count.
    #[must_use]
    pub fn crossing_direction(&self) -> Direction {
        self.direction
    }

    /// Evaluates the event function.
    pub fn value(&mut self, t: f64, y: &OVector<f64, D>) -> f64 {
        (self.g)(t, y)
    }
}

/// Whether an event with values `g` (old) and `g_new` (new) is active in a step
/// (scipy's `find_active_events`).
#[must_use]
pub fn is_active(g: f64, g_new: f64, direction: Direction) -> bool {
    let up = g <= 0.0 && g_new >= 0.0;
    let down = g >= 0.0 && g_new <= 0.0;
    match direction {
        Direction::Increasing => up,
        Direction::Decreasing => down,
        Direction::Either => up || down,
    }
}

/// Result of [`brentq`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root estimate.
    pub x: f64,
    /// Whether the tolerance was met (otherwise the iteration limit was hit, or the bracket
    /// had no sign change).
    pub converged: bool,
    /// Number of function evaluations.
    pub function_calls: usize,
}

/// Brent's root finder on the bracket `[xa, xb]`, a port of scipy's `brentq.c`.
///
/// Stops when the bracket half-width is below `(xtol + rtol |x|)/2` or `f(x) = 0`. If
/// `f(xa)` and `f(xb)` have the same sign (or one is NaN), returns `converged = false`.
pub fn brentq(
    mut f: impl FnMut(f64) -> f64,
    xa: f64,
    xb: f64,
    xtol: f64,
    rtol: f64,
    max_iter: usize,
) -> Root {
    let (mut xpre, mut xcur) = (xa, xb);
    let (mut xblk, mut fblk, mut spre, mut scur) = (0.0, 0.0, 0.0, 0.0);
    let mut fpre = f(xpre);
    let mut fcur = f(xcur);
    let mut calls = 2;
    if fpre == 0.0 {
        return Root {
            x: xpre,
            converged: true,
            function_calls: calls,
        };
    }
    if fcur == 0.0 {
        return Root {
            x: xcur,
            converged: true,
            function_calls: calls,
        };
    }
    if fpre.is_nan() || fcur.is_nan() || fpre.is_sign_negative() == fcur.is_sign_negative() {
        return Root {
            x: 0.0,
            converged: false,
            function_calls: calls,
        };
    }
    for _ in 0..max_iter {
        if fpre != 0.0 && fcur != 0.0 && fpre.is_sign_negative() != fcur.is_sign_negative() {
            xblk = xpre;
            fblk = fpre;
            spre = xcur - xpre;
            scur = spre;
        }
        if fblk.abs() < fcur.abs() {
            xpre = xcur;
            xcur = xblk;
            xblk = xpre;
            fpre = fcur;
            fcur = fblk;
            fblk = fpre;
        }
        let delta = (xtol + rtol * xcur.abs()) / 2.0;
        let sbis = (xblk - xcur) / 2.0;
        if fcur == 0.0 || sbis.abs() < delta {
            return Root {
                x: xcur,
                converged: true,
                function_calls: calls,
            };
        }
        if spre.abs() > delta && fcur.abs() < fpre.abs() {
            let stry = if xpre == xblk {
                // interpolate
                -fcur * (xcur - xpre) / (fcur - fpre)
            } else {
                // extrapolate
                let dpre = (fpre - fcur) / (xpre - xcur);
                let dblk = (fblk - fcur) / (xblk - xcur);
                -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            };
            if 2.0 * stry.abs() < spre.abs().min(3.0 * sbis.abs() - delta) {
                // good short step
                spre = scur;
                scur = stry;
            } else {
                spre = sbis;
                scur = sbis;
            }
        } else {
            spre = sbis;
            scur = sbis;
        }
        xpre = xcur;
        fpre = fcur;
        if scur.abs() > delta {
            xcur += scur;
        } else {
            xcur += if sbis > 0.0 { delta } else { -delta };
        }
        fcur = f(xcur);
        calls += 1;
    }
    Root {
        x: xcur,
        converged: false,
        function_calls: calls,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brentq_finds_sqrt2() {
        let r = brentq(
            |x| x * x - 2.0,
            0.0,
            2.0,
            4.0 * f64::EPSILON,
            4.0 * f64::EPSILON,
            100,
        );
        assert!(r.converged);
        assert!((r.x - 2f64.sqrt()).abs() < 1e-15, "{}", r.x);
    }

    #[test]
    fn brentq_reversed_bracket_and_endpoints() {
        let r = brentq(|x| x.cos(), 3.0, 0.0, 1e-14, 1e-14, 100);
        assert!(r.converged && (r.x - std::f64::consts::FRAC_PI_2).abs() < 1e-13);
        assert_eq!(brentq(|x| x, 0.0, 1.0, 1e-14, 1e-14, 100).x, 0.0);
        assert!(!brentq(|x| x * x + 1.0, -1.0, 1.0, 1e-14, 1e-14, 100).converged);
        assert!(!brentq(|_| f64::NAN, -1.0, 1.0, 1e-14, 1e-14, 100).converged);
    }

    #[test]
    fn activity_follows_direction() {
        assert!(is_active(-1.0, 1.0, Direction::Increasing));
        assert!(!is_active(-1.0, 1.0, Direction::Decreasing));
        assert!(is_active(1.0, -1.0, Direction::Decreasing));
        assert!(is_active(1.0, -1.0, Direction::Either));
        assert!(!is_active(1.0, 2.0, Direction::Either));
        assert!(is_active(0.0, 2.0, Direction::Increasing));
    }
}
