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

mod kinematic {
    use auv_core::Error;
    use auv_core::scenario::Scenario;
    use auv_core::stepping::Inputs;
    use auv_core::transforms::to_chained;
    use nalgebra::{Vector4, Vector6};

    #[test]
    fn body_and_chained_steps_are_their_exact_motions() {
        let (task, _, _) = Scenario::builtin("book-4.3")
            .unwrap()
            .kinematic_task()
            .unwrap();
        // A constant yaw rate r at speed U: a circle of radius U/r.
        let (u, r, t) = (1.5, 0.2, 3.0);
        let q = task
            .step(
                &Vector6::zeros(),
                &Vector4::new(u, 0.0, 0.0, r),
                Inputs::Body,
                t,
            )
            .unwrap();
        let exact = Vector6::new(
            u / r * (r * t).sin(),
            u / r * (1.0 - (r * t).cos()),
            0.0,
            0.0,
            0.0,
            r * t,
        );
        assert!((q - exact).norm() < 1e-6, "{q} vs {exact}");
        // Chained inputs held: x₁ advances by u₁ dt, x₂ by u₂ dt.
        let q0 = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
        let a = Vector4::new(0.8, 0.1, -0.2, 0.05);
        let q1 = task.step(&q0, &a, Inputs::Chained, 0.5).unwrap();
        let (x0, x1) = (to_chained(&q0).unwrap(), to_chained(&q1).unwrap());
        assert!((x1[0] - x0[0] - 0.4).abs() < 1e-9 && (x1[1] - x0[1] - 0.05).abs() < 1e-9);
    }

    #[test]
    fn the_baseline_stepped_converges_to_the_closed_loop_with_order_one() {
        let scenario = Scenario::builtin("book-4.3").unwrap();
        let (task, q0, (t0, tf)) = scenario.kinematic_task().unwrap();
        assert!(task.tracks() && task.has_baseline());
        let continuous = scenario.run().unwrap().samples.last().unwrap().q;
        let stepped = |dt: f64| {
            let (mut q, mut t) = (q0, t0);
            let n = ((tf - t0) / dt).round() as usize;
            for _ in 0..n {
                let v = task.baseline(t, &q, Inputs::Body).unwrap();
                q = task.step(&q, &v, Inputs::Body, dt).unwrap();
                t += dt;
            }
            (q - continuous).xyz().norm()
        };
        // The law held for dt (a zero-order hold) departs from the continuous loop by O(dt).
        let (coarse, fine) = (stepped(0.02), stepped(0.01));
        assert!(fine < 0.05, "{fine}");
        assert!((1.6..2.4).contains(&(coarse / fine)), "{coarse} / {fine}");
    }

    #[test]
    fn bad_kinematic_steps_are_typed() {
        let (task, _, _) = Scenario::builtin("book-4.5-point-stabilization")
            .unwrap()
            .kinematic_task()
            .unwrap();
        assert!(!task.tracks() && task.has_baseline());
        let q = Vector6::zeros();
        let a = Vector4::new(1.0, 0.0, 0.0, 0.0);
        assert!(matches!(
            task.step(&q, &a, Inputs::Body, 0.0),
            Err(Error::InvalidParameter { name: "dt", .. })
        ));
        let nan = Vector4::new(f64::NAN, 0.0, 0.0, 0.0);
        assert!(matches!(
            task.step(&q, &nan, Inputs::Body, 0.1),
            Err(Error::InvalidParameter { name: "action", .. })
        ));
        let sideways = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2);
        assert!(matches!(
            task.step(&sideways, &a, Inputs::Chained, 0.1),
            Err(Error::Singularity(_))
        ));
        let e = Scenario::builtin("remus100-4.3")
            .unwrap()
            .kinematic_task()
            .unwrap_err();
        assert_eq!(e.key.as_deref(), Some("model"));
        let (dfl, _, _) = Scenario::builtin("book-4.4")
            .unwrap()
            .kinematic_task()
            .unwrap();
        assert!(!dfl.has_baseline());
        assert!(dfl.baseline(0.0, &q, Inputs::Body).is_err());
    }
}
