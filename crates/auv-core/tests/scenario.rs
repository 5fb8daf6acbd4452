//! Scenario files: parsing, validation with located errors, and the book's scenarios run on the
//! nonlinear vehicle.

use auv_core::integrate::Status;
use auv_core::scenario::{BUILTIN, Scenario, ScenarioError};
use auv_core::transforms::to_power;
use auv_core::{Error, SingularityKind};
use nalgebra::Vector6;
use std::path::PathBuf;

/// A scenario file read as a front end reads one: the text, its errors naming the file.
fn from_file(path: impl AsRef<std::path::Path>) -> Result<Scenario, ScenarioError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::unreadable(path, &e))?;
    Scenario::from_toml_str(&text).map_err(|e| e.in_file(path))
}

fn scenario_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenarios")
}

#[test]
fn builtin_scenarios_are_the_example_files() {
    let mut files: Vec<String> = std::fs::read_dir(scenario_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    files.sort();
    let mut names: Vec<String> = BUILTIN.iter().map(|(n, _)| format!("{n}.toml")).collect();
    names.sort();
    assert_eq!(files, names);
    for (name, text) in BUILTIN {
        let from_file = from_file(scenario_dir().join(format!("{name}.toml"))).unwrap();
        assert_eq!(from_file.to_toml(), *text);
        assert_eq!(from_file.name(), *name);
    }
    assert!(Scenario::builtin("book-6").is_err(), "ambiguous prefix");
    assert!(
        Scenario::builtin("book-6.2-robust").is_err(),
        "ambiguous prefix"
    );
    // A scenario and its variants: the prefix names the scenario.
    let base = Scenario::builtin("book-4.5").unwrap();
    assert_eq!(base.name(), "book-4.5-point-stabilization");
    assert!(
        Scenario::builtin("nope")
            .unwrap_err()
            .to_string()
            .contains("book-4.3-approximate-linearization")
    );
}

#[test]
fn book_4_3_converges_exponentially() {
    let run = Scenario::builtin("book-4.3-approximate-linearization")
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(run.status, Status::Finished);
    assert_eq!(run.samples.len(), 1001);
    assert_eq!(run.compensator_dim, 0);
    let e = |i: usize| run.samples[i].x_error().unwrap();
    assert!(
        e(1000).norm() < 1e-4 * e(0).norm(),
        "{} → {}",
        e(0).norm(),
        e(1000).norm()
    );
    // x₁ and x₆ channels: exactly e^{−2t}.
    for s in run.samples.iter().step_by(50) {
        let ex = s.x_error().unwrap();
        assert!(
            (ex[0] - (-2.0 * s.t).exp()).abs() < 1e-6,
            "t = {}: {}",
            s.t,
            ex[0]
        );
        assert!(ex[5].abs() < 1e-6);
    }
}

#[test]
fn book_4_4_converges_exponentially() {
    let run = Scenario::builtin("book-4.4").unwrap().run().unwrap();
    assert_eq!(run.compensator_dim, 2);
    let e0 = run.samples[0].x_error().unwrap().norm();
    let e_end = run.samples.last().unwrap().x_error().unwrap().norm();
    assert!(e_end < 1e-4 * e0, "{e0} → {e_end}");
    // ζ starts at (ż_d1(0), ż_d4(0)) = (1, 0), eq. (4.32).
    assert_eq!((run.samples[0].zeta[0], run.samples[0].zeta[1]), (1.0, 0.0));
}

fn z_norm(s: &auv_core::scenario::ScenarioSample) -> f64 {
    let p = to_power(&s.x).unwrap();
    p[4].hypot(p[5])
}

/// §4.5.4 from the book's start, ‖q(0)‖ = 36.65 (y(0) = [−5, −2, −7, −5], z(0) = (0.5, 0.1)):
/// the fast states y settle within about 10 s, driving z out to |z| ≈ 18 on the way; from there
/// the corrected law brings z back in (‖q‖ = 7.43 at t = 120 s) and the printed one drives it out
/// further (‖q‖ = 36.41).
#[test]
fn book_4_5_corrected_converges_and_as_printed_diverges() {
    let at = |run: &auv_core::scenario::ScenarioRun, t: f64| *run.sample_near(t).unwrap();
    let corrected = Scenario::builtin("book-4.5-point-stabilization")
        .unwrap()
        .run()
        .unwrap();
    let printed = Scenario::builtin("book-4.5-point-stabilization-as-printed")
        .unwrap()
        .run()
        .unwrap();
    for run in [&corrected, &printed] {
        assert!((at(run, 0.0).q.norm() - 36.651).abs() < 1e-3);
        let p = to_power(&at(run, 0.0).x).unwrap();
        assert!((p - Vector6::new(-5.0, -2.0, -7.0, -5.0, 0.5, 0.1)).norm() < 1e-12);
    }
    let (q0, q_end) = (at(&corrected, 0.0).q.norm(), at(&corrected, 120.0).q.norm());
    assert!(q_end < 0.25 * q0, "corrected: ‖q‖ {q0} → {q_end}");
    let (z10, z_end) = (
        z_norm(&at(&corrected, 10.0)),
        z_norm(&at(&corrected, 120.0)),
    );
    assert!(
        z_end < 0.25 * z10,
        "corrected: |z| {z10} at t = 10 → {z_end}"
    );
    let (z10, z_end) = (z_norm(&at(&printed, 10.0)), z_norm(&at(&printed, 120.0)));
    assert!(z_end > 1.5 * z10, "printed: |z| {z10} at t = 10 → {z_end}");
    assert!(at(&printed, 120.0).q.norm() > 0.9 * q0);
}

fn err(text: &str) -> ScenarioError {
    Scenario::from_toml_str(text).unwrap_err()
}

const GOOD: &str =
    include_str!("../../../examples/scenarios/book-4.3-approximate-linearization.toml");

#[test]
fn unknown_and_missing_keys_are_located() {
    let text = GOOD.replace("amplitude = 1.0", "amplitude = 1.0\namplitdue = 2.0");
    let e = err(&text);
    assert_eq!(e.key.as_deref(), Some("reference.amplitdue"), "{e}");
    let line = text
        .lines()
        .position(|l| l.starts_with("amplitdue"))
        .unwrap()
        + 1;
    assert_eq!(e.line, Some(line), "{e}");
    assert!(e.to_string().contains("amplitdue"), "{e}");

    let e = err(&GOOD.replace("[time]\nstart = 0.0\nend = 10.0", "[time]\nstart = 0.0"));
    assert!(e.message.contains("end"), "{e}");

    let e = err(&GOOD.replace("kind = \"sinusoid\"", "kind = \"circle\""));
    assert!(
        e.message.contains("circle") && e.key.as_deref() == Some("reference"),
        "{e}"
    );

    let text = GOOD.replace("end = 10.0", "end = \"ten\"");
    let e = err(&text);
    assert_eq!(e.key.as_deref(), Some("time.end"), "{e}");
    assert_eq!(
        e.line,
        Some(text.lines().position(|l| l.starts_with("end")).unwrap() + 1),
        "{e}"
    );

    let e = err("name = \"x\"\n[controller\n");
    assert_eq!(e.line, Some(2), "{e}");

    // Inside a tagged table (parsed whole, so serde names no field) a wrong type or length is
    // found by its value.
    for (bad, key) in [
        ("poles = [-2.0, -2.0]", "controller.poles"),
        ("poles = \"fast\"", "controller.poles"),
    ] {
        let text = GOOD.replace("poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]", bad);
        let e = err(&text);
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        let line = text.lines().position(|l| l == bad).unwrap() + 1;
        assert_eq!(e.line, Some(line), "{e}");
    }
    let text = GOOD.replace("amplitude = 1.0", "amplitude = true");
    assert_eq!(err(&text).key.as_deref(), Some("reference.amplitude"));
    // Sub-tables are parsed with their table, and searched with it: named when one key fits,
    // the table alone when several do (here `current` and `weights`, both of length 3).
    let actuated =
        include_str!("../../../examples/scenarios/remus100-actuated-4.4-turn-current.toml");
    for (bad, key) in [
        ("fin_angle_deg = \"20\"", "model.actuators.fin_angle_deg"),
        ("weights = [1.0, 1.0, 1.0]", "model"),
    ] {
        let text = actuated.replace("roll = \"passive\"", &format!("roll = \"passive\"\n{bad}"));
        assert_eq!(err(&text).key.as_deref(), Some(key), "{bad}");
    }
    // A value in backticks is not a field.
    let text = GOOD.replace("end = 10.0", "end = true");
    assert_eq!(err(&text).key.as_deref(), Some("time.end"));
}

#[test]
fn invalid_values_name_the_key_and_line() {
    let text = GOOD.replace("speed = 1.0", "speed = 0.0");
    let e = err(&text);
    assert_eq!(e.key.as_deref(), Some("reference.speed"), "{e}");
    assert_eq!(
        e.line,
        Some(text.lines().position(|l| l.starts_with("speed")).unwrap() + 1)
    );

    let e = err(&GOOD.replace(
        "poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]",
        "poles = [-2.0, -2.0, 2.0, -2.0, -2.0, -2.0]",
    ));
    assert_eq!(e.key.as_deref(), Some("controller.poles"), "{e}");

    let e = err(&GOOD.replace(
        "poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]",
        "poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]\ngains = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
    ));
    assert!(e.message.contains("exactly one"), "{e}");

    let e = err(&GOOD.replace("rtol = 1e-6", "rtol = -1.0"));
    assert_eq!(e.key.as_deref(), Some("solver.rtol"), "{e}");

    let e = err(&GOOD.replace("end = 10.0", "end = -1.0"));
    assert_eq!(e.key.as_deref(), Some("time.end"), "{e}");

    let e = err(&GOOD.replace(
        "chained = [1.0, 3.141592653589793, 2.0, 0.0, 3.0, 0.0]",
        "q = [0.0, 0.0, 0.0, 0.0, 1.5707963267948966, 0.0]",
    ));
    assert_eq!(e.key.as_deref(), Some("initial.q"), "{e}");
    assert!(e.message.contains("gimbal"), "{e}");

    let stab = include_str!("../../../examples/scenarios/book-4.5-point-stabilization.toml");
    let e = err(&format!(
        "{stab}\n[reference]\nkind = \"line\"\nstart = [0.0, 0.0, 0.0]\nvelocity = [1.0, 0.0, 0.0]\n"
    ));
    assert_eq!(e.key.as_deref(), Some("reference"), "{e}");
    let e = err(&stab.replace("delta = 0.5", "delta = 0.1"));
    assert_eq!(e.key.as_deref(), Some("controller.delta"), "{e}");

    // Dotted core parameter names keep their path; a bad value of an initial vector names it.
    let line = include_str!("../../../examples/scenarios/book-4.3-approximate-linearization.toml")
        .replace(
            "kind = \"sinusoid\"\namplitude = 1.0\nomega = 3.141592653589793\nspeed = 1.0\norigin = [0.0, 0.0, 1.0]",
            "kind = \"line\"\nstart = [0.0, 0.0, 1.0]\nvelocity = [0.0, 1.0, 0.0]",
        );
    let e = err(&line);
    assert_eq!(e.key.as_deref(), Some("reference.velocity.x"), "{e}");
    let e = err(&GOOD.replace(
        "chained = [1.0, 3.141592653589793, 2.0, 0.0, 3.0, 0.0]",
        "q = [0.0, 0.0, 0.0, 0.0, 0.0, nan]",
    ));
    assert_eq!(e.key.as_deref(), Some("initial.q"), "{e}");

    let path = scenario_dir().join("does-not-exist.toml");
    let e = from_file(&path).unwrap_err();
    assert!(
        e.to_string().starts_with(&path.display().to_string()),
        "{e}"
    );
}

#[test]
fn a_scenario_that_meets_a_singularity_returns_its_data() {
    // A reference that stops at t = 5 cannot be built from the built-in kinds, but a start far
    // off the trajectory with a fast controller turns the vehicle through 90° of yaw.
    let text = GOOD
        .replace(
            "chained = [1.0, 3.141592653589793, 2.0, 0.0, 3.0, 0.0]",
            "chained = [0.0, 60.0, 0.0, 0.0, 1.0, 0.0]",
        )
        .replace(
            "poles = [-2.0, -2.0, -2.0, -2.0, -2.0, -2.0]",
            "poles = [-2.0, -20.0, -20.0, -2.0, -2.0, -2.0]",
        );
    let scenario = Scenario::from_toml_str(&text).unwrap();
    match scenario.run() {
        Ok(run) => {
            // It may also recover; then it must have stayed in the domain.
            assert!(run.samples.iter().all(|s| s.q[5].cos() > 0.0));
        }
        Err(failed) => {
            assert!(
                matches!(&failed.error, Error::Singularity(s) if matches!(s.kind, SingularityKind::CosPsiCosThetaZero | SingularityKind::PitchGimbalLock)),
                "{}",
                failed.error
            );
            assert_eq!(failed.partial.status, Status::Failed);
            assert!(
                failed
                    .partial
                    .samples
                    .iter()
                    .all(|s| s.q.iter().all(|c| c.is_finite()))
            );
        }
    }
}

#[test]
fn specs_round_trip_through_toml() {
    for (_, text) in BUILTIN {
        let s = Scenario::from_toml_str(text).unwrap();
        let again = Scenario::from_spec(s.spec().clone()).unwrap();
        let reparsed = Scenario::from_toml_str(&again.to_toml()).unwrap();
        assert_eq!(reparsed.spec(), s.spec());
    }
}

#[test]
fn dynamic_feedback_started_ahead_of_the_reference_stops_at_zeta1_zero() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/scenarios/singular-compensator.toml");
    let failed = from_file(path).unwrap().run().unwrap_err();
    match &failed.error {
        Error::Singularity(e) => {
            assert_eq!(e.kind, SingularityKind::Zeta1Zero, "{e}");
            let t = e.t.unwrap();
            assert!(t > 0.05 && t < 5.0, "{e}");
            let last = failed.partial.samples.last().unwrap();
            assert!(last.t <= t && last.zeta[0] > 0.0);
        }
        other => panic!("expected ζ₁ → 0, got {other}"),
    }
    assert!(failed.partial.samples.len() > 5);
}

#[test]
fn a_disturbed_run_stays_bounded_but_does_not_converge() {
    let text = format!(
        "{GOOD}\n[disturbance]\nbias = [0.05, 0.0, 0.02, 0.0]\namplitude = [0.0, 0.1, 0.0, 0.05]\nomega = 2.0\n"
    );
    let run = Scenario::from_toml_str(&text).unwrap().run().unwrap();
    let clean = Scenario::from_toml_str(GOOD).unwrap().run().unwrap();
    let tail = |r: &auv_core::scenario::ScenarioRun| {
        r.samples[800..]
            .iter()
            .map(|s| s.x_error().unwrap().norm())
            .fold(0.0, f64::max)
    };
    assert!(
        tail(&run) > 1e-3 && tail(&run) < 0.5,
        "disturbed tail error {}",
        tail(&run)
    );
    assert!(tail(&clean) < 1e-3);
}
