//! [`PathTask`]: the actuated REMUS 100 stepped under actuator commands, the mission's guidance
//! as the baseline action, batches equal to single steps, and the typed errors of bad input.

use auv_core::Error;
use auv_core::models::ActuatorCommand;
use auv_core::scenario::Scenario;
use auv_core::stepping::PathTask;

fn task(name: &str) -> (PathTask, nalgebra::Vector6<f64>) {
    Scenario::builtin(name).unwrap().path_task().unwrap()
}

#[test]
fn the_baseline_stepped_at_10_hz_follows_the_waypoints() {
    let (task, q0) = task("remus100-waypoints-ilos");
    let (mut s, mut leg) = task.initial_state(&q0, None).unwrap();
    let limits = *task.limits();
    let mut on_leg: Vec<Vec<f64>> = vec![Vec::new(); 4];
    for _ in 0..7200 {
        let c = task.baseline(&s, leg).unwrap();
        // The allocation's commands lie within the actuators' limits.
        assert!(c.shaft_speed.abs() <= limits.shaft_speed + 1e-9);
        assert!(c.fins.iter().all(|d| d.abs() <= limits.fin_angle + 1e-9));
        let step = task.step(&s, leg, &c, 0.1).unwrap();
        (s, leg) = (step.state, step.leg);
        let o = task.observe(&s, leg).unwrap();
        on_leg[leg].push(o.errors.cross.abs());
    }
    // Every leg flown; on the second half of each after the first, the commands held for
    // 0.1 s keep the track within half a metre (the continuous loop: 0.25 m,
    // tests/guidance_scenarios.rs).
    assert_eq!(leg, 3);
    for (k, e) in on_leg.iter().enumerate().skip(1) {
        let late = e[e.len() / 2..].iter().fold(0.0f64, |a, &b| a.max(b));
        assert!(late < 0.5, "leg {k}: {late}");
    }
}

#[test]
fn steps_are_deterministic_compose_and_batch() {
    let (task, q0) = task("remus100-survey-ilos");
    let (s0, leg0) = task.initial_state(&q0, None).unwrap();
    let c = ActuatorCommand {
        shaft_speed: 20.0,
        fins: [0.05, 0.05, -0.02, -0.02],
    };
    let a = task.step(&s0, leg0, &c, 0.2).unwrap();
    let b = task.step(&s0, leg0, &c, 0.2).unwrap();
    assert_eq!(a.state, b.state);
    // Two steps of 0.1 s under the same command are one of 0.2 s, to the tolerances.
    let h = task.step(&s0, leg0, &c, 0.1).unwrap();
    let hh = task.step(&h.state, h.leg, &c, 0.1).unwrap();
    let d = (hh.state - a.state).abs().max();
    assert!(d < 1e-4, "{d}");
    // A batch is the single steps, in order.
    let states = [s0, h.state, a.state];
    let legs = [leg0, h.leg, a.leg];
    let commands = [c, task.baseline(&h.state, h.leg).unwrap(), c];
    let batch = task.step_many(&states, &legs, &commands, 0.1);
    for i in 0..3 {
        let single = task.step(&states[i], legs[i], &commands[i], 0.1).unwrap();
        assert_eq!(batch[i].as_ref().unwrap().state, single.state);
    }
}

#[test]
fn bad_steps_are_named() {
    let (task, q0) = task("remus100-survey-ilos");
    let (s0, leg0) = task.initial_state(&q0, None).unwrap();
    let c = task.baseline(&s0, leg0).unwrap();
    let name = |r: Result<_, Error>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(task.step(&s0, leg0, &c, 0.0).map(|_| ())), "dt");
    assert_eq!(name(task.step(&s0, leg0, &c, f64::NAN).map(|_| ())), "dt");
    let nan = ActuatorCommand {
        shaft_speed: f64::NAN,
        ..c
    };
    assert_eq!(
        name(task.step(&s0, leg0, &nan, 0.1).map(|_| ())),
        "shaft_speed"
    );
    let mut bad = s0;
    bad[0] = f64::INFINITY;
    assert!(task.observe(&bad, leg0).is_err());
    // A scenario without a mission is not a path task.
    let e = Scenario::builtin("book-4.3")
        .unwrap()
        .path_task()
        .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("controller"));
}
