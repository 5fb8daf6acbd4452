//! The compensator of dynamic feedback linearization on the actuated REMUS 100: `ζ₁`, the
//! commanded speed along x, held within the vehicle's speed bounds
//! ([`auv_core::controllers::SpeedBounds`]) instead of winding up while the propeller is at its
//! limit, or falling to the singular set `ζ₁ = 0` while the vehicle waits for its reference;
//! through `examples/remus100_speed_bounds.rs` (the code of `docs/remus100.md`'s table).

mod common;

use auv_core::SingularityKind;
use auv_core::scenario::Scenario;
use auv_core::scenario::schema::{ModelSpec, ReferenceSpec};
use common::actuated::design;
use common::actuated::speed_bounds::{
    FLIGHTS, MOVED, closing_time, flight, late_error, lateral_error, zeta1_range,
};

/// The bounds a scenario's run applies.
fn bounds(scenario: &Scenario) -> auv_core::controllers::SpeedBounds {
    scenario.speed_bounds().unwrap().unwrap()
}

/// 30 m behind its reference, the vehicle runs at full shaft speed for a minute. The book's law
/// winds `ζ₁` up to several times what the vehicle can make; the surplus over the speed it
/// achieves along x, times the path's slope, is a rate error on the lateral chains (their model
/// is `ż₂ = x₂ζ₁`), and after the turn they are metres off. Held at the top speed, `ζ₁` keeps
/// that error to the vehicle's own shortfall: sub-metre.
#[test]
fn the_compensator_holds_at_the_top_speed_while_the_vehicle_catches_up() {
    for name in MOVED {
        let scenario = flight(name, -30.0, false).unwrap();
        let top = bounds(&scenario).max();
        let held = scenario.run().unwrap();
        let wound = flight(name, -30.0, true).unwrap().run().unwrap();
        let (_, held_max) = zeta1_range(&held.samples);
        let (_, wound_max) = zeta1_range(&wound.samples);
        // At the ceiling within one integrator step's overshoot.
        assert!((held_max - top).abs() < 1e-3, "{name}: {held_max} vs {top}");
        assert!(wound_max > 3.0 * top, "{name}: {wound_max}");
        let (eh, ew) = (lateral_error(&held, 40.0), lateral_error(&wound, 40.0));
        assert!(
            eh < 0.5 && eh < ew / 5.0,
            "{name}: held {eh} m, wound up {ew} m"
        );
    }
}

/// 30 m ahead of its reference, the book's law drives `ζ₁` to 0 within a second, where the
/// chained inputs are undefined; the floor, half the reference's slowest speed along x, holds
/// the vehicle back, so the reference closes at least that fast: the flight is back on it
/// within `30 m / ζ_min` and the law's memory `3k_v/k_p`, and then as close as in its own
/// flight.
#[test]
fn the_floor_lets_a_vehicle_ahead_wait_for_its_reference() {
    for name in MOVED {
        let failed = flight(name, 30.0, true).unwrap().run().unwrap_err();
        let auv_core::Error::Singularity(e) = &failed.error else {
            panic!("{name}: {}", failed.error);
        };
        assert_eq!(e.kind, SingularityKind::Zeta1Zero, "{name}");
        assert!(e.t.unwrap() < 1.0, "{name}: {:?}", e.t);

        let scenario = flight(name, 30.0, false).unwrap();
        let run = scenario.run().unwrap();
        let slowest = run
            .samples
            .iter()
            .map(|s| s.reference.unwrap().flat.rate[0])
            .fold(f64::INFINITY, f64::min);
        let floor = bounds(&scenario).min();
        assert!((floor - 0.5 * slowest).abs() < 1e-9, "{name}: {floor}");
        let (lowest, _) = zeta1_range(&run.samples);
        assert!((lowest - floor).abs() < 1e-3, "{name}: {lowest} vs {floor}");
        let back = closing_time(&scenario, 30.0).unwrap();
        let late = late_error(&run, back);
        assert!(
            back < 100.0 && late < 0.2,
            "{name}: {late} m after {back} s"
        );
    }
}

/// In the built-in flights `ζ₁` never reaches its bounds: they fly the book's law.
#[test]
fn the_built_in_flights_stay_inside_the_speed_bounds() {
    for name in FLIGHTS {
        let scenario = Scenario::builtin(name).unwrap();
        let b = bounds(&scenario);
        let (lo, hi) = zeta1_range(&scenario.run().unwrap().samples);
        assert!(
            b.min() < lo && hi < b.max(),
            "{name}: ζ₁ in [{lo}, {hi}], bounds {b:?}"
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

/// The default ceiling is the fastest speed along x over the ground: the top speed through the
/// water plus the current's x component (0.2 m/s on the built-in current flights).
#[test]
fn a_following_current_raises_the_ceiling() {
    let name = "remus100-actuated-4.4-turn-current";
    let ModelSpec::Remus100 { current, .. } = Scenario::builtin(name).unwrap().spec().model else {
        unreachable!("{name} is a REMUS 100 scenario")
    };
    let ceiling = design(current).top_speed() + current[0];
    let held = flight(name, -30.0, false).unwrap();
    assert!((bounds(&held).max() - ceiling).abs() < 1e-12);
    let (_, held_max) = zeta1_range(&held.run().unwrap().samples);
    assert!(
        (held_max - ceiling).abs() < 1e-3,
        "{held_max} vs ceiling {ceiling}"
    );
}

/// A reference faster along x at its start than the ceiling starts `ζ₁` at the ceiling, not
/// at `ż_d1(t₀)` (eq. 4.32), and it never rises past it.
#[test]
fn the_compensator_starts_within_its_bounds() {
    let text = Scenario::builtin("remus100-actuated-4.4-turn")
        .unwrap()
        .to_toml();
    let slow = text.replacen("\nkp = ", "\nspeed_bounds = [0.5, 0.9]\nkp = ", 1);
    let run = Scenario::from_toml_str(&slow).unwrap().run().unwrap();
    let start = run.samples[0].reference.unwrap().flat.rate[0];
    assert!(start > 1.0, "the reference starts at {start} m/s along x");
    assert_eq!(run.samples[0].zeta[0], 0.9);
    let (_, highest) = zeta1_range(&run.samples);
    assert!(highest <= 0.9 + 1e-3, "{highest}");
}

/// No default bounds where they cannot be formed. A reference that runs back along x keeps the
/// book's law: a floor would hold `ζ₁ < 0` from moving further from the singular set `ζ₁ = 0`.
/// (Reversing, the REMUS 100 loses the path, its fins in reverse flow; the test reads the
/// partial run.) A current against x stronger than the top speed is an error naming the key to
/// set, for a reference moving forward.
#[test]
fn the_default_bounds_need_a_reference_moving_forward_and_headway() {
    let turn = Scenario::builtin("remus100-actuated-4.4-turn").unwrap();
    let mut back = turn.spec().clone();
    back.reference = Some(ReferenceSpec::Line {
        start: [0.0, 0.0, 5.0],
        velocity: [-1.2, 0.0, 0.0],
    });
    back.initial.q.as_mut().unwrap()[5] = 0.0;
    let mut swept = back.clone();
    let ModelSpec::Remus100 { current, .. } = &mut swept.model else {
        unreachable!("a REMUS 100 scenario")
    };
    *current = [-2.0, 0.0, 0.0];
    // No headway along x is no error for a reference that does not move forward along x.
    assert_eq!(
        Scenario::from_spec(swept).unwrap().speed_bounds().unwrap(),
        None
    );
    let back = Scenario::from_spec(back).unwrap();
    assert_eq!(back.speed_bounds().unwrap(), None);
    let samples = match back.run() {
        Ok(run) => run.samples,
        Err(failed) => failed.partial.samples,
    };
    let lowest = samples.iter().map(|s| s.zeta[0]).fold(0.0, f64::min);
    assert!(
        samples[0].zeta[0] == -1.2 && lowest < -1.3,
        "ζ₁ from {} down to {lowest}",
        samples[0].zeta[0]
    );

    let mut against = turn.spec().clone();
    let ModelSpec::Remus100 { current, .. } = &mut against.model else {
        unreachable!("a REMUS 100 scenario")
    };
    *current = [-2.0, 0.0, 0.0];
    let e = Scenario::from_spec(against).unwrap_err().to_string();
    assert!(
        e.contains("controller.speed_bounds") && e.contains("-2"),
        "{e}"
    );
}
