//! Dense output of the Dormand–Prince integrator: at the step ends, its order, between steps,
//! backwards and with `t_eval`, the segments an observer receives, and the end at a terminal
//! event.

mod common;

use auv_core::integrate::{
    DenseSegment, Event, Observer, Rk45, SolveOptions, StepStatus, solve_ivp, solve_ivp_observe,
};
use common::ode::{ARENSTORF_T, ARENSTORF_Y0, arenstorf, opts, oscillator};
use nalgebra::{Vector1, Vector2, Vector4};

#[test]
fn dense_output_matches_step_endpoints() {
    let o = opts(1e-6, 1e-9).dense_output(true);
    let sol = solve_ivp(
        arenstorf,
        (0.0, ARENSTORF_T),
        Vector4::from(ARENSTORF_Y0),
        &o,
        &mut [],
    )
    .unwrap();
    let dense = sol.sol.as_ref().unwrap();
    assert_eq!(dense.segments().len(), sol.t.len() - 1);
    assert_eq!(dense.ts(), &sol.t[..]);
    for (i, (t, y)) in sol.t.iter().zip(&sol.y).enumerate() {
        let d = (dense.evaluate(*t).unwrap() - y).amax();
        assert!(d <= 1e-14 * (1.0 + y.amax()), "point {i}: {d:e}");
        // Both adjacent interpolants agree at the breakpoint.
        if i > 0 {
            let d = (dense.segments()[i - 1].evaluate(*t) - y).amax();
            assert!(
                d <= 1e-14 * (1.0 + y.amax()),
                "end of segment {}: {d:e}",
                i - 1
            );
        }
    }
    assert!(dense.evaluate(ARENSTORF_T + 1.0).is_err());
    assert!(dense.evaluate(-1e-9).is_err());
}

#[test]
fn dense_output_is_fourth_order() {
    // One step of size h from the exact value of y' = y cos t; the interpolant's error at the
    // middle of the step is O(h⁵): halving h divides it by ~32.
    let f = |t: f64, y: &Vector1<f64>| Ok(Vector1::new(y[0] * t.cos()));
    let exact = |t: f64| (t.sin()).exp();
    let mut errs = Vec::new();
    for h in [0.4, 0.2, 0.1, 0.05] {
        let o = SolveOptions::default()
            .rtol(1.0)
            .atol(1.0)
            .first_step(h)
            .max_step(h);
        let mut s = Rk45::new(f, 0.0, Vector1::new(1.0), 1.0, &o).unwrap();
        assert_eq!(s.step().unwrap(), StepStatus::Running);
        assert_eq!(s.t(), h);
        let seg = s.dense_output().unwrap();
        let e = (seg.evaluate(0.5 * h)[0] - exact(0.5 * h)).abs();
        errs.push(e);
    }
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        println!("dense midpoint errors {w:?}: ratio {ratio:.2}");
        assert!((20.0..50.0).contains(&ratio), "ratio {ratio}");
    }
}

#[test]
fn dense_output_converges_between_steps() {
    // Global accuracy of the continuous solution at points between the steps.
    for (rtol, atol) in [(1e-6, 1e-9), (1e-10, 1e-12)] {
        let o = opts(rtol, atol).dense_output(true);
        let sol = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut []).unwrap();
        let dense = sol.sol.unwrap();
        let mut worst = 0.0_f64;
        for i in 0..=1000 {
            let t = 10.0 * f64::from(i) / 1000.0;
            let y = dense.evaluate(t).unwrap();
            worst = worst.max((y[0] - t.cos()).abs().max((y[1] + t.sin()).abs()));
        }
        println!("dense oscillator rtol {rtol:e}: worst {worst:e}");
        assert!(worst < 50.0 * rtol, "rtol {rtol:e}: {worst:e}");
    }
}

#[test]
fn dense_output_backwards_and_with_t_eval() {
    let t_eval: Vec<f64> = (0..=20).map(|i| -f64::from(i) * 0.25).collect();
    let o = opts(1e-9, 1e-12).dense_output(true).t_eval(t_eval.clone());
    let sol = solve_ivp(oscillator, (0.0, -5.0), Vector2::new(1.0, 0.0), &o, &mut []).unwrap();
    assert_eq!(sol.t, t_eval);
    let dense = sol.sol.unwrap();
    assert_eq!((dense.t_min(), dense.t_max()), (-5.0, 0.0));
    for (t, y) in sol.t.iter().zip(&sol.y) {
        assert!((dense.evaluate(*t).unwrap() - y).amax() < 1e-14);
        assert!((y[0] - t.cos()).abs() < 1e-8);
    }
}

#[test]
fn observer_receives_segments_with_dense_output() {
    struct Probe {
        points: usize,
        segments: usize,
        max_gap: f64,
        last_end: f64,
    }
    impl Observer<nalgebra::U2> for Probe {
        fn point(&mut self, _t: f64, _y: &Vector2<f64>) {
            self.points += 1;
        }
        fn segment(&mut self, s: &DenseSegment<nalgebra::U2>, t_end: f64) {
            self.segments += 1;
            // Segments are contiguous.
            self.max_gap = self.max_gap.max((s.t_old() - self.last_end).abs());
            self.last_end = t_end;
        }
    }
    let mut p = Probe {
        points: 0,
        segments: 0,
        max_gap: 0.0,
        last_end: 0.0,
    };
    let o = opts(1e-6, 1e-9).dense_output(true);
    let s = solve_ivp_observe(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &o,
        &mut [],
        &mut p,
    )
    .unwrap();
    assert_eq!(p.segments, s.stats.naccept);
    assert_eq!(p.points, s.stats.naccept + 1);
    assert_eq!(p.max_gap, 0.0);
    assert_eq!(p.last_end, 10.0);
    // Without dense_output no segment is handed out.
    let mut q = Probe {
        points: 0,
        segments: 0,
        max_gap: 0.0,
        last_end: 0.0,
    };
    solve_ivp_observe(
        oscillator,
        (0.0, 10.0),
        Vector2::new(1.0, 0.0),
        &opts(1e-6, 1e-9),
        &mut [],
        &mut q,
    )
    .unwrap();
    assert_eq!(q.segments, 0);
}

#[test]
fn dense_output_ends_at_a_terminal_event() {
    let o = opts(1e-9, 1e-12).dense_output(true);
    let mut ev = [Event::new(|_t, y: &Vector2<f64>| y[0]).terminal()];
    let sol = solve_ivp(oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0), &o, &mut ev).unwrap();
    let t_event = sol.t_events[0][0];
    let dense = sol.sol.as_ref().unwrap();
    assert_eq!(dense.t_max(), t_event);
    assert_eq!(*sol.t.last().unwrap(), t_event);
    assert!((dense.evaluate(t_event).unwrap() - sol.y_events[0][0]).amax() < 1e-15);
    assert!(dense.evaluate(t_event + 1e-3).is_err());
}
