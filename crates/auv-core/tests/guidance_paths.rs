//! Path geometry: arc-length parametrization, continuity of the course at the joints, curvature,
//! track errors, closest points, surveys, and the typed errors of bad paths.

use std::f64::consts::PI;

use auv_core::Error;
use auv_core::guidance::{Level, Path, PathLimits, Seabed, Segment, Survey};
use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;

fn limits(r: f64) -> PathLimits {
    PathLimits::new(r, 0.5).unwrap()
}

fn zigzag() -> Path {
    let w = [
        Vector3::new(0.0, 0.0, 5.0),
        Vector3::new(100.0, 0.0, 5.0),
        Vector3::new(150.0, 80.0, 10.0),
        Vector3::new(60.0, 120.0, 10.0),
        Vector3::new(60.0, 220.0, 8.0),
    ];
    Path::from_waypoints(&w, &limits(15.0)).unwrap()
}

fn waypoint_index(r: Result<Path, Error>) -> usize {
    match r {
        Err(Error::InvalidParameter {
            name: "waypoints",
            value,
            ..
        }) => value as usize,
        other => panic!("expected an invalid waypoint, got {other:?}"),
    }
}

/// `dp/ds` is the unit tangent everywhere (central differences), so `s` is arc length.
fn assert_arc_length_parametrized(path: &Path) {
    let l = path.length();
    let h = 1e-5;
    for i in 1..2000 {
        let s = l * i as f64 / 2000.0;
        let t = path.tangent(s);
        assert!((t.norm() - 1.0).abs() < 1e-12, "|t| at {s}");
        if (0..=path.segments().len()).any(|j| (path.segment_start(j) - s).abs() < 2.0 * h) {
            continue;
        }
        let d = (path.point(s + h) - path.point(s - h)) / (2.0 * h);
        assert!((d - t).norm() < 1e-6, "dp/ds at {s}: {d} vs {t}");
    }
}

#[test]
fn waypoint_paths_are_arc_length_parametrized_with_a_continuous_course() {
    let path = zigzag();
    assert_arc_length_parametrized(&path);
    // Lines and fillets alternate, and the course has no jump at any joint.
    assert_eq!(path.segments().len(), 7);
    for j in 1..path.segments().len() {
        let s = path.segment_start(j);
        let jump = (path.course(s + 1e-9) - path.course(s - 1e-9)).abs();
        assert!(jump < 1e-6, "course jump {jump} at joint {j}");
        assert!((path.point(s + 1e-9) - path.point(s - 1e-9)).norm() < 1e-6);
    }
    // The ends are the first and last waypoints.
    assert!((path.point(0.0) - Vector3::new(0.0, 0.0, 5.0)).norm() < 1e-12);
    assert!((path.point(path.length()) - Vector3::new(60.0, 220.0, 8.0)).norm() < 1e-9);
}

#[test]
fn the_curvature_is_that_of_the_fillets_and_is_the_course_rate() {
    let path = zigzag();
    for (j, seg) in path.segments().iter().enumerate() {
        let (a, b) = (path.segment_start(j), path.segment_start(j + 1));
        let s = (a + b) / 2.0;
        let kappa = path.horizontal_curvature(s);
        match seg {
            Segment::Line { .. } => assert_eq!(kappa, 0.0),
            Segment::Arc { .. } => assert!((kappa.abs() - 1.0 / 15.0).abs() < 1e-12),
        }
        // dχ/ds_h = κ, with ds_h = cos γ ds.
        let h = 1e-4;
        let dchi = (path.course(s + h) - path.course(s - h)) / (2.0 * h);
        let gamma = path.flight_path_angle(s);
        assert!(
            (dchi - kappa * gamma.cos()).abs() < 1e-6,
            "segment {j}: {dchi} vs {kappa}"
        );
    }
    // The turn at the second waypoint, from north to north-east, is to starboard.
    assert!(path.horizontal_curvature(path.segment_start(1) + 1.0) > 0.0);
}

#[test]
fn track_errors_are_the_offsets_in_the_path_frame() {
    let path = zigzag();
    for i in 0..50 {
        let s = path.length() * i as f64 / 50.0;
        let chi = path.course(s);
        let starboard = Vector3::new(-chi.sin(), chi.cos(), 0.0);
        let ahead = Vector3::new(chi.cos(), chi.sin(), 0.0);
        let p = path.point(s) + starboard * 2.5 + ahead * -1.5 + Vector3::z() * 0.75;
        let e = path.errors(s, &p);
        assert!((e.cross - 2.5).abs() < 1e-9, "{e:?}");
        assert!((e.along + 1.5).abs() < 1e-9, "{e:?}");
        assert!((e.vertical - 0.75).abs() < 1e-9, "{e:?}");
    }
}

#[test]
fn the_path_continues_along_its_end_tangents() {
    let path = zigzag();
    let l = path.length();
    let t = path.tangent(l);
    assert!((path.point(l + 3.0) - (path.point(l) + t * 3.0)).norm() < 1e-9);
    let t0 = path.tangent(0.0);
    assert!((path.point(-2.0) - (path.point(0.0) - t0 * 2.0)).norm() < 1e-12);
}

proptest! {
    /// The closest point is no farther than any of a dense sample of the path.
    #[test]
    fn the_closest_point_is_nearest(
        x in -50.0..250.0f64, y in -50.0..250.0f64, z in 0.0..20.0f64,
    ) {
        let path = zigzag();
        let p = Vector3::new(x, y, z);
        let s = path.closest(&p);
        let d = (path.point(s) - p).norm();
        let n = 20_000;
        for i in 0..=n {
            let q = path.point(path.length() * i as f64 / n as f64);
            prop_assert!(d <= (q - p).norm() + 1e-9, "{d} vs {} at sample {i}", (q - p).norm());
        }
    }

    /// Random waypoints either give an arc-length parametrized path or a typed error.
    #[test]
    fn random_waypoints_give_a_path_or_an_error(
        pts in proptest::collection::vec((-100.0..100.0f64, -100.0..100.0f64, 0.0..30.0f64), 2..6),
        r in 0.0..20.0f64,
    ) {
        let w: Vec<_> = pts.iter().map(|&(x, y, z)| Vector3::new(x, y, z)).collect();
        match Path::from_waypoints(&w, &PathLimits::new(r, 1.2).unwrap()) {
            Ok(path) => {
                let l = path.length();
                for i in 0..200 {
                    let t = path.tangent(l * i as f64 / 200.0);
                    prop_assert!((t.norm() - 1.0).abs() < 1e-9);
                }
            }
            Err(Error::InvalidParameter { name, .. }) => prop_assert_eq!(name, "waypoints"),
            Err(e) => prop_assert!(false, "{e:?}"),
        }
    }
}

#[test]
fn helices_and_circles() {
    let h = Path::helix(Vector2::new(10.0, -5.0), 20.0, 2.0, 32.0, 3.0, 0.0, true).unwrap();
    let horizontal = 2.0 * PI * 20.0 * 3.0;
    assert!((h.length() - horizontal.hypot(30.0)).abs() < 1e-9);
    assert!((h.flight_path_angle(1.0) + (30.0 / horizontal).atan()).abs() < 1e-12);
    assert_arc_length_parametrized(&h);
    assert!((h.horizontal_curvature(5.0) - 1.0 / 20.0).abs() < 1e-15);
    // A point 0.3 m outside the helix (along the radius, normal to the tangent): its closest
    // point is the one it was moved from, not a point of the turns above or below.
    let s = h.length() * 0.55;
    let radial = (h.point(s) - Vector3::new(10.0, -5.0, h.point(s).z)).normalize();
    let p = h.point(s) + radial * 0.3;
    assert!((h.closest(&p) - s).abs() < 1e-6, "{} vs {s}", h.closest(&p));
    let c = Path::circle(Vector2::zeros(), 10.0, 4.0, PI / 2.0, false).unwrap();
    assert!((c.length() - 2.0 * PI * 10.0).abs() < 1e-12);
    assert!((c.point(0.0) - Vector3::new(0.0, 10.0, 4.0)).norm() < 1e-12);
    assert!(c.horizontal_curvature(1.0) < 0.0);
    assert!(Path::helix(Vector2::zeros(), 0.0, 0.0, 1.0, 1.0, 0.0, true).is_err());
    assert!(Path::helix(Vector2::zeros(), 1.0, 0.0, 1.0, f64::NAN, 0.0, true).is_err());
}

#[test]
fn a_survey_is_lines_joined_by_u_turns() {
    let survey = Survey {
        origin: Vector2::new(0.0, 0.0),
        course: 0.3,
        length: 200.0,
        width: 100.0,
        spacing: 25.0,
        level: Level::Depth(10.0),
        starboard: true,
    };
    assert_eq!(survey.lines(), 5);
    let w = survey.waypoints().unwrap();
    assert_eq!(w.len(), 10);
    // Neighbouring legs are `spacing` apart, to starboard, and flown in opposite directions.
    let across = Vector3::new(-(0.3f64).sin(), (0.3f64).cos(), 0.0);
    assert!(((w[3] - w[0]) - across * 25.0).norm() < 1e-9);
    assert!(((w[1] - w[0]) + (w[3] - w[2])).norm() < 1e-9);
    let r = 10.0;
    let path = survey.path(&limits(r)).unwrap();
    // Each of the 8 quarter turns replaces 2R of corner with an arc of πR/2.
    let polyline = 5.0 * 200.0 + 4.0 * 25.0;
    assert!((path.length() - (polyline - 8.0 * (2.0 * r - PI * r / 2.0))).abs() < 1e-9);
    assert!(path.segments().iter().all(|s| s.point(0.0).z == 10.0));
    // A spacing below 2R does not fit the U-turn.
    assert!(matches!(
        survey.path(&limits(12.6)),
        Err(Error::InvalidParameter {
            name: "waypoints",
            ..
        })
    ));
    let bad = Survey {
        spacing: 0.0,
        ..survey
    };
    assert!(matches!(
        bad.waypoints(),
        Err(Error::InvalidParameter {
            name: "spacing",
            ..
        })
    ));
    let bad = Survey {
        level: Level::Depth(f64::NAN),
        ..survey
    };
    assert!(matches!(
        bad.waypoints(),
        Err(Error::InvalidParameter { name: "depth", .. })
    ));
}

#[test]
fn bad_waypoints_are_named_with_their_index() {
    let p = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
    let l = limits(10.0);
    assert_eq!(
        waypoint_index(Path::from_waypoints(&[p(0.0, 0.0, 0.0)], &l)),
        1
    );
    let repeated = [p(0.0, 0.0, 0.0), p(50.0, 0.0, 0.0), p(50.0, 0.0, 0.0)];
    assert_eq!(waypoint_index(Path::from_waypoints(&repeated, &l)), 2);
    let vertical = [p(0.0, 0.0, 0.0), p(0.0, 0.0, 10.0)];
    assert_eq!(waypoint_index(Path::from_waypoints(&vertical, &l)), 1);
    let nan = [p(0.0, 0.0, 0.0), p(f64::NAN, 0.0, 0.0)];
    assert_eq!(waypoint_index(Path::from_waypoints(&nan, &l)), 1);
    // A 90° turn needs R = 10 m on each leg: a 5 m leg after it is too short.
    let tight = [
        p(0.0, 0.0, 0.0),
        p(50.0, 0.0, 0.0),
        p(50.0, 5.0, 0.0),
        p(100.0, 5.0, 0.0),
    ];
    let i = waypoint_index(Path::from_waypoints(&tight, &l));
    assert!(i == 1 || i == 2, "{i}");
    let back = [p(0.0, 0.0, 0.0), p(50.0, 0.0, 0.0), p(10.0, 0.0, 0.0)];
    assert_eq!(waypoint_index(Path::from_waypoints(&back, &l)), 1);
    // 10 m down over 10 m: a 45° dive, steeper than 0.5 rad.
    let steep = [p(0.0, 0.0, 0.0), p(10.0, 0.0, 10.0)];
    assert_eq!(waypoint_index(Path::from_waypoints(&steep, &l)), 0);
    assert!(PathLimits::new(-1.0, 0.5).is_err());
    assert!(PathLimits::new(1.0, 0.0).is_err());
    assert!(PathLimits::new(1.0, 2.0).is_err());
    // Sharp corners (R = 0) are allowed.
    let sharp = Path::from_waypoints(&tight, &limits(0.0)).unwrap();
    assert_eq!(sharp.segments().len(), 3);
}

#[test]
fn a_survey_at_an_altitude_keeps_it_over_a_sloping_seabed() {
    let gradient = Vector2::new(0.04, -0.03);
    let seabed = Seabed::new(40.0, gradient).unwrap();
    let altitude = 10.0;
    let survey = Survey {
        origin: Vector2::new(0.0, 0.0),
        course: 0.3,
        length: 200.0,
        width: 100.0,
        spacing: 25.0,
        level: Level::Altitude { altitude, seabed },
        starboard: true,
    };
    let r = 10.0;
    let path = survey.path(&limits(r)).unwrap();
    for w in survey.waypoints().unwrap() {
        assert!((seabed.altitude(&w) - altitude).abs() < 1e-12);
    }
    // On the lines and the crossings (straight, on the plane) the altitude is exact; on the
    // quarter turns it departs by at most 0.3 |g| R, and by a good part of it.
    let bound = 0.3 * gradient.norm() * r;
    let mut worst_turn = 0.0f64;
    for (i, seg) in path.segments().iter().enumerate() {
        for k in 0..=50 {
            let s = path.segment_start(i) + seg.length() * f64::from(k) / 50.0;
            let off = (seabed.altitude(&path.point(s)) - altitude).abs();
            match seg {
                Segment::Line { .. } => assert!(off < 1e-9, "line {i}: {off}"),
                Segment::Arc { .. } => worst_turn = worst_turn.max(off),
            }
        }
    }
    assert!(
        worst_turn <= bound && worst_turn > 0.3 * bound,
        "{worst_turn} vs {bound}"
    );
    // An altitude above the seabed's depth would put lines above the surface.
    let high = Survey {
        level: Level::Altitude {
            altitude: 45.0,
            seabed,
        },
        ..survey
    };
    assert!(matches!(
        high.waypoints(),
        Err(Error::InvalidParameter {
            name: "altitude",
            ..
        })
    ));
    for bad in [0.0, -1.0, f64::NAN] {
        let s = Survey {
            level: Level::Altitude {
                altitude: bad,
                seabed,
            },
            ..survey
        };
        assert!(matches!(
            s.waypoints(),
            Err(Error::InvalidParameter {
                name: "altitude",
                ..
            })
        ));
    }
}

#[test]
fn bad_seabeds_are_named() {
    let name = |r: Result<Seabed, Error>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(Seabed::flat(0.0)), "depth");
    assert_eq!(name(Seabed::flat(f64::NAN)), "depth");
    assert_eq!(name(Seabed::new(10.0, Vector2::new(1.0, 0.0))), "gradient");
    assert_eq!(
        name(Seabed::new(10.0, Vector2::new(f64::NAN, 0.0))),
        "gradient"
    );
    let flat = Seabed::flat(30.0).unwrap();
    assert_eq!(flat.altitude(&Vector3::new(5.0, -7.0, 12.0)), 18.0);
}
