//! Scenarios on the REMUS 100 6-DOF model (`[model] kind = "remus100"`): the dispatch to
//! `DynamicClosedLoop`, the 6-DOF sample fields, plant-only model error, the disturbance and
//! input-uncertainty semantics, located errors, and the hydrodynamics spread of Monte Carlo.

use auv_core::controllers::{
    ApproxLinearization, ApproxLinearizationGains, Controller, DynamicLinearization, PdGains, Pole,
    VelocityLoop, VelocityLoopGains, place_chained,
};
use auv_core::integrate::SolveOptions;
use auv_core::models::{MarineCraft, Remus100Set, remus100};
use auv_core::monte_carlo::{MonteCarlo, Perturbation, summarize};
use auv_core::reference::Sinusoid;
use auv_core::scenario::schema::ModelSpec;
use auv_core::scenario::{Scenario, ScenarioError, ScenarioRun};
use auv_core::simulate::SimulationOptions;
use auv_core::simulate_dynamic::{DynamicClosedLoop, DynamicRun, DynamicSimulationOptions};
use nalgebra::{Vector3, Vector4};

const R43: &str =
    include_str!("../../../examples/scenarios/remus100-4.3-approximate-linearization.toml");
const R44: &str = include_str!("../../../examples/scenarios/remus100-4.4-dynamic-feedback.toml");

fn err(text: &str) -> ScenarioError {
    Scenario::from_toml_str(text).unwrap_err()
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

/// A scenario from `text` with the time span cut to `end`.
fn short(text: &str, end: f64) -> Scenario {
    let mut spec = Scenario::from_toml_str(text).unwrap().spec().clone();
    spec.time.end = end;
    Scenario::from_spec(spec).unwrap()
}

/// The same loop built by hand: the scenario's own sinusoid, controller, plant and gains.
fn direct<C: Controller<NC>, const N: usize, const NC: usize>(
    scenario: &Scenario,
    controller: &C,
) -> DynamicRun<NC> {
    let spec = scenario.spec();
    let craft = MarineCraft::new(remus100(Remus100Set::FieldAdjusted).unwrap()).unwrap();
    let inner = VelocityLoop::new(craft, VelocityLoopGains::uniform(10.0).unwrap()).unwrap();
    let sinusoid =
        Sinusoid::new(1.0, std::f64::consts::PI, 1.0, Vector3::new(0.0, 0.0, 1.0)).unwrap();
    let cl =
        DynamicClosedLoop::<C, N, NC>::new(controller, Some(&sinusoid), &craft, &inner).unwrap();
    let step = spec.time.step.unwrap();
    let n = ((spec.time.end - spec.time.start) / step).round() as usize;
    let grid: Vec<f64> = (0..=n)
        .map(|i| (spec.time.start + i as f64 * step).min(spec.time.end))
        .collect();
    let options = DynamicSimulationOptions {
        simulation: SimulationOptions {
            solve: SolveOptions::default()
                .rtol(spec.solver.rtol)
                .atol(spec.solver.atol)
                .t_eval(grid),
            singularity_margin: spec.solver.singularity_margin,
            ..SimulationOptions::default()
        },
        ..DynamicSimulationOptions::default()
    };
    let q0 = scenario.initial_configuration().unwrap();
    cl.run((spec.time.start, spec.time.end), &q0, None, &options)
        .unwrap()
}

fn assert_same<const NC: usize>(scenario: &ScenarioRun, direct: &DynamicRun<NC>) {
    assert_eq!(scenario.samples.len(), direct.samples.len());
    assert_eq!(scenario.stats, direct.stats);
    for (a, b) in scenario.samples.iter().zip(&direct.samples) {
        let d = a
            .dynamics
            .expect("a remus100 sample carries the 6-DOF state");
        assert_eq!(a.t, b.t);
        assert_eq!(a.q, b.q);
        assert_eq!(a.v, b.v_c, "v is the controller's command v_c");
        assert_eq!(a.x, b.x);
        assert_eq!(a.u, b.u);
        assert_eq!(a.reference, b.reference);
        for i in 0..NC {
            assert_eq!(a.zeta[i], b.zeta[i]);
        }
        assert!(a.zeta.iter().skip(NC).all(|z| *z == 0.0));
        assert_eq!(d.nu, b.nu);
        assert_eq!(d.tau, b.tau);
        assert_eq!(d.sideslip, b.sideslip);
        assert_eq!(d.angle_of_attack, b.angle_of_attack);
    }
}

#[test]
fn remus100_4_3_scenario_is_the_dynamic_closed_loop() {
    let s = short(R43, 2.0);
    let run = s.run().unwrap();
    assert_eq!(run.compensator_dim, 0);
    let k = place_chained(
        -2.0,
        &[Pole::Real(-2.0), Pole::Real(-2.0)],
        &[Pole::Real(-2.0), Pole::Real(-2.0)],
        -2.0,
    )
    .unwrap();
    let c = ApproxLinearization::new(ApproxLinearizationGains::new(k).unwrap());
    assert_same(&run, &direct::<_, 12, 0>(&s, &c));
}

#[test]
fn remus100_4_4_scenario_is_the_dynamic_closed_loop() {
    let s = short(R44, 2.0);
    let run = s.run().unwrap();
    assert_eq!(run.compensator_dim, 2);
    let c = DynamicLinearization::new(PdGains::new([4.0; 4], [4.0; 4]).unwrap());
    assert_same(&run, &direct::<_, 14, 2>(&s, &c));
}

#[test]
fn remus100_builtins_keep_the_documented_residual() {
    for name in ["remus100-4.3", "remus100-4.4"] {
        let run = Scenario::builtin(name).unwrap().run().unwrap();
        let last = run.samples.last().unwrap();
        let e = last.q_error().unwrap().fixed_rows::<3>(0).norm();
        // docs/robustness.md: 0.129 m (4.3) and 0.156 m (4.4); the kinematic runs reach 1e-7.
        assert!((0.1..0.2).contains(&e), "{name}: final error {e}");
        let max_beta = run
            .samples
            .iter()
            .filter(|s| s.t >= 5.0)
            .map(|s| s.dynamics.unwrap().sideslip.abs().to_degrees())
            .fold(0.0, f64::max);
        assert!(
            (10.0..25.0).contains(&max_beta),
            "{name}: max β {max_beta}°"
        );
        // The inner loop tracks the command: v is v_c, the actual [u, p, q, r] follow it.
        let worst = run
            .samples
            .iter()
            .map(|s| {
                let nu = s.dynamics.unwrap().nu;
                (VelocityLoop::actuated(&nu) - s.v).amax()
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-3, "{name}: |ν_a − v_c| = {worst}");
    }
}

#[test]
fn kinematic_scenarios_have_no_dynamics() {
    let run = short(
        include_str!("../../../examples/scenarios/book-4.3-approximate-linearization.toml"),
        1.0,
    )
    .run()
    .unwrap();
    assert!(run.samples.iter().all(|s| s.dynamics.is_none()));
}

/// Largest actuated velocity error over a run.
fn max_velocity_error(run: &ScenarioRun) -> f64 {
    run.samples
        .iter()
        .map(|s| (VelocityLoop::actuated(&s.dynamics.unwrap().nu) - s.v).amax())
        .fold(0.0, f64::max)
}

#[test]
fn added_mass_and_damping_scales_are_plant_only_model_error() {
    let nominal = short(R43, 3.0).run().unwrap();
    let nominal_error = max_velocity_error(&nominal);
    // (Less damping than the design model, e.g. 0.8, diverges on this aggressive reference: the
    // loop's cancellation of the large quadratic damping then injects energy.)
    for (key, value) in [("added_mass_scale", "1.2"), ("damping_scale", "1.2")] {
        let text = R43.replace(&format!("{key} = 1.0"), &format!("{key} = {value}"));
        let scaled = short(&text, 3.0).run().unwrap();
        // Had the design model been scaled too, the computed torque would still be exact.
        let e = max_velocity_error(&scaled);
        assert!(
            e > 100.0 * nominal_error && e > 1e-3,
            "{key} = {value}: |ν_a − v_c| {e} vs nominal {nominal_error}"
        );
    }
    // Trim and current change the vehicle (and the inner loop, which knows them).
    for (from, to) in [
        ("trim = false", "trim = true"),
        ("current = [0.0, 0.0, 0.0]", "current = [0.0, 0.2, 0.0]"),
        ("set = \"field-adjusted\"", "set = \"derived\""),
    ] {
        let other = short(&R43.replace(from, to), 3.0).run().unwrap();
        let (a, b) = (
            nominal.samples.last().unwrap(),
            other.samples.last().unwrap(),
        );
        assert!((a.q - b.q).norm() > 1e-6, "{to}");
        // Known to the loop: the actuated velocities still follow the command.
        assert!(max_velocity_error(&other) < 1e-3, "{to}");
    }
}

#[test]
fn the_inner_gains_set_the_velocity_loop() {
    let run = |text: &str| short(text, 2.0).run().unwrap();
    let uniform = run(R43);
    let same = run(&R43.replace(
        "inner_gains = 10.0",
        "inner_gains = [10.0, 10.0, 10.0, 10.0]",
    ));
    assert_eq!(uniform.samples, same.samples);
    let slow = run(&R43.replace(
        "inner_gains = 10.0",
        "inner_gains = [1.0, 10.0, 10.0, 10.0]",
    ));
    assert_ne!(uniform.samples, slow.samples);
}

#[test]
fn a_disturbance_offsets_the_velocity_loop_target() {
    // d = 0.1 m/s on v_x: the vehicle's surge settles on v_c + d (K = 10 1/s, e^{-10·3} ≈ 0).
    let text = format!("{R43}\n[disturbance]\nbias = [0.1, 0.0, 0.0, 0.0]\n");
    let run = short(&text, 3.0).run().unwrap();
    for s in run.samples.iter().filter(|s| s.t > 1.0) {
        let e = VelocityLoop::actuated(&s.dynamics.unwrap().nu) - s.v;
        assert!(
            (e - Vector4::new(0.1, 0.0, 0.0, 0.0)).amax() < 1e-3,
            "t = {}: {e:?}",
            s.t
        );
    }
}

#[test]
fn input_uncertainty_is_an_error_of_the_command() {
    let text = format!("{R43}\n[uncertainty.input]\nbias = [0.0, 0.2, 0.0, 0.0]\n");
    let uncertain = short(&text, 3.0).run().unwrap();
    let nominal = short(R43, 3.0).run().unwrap();
    assert_ne!(
        uncertain.samples.last().unwrap().q,
        nominal.samples.last().unwrap().q
    );
    // The erroneous command is what the loop tracks (v = F⁻¹(u + θ)), so it still follows it.
    assert!(max_velocity_error(&uncertain) < 1e-3);
}

#[test]
fn bad_model_keys_are_located() {
    let cases: [(&str, &str, &str, &str); 6] = [
        (
            "set = \"field-adjusted\"",
            "set = \"measured\"",
            "model.set",
            "set = ",
        ),
        (
            "added_mass_scale = 1.0",
            "added_mass_scale = 0.0",
            "model.added_mass_scale",
            "added_mass_scale",
        ),
        (
            "damping_scale = 1.0",
            "damping_scale = -1.0",
            "model.damping_scale",
            "damping_scale",
        ),
        (
            "inner_gains = 10.0",
            "inner_gains = [10.0, 10.0, -1.0, 10.0]",
            "model.inner_gains",
            "inner_gains",
        ),
        (
            "current = [0.0, 0.0, 0.0]",
            "current = [0.0, nan, 0.0]",
            "model.current",
            "current",
        ),
        (
            "trim = false",
            "trim = false\nballast = 1.0",
            "model.ballast",
            "ballast",
        ),
    ];
    for (from, to, key, needle) in cases {
        let text = R43.replace(from, to);
        let e = err(&text);
        assert_eq!(e.key.as_deref(), Some(key), "{to}: {e}");
        assert_eq!(e.line, Some(line_of(&text, needle)), "{to}: {e}");
    }
}

#[test]
fn combinations_without_meaning_are_rejected() {
    let backstepping =
        include_str!("../../../examples/scenarios/book-5.2-backstepping.toml").to_owned();
    let start = backstepping.find("kind = \"reduced-dynamics\"").unwrap();
    let end = start + backstepping[start..].find("\n]\n").unwrap() + 3;
    let text = format!(
        "{}kind = \"remus100\"\n{}",
        &backstepping[..start],
        &backstepping[end..]
    );
    let e = err(&text);
    assert_eq!(e.key.as_deref(), Some("model.kind"), "{e}");
    assert!(e.message.contains("backstepping"), "{e}");
    assert_eq!(e.line, Some(line_of(&text, "kind = \"remus100\"")), "{e}");

    let e = err(&format!(
        "{R43}\n[uncertainty.force]\nbias = [0.1, 0.0, 0.0, 0.0]\n"
    ));
    assert_eq!(e.key.as_deref(), Some("uncertainty.force"), "{e}");
    assert!(e.message.contains("remus100"), "{e}");
}

#[test]
fn redesign_and_point_stabilization_run_on_remus100() {
    let model = "[model]\nkind = \"remus100\"\ntrim = true\n";
    for name in [
        "book-6.1-tracking-redesign",
        "book-6.1-lyapunov-redesign",
        "book-4.5-point-stabilization",
    ] {
        let text = Scenario::builtin(name).unwrap().to_toml();
        let mut spec = Scenario::from_toml_str(&format!("{text}\n{model}"))
            .unwrap()
            .spec()
            .clone();
        spec.time.end = 1.0;
        let run = Scenario::from_spec(spec).unwrap().run().unwrap();
        assert!(run.samples.iter().all(|s| s.dynamics.is_some()), "{name}");
        assert!(max_velocity_error(&run) < 1e-2, "{name}");
    }
}

fn hydro_study(threads: Option<usize>, seed: u64, spread: f64) -> MonteCarlo {
    MonteCarlo::new(
        4,
        seed,
        Perturbation {
            hydrodynamics_spread: spread,
            ..Perturbation::default()
        },
        threads,
    )
    .unwrap()
}

#[test]
fn monte_carlo_hydrodynamics_spread_is_bounded_independent_and_deterministic() {
    let base = short(R43, 0.5);
    let mc = hydro_study(Some(1), 7, 0.2);
    let mut pairs = Vec::new();
    for i in 0..40 {
        let spec = mc.perturbed_spec(&base, i).unwrap();
        let ModelSpec::Remus100 {
            added_mass_scale,
            damping_scale,
            ..
        } = spec.model
        else {
            panic!("model");
        };
        assert!(
            (0.8..=1.2).contains(&added_mass_scale),
            "run {i}: {added_mass_scale}"
        );
        assert!(
            (0.8..=1.2).contains(&damping_scale),
            "run {i}: {damping_scale}"
        );
        pairs.push((added_mass_scale, damping_scale));
        // The perturbed plant is valid.
        Scenario::from_spec(spec).unwrap();
    }
    // Independent draws, spread over the interval.
    assert!(pairs.iter().any(|(a, d)| (a - d).abs() > 0.05));
    assert!(pairs.iter().any(|(a, _)| *a < 0.9) && pairs.iter().any(|(a, _)| *a > 1.1));
    assert!(pairs.iter().any(|(_, d)| *d < 0.9) && pairs.iter().any(|(_, d)| *d > 1.1));

    // Runs at ±2 % (at ±20 % some diverge, slowly in a debug build: docs/robustness.md).
    let one = hydro_study(Some(1), 7, 0.02).run(&base).unwrap();
    let two = hydro_study(Some(2), 7, 0.02).run(&base).unwrap();
    assert_eq!(one, two);
    assert_eq!(summarize(&one).failures, 0);
    // The model error changes the runs (the initial state is not perturbed here).
    assert!(one.windows(2).any(|w| w[0].final_error != w[1].final_error));
    let other = hydro_study(Some(2), 8, 0.02).run(&base).unwrap();
    assert_ne!(one, other);
}

#[test]
fn monte_carlo_hydrodynamics_spread_needs_remus100() {
    let kinematic = Scenario::builtin("book-4.3").unwrap();
    let e = hydro_study(Some(1), 0, 0.2).run(&kinematic).unwrap_err();
    assert!(e.to_string().contains("hydrodynamics_spread"), "{e}");
    let bad = Perturbation {
        hydrodynamics_spread: 1.0,
        ..Perturbation::default()
    };
    assert!(MonteCarlo::new(1, 0, bad, None).is_err());
    let bad = Perturbation {
        hydrodynamics_spread: f64::NAN,
        ..Perturbation::default()
    };
    assert!(MonteCarlo::new(1, 0, bad, None).is_err());
}

/// The ocean-current built-in: the same tracking in a 0.22 m/s current. The current is known
/// to the inner loop (relative velocity), so the loop still tracks its command, but the drift
/// adds sideslip and error; the run stays within the REMUS residual band of the other built-ins.
#[test]
fn an_ocean_current_adds_sideslip_and_error() {
    let still = Scenario::builtin("remus100-4.3-approximate-linearization")
        .unwrap()
        .run()
        .unwrap();
    let current = Scenario::builtin("remus100-ocean-current-4.3")
        .unwrap()
        .run()
        .unwrap();
    assert!(current.samples[0].dynamics.is_some());
    let final_error = |r: &ScenarioRun| {
        let s = r.samples.last().unwrap();
        s.q_error().unwrap().fixed_rows::<3>(0).norm()
    };
    let max_beta = |r: &ScenarioRun| {
        let n = r.samples.len();
        r.samples[n / 2..]
            .iter()
            .map(|s| s.dynamics.unwrap().sideslip.abs())
            .fold(0.0, f64::max)
    };
    let (e0, e1) = (final_error(&still), final_error(&current));
    assert!(e1 > 1.1 * e0 && e1 < 0.3, "error {e0} → {e1}");
    assert!(max_beta(&current) > max_beta(&still), "sideslip");
    assert!(max_velocity_error(&current) < 1e-3);
}
