//! A path of bounded size: every `stride`-th pose, the stride doubling when the list is full.

use super::messages::Pose;

/// The poses of a path, decimated so that at most `max` are kept (memory stays flat).
///
/// Pose `k` (counting from 0) is kept when `k` is a multiple of the stride; when the list
/// reaches `max`, every other pose is dropped and the stride doubles, so the kept poses stay
/// evenly spaced over the whole run.
#[derive(Debug, Clone)]
pub(crate) struct DecimatedPath {
    poses: Vec<Pose>,
    stride: usize,
    seen: usize,
    max: usize,
    latest: Option<Pose>,
}

impl DecimatedPath {
    /// An empty path keeping at most `max` poses (at least 2).
    pub(crate) fn new(max: usize) -> Self {
        let max = max.max(2);
        Self {
            poses: Vec::with_capacity(max.min(4096) + 1),
            stride: 1,
            seen: 0,
            max,
            latest: None,
        }
    }

    /// Adds the next pose of the run.
    pub(crate) fn push(&mut self, pose: Pose) {
        if self.seen.is_multiple_of(self.stride) {
            self.poses.push(pose);
            if self.poses.len() >= self.max {
                let mut i = 0;
                self.poses.retain(|_| {
                    i += 1;
                    (i - 1) % 2 == 0
                });
                self.stride *= 2;
            }
        }
        self.seen += 1;
        self.latest = Some(pose);
    }

    /// The kept poses followed by the latest one (so a path always ends at the vehicle), in
    /// `out` (cleared first).
    pub(crate) fn snapshot(&self, out: &mut Vec<Pose>) {
        out.clear();
        out.extend_from_slice(&self.poses);
        if let Some(p) = self.latest
            && out.last() != Some(&p)
        {
            out.push(p);
        }
    }

    /// Number of poses a snapshot holds now.
    pub(crate) fn len(&self) -> usize {
        self.poses.len() + 1
    }

    /// Whether no pose was pushed yet.
    pub(crate) const fn is_empty(&self) -> bool {
        self.latest.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector6;

    fn pose(x: f64) -> Pose {
        Pose::of_configuration(&Vector6::new(x, 0.0, 0.0, 0.0, 0.0, 0.0))
    }

    #[test]
    fn stays_bounded_evenly_spaced_and_ends_at_the_latest_pose() {
        let mut path = DecimatedPath::new(100);
        let mut out = Vec::new();
        for k in 0..100_000 {
            path.push(pose(f64::from(k)));
            path.snapshot(&mut out);
            assert!(out.len() <= 101);
            assert_eq!(out.last().map(|p| p.position.x), Some(f64::from(k)));
        }
        let xs: Vec<f64> = path.poses.iter().map(|p| p.position.x).collect();
        assert_eq!(xs[0], 0.0);
        let d = xs[1] - xs[0];
        assert!(xs.windows(2).all(|w| w[1] - w[0] == d));
        assert!(xs.len() >= 50);
    }
}
