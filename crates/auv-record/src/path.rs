//! A path of bounded size: every `stride`-th pose, the stride doubling when the list is full.

use crate::json::WriteJson;
use crate::messages::{Pose, PoseJson};

/// The poses of a path, decimated so that at most `max` are kept (memory stays flat).
///
/// Pose `k` (counting from 0) is kept when `k` is a multiple of the stride; when the list
/// reaches `max`, every other pose is dropped and the stride doubles, so the kept poses stay
/// evenly spaced over the whole run.
///
/// The path keeps the JSON text of its poses too (rendered once, when the pose was
/// recorded), so a path message costs copies, not number formatting: its JSON
/// ([`WriteJson`]) is the array of the kept poses followed by the latest one.
#[derive(Debug, Clone)]
pub(crate) struct DecimatedPath {
    poses: Vec<Pose>,
    /// The JSON of the kept poses, joined by commas.
    text: Vec<u8>,
    /// Where the JSON of each kept pose ends in `text`.
    ends: Vec<usize>,
    stride: usize,
    seen: usize,
    max: usize,
    latest: Option<PoseJson>,
}

impl DecimatedPath {
    /// An empty path keeping at most `max` poses (at least 2).
    pub(crate) fn new(max: usize) -> Self {
        let max = max.max(2);
        let capacity = max.min(4096) + 1;
        Self {
            poses: Vec::with_capacity(capacity),
            text: Vec::new(),
            ends: Vec::with_capacity(capacity),
            stride: 1,
            seen: 0,
            max,
            latest: None,
        }
    }

    /// Adds the next pose of the run.
    pub(crate) fn push(&mut self, pose: &PoseJson) {
        if self.seen.is_multiple_of(self.stride) {
            self.poses.push(*pose.pose());
            if !self.text.is_empty() {
                self.text.push(b',');
            }
            self.text.extend_from_slice(pose.text());
            self.ends.push(self.text.len());
            if self.poses.len() >= self.max {
                self.drop_every_other_pose();
                self.stride *= 2;
            }
        }
        self.seen += 1;
        match &mut self.latest {
            Some(latest) => latest.copy_from(pose),
            None => self.latest = Some(pose.clone()),
        }
    }

    /// Keeps poses 0, 2, 4, … (and their text).
    fn drop_every_other_pose(&mut self) {
        let mut i = 0;
        self.poses.retain(|_| {
            i += 1;
            (i - 1) % 2 == 0
        });
        let mut len = 0;
        let mut kept = 0;
        for k in (0..self.ends.len()).step_by(2) {
            let start = if k == 0 { 0 } else { self.ends[k - 1] + 1 };
            let end = self.ends[k];
            if kept > 0 {
                self.text[len] = b',';
                len += 1;
            }
            self.text.copy_within(start..end, len);
            len += end - start;
            self.ends[kept] = len;
            kept += 1;
        }
        self.text.truncate(len);
        self.ends.truncate(kept);
    }

    /// The kept poses followed by the latest one (so a path always ends at the vehicle), in
    /// `out` (cleared first).
    #[cfg(test)]
    pub(crate) fn snapshot(&self, out: &mut Vec<Pose>) {
        out.clear();
        out.extend_from_slice(&self.poses);
        if let Some(p) = self.latest_if_not_kept() {
            out.push(*p.pose());
        }
    }

    /// The latest pose, unless it is the last kept pose.
    fn latest_if_not_kept(&self) -> Option<&PoseJson> {
        self.latest
            .as_ref()
            .filter(|p| self.poses.last() != Some(p.pose()))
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

impl WriteJson for DecimatedPath {
    /// The JSON array of the snapshot's poses.
    fn write_json(&self, out: &mut Vec<u8>) {
        out.push(b'[');
        out.extend_from_slice(&self.text);
        if let Some(p) = self.latest_if_not_kept() {
            if !self.text.is_empty() {
                out.push(b',');
            }
            out.extend_from_slice(p.text());
        }
        out.push(b']');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector6;

    fn pose(x: f64) -> Pose {
        Pose::of_configuration(&Vector6::new(x, 0.5 * x, -x, 0.01 * x, 0.0, 0.02 * x))
    }

    #[test]
    fn stays_bounded_evenly_spaced_and_ends_at_the_latest_pose() {
        let mut path = DecimatedPath::new(100);
        let mut out = Vec::new();
        for k in 0..100_000 {
            path.push(&PoseJson::new(pose(f64::from(k))));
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

    #[test]
    fn the_json_is_the_snapshot_through_every_decimation() {
        let mut path = DecimatedPath::new(7);
        let mut snapshot = Vec::new();
        let mut json = Vec::new();
        assert!(path.is_empty());
        for k in 0..500 {
            // Repeat a pose now and then: the latest pose is not written twice.
            let x = f64::from(k - k % 3);
            path.push(&PoseJson::new(pose(x)));
            path.snapshot(&mut snapshot);
            json.clear();
            path.write_json(&mut json);
            assert_eq!(
                json,
                serde_json::to_vec(&snapshot).unwrap(),
                "after {k} poses"
            );
            assert_eq!(path.ends.len(), path.poses.len());
        }
    }
}
