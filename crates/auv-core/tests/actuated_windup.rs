//! The compensator of dynamic feedback linearization on the actuated REMUS 100: `ζ₁`, the
//! commanded speed along x, held within the vehicle's speed bounds
//! ([`auv_core::controllers::SpeedBounds`]) instead of winding up while the propeller is at its
//! limit, or falling to the singular set `ζ₁ = 0` while the vehicle waits for its reference.

mod common;

use auv_core::SingularityKind;
use auv_core::scenario::{Scenario, ScenarioRun};
use common::actuated::{design, late_error};

/// The still-water speed at the shaft limit of the built-in flights' design craft.
fn top_speed() -> f64 {
    design([0.0; 3]).top_speed()
}

/// The built-in `name` started `ahead` metres along x from its own start; `unbounded` gives
/// the book's law (no floor, a ceiling far out of reach).
fn flight(name: &str, ahead: f64, unbounded: bool) -> Scenario {
    let mut spec = Scenario::builtin(name).unwrap().spec().clone();
    spec.initial.q.as_mut().unwrap()[0] += ahead;
    let mut text = Scenario::from_spec(spec).unwrap().to_toml();
    if unbounded {
        text = text.replacen("\nkp = ", "\nspeed_bounds = [0.0, 1000.0]\nkp = ", 1);
    }
    Scenario::from_toml_str(&text).unwrap()
}

fn zeta1(run: &ScenarioRun) -> impl Iterator<Item = f64> + '_ {
    run.samples.iter().map(|s| s.zeta[0])
}

/// The largest error of the lateral chains `(x₃, x₅)` from `t0` s on.
fn lateral_error(run: &ScenarioRun, t0: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.t >= t0)
        .map(|s| {
            let e = s.x_error().unwrap();
            e[2].abs().max(e[4].abs())
        })
        .fold(0.0, f64::max)
}

/// Half the slowest along-x speed of the reference: the default floor.
fn floor(run: &ScenarioRun) -> f64 {
    let slowest = run
        .samples
        .iter()
        .map(|s| s.reference.unwrap().flat.rate[0])
        .fold(f64::INFINITY, f64::min);
    0.5 * slowest.min(top_speed())
}

/// 30 m behind its reference, the vehicle runs at full shaft speed for a minute. The book's law
/// winds `ζ₁` up to several times what the vehicle can make; the surplus over the speed it
/// achieves along x, times the path's slope, is a rate error on the lateral chains (their model
/// is `ż₂ = x₂ζ₁`), and after the turn they are metres off. Held at the top speed, `ζ₁` keeps
/// that error to the vehicle's own shortfall: sub-metre.
#[test]
fn the_compensator_holds_at_the_top_speed_while_the_vehicle_catches_up() {
    let top = top_speed();
    for name in ["remus100-actuated-4.4-turn", "remus100-actuated-6.1-turn"] {
        let held = flight(name, -30.0, false).run().unwrap();
        let wound = flight(name, -30.0, true).run().unwrap();
        let held_max = zeta1(&held).fold(0.0, f64::max);
        let wound_max = zeta1(&wound).fold(0.0, f64::max);
        // At the ceiling within one integrator step's overshoot.
        assert!(
            held_max <= top + 1e-3 && held_max >= top - 1e-3,
            "{name}: {held_max}"
        );
        assert!(wound_max > 3.0 * top, "{name}: {wound_max}");
        let (eh, ew) = (lateral_error(&held, 40.0), lateral_error(&wound, 40.0));
        assert!(
            eh < 0.5 && eh < ew / 5.0,
            "{name}: held {eh} m, wound up {ew} m"
        );
    }
}

/// 30 m ahead of its reference, the book's law drives `ζ₁` to 0 within a second, where the
/// chained inputs are undefined; the floor holds the vehicle at half the reference's slowest
/// speed along x, so the reference closes at least that fast: the flight is back on it within
/// `30 m / ζ_min` and the law's memory `3k_v/k_p`, and then as close as in its own flight.
#[test]
fn the_floor_lets_a_vehicle_ahead_wait_for_its_reference() {
    let name = "remus100-actuated-4.4-turn";
    let failed = flight(name, 30.0, true).run().unwrap_err();
    let auv_core::Error::Singularity(e) = &failed.error else {
        panic!("{}", failed.error);
    };
    assert_eq!(e.kind, SingularityKind::Zeta1Zero);
    assert!(failed.partial.samples.last().unwrap().t < 1.0);

    let run = flight(name, 30.0, false).run().unwrap();
    let floor = floor(&run);
    let lowest = zeta1(&run).fold(f64::INFINITY, f64::min);
    assert!((lowest - floor).abs() < 1e-3, "{lowest} vs floor {floor}");
    let back = 30.0 / floor + 3.0 * 0.9 / 0.2;
    let late = late_error(&run, back);
    assert!(back < 100.0 && late < 0.2, "{late} m after {back} s");
}

/// In the built-in flights `ζ₁` never reaches its bounds: they fly the book's law.
#[test]
fn the_built_in_flights_stay_inside_the_speed_bounds() {
    let top = top_speed();
    for name in [
        "remus100-actuated-4.4-turn",
        "remus100-actuated-4.4-turn-current",
        "remus100-actuated-4.4-waypoints",
        "remus100-actuated-6.1-turn",
        "remus100-actuated-6.1-turn-current",
    ] {
        let run = Scenario::builtin(name).unwrap().run().unwrap();
        let floor = floor(&run);
        let (lo, hi) = zeta1(&run).fold((f64::INFINITY, 0.0_f64), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        });
        assert!(
            floor < lo && hi < top,
            "{name}: ζ₁ in [{lo}, {hi}], bounds [{floor}, {top}]"
        );
    }
}

/// Bad bounds are a scenario error naming `controller.speed_bounds` and the value.
#[test]
fn bad_speed_bounds_name_their_key() {
    let text = Scenario::builtin("remus100-actuated-4.4-turn")
        .unwrap()
        .to_toml();
    for (bounds, value) in [
        ("[-0.1, 1.5]", "-0.1"),
        ("[1.0, 0.5]", "0.5"),
        ("[0.5, nan]", "NaN"),
        ("[0.5, inf]", "inf"),
    ] {
        let bad = text.replacen("\nkp = ", &format!("\nspeed_bounds = {bounds}\nkp = "), 1);
        let e = Scenario::from_toml_str(&bad).unwrap_err().to_string();
        assert!(
            e.contains("controller.speed_bounds") && e.contains(value),
            "{bounds}: {e}"
        );
    }
}
