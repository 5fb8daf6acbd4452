//! `[reference] kind = "waypoints"`: a path flown by the book's trackers on the actuated
//! REMUS 100, its speed profile in the run, and the keys its errors name.

use auv_core::scenario::{Scenario, ScenarioError};
use auv_core::{Error, SingularityKind};

const WAYPOINTS: &str =
    include_str!("../../../examples/scenarios/remus100-actuated-4.4-waypoints.toml");

fn key_of(text: &str) -> (String, String) {
    let e: ScenarioError = Scenario::from_toml_str(text).unwrap_err();
    (e.key.unwrap_or_default(), e.message)
}

#[test]
fn the_waypoint_transit_is_flown_within_a_metre_and_slows_for_the_turns() {
    let run = Scenario::builtin("remus100-actuated-4.4-waypoints")
        .unwrap()
        .run()
        .unwrap();
    let last = run.samples.last().unwrap();
    assert!(last.position_error() < 0.01, "{}", last.position_error());
    let mut slowest = f64::INFINITY;
    let mut worst = 0.0f64;
    for s in run.samples.iter().filter(|s| s.t >= 60.0) {
        let r = s.reference.unwrap();
        slowest = slowest.min(r.flat.rate.xyz().norm());
        worst = worst.max(s.position_error());
    }
    // 3°/s on a 20 m turn: 1.047 m/s (the dive angle's cos γ adds < 0.1 %).
    assert!(
        (slowest - 3.0_f64.to_radians() * 20.0).abs() < 2e-3,
        "{slowest}"
    );
    assert!(worst < 0.2, "{worst}");
    // The end of the run is on the last leg, 10 m deep.
    let p = last.reference.unwrap().q;
    assert!(
        p[0] > 300.0 && (p[1] - 60.0).abs() < 1e-6 && (p[2] - 10.0).abs() < 1e-6,
        "{p}"
    );
}

/// The chained form needs `ẋ ≠ 0`: turning through east stops the run at a typed singularity,
/// dynamic feedback linearization's `ζ₁ = ẋ = 0` (or the reference's own `ẋ_d = 0`).
#[test]
fn a_leg_heading_south_stops_the_chained_tracker() {
    let text = WAYPOINTS.replace(
        "waypoints = [[0.0, 0.0, 5.0], [120.0, 0.0, 5.0], [200.0, 60.0, 10.0], [320.0, 60.0, 10.0]]",
        "waypoints = [[0.0, 0.0, 5.0], [60.0, 0.0, 5.0], [60.0, 80.0, 5.0], [0.0, 80.0, 5.0]]",
    );
    let failed = Scenario::from_toml_str(&text).unwrap().run().unwrap_err();
    match failed.error {
        Error::Singularity(s) => assert!(
            matches!(
                s.kind,
                SingularityKind::Zeta1Zero | SingularityKind::StoppedReference
            ),
            "{s:?}"
        ),
        e => panic!("{e:?}"),
    }
    // What was computed up to the turn through east is kept.
    assert!(failed.partial.samples.len() > 100);
}

#[test]
fn bad_waypoint_references_name_their_key() {
    let cases = [
        (
            "[200.0, 60.0, 10.0], [320.0",
            "[120.0, 0.0, 5.0], [320.0",
            "reference.waypoints",
            "waypoint 2",
        ),
        (
            "turn_radius = 20.0",
            "turn_radius = -1.0",
            "reference.turn_radius",
            "-1",
        ),
        (
            "max_turn_rate_deg = 3.0",
            "max_turn_rate_deg = 0.0",
            "reference.max_turn_rate_deg",
            "0",
        ),
        (
            "max_dive_angle_deg = 15.0",
            "max_dive_angle_deg = 2.0",
            "reference.waypoints",
            "waypoint 1",
        ),
        (
            "max_dive_angle_deg = 15.0",
            "max_dive_angle_deg = 95.0",
            "reference.max_dive_angle_deg",
            "95",
        ),
        ("speed = 1.2", "speed = 0.0", "reference.speed", "0"),
        (
            "turn_radius = 20.0",
            "turn_radius = 200.0",
            "reference.waypoints",
            "tighter",
        ),
    ];
    for (from, to, key, words) in cases {
        assert!(WAYPOINTS.contains(from), "{from}");
        let (k, message) = key_of(&WAYPOINTS.replace(from, to));
        assert_eq!(k, key, "{to}: {message}");
        assert!(message.contains(words), "{to}: {message}");
    }
}
