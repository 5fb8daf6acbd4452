//! The actuated REMUS 100 (`[model.actuators]`): the propeller's thrust, the actuator limits
//! along runs, the applied and achieved force when saturated, the validation of every limit,
//! and the built-in scenarios' tracking error against a bound derived from their gains.

mod common;

use auv_core::controllers::{AllocationWeights, Allocator, RollControl};
use auv_core::models::{ActuatorCommand, Remus100Set, remus100_actuated};
use auv_core::monte_carlo::{MonteCarlo, Perturbation, summarize};
use auv_core::scenario::schema::{ControllerSpec, Gains4, ModelSpec};
use auv_core::scenario::{BUILTIN, Scenario, ScenarioRun};
use common::actuated::design;
use common::actuated::speed_bounds::late_error;
use proptest::prelude::*;

const WEAVE: &str = include_str!("../../../examples/scenarios/remus100-actuated-4.3-weave.toml");

fn scenario(name: &str) -> Scenario {
    Scenario::builtin(name).unwrap()
}

/// `text` with `[model.actuators]` limits and the initial offset replaced, cut to `end` s.
fn with(text: &str, actuators: &str, initial: [f64; 6], end: f64) -> Scenario {
    let text = text
        .replace(
            "[model.actuators]\nroll = \"passive\"",
            &format!("[model.actuators]\n{actuators}"),
        )
        .replace(
            "q = [0.0, 2.0, 6.0, 0.0, 0.0, 0.0]",
            &format!("q = {initial:?}"),
        );
    let mut spec = Scenario::from_toml_str(&text).unwrap().spec().clone();
    spec.time.end = end;
    Scenario::from_spec(spec).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// No thrust at rest; more shaft speed, more thrust, at any advance speed, once the
    /// propeller thrusts at all (below the zero-thrust speed `n = V_a/(J₀D)` the thrust is
    /// zero: a windmilling propeller's drag is neglected).
    #[test]
    fn thrust_is_zero_at_rest_and_grows_with_shaft_speed(
        u in 0.0..2.5f64,
        n1 in 0.0..25.4f64,
        dn in 1e-3..25.0f64,
    ) {
        let (_, propeller, _) = remus100_actuated(Remus100Set::FieldAdjusted).unwrap();
        prop_assert_eq!(propeller.thrust(0.0, u), 0.0);
        prop_assert!(propeller.thrust(n1 + dn, 0.0) > propeller.thrust(n1, 0.0));
        prop_assume!(propeller.thrust(n1, u) > 0.0);
        prop_assert!(propeller.thrust(n1 + dn, u) > propeller.thrust(n1, u));
        prop_assert!(propeller.surge_force(n1 + dn, u) > propeller.surge_force(n1, u));
    }
}

/// The fins' angle and sampled rate over `run` stay within `angle` (deg) and `rate` (deg/s).
fn check_fin_limits(run: &ScenarioRun, angle: f64, rate: f64) -> Result<(), String> {
    let (max_angle, max_rate) = (angle.to_radians(), rate.to_radians());
    for w in run.samples.windows(2) {
        let a = w[0].dynamics.unwrap().actuators.unwrap();
        let b = w[1].dynamics.unwrap().actuators.unwrap();
        for i in 0..4 {
            if b.fins[i].abs() > max_angle * (1.0 + 1e-12) {
                return Err(format!("{:?} beyond {max_angle}", b.fins));
            }
            // |δ̇| < rate along the exact solution (the servo's smooth clamp); the integrated
            // one keeps it to the integration tolerance.
            let moved = (b.fins[i] - a.fins[i]).abs() / (w[1].t - w[0].t);
            if moved > max_rate * (1.0 + 1e-6) {
                return Err(format!("{moved} > {max_rate} at t = {}", w[1].t));
            }
        }
    }
    Ok(())
}

/// A case where the fins run at their rate limit for seconds (the one that showed a hard
/// clamp's overshoot between samples).
#[test]
fn fins_at_their_rate_limit_stay_within_it() {
    let limits = "fin_angle_deg = 15.716972804566362\nfin_rate_deg_s = 14.901924238040841";
    let initial = [
        0.0,
        1.5551804873206574,
        3.7569937333166483,
        0.0,
        0.0,
        -0.21485931916775894,
    ];
    let run = with(WEAVE, limits, initial, 15.0).run().unwrap();
    let limited = run
        .samples
        .iter()
        .filter(|s| s.dynamics.unwrap().actuators.unwrap().saturation.fin_rate[0])
        .count();
    assert!(limited > 10, "{limited}");
    check_fin_limits(&run, 15.716972804566362, 14.901924238040841).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Whatever the limits and the start, the fins stay within their angle, and between samples
    /// they move no faster than their rate limit.
    #[test]
    fn fins_respect_their_angle_and_rate_limits(
        angle in 5.0..20.0f64,
        rate in 10.0..90.0f64,
        y0 in -4.0..4.0f64,
        z0 in 2.0..8.0f64,
        yaw0 in -0.5..0.5f64,
    ) {
        let limits = format!("fin_angle_deg = {angle}\nfin_rate_deg_s = {rate}");
        let run = with(WEAVE, &limits, [0.0, y0, z0, 0.0, 0.0, yaw0], 15.0).run().unwrap();
        prop_assert!(check_fin_limits(&run, angle, rate).is_ok(), "{:?}", check_fin_limits(&run, angle, rate));
    }
}

/// When the actuators saturate, the force applied to the plant is the actuators' own in their
/// state, and the achieved force reported is its equivalent, not the wanted one.
#[test]
fn saturated_samples_report_the_force_applied() {
    let run = scenario("remus100-actuated-4.3-weave").run().unwrap();
    let craft = design([0.0; 3]);
    let allocator =
        Allocator::new(craft, AllocationWeights::default(), RollControl::Passive).unwrap();
    let mut saturated = 0;
    for s in &run.samples {
        let d = s.dynamics.unwrap();
        let a = d.actuators.unwrap();
        let eta = s.q;
        let applied = craft.actuator_force(&eta, &d.nu, a.shaft_speed, &a.fins);
        assert!((applied - d.tau).amax() < 1e-9, "t = {}", s.t);
        let achieved = allocator.equivalent_force(&d.tau);
        assert!((achieved - a.tau_achieved).amax() < 1e-9, "t = {}", s.t);
        if a.saturation.fin_angle.iter().any(|&f| f) {
            saturated += 1;
            assert!((a.tau_achieved - a.tau_wanted).amax() > 1e-3, "t = {}", s.t);
        }
    }
    // The 2 m start saturates the fins for a while.
    assert!(saturated > 0);
}

/// Along every actuated built-in flight the fins stay within 13.6° and 60°/s and the shaft
/// within 1525 rpm, and the force applied is the actuators' own in their state.
#[test]
fn every_actuated_flight_keeps_its_limits_and_applies_the_actuators_force() {
    let flights: Vec<_> = BUILTIN
        .iter()
        .filter(|(name, _)| name.starts_with("remus100-actuated"))
        .collect();
    assert!(flights.len() >= 8);
    for (name, _) in flights {
        let s = scenario(name);
        let run = s.run().unwrap();
        check_fin_limits(&run, 13.6, 60.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        let ModelSpec::Remus100 { current, .. } = s.spec().model else {
            panic!("{name}: model");
        };
        let craft = design(current);
        for x in &run.samples {
            let d = x.dynamics.unwrap();
            let a = d.actuators.unwrap();
            assert!(
                a.shaft_speed.abs() <= 1525.0 / 60.0 * (1.0 + 1e-12),
                "{name}"
            );
            let applied = craft.actuator_force(&x.q, &d.nu, a.shaft_speed, &a.fins);
            assert!((applied - d.tau).amax() < 1e-9, "{name}: t = {}", x.t);
        }
    }
}

fn error(text: &str) -> String {
    Scenario::from_toml_str(text)
        .and_then(|s| s.run().map(|_| ()).map_err(|_| unreachable!()))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_limits_name_their_key() {
    for (line, key) in [
        ("fin_angle_deg = -5.0", "model.actuators.fin_angle_deg"),
        ("fin_angle_deg = nan", "model.actuators.fin_angle_deg"),
        ("fin_angle_deg = 90.0", "model.actuators.fin_angle_deg"),
        ("fin_rate_deg_s = -1.0", "model.actuators.fin_rate_deg_s"),
        ("fin_rate_deg_s = nan", "model.actuators.fin_rate_deg_s"),
        (
            "fin_time_constant = -0.1",
            "model.actuators.fin_time_constant",
        ),
        ("shaft_speed_rpm = 0.0", "model.actuators.shaft_speed_rpm"),
        ("shaft_speed_rpm = nan", "model.actuators.shaft_speed_rpm"),
        (
            "shaft_time_constant = -1.0",
            "model.actuators.shaft_time_constant",
        ),
        ("weights = [1.0, 0.1, -1.0, 1.0]", "model.actuators.weights"),
    ] {
        let text = WEAVE.replace("roll = \"passive\"", line);
        let e = error(&text);
        assert!(e.contains(key), "{line}: {e}");
    }
    // An unknown roll mode is a parse error at its line, listing the modes.
    let e = error(&WEAVE.replace("roll = \"passive\"", "roll = \"sideways\""));
    assert!(e.contains("sideways") && e.contains("passive"), "{e}");
}

/// The largest steady gain of the law's chains from a constant velocity offset to the position
/// error: `Σp/Πp` of the poles of a second-order chain (`(x₂, x₃)`, `(x₄, x₅)`, eq. 4.11), whose
/// steady state `ė = 0` leaves `e = (Σp/Πp)·d`, and `1/|p₁|` of the along-track chain;
/// `k_v/k_p` for the PD chains of dynamic feedback linearization.
fn chain_gain(run: &Scenario) -> f64 {
    match &run.spec().controller {
        ControllerSpec::ApproximateLinearization { poles: Some(p), .. } => [
            -1.0 / p[0],
            -(p[1] + p[2]) / (p[1] * p[2]),
            -(p[3] + p[4]) / (p[3] * p[4]),
        ]
        .into_iter()
        .fold(0.0, f64::max),
        ControllerSpec::DynamicFeedbackLinearization {
            kv: Gains4::Uniform(kv),
            kp: Gains4::Uniform(kp),
            ..
        } => kv / kp,
        other => panic!("{other:?}"),
    }
}

/// The largest position error after `settle` s, and the bound the law's gains give for it.
///
/// The kinematic law does not know the sway and heave over the ground (sideslip and current):
/// a velocity offset `d` the chains see as a constant disturbance, leaving each chain's error at
/// `G·d` (`G` from [`chain_gain`]), across the path and along it. An along-track lag `e_x` on
/// a path of slope `s` (the reference's `|tan ψ_d|`, `|tan θ_d|`) is also a cross error `s·e_x`
/// at the same time, so `|e| ≤ G·d·(1 + s)`, with `d` and `s` their largest over the window
/// and the law's memory `3G` before it.
fn error_and_bound(scenario: &Scenario, run: &ScenarioRun, settle: f64) -> (f64, f64) {
    let gain = chain_gain(scenario);
    let error = run
        .samples
        .iter()
        .filter(|s| s.t >= settle)
        .map(|s| s.position_error())
        .fold(0.0, f64::max);
    let window = run.samples.iter().filter(|s| s.t + 3.0 * gain >= settle);
    let (mut offset, mut slope) = (0.0f64, 0.0f64);
    for s in window {
        let nu = s.dynamics.unwrap().nu;
        offset = offset.max(nu.fixed_rows::<2>(1).norm());
        let q = s.reference.unwrap().q;
        slope = slope.max(q[5].tan().hypot(q[4].tan()));
    }
    (error, gain * offset * (1.0 + slope))
}

#[test]
fn built_in_flights_stay_within_the_bound_of_their_gains_and_unsaturated() {
    for name in [
        "remus100-actuated-4.3-weave",
        "remus100-actuated-4.3-weave-current",
        "remus100-actuated-4.3-helix",
        "remus100-actuated-4.4-turn",
        "remus100-actuated-4.4-turn-current",
        "remus100-actuated-4.4-waypoints",
    ] {
        let s = scenario(name);
        let run = s.run().unwrap();
        let (error, bound) = error_and_bound(&s, &run, 60.0);
        assert!(error <= bound, "{name}: {error} > {bound}");
        // The references are within the vehicle's reach: no saturation once the start is over,
        // but for a moment at the joints of a waypoint path's legs and fillets, where its
        // curvature jumps and the turn-rate command with it (a tenth of a second at each).
        let saturated = saturated_samples(&run, 30.0);
        let allowed = if name.ends_with("waypoints") { 8 } else { 0 };
        assert!(
            saturated <= allowed,
            "{name}: {saturated} saturated samples"
        );
        let ModelSpec::Remus100 { current, .. } = s.spec().model else {
            panic!("model");
        };
        if current == [0.0; 3] {
            assert!(error < 0.2, "{name}: {error}");
        } else {
            assert!(error < 1.5, "{name}: {error}");
        }
    }
}

#[test]
fn the_redesign_removes_most_of_the_current_s_error() {
    let nominal = scenario("remus100-actuated-4.4-turn-current");
    let robust = scenario("remus100-actuated-6.1-turn-current");
    let (en, er) = (
        late_error(&nominal.run().unwrap(), 60.0),
        late_error(&robust.run().unwrap(), 60.0),
    );
    assert!(er < 0.5 * en && er < 0.5, "nominal {en}, redesigned {er}");
}

/// The samples from `t0` s on with an actuator at a limit.
fn saturated_samples(run: &ScenarioRun, t0: f64) -> usize {
    run.samples
        .iter()
        .filter(|x| x.t >= t0 && x.dynamics.unwrap().actuators.unwrap().saturation.any())
        .count()
}

/// In still water the redesign's boundary layer (`ε = 2`) keeps its term smooth where its
/// argument passes through zero: the flight settles as the nominal law's does, unsaturated
/// after the start, and so it does on a plant with 15 % less damping and 17 % more added
/// mass than the design (the worst run of the ±20 % Monte Carlo, where `ε ≤ 1` leaves a limit
/// cycle of half a metre and more).
#[test]
fn the_redesign_settles_in_still_water() {
    let nominal = late_error(&scenario("remus100-actuated-4.4-turn").run().unwrap(), 60.0);
    for (mass, damping) in [(1.0, 1.0), (1.17, 0.85)] {
        let mut spec = scenario("remus100-actuated-6.1-turn").spec().clone();
        let ModelSpec::Remus100 {
            added_mass_scale,
            damping_scale,
            ..
        } = &mut spec.model
        else {
            panic!("model");
        };
        (*added_mass_scale, *damping_scale) = (mass, damping);
        let run = Scenario::from_spec(spec).unwrap().run().unwrap();
        let error = late_error(&run, 60.0);
        let case = format!("added mass ×{mass}, damping ×{damping}");
        assert!(
            error < 0.2 && error < 2.0 * nominal,
            "{case}: {error} ({nominal})"
        );
        assert_eq!(
            saturated_samples(&run, 30.0),
            0,
            "{case}: saturated after 30 s"
        );
    }
}

#[test]
fn model_error_of_twenty_percent_fails_no_run() {
    let s = scenario("remus100-actuated-4.4-turn-current");
    let mut spec = s.spec().clone();
    spec.time.end = 60.0;
    let s = Scenario::from_spec(spec).unwrap();
    let study = MonteCarlo::new(
        16,
        3,
        Perturbation {
            hydrodynamics_spread: 0.2,
            ..Perturbation::default()
        },
        None,
    )
    .unwrap();
    let runs = study.run(&s).unwrap();
    let summary = summarize(&runs);
    assert_eq!(summary.failures, 0);
    assert!(runs.iter().all(|r| r.final_error < 1.5), "{runs:?}");
}

/// Straight and level at `u`, 1500 rpm, fins centred; and the command that keeps it so.
fn cruise(u: f64) -> (nalgebra::SVector<f64, 17>, ActuatorCommand) {
    let mut s = nalgebra::SVector::<f64, 17>::zeros();
    s[6] = u;
    s[12] = 25.0;
    let command = ActuatorCommand {
        shaft_speed: 25.0,
        fins: [0.0; 4],
    };
    (s, command)
}

/// With the fins fixed, straight flight is a saddle in sway and yaw, as Prestero's coefficients
/// say it must be: the linear sway-yaw force matrix `u [[Y_uv, Y_ur − m], [N_uv, N_ur]]` (his
/// Tables 4.2–4.3, C.4, C.10: `Y_uv = −28.6 − 9.64` with the fins' lift, `Y_ur = 5.22`,
/// `N_uv = −24.0`, `N_ur = −2.0`, `m = 30.48`) has a negative determinant (the Munk moment
/// outweighs the fins), so `M⁻¹` of it has one positive eigenvalue.
#[test]
fn straight_flight_with_fixed_fins_is_directionally_unstable_as_prestero_s_coefficients_imply() {
    let prestero = (-28.6 - 9.64) * -2.0 - (-24.0) * (5.22 - 30.48);
    assert!(prestero < 0.0);
    let craft = design([0.0; 3]);
    let (s, command) = cruise(1.54);
    let h = 1e-6;
    let jacobian = nalgebra::Matrix2::from_fn(|i, j| {
        let (row, col) = ([7, 11][i], [7, 11][j]);
        let (mut plus, mut minus) = (s, s);
        plus[col] += h;
        minus[col] -= h;
        let d = |x| craft.derivative(&x, &command).unwrap().0[row];
        (d(plus) - d(minus)) / (2.0 * h)
    });
    let eig = jacobian.complex_eigenvalues();
    assert!(jacobian.determinant() < 0.0);
    assert!(
        eig.iter().any(|z| z.re > 0.5) && eig.iter().any(|z| z.re < -1.0),
        "{eig}"
    );
}

/// At 1500 rpm the vehicle runs at Prestero's 1.51–1.54 m/s, heeled by the propeller torque to
/// his −5° (simulator, Table 8.1) and −5.3° (measured, §4.6.2).
#[test]
fn the_straight_run_at_1500_rpm_has_prestero_s_speed_and_heel() {
    let craft = design([0.0; 3]);
    let (s, command) = cruise(1.54);
    // Surge balance: u̇ changes sign between 1.51 and 1.55 m/s.
    let surge = |u: f64| craft.derivative(&cruise(u).0, &command).unwrap().0[6];
    assert!(surge(1.51) > 0.0 && surge(1.55) < 0.0);
    // Roll balance: the heel φ at which the restoring moment takes the propeller torque.
    let roll = |phi: f64| {
        let mut x = s;
        x[3] = phi;
        craft.derivative(&x, &command).unwrap().0[9]
    };
    let (mut lo, mut hi) = (-0.2, 0.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        // ṗ < 0 at the propeller torque alone, > 0 once the restoring moment outweighs it.
        if roll(mid) < 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let heel = (0.5 * (lo + hi)).to_degrees();
    assert!((-5.6..=-5.0).contains(&heel), "{heel}");
}
