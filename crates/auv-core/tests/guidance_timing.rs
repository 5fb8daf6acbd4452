//! A path flown in time: the speed profile respects the cruise speed, the turn rate and the
//! acceleration, and the flat outputs are the derivatives of one another.

use auv_core::guidance::{Path, PathLimits, PathReference, SpeedLimits};
use auv_core::reference::FlatTrajectory;
use nalgebra::Vector3;

fn transit() -> Path {
    // Legs of 150 m and 40 m with turns of 60° and 35° on 12 m fillets, descending 10 m.
    let w = [
        Vector3::new(0.0, 0.0, 2.0),
        Vector3::new(150.0, 0.0, 2.0),
        Vector3::new(170.0, 34.6, 6.0),
        Vector3::new(320.0, 60.0, 12.0),
    ];
    Path::from_waypoints(&w, &PathLimits::new(12.0, 0.4).unwrap()).unwrap()
}

const LIMITS: SpeedLimits = SpeedLimits {
    speed: 1.5,
    max_turn_rate: 0.08, // 0.96 m/s on a 12 m turn
    max_acceleration: 0.05,
};

#[test]
fn the_profile_respects_the_limits() {
    let r = PathReference::new(transit(), &LIMITS).unwrap();
    let path = r.path();
    let n = 20_000;
    let mut previous = r.progress(0.0);
    let dt = r.duration() / n as f64;
    let mut slowest: f64 = f64::INFINITY;
    for i in 1..=n {
        let t = dt * i as f64;
        let (s, v, a) = r.progress(t);
        assert!(v <= LIMITS.speed + 1e-12 && v > 0.0, "v = {v} at {t}");
        assert!(a.abs() <= LIMITS.max_acceleration + 1e-12, "a = {a} at {t}");
        let turn_rate = path.horizontal_curvature(s).abs() * v * path.flight_path_angle(s).cos();
        assert!(
            turn_rate <= LIMITS.max_turn_rate + 1e-9,
            "turn rate {turn_rate} at s = {s}"
        );
        // s and v are continuous in time.
        assert!(
            (s - previous.0 - v * dt).abs() < 1e-3 * dt + 0.5 * LIMITS.max_acceleration * dt * dt
        );
        assert!((v - previous.1).abs() <= LIMITS.max_acceleration * dt + 1e-12);
        previous = (s, v, a);
        slowest = slowest.min(v);
    }
    // It slows down for the turns, to the turn-rate limit, and flies the legs at cruise speed.
    assert!(
        (slowest - 0.08 * 12.0 / path.flight_path_angle(151.0 + 5.0).cos()).abs() < 0.02,
        "{slowest}"
    );
    assert!((r.progress(r.duration()).0 - path.length()).abs() < 1e-6);
    assert!((r.progress(20.0).1 - LIMITS.speed).abs() < 1e-12);
}

#[test]
fn the_duration_is_the_integral_of_ds_over_v() {
    let r = PathReference::new(transit(), &LIMITS).unwrap();
    // ∫ ds / v by the midpoint rule over the time-sampled speed.
    let n = 200_000;
    let l = r.path().length();
    let mut t = 0.0;
    let mut s = 0.0;
    let ds = l / n as f64;
    for _ in 0..n {
        // dt = ds / v(t), stepping along the path.
        let (_, v, _) = r.progress(t);
        t += ds / v;
        s += ds;
    }
    assert!((s - l).abs() < 1e-6);
    assert!(
        (t - r.duration()).abs() < 1e-3 * r.duration(),
        "{t} vs {}",
        r.duration()
    );
}

#[test]
fn the_flat_outputs_are_the_derivatives_of_one_another() {
    let r = PathReference::new(transit(), &LIMITS).unwrap();
    let h = 1e-5;
    let mut checked = 0;
    for i in 1..400 {
        let t = r.duration() * i as f64 / 400.0;
        let f = r.flat_outputs(t).unwrap();
        let (plus, minus) = (
            r.flat_outputs(t + h).unwrap(),
            r.flat_outputs(t - h).unwrap(),
        );
        let rate = (plus.value - minus.value) / (2.0 * h);
        assert!((rate - f.rate).norm() < 1e-6, "rate at {t}");
        let accel = (plus.accel - minus.accel).norm();
        if accel > 1e-9 {
            continue; // a piece or segment boundary: the acceleration jumps
        }
        let fd = (plus.rate - minus.rate) / (2.0 * h);
        assert!(
            (fd - f.accel).norm() < 1e-5,
            "accel at {t}: {fd} vs {}",
            f.accel
        );
        checked += 1;
    }
    assert!(checked > 350, "{checked}");
    // Beyond the end: straight on at the last speed.
    let end = r.flat_outputs(r.duration() + 10.0).unwrap();
    assert!((end.rate.xyz().norm() - LIMITS.speed).abs() < 1e-9);
    assert_eq!(end.accel.norm(), 0.0);
}

#[test]
fn bad_limits_are_named() {
    use auv_core::Error;
    let bad = |l: SpeedLimits| match PathReference::new(transit(), &l) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        bad(SpeedLimits {
            speed: 0.0,
            ..LIMITS
        }),
        "speed"
    );
    assert_eq!(
        bad(SpeedLimits {
            max_turn_rate: f64::NAN,
            ..LIMITS
        }),
        "max_turn_rate"
    );
    assert_eq!(
        bad(SpeedLimits {
            max_acceleration: -1.0,
            ..LIMITS
        }),
        "max_acceleration"
    );
}
