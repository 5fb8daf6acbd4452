//! `foxglove.SceneUpdate` and the primitives the recorder draws with: cubes, spheres,
//! cylinders, line strips and arrows, grouped in entities.
//!
//! Every field the schema requires is written (empty arrays for the primitives not used, a
//! zero `lifetime`: an entity stays until an entity of the same id replaces it).

use super::foxglove::Time;
use super::pose::{Pose, Vector3};
use crate::json::{WriteJson, object};

/// Foxglove's `Color` (each component in `[0, 1]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

/// A box (`CubePrimitive`), centred at its pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cube {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

/// An ellipsoid (`SpherePrimitive`), centred at its pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sphere {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

/// A cylinder or cone (`CylinderPrimitive`) along its pose's z axis, its bottom and top
/// diameters `size.x` scaled by `bottom_scale` and `top_scale`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cylinder {
    pub pose: Pose,
    pub size: Vector3,
    pub bottom_scale: f64,
    pub top_scale: f64,
    pub color: Color,
}

/// A line strip (`LinePrimitive` of type `LINE_STRIP`) through `points`, in its pose's frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LineStrip {
    pub pose: Pose,
    /// Width (m).
    pub thickness: f64,
    pub points: Vec<Vector3>,
    pub color: Color,
}

/// An arrow (`ArrowPrimitive`) from its pose's origin along its pose's x axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Arrow {
    pub pose: Pose,
    pub shaft_length: f64,
    pub shaft_diameter: f64,
    pub head_length: f64,
    pub head_diameter: f64,
    pub color: Color,
}

/// A `SceneEntity`: primitives sharing one frame, replacing the earlier entity of its `id`.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Entity {
    pub timestamp: Time,
    pub frame_id: &'static str,
    pub id: &'static str,
    /// Whether the entity moves with its frame (the vehicle's body) or stays where it was
    /// drawn in the fixed frame.
    pub frame_locked: bool,
    pub arrows: Vec<Arrow>,
    pub cubes: Vec<Cube>,
    pub spheres: Vec<Sphere>,
    pub cylinders: Vec<Cylinder>,
    pub lines: Vec<LineStrip>,
}

/// `foxglove.SceneUpdate`: entities to add or replace (no deletions).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SceneUpdate<'a> {
    pub entities: &'a [Entity],
}

impl Default for Time {
    fn default() -> Self {
        Self::from_ns(0)
    }
}

impl WriteJson for Color {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; r: self.r, g: self.g, b: self.b, a: self.a);
    }
}

impl WriteJson for Cube {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; pose: self.pose, size: self.size, color: self.color);
    }
}

impl WriteJson for Sphere {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; pose: self.pose, size: self.size, color: self.color);
    }
}

impl WriteJson for Cylinder {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            pose: self.pose,
            size: self.size,
            bottom_scale: self.bottom_scale,
            top_scale: self.top_scale,
            color: self.color,
        );
    }
}

impl WriteJson for LineStrip {
    fn write_json(&self, out: &mut Vec<u8>) {
        let none: &[u32] = &[];
        let no_colors: &[Color] = &[];
        // `type` is a Rust keyword, so the object is opened by hand with it (0 = LINE_STRIP)
        // and the other fields' object is appended without its own opening brace.
        out.extend_from_slice(b"{\"type\":0,");
        let start = out.len();
        object!(out;
            pose: self.pose,
            thickness: self.thickness,
            scale_invariant: false,
            points: self.points.as_slice(),
            color: self.color,
            colors: no_colors,
            indices: none,
        );
        out.remove(start);
    }
}

impl WriteJson for Arrow {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            pose: self.pose,
            shaft_length: self.shaft_length,
            shaft_diameter: self.shaft_diameter,
            head_length: self.head_length,
            head_diameter: self.head_diameter,
            color: self.color,
        );
    }
}

/// A zero `duration`.
struct Forever;

impl WriteJson for Forever {
    fn write_json(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(b"{\"sec\":0,\"nsec\":0}");
    }
}

/// An empty JSON array.
struct Empty;

impl WriteJson for Empty {
    fn write_json(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(b"[]");
    }
}

impl WriteJson for Entity {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out;
            timestamp: self.timestamp,
            frame_id: self.frame_id,
            id: self.id,
            lifetime: Forever,
            frame_locked: self.frame_locked,
            metadata: Empty,
            arrows: self.arrows.as_slice(),
            cubes: self.cubes.as_slice(),
            spheres: self.spheres.as_slice(),
            cylinders: self.cylinders.as_slice(),
            lines: self.lines.as_slice(),
            triangles: Empty,
            texts: Empty,
            models: Empty,
        );
    }
}

impl WriteJson for SceneUpdate<'_> {
    fn write_json(&self, out: &mut Vec<u8>) {
        object!(out; deletions: Empty, entities: self.entities);
    }
}
