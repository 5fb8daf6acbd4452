//! Events of the Dormand–Prince integrator: located crossings, directions, terminal events
//! (backwards, with a count, with `t_eval`), and a NaN event function.

mod common;

use std::f64::consts::PI;

use auv_core::Error;
use auv_core::integrate::{Direction, Event, IntegrationError, SolveOptions, Status, solve_ivp};
use common::ode::{opts, oscillator};
use nalgebra::Vector2;

#[test]
fn an_infinite_end_stops_at_the_terminal_event_with_the_finite_span_steps() {
    // scipy's t_span = (0, inf): the solver runs until the terminal event. The steps are those
    // of a finite end beyond the event (the end enters only the clipping of the last step).
    let rhs = |_t: f64, y: &Vector2<f64>| Ok(Vector2::new(y[1], -9.81));
    let run = |tf: f64| {
        let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0])
            .terminal()
            .direction(Direction::Decreasing)];
        solve_ivp(
            rhs,
            (0.0, tf),
            Vector2::new(10.0, 0.0),
            &opts(1e-8, 1e-10).first_step(0.1),
            &mut ev,
        )
        .unwrap()
    };
    let (inf, far) = (run(f64::INFINITY), run(1e6));
    assert_eq!(inf.status, Status::TerminalEvent);
    assert_eq!(inf.t, far.t);
    assert_eq!(inf.t_events, far.t_events);
    assert!((inf.t_events[0][0] - (20.0_f64 / 9.81).sqrt()).abs() < 1e-10);
}

#[test]
fn a_per_component_rtol_of_equal_values_is_the_scalar_rtol() {
    let scalar = solve_ivp(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &opts(1e-7, 1e-9),
        &mut [],
    )
    .unwrap();
    let listed = SolveOptions::default().rtol([1e-7, 1e-7]).atol(1e-9);
    let per = solve_ivp(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &listed,
        &mut [],
    )
    .unwrap();
    assert_eq!(scalar.t, per.t);
    assert_eq!(scalar.y, per.y);
    // A tighter rtol on one component only takes more steps.
    let tighter = SolveOptions::default().rtol([1e-7, 1e-10]).atol(1e-12);
    let more = solve_ivp(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &tighter,
        &mut [],
    )
    .unwrap();
    assert!(more.stats.naccept > scalar.stats.naccept);
}

#[test]
fn falling_ball_hits_the_ground() {
    let g = 9.81;
    let h0 = 10.0;
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0])
        .terminal()
        .direction(Direction::Decreasing)];
    let rhs = move |_t: f64, y: &Vector2<f64>| Ok(Vector2::new(y[1], -g));
    let sol = solve_ivp(
        rhs,
        (0.0, 10.0),
        Vector2::new(h0, 0.0),
        &SolveOptions::default(),
        &mut ev,
    )
    .unwrap();
    let t_hit = (2.0 * h0 / g).sqrt();
    assert_eq!(sol.status, Status::TerminalEvent);
    assert_eq!(sol.message, "A termination event occurred.");
    assert_eq!(sol.t_events[0].len(), 1);
    assert!(
        (sol.t_events[0][0] - t_hit).abs() < 1e-12,
        "{}",
        sol.t_events[0][0] - t_hit
    );
    assert_eq!(*sol.t.last().unwrap(), sol.t_events[0][0]);
    let y_end = sol.y.last().unwrap();
    assert_eq!(*y_end, sol.y_events[0][0]);
    assert!(y_end[0].abs() < 1e-12);
    assert!((y_end[1] + g * t_hit).abs() < 1e-10);
}

#[test]
fn oscillator_zero_crossings_and_directions() {
    let o = opts(1e-12, 1e-14);
    let mut ev = [
        Event::new(|_t, y: &Vector2<f64>| y[0]),
        Event::new(|_t, y: &Vector2<f64>| y[0]).direction(Direction::Increasing),
        Event::new(|_t, y: &Vector2<f64>| y[0]).direction(Direction::Decreasing),
    ];
    let sol = solve_ivp(oscillator, (0.0, 20.0), Vector2::new(1.0, 0.0), &o, &mut ev).unwrap();
    assert_eq!(sol.status, Status::Finished);
    // cos t = 0 at π/2 + kπ; decreasing at π/2 + 2kπ, increasing at 3π/2 + 2kπ.
    let all: Vec<f64> = (0..6).map(|k| PI / 2.0 + f64::from(k) * PI).collect();
    assert_eq!(sol.t_events[0].len(), all.len());
    for (t, e) in sol.t_events[0].iter().zip(&all) {
        assert!((t - e).abs() < 1e-10, "{t} vs {e}");
    }
    let up: Vec<f64> = all.iter().copied().skip(1).step_by(2).collect();
    let down: Vec<f64> = all.iter().copied().step_by(2).collect();
    assert_eq!(sol.t_events[1].len(), up.len());
    assert_eq!(sol.t_events[2].len(), down.len());
    for (t, e) in sol.t_events[1]
        .iter()
        .zip(&up)
        .chain(sol.t_events[2].iter().zip(&down))
    {
        assert!((t - e).abs() < 1e-10, "{t} vs {e}");
    }
    for (t, y) in sol.t_events[0].iter().zip(&sol.y_events[0]) {
        assert!(y[0].abs() < 1e-10 && (y[1] + t.sin()).abs() < 1e-10);
    }
}

#[test]
fn terminal_event_backwards_with_count() {
    let o = opts(1e-10, 1e-12);
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal_after(3)];
    let sol = solve_ivp(
        oscillator,
        (0.0, -20.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut ev,
    )
    .unwrap();
    assert_eq!(sol.status, Status::TerminalEvent);
    let expect = [-PI / 2.0, -1.5 * PI, -2.5 * PI];
    assert_eq!(sol.t_events[0].len(), 3);
    for (t, e) in sol.t_events[0].iter().zip(expect) {
        assert!((t - e).abs() < 1e-10, "{t} vs {e}");
    }
    assert_eq!(*sol.t.last().unwrap(), sol.t_events[0][2]);
}

#[test]
fn terminal_event_with_t_eval_stops_output() {
    let t_eval: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
    let o = opts(1e-8, 1e-10).t_eval(t_eval);
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal()];
    let sol = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut ev).unwrap();
    assert_eq!(sol.status, Status::TerminalEvent);
    // The output stops at the last t_eval point before π/2 (as scipy).
    assert_eq!(sol.t.len(), 16);
    assert!((sol.t[15] - 1.5).abs() < 1e-15);
}

#[test]
fn nan_event_function_is_an_error() {
    let mut ev = [Event::new(
        |t, _y: &Vector2<f64>| if t > 1.0 { f64::NAN } else { 1.0 },
    )];
    let err = solve_ivp(
        oscillator,
        (0.0, 5.0),
        Vector2::new(1.0, 0.0),
        &SolveOptions::default(),
        &mut ev,
    )
    .unwrap_err();
    assert!(matches!(
        err.error,
        Error::Integration(IntegrationError::NonFinite {
            what: "event function",
            component: 0,
            ..
        })
    ));
}
