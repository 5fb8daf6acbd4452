//! 3-D paths parametrized by arc length: straight legs and circular arcs with a constant
//! descent (helical arcs), chained end to end.
//!
//! Coordinates are North–East–Down. A horizontal direction is given by its *course* `χ`,
//! measured from north towards east, so `t_h = (cos χ, sin χ)`; an arc turning to starboard
//! (clockwise seen from above, yaw rate `r > 0`) has a positive sweep. The vertical direction
//! is the *flight-path angle* `γ` of the path, positive when it climbs: `dz/ds = −sin γ`.
//!
//! Every segment is parametrized by its 3-D arc length `s`, so `‖dp/ds‖ = 1`; a [`Path`] joins
//! segments and is parametrized by the total arc length.
//!
//! The errors of a position `p` relative to the path point at `s` ([`Path::errors`]) are
//! decoupled, as in Fossen's LOS guidance (*Handbook of Marine Craft Hydrodynamics and Motion
//! Control*, 2nd ed., 2021, §12.4): the along-track and cross-track errors are the horizontal
//! offset expressed in the path-tangential frame rotated by `χ_p(s)`,
//!
//! ```text
//! [e_x]   [ cos χ_p   sin χ_p] [x − x_p(s)]
//! [e_y] = [−sin χ_p   cos χ_p] [y − y_p(s)]        e_z = z − z_p(s),
//! ```
//!
//! `e_y > 0` to starboard of the path, `e_z > 0` below it.

use nalgebra::{Vector2, Vector3};

use crate::geometry::so2::wrap_angle;
use crate::{Error, Result};

/// One piece of a [`Path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// A straight leg from `start` to `end` (3-D: it may descend or climb).
    Line {
        /// First point.
        start: Vector3<f64>,
        /// Last point.
        end: Vector3<f64>,
    },
    /// A circular arc in the horizontal plane with a constant rate of descent (a helix when
    /// `z_end ≠ z_start`).
    Arc {
        /// Centre of the circle (north, east).
        center: Vector2<f64>,
        /// Radius (> 0).
        radius: f64,
        /// Polar angle of the first point about the centre, from north towards east: the
        /// first point is `center + radius (cos α₀, sin α₀)`.
        start_angle: f64,
        /// Signed angle swept: positive to starboard (clockwise from above).
        sweep: f64,
        /// Depth of the first point.
        z_start: f64,
        /// Depth of the last point.
        z_end: f64,
    },
}

impl Segment {
    /// The 3-D arc length.
    #[must_use]
    pub fn length(&self) -> f64 {
        match *self {
            Self::Line { start, end } => (end - start).norm(),
            Self::Arc {
                radius,
                sweep,
                z_start,
                z_end,
                ..
            } => (radius * sweep).hypot(z_end - z_start),
        }
    }

    /// The horizontal length (the length of the projection on the horizontal plane).
    #[must_use]
    pub fn horizontal_length(&self) -> f64 {
        match *self {
            Self::Line { start, end } => (end.xy() - start.xy()).norm(),
            Self::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    /// The point at arc length `s` from the start (`s` is clamped to the segment).
    #[must_use]
    pub fn point(&self, s: f64) -> Vector3<f64> {
        let l = self.length();
        let f = if l > 0.0 {
            (s / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        match *self {
            Self::Line { start, end } => start + (end - start) * f,
            Self::Arc {
                center,
                radius,
                start_angle,
                sweep,
                z_start,
                z_end,
            } => {
                let a = start_angle + sweep * f;
                Vector3::new(
                    center.x + radius * a.cos(),
                    center.y + radius * a.sin(),
                    z_start + (z_end - z_start) * f,
                )
            }
        }
    }

    /// The unit tangent `dp/ds` at arc length `s`.
    #[must_use]
    pub fn tangent(&self, s: f64) -> Vector3<f64> {
        let l = self.length();
        match *self {
            Self::Line { start, end } => (end - start) / l,
            Self::Arc {
                radius,
                start_angle,
                sweep,
                z_start,
                z_end,
                ..
            } => {
                let a = start_angle + sweep * (s / l).clamp(0.0, 1.0);
                let w = radius * sweep / l; // horizontal speed per unit arc length, signed
                Vector3::new(-w * a.sin(), w * a.cos(), (z_end - z_start) / l)
            }
        }
    }

    /// The course `χ_p` of the path at `s` (the azimuth of the horizontal tangent).
    #[must_use]
    pub fn course(&self, s: f64) -> f64 {
        let t = self.tangent(s);
        t.y.atan2(t.x)
    }

    /// The curvature vector `d²p/ds²` at `s` (zero on a line; on an arc, horizontal and
    /// pointing at the axis, of length `R (α′)²` with `α′ = sweep / length`).
    #[must_use]
    pub fn curvature_vector(&self, s: f64) -> Vector3<f64> {
        match *self {
            Self::Line { .. } => Vector3::zeros(),
            Self::Arc {
                radius,
                start_angle,
                sweep,
                ..
            } => {
                let l = self.length();
                let a = start_angle + sweep * (s / l).clamp(0.0, 1.0);
                let w = sweep / l;
                Vector3::new(a.cos(), a.sin(), 0.0) * (-radius * w * w)
            }
        }
    }

    /// The flight-path angle `γ_p` (positive climbing), constant on a segment.
    #[must_use]
    pub fn flight_path_angle(&self) -> f64 {
        match *self {
            Self::Line { start, end } => (start.z - end.z).atan2(self.horizontal_length()),
            Self::Arc { z_start, z_end, .. } => (z_start - z_end).atan2(self.horizontal_length()),
        }
    }

    /// The signed curvature of the horizontal projection (`1/R`, positive to starboard; 0 on a
    /// line), as a function of the horizontal arc length.
    #[must_use]
    pub fn horizontal_curvature(&self) -> f64 {
        match *self {
            Self::Line { .. } => 0.0,
            Self::Arc { radius, sweep, .. } => sweep.signum() / radius,
        }
    }

    /// The arc length of the point of the segment nearest to `p` (3-D distance).
    #[must_use]
    pub fn closest(&self, p: &Vector3<f64>) -> f64 {
        let l = self.length();
        match *self {
            Self::Line { start, end } => {
                let d = end - start;
                (((p - start).dot(&d)) / d.norm_squared()).clamp(0.0, 1.0) * l
            }
            Self::Arc { .. } => {
                // The distance along a helical arc has at most a few local minima per turn:
                // sample it finely, then refine the best sample by golden-section search.
                let n = ((l / self.radius_or(1.0)).ceil() as usize * 16).max(32);
                let d2 = |s: f64| (self.point(s) - p).norm_squared();
                let mut best = 0.0;
                let mut best_d = d2(0.0);
                for i in 1..=n {
                    let s = l * i as f64 / n as f64;
                    let d = d2(s);
                    if d < best_d {
                        best = s;
                        best_d = d;
                    }
                }
                let h = l / n as f64;
                golden_section(d2, (best - h).max(0.0), (best + h).min(l))
            }
        }
    }

    fn radius_or(&self, default: f64) -> f64 {
        match *self {
            Self::Arc { radius, .. } => radius,
            Self::Line { .. } => default,
        }
    }

    /// The point at the end.
    #[must_use]
    pub fn end(&self) -> Vector3<f64> {
        self.point(self.length())
    }
}

/// Minimizes a unimodal `f` on `[a, b]` (to a relative bracket of 1e-12).
fn golden_section(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = (5.0_f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if (b - a).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs())) {
            break;
        }
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    (a + b) / 2.0
}

/// The errors of a position relative to a point of a path (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathErrors {
    /// Along-track error `e_x` (m): positive ahead of the path point.
    pub along: f64,
    /// Cross-track error `e_y` (m): positive to starboard of the path.
    pub cross: f64,
    /// Vertical-track error `e_z` (m): positive below the path.
    pub vertical: f64,
}

/// A path: segments joined end to end, parametrized by the total arc length `s ∈ [0, L]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    segments: Vec<Segment>,
    /// Arc length at the start of each segment, and the total length last.
    starts: Vec<f64>,
}

impl Path {
    /// A path of `segments`, each starting where the previous one ends.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`segments`) for no segment, a segment of zero length, a
    /// non-finite coordinate, an arc of non-positive radius, or a gap of more than 1 µm
    /// between consecutive segments (value: the index of the segment).
    pub fn new(segments: Vec<Segment>) -> Result<Self> {
        let bad = |i: usize, reason: &'static str| Error::InvalidParameter {
            name: "segments",
            value: i as f64,
            reason,
        };
        if segments.is_empty() {
            return Err(bad(0, "a path needs at least one segment"));
        }
        let mut starts = Vec::with_capacity(segments.len() + 1);
        let mut s = 0.0;
        for (i, seg) in segments.iter().enumerate() {
            let finite = match *seg {
                Segment::Line { start, end } => {
                    start.iter().chain(end.iter()).all(|v| v.is_finite())
                }
                Segment::Arc {
                    center,
                    radius,
                    start_angle,
                    sweep,
                    z_start,
                    z_end,
                } => {
                    if radius.is_finite() && radius <= 0.0 {
                        return Err(bad(i, "an arc's radius must be positive"));
                    }
                    center.iter().all(|v| v.is_finite())
                        && [radius, start_angle, sweep, z_start, z_end]
                            .iter()
                            .all(|v| v.is_finite())
                }
            };
            if !finite {
                return Err(bad(i, "segment coordinates must be finite"));
            }
            let l = seg.length();
            if l.is_nan() || l <= 0.0 {
                return Err(bad(i, "a segment must have a positive length"));
            }
            if i > 0 && (segments[i - 1].end() - seg.point(0.0)).norm() > 1e-6 {
                return Err(bad(i, "a segment must start where the previous one ends"));
            }
            starts.push(s);
            s += l;
        }
        starts.push(s);
        Ok(Self { segments, starts })
    }

    /// The segments.
    #[must_use]
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The total arc length `L`.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.starts[self.segments.len()]
    }

    /// The arc length at the start of segment `i` (and `L` for `i = segments().len()`).
    #[must_use]
    pub fn segment_start(&self, i: usize) -> f64 {
        self.starts[i.min(self.segments.len())]
    }

    /// The index of the segment holding arc length `s` (clamped to the path; at a joint, the
    /// later segment).
    #[must_use]
    pub fn segment_at(&self, s: f64) -> usize {
        let n = self.segments.len();
        self.starts[1..n].partition_point(|&b| b <= s)
    }

    fn local(&self, s: f64) -> (&Segment, f64) {
        let i = self.segment_at(s);
        (&self.segments[i], s - self.starts[i])
    }

    /// The point at arc length `s`; beyond the ends the path is continued along its end
    /// tangents (a vehicle that overshoots keeps a defined target).
    #[must_use]
    pub fn point(&self, s: f64) -> Vector3<f64> {
        let l = self.length();
        if s < 0.0 {
            let first = &self.segments[0];
            return first.point(0.0) + first.tangent(0.0) * s;
        }
        if s > l {
            let last = &self.segments[self.segments.len() - 1];
            return last.end() + last.tangent(last.length()) * (s - l);
        }
        let (seg, local) = self.local(s);
        seg.point(local)
    }

    /// The unit tangent at `s` (the end tangents beyond the ends).
    #[must_use]
    pub fn tangent(&self, s: f64) -> Vector3<f64> {
        let (seg, local) = self.local(s.clamp(0.0, self.length()));
        seg.tangent(local)
    }

    /// The curvature vector `d²p/ds²` at `s` (zero beyond the ends).
    #[must_use]
    pub fn curvature_vector(&self, s: f64) -> Vector3<f64> {
        if s < 0.0 || s > self.length() {
            return Vector3::zeros();
        }
        let (seg, local) = self.local(s);
        seg.curvature_vector(local)
    }

    /// The course `χ_p(s)` of the path, in (−π, π].
    #[must_use]
    pub fn course(&self, s: f64) -> f64 {
        let t = self.tangent(s);
        wrap_angle(t.y.atan2(t.x))
    }

    /// The flight-path angle `γ_p(s)` (positive climbing).
    #[must_use]
    pub fn flight_path_angle(&self, s: f64) -> f64 {
        self.local(s.clamp(0.0, self.length()))
            .0
            .flight_path_angle()
    }

    /// The signed horizontal curvature at `s` (positive turning to starboard).
    #[must_use]
    pub fn horizontal_curvature(&self, s: f64) -> f64 {
        if s < 0.0 || s > self.length() {
            return 0.0;
        }
        self.local(s).0.horizontal_curvature()
    }

    /// The errors of `p` relative to the path point at `s` (see the [module docs](self)).
    #[must_use]
    pub fn errors(&self, s: f64, p: &Vector3<f64>) -> PathErrors {
        let q = self.point(s);
        let chi = self.course(s);
        let (sin, cos) = chi.sin_cos();
        let d = p - q;
        PathErrors {
            along: cos * d.x + sin * d.y,
            cross: -sin * d.x + cos * d.y,
            vertical: d.z,
        }
    }

    /// The arc length of the point of the path nearest to `p` (3-D distance; the first of
    /// equally near points).
    #[must_use]
    pub fn closest(&self, p: &Vector3<f64>) -> f64 {
        let mut best = (f64::INFINITY, 0.0);
        for (i, seg) in self.segments.iter().enumerate() {
            let local = seg.closest(p);
            let d = (seg.point(local) - p).norm_squared();
            if d < best.0 {
                best = (d, self.starts[i] + local);
            }
        }
        best.1
    }
}
