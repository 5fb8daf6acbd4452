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

const SURVEY: &str = include_str!("../../../examples/scenarios/remus100-survey-ilos.toml");

/// The largest cross-track error on the second half of each survey line after the first
/// (segments 4, 8, 12: line, quarter turn, crossing, quarter turn, line, ...).
fn lines_error(run: &auv_core::scenario::ScenarioRun) -> f64 {
    let mut worst = 0.0f64;
    for line in [4, 8, 12] {
        let on: Vec<_> = run
            .samples
            .iter()
            .filter_map(|s| s.guidance)
            .filter(|g| g.segment == line)
            .collect();
        for g in &on[on.len() / 2..] {
            worst = worst.max(g.errors.cross.abs());
        }
    }
    worst
}

#[test]
fn the_built_in_surveys_fly_every_leg_and_los_keeps_its_crab_offset() {
    let ilos = Scenario::builtin("remus100-survey-ilos").unwrap();
    assert_eq!(ilos.compensator_dim(), 3);
    let run = ilos.run().unwrap();
    assert!(
        run.samples
            .iter()
            .all(|s| !s.has_chained() && s.reference.is_none())
    );
    let mut legs: Vec<usize> = run
        .samples
        .iter()
        .filter_map(|s| s.guidance)
        .map(|g| g.segment)
        .collect();
    legs.dedup();
    assert_eq!(legs, (0..13).collect::<Vec<_>>());
    assert!(lines_error(&run) < 0.15, "{}", lines_error(&run));
    let los = Scenario::builtin("remus100-survey-los")
        .unwrap()
        .run()
        .unwrap();
    let offset = lines_error(&los);
    let expected = 12.0 * (0.25f64 / 1.2).asin().tan();
    assert!(
        (offset - expected).abs() < 0.25 * expected,
        "{offset} vs {expected}"
    );
    assert!(run.error_table(&[0.0, 400.0]).contains("cross (m)"));
}

#[test]
fn a_guided_study_is_deterministic() {
    use auv_core::monte_carlo::{MonteCarlo, Perturbation};
    let mut spec = Scenario::builtin("remus100-survey-ilos")
        .unwrap()
        .spec()
        .clone();
    spec.time.end = 60.0;
    let s = Scenario::from_spec(spec).unwrap();
    let study = |threads| {
        MonteCarlo::new(
            4,
            1,
            Perturbation {
                initial_spread: [1.0, 1.0, 0.5, 0.0, 0.0, 0.1],
                ..Perturbation::default()
            },
            Some(threads),
        )
        .unwrap()
        .run(&s)
        .unwrap()
    };
    let (one, two) = (study(1), study(2));
    assert_eq!(one, two);
    assert!(
        one.iter()
            .all(|m| m.failure.is_none() && m.final_error < 5.0),
        "{one:?}"
    );
}

#[test]
fn line_of_sight_scenarios_name_their_bad_keys() {
    let cases = [
        (
            "law = \"integral\"\nlookahead = 12.0\ngain = 0.5",
            "law = \"integral\"\nlookahead = 12.0",
            "controller.gain",
        ),
        (
            "lookahead = 12.0",
            "lookahead = 0.0",
            "controller.lookahead",
        ),
        (
            "vertical_lookahead = 8.0",
            "vertical_lookahead = -1.0",
            "controller.vertical_lookahead",
        ),
        ("speed = 1.2", "speed = 0.0", "controller.speed"),
        (
            "speed = 1.2",
            "speed = 1.2\nacceptance_radius = -3.0",
            "controller.acceptance_radius",
        ),
        (
            "turn_radius = 15.0",
            "turn_radius = 25.0",
            "mission.turn_radius",
        ),
        ("spacing = 40.0", "spacing = 0.0", "mission.spacing"),
        ("[model.actuators]\nroll = \"passive\"\n", "", "model"),
        (
            "q = [-5.0, -5.0, 5.0, 0.0, 0.0, 0.0]",
            "chained = [0.0, 0.0, 5.0, 0.0, 0.0, 0.0]",
            "initial",
        ),
    ];
    for (from, to, key) in cases {
        assert!(SURVEY.contains(from), "{from}");
        let (k, message) = key_of(&SURVEY.replace(from, to));
        assert_eq!(k, key, "{to}: {message}");
    }
    let with_reference = format!(
        "{SURVEY}\n[reference]\nkind = \"line\"\nstart = [0.0, 0.0, 5.0]\nvelocity = [1.0, 0.0, 0.0]\n"
    );
    assert_eq!(key_of(&with_reference).0, "reference");
    let no_mission = SURVEY.split("[mission]").next().unwrap().to_owned()
        + &SURVEY[SURVEY.find("[controller]").unwrap()..];
    assert_eq!(key_of(&no_mission).0, "mission");
    let mission_for_a_tracker = format!(
        "{}\n[mission]\nkind = \"helix\"\ncenter = [0.0, 0.0]\nradius = 20.0\nz_start = 5.0\nz_end = 10.0\nturns = 1.0\n",
        WAYPOINTS
    );
    assert_eq!(key_of(&mission_for_a_tracker).0, "mission");
}

#[test]
fn the_built_in_waypoint_mission_switches_by_its_acceptance_radius() {
    let scenario = Scenario::builtin("remus100-waypoints-ilos").unwrap();
    let waypoints = scenario.mission_waypoints();
    let run = scenario.run().unwrap();
    let guided: Vec<_> = run
        .samples
        .iter()
        .filter_map(|s| s.guidance.map(|g| (s, g)))
        .collect();
    let mut legs: Vec<usize> = guided.iter().map(|(_, g)| g.segment).collect();
    legs.dedup();
    assert_eq!(legs, [0, 1, 2, 3]);
    // Each switch within the 10 m radius of the waypoint ending the leg (at the first sample
    // on the next leg, 0.1 s after the event at most: 0.12 m at 1.2 m/s).
    for w in guided
        .windows(2)
        .filter(|w| w[1].1.segment != w[0].1.segment)
    {
        let (s, g) = w[1];
        let d = (s.q.xyz() - waypoints[g.segment]).norm();
        assert!(d <= 10.0 + 0.13, "leg {} at t = {}: {d} m", g.segment, s.t);
    }
    // Past the transient of each corner (the second half of each leg after the first, which
    // starts 10 m off): on the track within 0.25 m, at depth within 0.05 m.
    for leg in 1..4 {
        let on: Vec<_> = guided.iter().filter(|(_, g)| g.segment == leg).collect();
        let late = &on[on.len() / 2..];
        let cross = late
            .iter()
            .map(|(_, g)| g.errors.cross.abs())
            .fold(0.0, f64::max);
        let depth = late
            .iter()
            .map(|(_, g)| g.errors.vertical.abs())
            .fold(0.0, f64::max);
        assert!(
            cross < 0.25 && depth < 0.05,
            "leg {leg}: {cross} m, {depth} m"
        );
    }
}

#[test]
fn a_survey_at_an_altitude_keeps_it_and_names_its_bad_keys() {
    let scenario = Scenario::builtin("remus100-survey-altitude").unwrap();
    let run = scenario.run().unwrap();
    let guided: Vec<_> = run.samples.iter().filter_map(|s| s.guidance).collect();
    let mut legs: Vec<usize> = guided.iter().map(|g| g.segment).collect();
    legs.dedup();
    assert_eq!(legs, (0..13).collect::<Vec<_>>());
    // After the first line, within the U-turns' 0.3 |g| R of the altitude (|g| = 0.036,
    // R = 15 m) plus 0.1 m for the vertical law.
    let first_turn = guided.iter().position(|g| g.segment == 1).unwrap();
    let worst = guided[first_turn..]
        .iter()
        .map(|g| (g.altitude.unwrap() - 10.0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.3 * 0.036 * 15.0 + 0.1, "{worst}");
    let text = include_str!("../../../examples/scenarios/remus100-survey-altitude.toml");
    let cases = [
        (
            "[seabed]\ndepth = 30.0\ngradient = [0.02, 0.03]\n",
            "",
            "mission.altitude",
        ),
        ("altitude = 10.0", "altitude = 10.0\ndepth = 8.0", "mission"),
        ("altitude = 10.0", "altitude = 35.0", "mission.altitude"),
        ("altitude = 10.0", "altitude = -2.0", "mission.altitude"),
        ("depth = 30.0", "depth = -30.0", "seabed.depth"),
        (
            "gradient = [0.02, 0.03]",
            "gradient = [1.2, 0.0]",
            "seabed.gradient",
        ),
    ];
    for (from, to, key) in cases {
        assert!(text.contains(from), "{from}");
        let (k, message) = key_of(&text.replace(from, to));
        assert_eq!(k, key, "{to}: {message}");
    }
    let tracker_over_a_seabed = format!("{WAYPOINTS}\n[seabed]\ndepth = 50.0\n");
    assert_eq!(key_of(&tracker_over_a_seabed).0, "seabed");
}
