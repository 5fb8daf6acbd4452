//! The 3-D scene (`foxglove.SceneUpdate`): the REMUS 100's body with its fins at their recorded
//! angles and its propeller, the reference vehicle as a ghost, the active leg and the current
//! (on `/auv/scene`), and the mission's planned path and waypoints (on `/auv/mission/scene`).
//!
//! The body is drawn in the vehicle's frame `auv` (x forward, y starboard, z down; origin at
//! the centre of buoyancy) from Prestero's geometry (MIT/WHOI 2001, Tables 2.1, 2.2 and A.2):
//! an ellipsoidal nose from x = 0.610 m to 0.437 m, a cylindrical midbody of diameter 0.191 m
//! to x = −0.218 m, a tail cone to x = −0.721 m, and four fins of chord 0.0747 m and span
//! 0.0857 m on posts at x = −0.638 m, their roots at 0.045 m and tips at 0.1306 m from the
//! axis. Each fin turns about its post by its angle with the sign conventions of the fin model
//! ([`Fin`](auv_core::models::actuators::Fin), Prestero eq. 4.43): a rudder about the body z
//! axis (`+δ_r`, trailing edge to port, gives `+Y`), a stern plane about the body y axis
//! (`+δ_s`, trailing edge down, gives `−Z`).
//!
//! Every message of `/auv/scene` holds all its entities, so a reader that shows only the
//! latest message before a time (Foxglove, after a seek) shows the whole scene.

use nalgebra::{UnitQuaternion, Vector3 as V3};

use auv_core::guidance::{Path, Segment};

use crate::frames;
use crate::messages::{
    Arrow, Color, Cube, Cylinder, Entity, LineStrip, Pose, Quaternion, Sphere, Time, Vector3,
};

/// The nose's tip and its join with the midbody (m, body x).
const X_BOW: (f64, f64) = (0.610, 0.437);
/// The midbody's join with the tail cone, and the tail's end (m).
const X_TAIL: (f64, f64) = (-0.218, -0.721);
/// The hull's diameter (m).
const DIAMETER: f64 = 0.191;
/// The tail cone's diameter at its end, as a fraction of the hull's (drawing only).
const TAIL_END_SCALE: f64 = 0.3;
/// The fins' post (m, body x), chord, span and tip radius (m).
const FIN_X: f64 = -0.638;
const FIN_CHORD: f64 = 0.0747;
const FIN_SPAN: f64 = 0.0857;
const FIN_TIP: f64 = 0.1306;
/// A fin's thickness (drawing only).
const FIN_THICKNESS: f64 = 0.008;
/// The propeller disc: its plane (m, body x), diameter (Fossen's REMUS 100 model) and width.
const PROP_X: f64 = -0.735;
const PROP_DIAMETER: f64 = 0.14;
const PROP_WIDTH: f64 = 0.012;
/// Seconds of drift the current's arrow stands for: its length is the current's speed times it.
pub(crate) const CURRENT_ARROW_SECONDS: f64 = 10.0;

const HULL: Color = Color {
    r: 1.0,
    g: 0.78,
    b: 0.1,
    a: 1.0,
};
const FIN: Color = Color {
    r: 0.2,
    g: 0.2,
    b: 0.22,
    a: 1.0,
};
const GHOST: Color = Color {
    r: 0.45,
    g: 0.75,
    b: 1.0,
    a: 0.3,
};
const PATH: Color = Color {
    r: 0.1,
    g: 0.9,
    b: 0.5,
    a: 0.8,
};
const LEG: Color = Color {
    r: 1.0,
    g: 0.3,
    b: 0.9,
    a: 1.0,
};
const CURRENT: Color = Color {
    r: 0.2,
    g: 0.6,
    b: 1.0,
    a: 0.9,
};

fn v(x: f64, y: f64, z: f64) -> Vector3 {
    Vector3 { x, y, z }
}

fn quaternion(q: UnitQuaternion<f64>) -> Quaternion {
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

fn pose(position: Vector3, orientation: UnitQuaternion<f64>) -> Pose {
    Pose {
        position,
        orientation: quaternion(orientation),
    }
}

/// The rotation of fin `i` (upper rudder, lower rudder, port, starboard stern plane) by
/// `delta` about its post: about the body z axis for a rudder, the body y axis for a stern
/// plane.
pub(crate) fn fin_rotation(i: usize, delta: f64) -> UnitQuaternion<f64> {
    let axis = if i < 2 { V3::z_axis() } else { V3::y_axis() };
    UnitQuaternion::from_axis_angle(&axis, delta)
}

/// The entity `id` of the vehicle's body in `frame`, its fins at `fins` (rad), in `tint` (the
/// body's own colours when None).
pub(crate) fn vehicle(
    timestamp: Time,
    frame: &'static str,
    id: &'static str,
    fins: [f64; 4],
    tint: Option<Color>,
) -> Entity {
    let hull = tint.unwrap_or(HULL);
    let dark = tint.unwrap_or(FIN);
    // A cylinder's axis is its z axis: turned onto the body x axis (bottom aft, top forward).
    let along_x = UnitQuaternion::from_axis_angle(&V3::y_axis(), std::f64::consts::FRAC_PI_2);
    let identity = UnitQuaternion::identity();
    let mid = X_BOW.1 - X_TAIL.0;
    let tail = X_TAIL.0 - X_TAIL.1;
    let cylinders = vec![
        Cylinder {
            pose: pose(v(0.5 * (X_BOW.1 + X_TAIL.0), 0.0, 0.0), along_x),
            size: v(DIAMETER, DIAMETER, mid),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: hull,
        },
        Cylinder {
            pose: pose(v(0.5 * (X_TAIL.0 + X_TAIL.1), 0.0, 0.0), along_x),
            size: v(DIAMETER, DIAMETER, tail),
            bottom_scale: TAIL_END_SCALE,
            top_scale: 1.0,
            color: hull,
        },
        Cylinder {
            pose: pose(v(PROP_X, 0.0, 0.0), along_x),
            size: v(PROP_DIAMETER, PROP_DIAMETER, PROP_WIDTH),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: dark,
        },
    ];
    let spheres = vec![Sphere {
        pose: pose(v(X_BOW.1, 0.0, 0.0), identity),
        size: v(2.0 * (X_BOW.0 - X_BOW.1), DIAMETER, DIAMETER),
        color: hull,
    }];
    let r = FIN_TIP - 0.5 * FIN_SPAN;
    let centres = [
        v(0.0, 0.0, -r),
        v(0.0, 0.0, r),
        v(0.0, -r, 0.0),
        v(0.0, r, 0.0),
    ];
    let cubes = (0..4)
        .map(|i| {
            let c = centres[i];
            let size = if i < 2 {
                v(FIN_CHORD, FIN_THICKNESS, FIN_SPAN)
            } else {
                v(FIN_CHORD, FIN_SPAN, FIN_THICKNESS)
            };
            Cube {
                pose: pose(v(FIN_X, c.y, c.z), fin_rotation(i, fins[i])),
                size,
                color: dark,
            }
        })
        .collect();
    Entity {
        timestamp,
        frame_id: frame,
        id,
        frame_locked: true,
        cubes,
        spheres,
        cylinders,
        ..Entity::default()
    }
}

/// The reference vehicle's ghost, in its frame.
pub(crate) fn ghost(timestamp: Time) -> Entity {
    vehicle(
        timestamp,
        frames::REFERENCE,
        "reference_vehicle",
        [0.0; 4],
        Some(GHOST),
    )
}

/// Points along segment `seg` of a path (two for a line, one every 5° or so of an arc).
fn segment_points(seg: &Segment) -> Vec<Vector3> {
    let n = match seg {
        Segment::Line { .. } => 1,
        Segment::Arc { sweep, .. } => ((sweep.abs() / 5f64.to_radians()).ceil() as usize).max(2),
    };
    (0..=n)
        .map(|k| {
            let p = seg.point(seg.length() * k as f64 / n as f64);
            v(p.x, p.y, p.z)
        })
        .collect()
}

/// The active leg `segment` of `path`, highlighted, in `ned`.
pub(crate) fn active_leg(timestamp: Time, path: &Path, segment: usize) -> Entity {
    let seg = &path.segments()[segment.min(path.segments().len() - 1)];
    Entity {
        timestamp,
        frame_id: frames::NED,
        id: "active_leg",
        lines: vec![LineStrip {
            pose: pose(v(0.0, 0.0, 0.0), UnitQuaternion::identity()),
            thickness: 0.25,
            points: segment_points(seg),
            color: LEG,
        }],
        ..Entity::default()
    }
}

/// The current `current` (m/s, NED) as an arrow from `at` (NED), its length the drift in
/// [`CURRENT_ARROW_SECONDS`]; None in still water.
pub(crate) fn current_arrow(timestamp: Time, current: &V3<f64>, at: &V3<f64>) -> Option<Entity> {
    let speed = current.norm();
    if speed == 0.0 {
        return None;
    }
    // The arrow points along its pose's x axis: Rz(ψ)·Ry(θ) x = the current's direction.
    let yaw = current.y.atan2(current.x);
    let pitch = (-current.z).atan2(current.xy().norm());
    let orientation = UnitQuaternion::from_euler_angles(0.0, pitch, yaw);
    let length = speed * CURRENT_ARROW_SECONDS;
    Some(Entity {
        timestamp,
        frame_id: frames::NED,
        id: "current",
        arrows: vec![Arrow {
            pose: pose(v(at.x, at.y, at.z), orientation),
            shaft_length: 0.7 * length,
            shaft_diameter: 0.06,
            head_length: 0.3 * length,
            head_diameter: 0.18,
            color: CURRENT,
        }],
        ..Entity::default()
    })
}

/// The mission's planned path and waypoints, in `ned`.
pub(crate) fn mission(timestamp: Time, path: &Path, waypoints: &[V3<f64>]) -> Vec<Entity> {
    let mut points = Vec::new();
    for seg in path.segments() {
        let mut p = segment_points(seg);
        if !points.is_empty() {
            p.remove(0);
        }
        points.extend(p);
    }
    let identity = UnitQuaternion::identity();
    let mut entities = vec![Entity {
        timestamp,
        frame_id: frames::NED,
        id: "mission_path",
        lines: vec![LineStrip {
            pose: pose(v(0.0, 0.0, 0.0), identity),
            thickness: 0.1,
            points,
            color: PATH,
        }],
        ..Entity::default()
    }];
    if !waypoints.is_empty() {
        entities.push(Entity {
            timestamp,
            frame_id: frames::NED,
            id: "waypoints",
            spheres: waypoints
                .iter()
                .map(|w| Sphere {
                    pose: pose(v(w.x, w.y, w.z), identity),
                    size: v(1.0, 1.0, 1.0),
                    color: PATH,
                })
                .collect(),
            ..Entity::default()
        });
    }
    entities
}

/// How far a fin turns (rad, 0.05°) before the scene is drawn again.
pub(crate) const FIN_CHANGE: f64 = 0.05 * std::f64::consts::PI / 180.0;
/// How far the vehicle goes (m) before the current's arrow, which follows it, is drawn again.
pub(crate) const ARROW_MOVE: f64 = 0.5;

/// What the latest `/auv/scene` message drew: its time, fin angles, active leg and the
/// vehicle's position (the current arrow's anchor).
#[derive(Debug, Clone, Copy)]
struct Drawn(f64, [f64; 4], Option<usize>, V3<f64>);

/// What `/auv/scene` draws of a run, and when: at the first sample; then, at most once per
/// `period` of simulated time, when the drawing changes (a fin turns by [`FIN_CHANGE`], the
/// active leg switches, the current's arrow falls [`ARROW_MOVE`] behind the vehicle); and at
/// the last sample. A kinematic run's scene, which never changes, is two messages.
#[derive(Debug, Clone)]
pub(crate) struct SceneState {
    period: f64,
    /// The current of a `[model] kind = "remus100"` (None in still water and kinematic runs).
    current: Option<V3<f64>>,
    /// The `[mission]` path, for the active leg.
    path: Option<Path>,
    /// The latest drawing.
    drawn: Option<Drawn>,
    /// Whether a sample has come since the latest drawing.
    pending: bool,
}

impl SceneState {
    /// The scene of `scenario`, drawn at most every `period` seconds.
    pub(crate) fn new(scenario: &auv_core::scenario::Scenario, period: f64) -> Self {
        let current = match scenario.spec().model {
            auv_core::scenario::schema::ModelSpec::Remus100 { current, .. } => {
                Some(V3::from(current))
            }
            _ => None,
        }
        .filter(|c| c.norm() > 0.0);
        Self {
            period,
            current,
            path: scenario.mission_path(),
            drawn: None,
            pending: false,
        }
    }

    /// The entities at sample `s` if the scene is due (always with `force`), else None.
    pub(crate) fn at(
        &mut self,
        s: &auv_core::scenario::ScenarioSample,
        timestamp: Time,
        force: bool,
    ) -> Option<Vec<Entity>> {
        let fins = s
            .dynamics
            .and_then(|d| d.actuators)
            .map_or([0.0; 4], |a| a.fins);
        let leg = s.guidance.map(|g| g.segment);
        let at = s.q.xyz();
        let due = force
            || self.drawn.is_none_or(|Drawn(t0, fins0, leg0, at0)| {
                // With a relative slack, so that an output step equal to the period can draw
                // every sample despite the rounding of the times.
                let waited = s.t - t0 >= self.period * (1.0 - 1e-9);
                let changed = fins
                    .iter()
                    .zip(&fins0)
                    .any(|(a, b)| (a - b).abs() > FIN_CHANGE)
                    || leg != leg0
                    || (self.current.is_some() && (at - at0).norm() > ARROW_MOVE);
                waited && changed
            });
        if !due {
            self.pending = true;
            return None;
        }
        self.drawn = Some(Drawn(s.t, fins, leg, at));
        self.pending = false;
        let mut entities = vec![vehicle(timestamp, frames::VEHICLE, "vehicle", fins, None)];
        if s.reference.is_some() {
            entities.push(ghost(timestamp));
        }
        if let (Some(path), Some(leg)) = (&self.path, leg) {
            entities.push(active_leg(timestamp, path, leg));
        }
        // The current's arrow 2 m above the vehicle.
        let above = at - V3::new(0.0, 0.0, 2.0);
        if let Some(c) = self
            .current
            .and_then(|c| current_arrow(timestamp, &c, &above))
        {
            entities.push(c);
        }
        Some(entities)
    }

    /// Whether a sample has come since the scene was last drawn.
    pub(crate) const fn pending(&self) -> bool {
        self.pending
    }
}
