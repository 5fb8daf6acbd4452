//! The streaming driver of the Dormand–Prince integrator (the same samples as collecting, flat
//! memory on a long run) and the stepper driven by hand.

mod common;

use auv_core::integrate::{Event, Rk45, Status, StepStatus, solve_ivp, solve_ivp_streaming};
use common::ode::{opts, oscillator};
use nalgebra::Vector2;

#[test]
fn streaming_matches_collecting() {
    let o = opts(1e-8, 1e-10);
    let mut events = [Event::new(|_t, y: &Vector2<f64>| y[1])];
    let sol = solve_ivp(
        oscillator,
        (0.0, 30.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut events,
    )
    .unwrap();
    let mut points = Vec::new();
    let mut events = [Event::new(|_t, y: &Vector2<f64>| y[1])];
    let summary = solve_ivp_streaming(
        oscillator,
        (0.0, 30.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut events,
        |t, y| {
            points.push((t, *y));
        },
    )
    .unwrap();
    assert_eq!(points.len(), sol.t.len());
    for ((t, y), (ts, ys)) in points.iter().zip(sol.t.iter().zip(&sol.y)) {
        assert_eq!((t, y), (ts, ys));
    }
    assert_eq!(summary.stats, sol.stats);
    assert_eq!(summary.t_events, sol.t_events);
    assert_eq!(summary.t, 30.0);
    assert_eq!(summary.y, *sol.y.last().unwrap());
    assert_eq!(summary.status, Status::Finished);
}

#[test]
fn streaming_long_run_keeps_only_a_counter() {
    let mut n = 0_usize;
    let mut last = 0.0;
    let o = opts(1e-6, 1e-9);
    let s = solve_ivp_streaming(
        oscillator,
        (0.0, 2.0e4),
        Vector2::new(1.0, 0.0),
        &o,
        &mut [],
        |t, _y| {
            n += 1;
            last = t;
        },
    )
    .unwrap();
    assert_eq!(n, s.stats.naccept + 1);
    assert_eq!(last, 2.0e4);
    assert!(n > 10_000);
}

#[test]
fn stepper_by_hand() {
    let mut s = Rk45::new(
        oscillator,
        0.0,
        Vector2::new(1.0, 0.0),
        1.0,
        &opts(1e-6, 1e-9),
    )
    .unwrap();
    assert!(s.dense_output().is_none());
    let mut n = 0;
    loop {
        let st = s.step().unwrap();
        n += 1;
        let seg = s.dense_output().unwrap();
        assert!((seg.evaluate(s.t()) - s.y()).amax() < 1e-15);
        assert_eq!(seg.t(), s.t());
        if st == StepStatus::Finished {
            break;
        }
    }
    assert_eq!(s.t(), 1.0);
    assert_eq!(s.stats().naccept, n);
    assert_eq!(s.step().unwrap(), StepStatus::Finished); // idempotent
    assert_eq!(s.stats().naccept, n);
}
