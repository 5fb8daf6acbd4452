//! The 3-D scene of a recording: the fins drawn at their recorded angles, every entity in a
//! frame the recording publishes, the mission's entities, and the events of leg switches and
//! saturation onsets.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Cursor;

use auv_core::scenario::Scenario;
use auv_record::{RecordSettings, schemas, topics};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;

mod common;
use common::messages;

/// The built-in `name` ending at `end` seconds, recorded.
fn record(name: &str, end: f64) -> Vec<(String, String, u64, Value)> {
    let mut spec = Scenario::builtin(name).unwrap().spec().clone();
    spec.time.end = end;
    let scenario = Scenario::from_spec(spec).unwrap();
    let run = match scenario.run() {
        Ok(run) => run,
        Err(f) => f.partial,
    };
    let (_, out) = auv_record::write_run_to(
        Cursor::new(Vec::new()),
        &scenario,
        &run,
        None,
        RecordSettings::default(),
    )
    .unwrap();
    messages(&out.into_inner())
}

fn quaternion(v: &Value) -> UnitQuaternion<f64> {
    let c = |k: &str| v[k].as_f64().unwrap();
    UnitQuaternion::from_quaternion(Quaternion::new(c("w"), c("x"), c("y"), c("z")))
}

fn entity<'a>(scene: &'a Value, id: &str) -> Option<&'a Value> {
    scene["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == id)
}

#[test]
fn the_fins_are_drawn_at_their_recorded_angles() {
    let msgs = record("remus100-survey-ilos", 60.0);
    let fins: BTreeMap<u64, Vec<f64>> = msgs
        .iter()
        .filter(|m| m.0 == topics::ACTUATORS)
        .map(|(_, _, ns, j)| {
            let f = &j["fins_deg"];
            let angles = [
                "upper_rudder",
                "lower_rudder",
                "port_stern_plane",
                "starboard_stern_plane",
            ]
            .iter()
            .map(|k| f[k].as_f64().unwrap())
            .collect();
            (*ns, angles)
        })
        .collect();
    let scenes: Vec<_> = msgs.iter().filter(|m| m.0 == topics::SCENE).collect();
    assert_eq!(scenes.last().unwrap().2, *fins.keys().last().unwrap());
    // The scene follows the fins: a sample 0.1 s (the scene's period) or more after the latest
    // drawing has its fins within 0.05° of the drawn ones.
    let drawn: Vec<(u64, &Vec<f64>)> = scenes.iter().map(|m| (m.2, &fins[&m.2])).collect();
    for (ns, angles) in &fins {
        let (t0, at) = drawn.iter().rev().find(|(t, _)| t <= ns).unwrap();
        if ns - t0 >= 100_000_000 {
            for (a, b) in angles.iter().zip(at.iter()) {
                assert!((a - b).abs() <= 0.05 + 1e-9, "at {ns}: {a} vs drawn {b}");
            }
        }
    }
    assert!(
        scenes.len() > 50 && scenes.len() < fins.len(),
        "{}",
        scenes.len()
    );
    let mut deflected = 0;
    for (_, schema, ns, scene) in &scenes {
        assert_eq!(schema, schemas::SCENE_UPDATE.name);
        let vehicle = entity(scene, "vehicle").unwrap();
        assert_eq!(vehicle["frame_id"], "auv");
        assert_eq!(vehicle["frame_locked"], true);
        let cubes = vehicle["cubes"].as_array().unwrap();
        assert_eq!(cubes.len(), 4);
        let recorded = &fins[ns];
        for (i, cube) in cubes.iter().enumerate() {
            // A rudder turns about the body z axis, a stern plane about y, by its angle.
            let (axis, angle) = quaternion(&cube["pose"]["orientation"])
                .axis_angle()
                .unwrap_or((Vector3::z_axis(), 0.0));
            let about = if i < 2 { Vector3::z() } else { Vector3::y() };
            let signed = angle * axis.dot(&about).signum();
            assert!(
                (signed.to_degrees() - recorded[i]).abs() < 1e-9,
                "fin {i} at {ns}: {} vs {}",
                signed.to_degrees(),
                recorded[i]
            );
            if angle > 0.0 {
                assert!((axis.dot(&about).abs() - 1.0).abs() < 1e-12);
                deflected += 1;
            }
        }
    }
    assert!(deflected > 100, "{deflected}");
}

#[test]
fn every_entity_is_in_a_published_frame_and_the_mission_is_drawn() {
    for (name, end) in [
        ("remus100-survey-ilos", 200.0),
        ("remus100-actuated-4.4-turn-current", 20.0),
        ("book-4.3", 10.0),
    ] {
        let msgs = record(name, end);
        let mut frames: BTreeSet<String> = BTreeSet::new();
        for (topic, _, _, j) in &msgs {
            if topic == topics::TF {
                frames.insert(j["parent_frame_id"].as_str().unwrap().to_owned());
                frames.insert(j["child_frame_id"].as_str().unwrap().to_owned());
            }
        }
        let mut ids = BTreeSet::new();
        for (topic, _, _, j) in &msgs {
            if topic == topics::SCENE || topic == topics::MISSION_SCENE {
                for e in j["entities"].as_array().unwrap() {
                    let frame = e["frame_id"].as_str().unwrap();
                    assert!(frames.contains(frame), "{name}: {frame} not in {frames:?}");
                    ids.insert(e["id"].as_str().unwrap().to_owned());
                }
            }
        }
        let want: &[&str] = match name {
            "remus100-survey-ilos" => &[
                "vehicle",
                "active_leg",
                "current",
                "mission_path",
                "waypoints",
            ],
            "remus100-actuated-4.4-turn-current" => &["vehicle", "reference_vehicle", "current"],
            _ => &["vehicle", "reference_vehicle"],
        };
        let want: BTreeSet<String> = want.iter().map(|s| (*s).to_owned()).collect();
        assert_eq!(ids, want, "{name}");
        if name == "book-4.3" {
            // Nothing in the kinematic scene changes: the first and the last sample.
            let scenes = msgs.iter().filter(|m| m.0 == topics::SCENE).count();
            assert_eq!(scenes, 2);
        }
    }
}

#[test]
fn leg_switches_and_saturation_onsets_are_logged() {
    let msgs = record("remus100-survey-ilos", 300.0);
    let logs: Vec<&str> = msgs
        .iter()
        .filter(|m| m.0 == topics::EVENTS)
        .map(|m| m.3["message"].as_str().unwrap())
        .collect();
    let legs: Vec<&&str> = logs.iter().filter(|m| m.starts_with("leg ")).collect();
    // One event per leg switch, in order.
    let guided: Vec<u64> = msgs
        .iter()
        .filter(|m| m.0 == topics::GUIDANCE)
        .map(|m| m.3["segment"].as_u64().unwrap())
        .collect();
    let switches = guided.windows(2).filter(|w| w[0] != w[1]).count();
    assert!(switches >= 3);
    assert_eq!(legs.len(), switches);
    assert!(legs[0].starts_with("leg 0 -> 1 at t = "), "{}", legs[0]);
    // Each onset of saturation once: a saturated sample after an unsaturated one.
    let saturated: Vec<bool> = msgs
        .iter()
        .filter(|m| m.0 == topics::ACTUATORS)
        .map(|m| m.3["saturated"].as_bool().unwrap())
        .collect();
    let onsets = usize::from(saturated[0]) + saturated.windows(2).filter(|w| !w[0] && w[1]).count();
    let logged = logs
        .iter()
        .filter(|m| m.starts_with("actuators saturated"))
        .count();
    assert!(onsets > 0);
    assert_eq!(logged, onsets);
}
