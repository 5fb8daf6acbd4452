//! A path flown in time: the speed profile that respects the vehicle's limits, and the
//! flat-output reference it gives the book's trackers (§4.2).
//!
//! The speed along the path is the largest that respects three limits:
//!
//! * the cruise speed `U`;
//! * the turn rate `|χ̇| ≤ r_max` on each arc: `χ̇ = v cos γ / R`, so `v ≤ r_max R / cos γ`;
//! * the along-track acceleration `|s̈| ≤ a_max`: the vehicle slows down before an arc it must
//!   fly slowly and speeds up after it.
//!
//! With `c_j` the speed cap of segment `j` on `[a_j, b_j]`, the profile is the lower envelope
//!
//! ```text
//! v(s)² = min(U², min_j c_j² + 2 a_max · dist(s, [a_j, b_j]))
//! ```
//!
//! a piecewise-linear function of `s` (`v²` grows or falls at the rate `2 a_max`, or is
//! constant), so on each piece `s̈` is constant and `s(t)` a quadratic in closed form. The path
//! starts at the speed of its first point and goes on beyond its end at its last speed, along
//! the end tangent.
//!
//! The reference's flat outputs (eq. 4.1) are `(x, y, z) = p(s(t))`, with `x₆ = 0` (no roll):
//!
//! ```text
//! ṗ = t̂ ṡ,        p̈ = t̂ s̈ + (d²p/ds²) ṡ².
//! ```
//!
//! The chained form of the trackers needs `ẋ ≠ 0`: a path on which the course reaches ±90°
//! (a lawnmower's U-turn) stops the chained reference there ([`crate::SingularityKind`]
//! `StoppedReference`); line-of-sight guidance has no such limit.

use super::path::Path;
use crate::reference::{FlatOutputs, FlatTrajectory};
use crate::{Error, Result};
use nalgebra::Vector4;

/// The limits of the speed profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedLimits {
    /// The cruise speed `U` (m/s).
    pub speed: f64,
    /// The largest turn rate `r_max` (rad/s).
    pub max_turn_rate: f64,
    /// The largest along-track acceleration `a_max` (m/s²).
    pub max_acceleration: f64,
}

/// One piece of the profile: `v² = v0² + 2 a (s − s0)` on `[s0, s1]`, entered at time `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    s0: f64,
    s1: f64,
    t0: f64,
    v0: f64,
    a: f64,
}

/// A path flown with the speed profile of its [`SpeedLimits`], starting at `s = 0` at `t = 0`:
/// a [`FlatTrajectory`] for the book's trackers.
#[derive(Debug, Clone, PartialEq)]
pub struct PathReference {
    path: Path,
    pieces: Vec<Piece>,
    /// The time at the end of the path.
    duration: f64,
}

impl PathReference {
    /// `path` flown within `limits` (see the [module docs](self)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `speed`, `max_turn_rate` or `max_acceleration`
    /// unless each is positive and finite.
    pub fn new(path: Path, limits: &SpeedLimits) -> Result<Self> {
        for (name, v) in [
            ("speed", limits.speed),
            ("max_turn_rate", limits.max_turn_rate),
            ("max_acceleration", limits.max_acceleration),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be positive and finite",
                });
            }
        }
        let a = limits.max_acceleration;
        let u2 = limits.speed * limits.speed;
        let n = path.segments().len();
        // (a_j, b_j, c_j²) of each segment.
        let caps: Vec<(f64, f64, f64)> = (0..n)
            .map(|j| {
                let seg = &path.segments()[j];
                let curvature = seg.horizontal_curvature().abs();
                let cap = if curvature > 0.0 {
                    limits.max_turn_rate / (curvature * seg.flight_path_angle().cos())
                } else {
                    f64::INFINITY
                };
                let c2 = (cap * cap).min(u2);
                (path.segment_start(j), path.segment_start(j + 1), c2)
            })
            .collect();
        let v2 = |s: f64| {
            caps.iter().fold(u2, |m, &(lo, hi, c2)| {
                let d = if s < lo {
                    lo - s
                } else if s > hi {
                    s - hi
                } else {
                    0.0
                };
                m.min(2.0f64.mul_add(a * d, c2))
            })
        };
        // Breakpoints of the envelope: the joints; where a ramp out of one segment meets a
        // ramp into another; where a ramp reaches another segment's level or the cruise speed.
        let mut breaks: Vec<f64> = caps.iter().flat_map(|&(lo, hi, _)| [lo, hi]).collect();
        let levels: Vec<f64> = caps.iter().map(|c| c.2).chain([u2]).collect();
        for &(lo_i, hi_i, ci) in &caps {
            for &(lo_j, _, cj) in &caps {
                // ci + 2a(s − hi_i) = cj + 2a(lo_j − s)
                breaks.push((cj - ci + 2.0 * a * (lo_j + hi_i)) / (4.0 * a));
            }
            for &c in &levels {
                breaks.push(hi_i + (c - ci) / (2.0 * a));
                breaks.push(lo_i - (c - ci) / (2.0 * a));
            }
        }
        let length = path.length();
        breaks.retain(|s| s.is_finite() && *s >= 0.0 && *s <= length);
        breaks.push(0.0);
        breaks.push(length);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|x, y| (*x - *y).abs() <= 1e-9 * (1.0 + length));
        let mut pieces = Vec::with_capacity(breaks.len());
        let mut t = 0.0;
        for w in breaks.windows(2) {
            let (s0, s1) = (w[0], w[1]);
            let (q0, q1) = (v2(s0), v2(s1));
            let (v0, v1) = (q0.sqrt(), q1.sqrt());
            let acc = (q1 - q0) / (2.0 * (s1 - s0));
            let dt = if acc.abs() < 1e-12 {
                (s1 - s0) / v0
            } else {
                (v1 - v0) / acc
            };
            pieces.push(Piece {
                s0,
                s1,
                t0: t,
                v0,
                a: if acc.abs() < 1e-12 { 0.0 } else { acc },
            });
            t += dt;
        }
        Ok(Self {
            path,
            pieces,
            duration: t,
        })
    }

    /// The path.
    #[must_use]
    pub const fn path(&self) -> &Path {
        &self.path
    }

    /// The time to fly the whole path (s).
    #[must_use]
    pub const fn duration(&self) -> f64 {
        self.duration
    }

    /// `(s, ṡ, s̈)` at time `t` (before 0 and after the end, at the end speeds).
    #[must_use]
    pub fn progress(&self, t: f64) -> (f64, f64, f64) {
        let first = self.pieces[0];
        if t <= 0.0 {
            return (first.v0 * t, first.v0, 0.0);
        }
        let i = self.pieces.partition_point(|p| p.t0 <= t) - 1;
        let p = self.pieces[i];
        let tau = t - p.t0;
        if i == self.pieces.len() - 1 && t >= self.duration {
            let v_end = p.a.mul_add(self.duration - p.t0, p.v0);
            return ((t - self.duration).mul_add(v_end, p.s1), v_end, 0.0);
        }
        let s = (0.5 * p.a * tau).mul_add(tau, p.v0.mul_add(tau, p.s0));
        (s.min(p.s1), p.a.mul_add(tau, p.v0), p.a)
    }
}

impl FlatTrajectory for PathReference {
    fn flat_outputs(&self, t: f64) -> Result<FlatOutputs> {
        let (s, sd, sdd) = self.progress(t);
        let p = self.path.point(s);
        let tangent = self.path.tangent(s);
        let rate = tangent * sd;
        let accel = tangent * sdd + self.path.curvature_vector(s) * (sd * sd);
        Ok(FlatOutputs::new(
            Vector4::new(p.x, p.y, p.z, 0.0),
            Vector4::new(rate.x, rate.y, rate.z, 0.0),
            Vector4::new(accel.x, accel.y, accel.z, 0.0),
        ))
    }
}
