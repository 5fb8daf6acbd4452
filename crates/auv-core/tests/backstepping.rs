//! Backstepping on the reduced dynamic model (book §5.2.4), in closed loop with the real vehicle
//! kinematics.

use auv_core::Error;
use auv_core::controllers::{
    Backstepping, Saturation, StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams,
};
use auv_core::integrate::SolveOptions;
use auv_core::models::ReducedDynamics;
use auv_core::simulate::{ClosedLoop, SimulationOptions};
use auv_core::transforms::{from_chained, power_dynamics, to_power};
use nalgebra::{Matrix4, Vector4, Vector6};

fn stabilizer() -> TimeVaryingStabilizer {
    let sat = Saturation::new(0.25, 0.5).unwrap();
    TimeVaryingStabilizer::new(
        TimeVaryingStabilizerParams::new(2.0, 2.0, sat, StabilizerForm::Corrected).unwrap(),
    )
}

fn mass() -> Matrix4<f64> {
    Matrix4::new(
        2.0, 0.1, 0.0, 0.0, 0.1, 1.5, 0.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.2, 0.0, 1.2,
    )
}

fn controller(k: f64) -> Backstepping {
    Backstepping::new(stabilizer(), k, ReducedDynamics::new(mass()).unwrap()).unwrap()
}

/// Ḣ includes ∂H/∂t: against a central difference of H along (t, y(t)) with ẏ = g(y)u.
/// Dropping ∂H/∂t, as eq. (5.31) does, misses it by O(1).
#[test]
fn erratum_eq_5_31_h_dot_needs_the_time_derivative() {
    let bs = controller(1.0);
    let tv = stabilizer();
    let y = Vector6::new(0.3, -0.2, 0.1, 0.05, 0.2, -0.15);
    let u = Vector4::new(0.4, -0.3, 0.2, 0.1);
    for t in [0.3, 1.7, 4.0] {
        let (h, h_dot) = bs.conceptual(t, &y, &u);
        assert!((h - tv.law(t, &y)).norm() < 1e-15);
        let ydot = power_dynamics(&y, &u);
        let eps = 1e-6;
        let fd =
            (tv.law(t + eps, &(y + ydot * eps)) - tv.law(t - eps, &(y - ydot * eps))) / (2.0 * eps);
        assert!((h_dot - fd).norm() < 1e-8, "Ḣ = {h_dot}, fd = {fd}");
        let without_dt =
            (tv.law(t, &(y + ydot * eps)) - tv.law(t, &(y - ydot * eps))) / (2.0 * eps);
        assert!(
            (h_dot - without_dt).norm() > 0.05,
            "∂H/∂t matters at t = {t}"
        );
    }
}

#[test]
fn backstepping_drives_the_vehicle_and_its_inputs_to_the_origin() {
    let bs = controller(2.0);
    let cl = ClosedLoop::<_, 10, 4>::new(&bs, None).unwrap();
    let q0 = from_chained(&Vector6::new(-1.0, -0.5, 0.0, -0.5, 0.0, -0.5)).unwrap();
    let t1 = 600.0;
    let grid: Vec<f64> = (0..=600).map(|i| i as f64).collect();
    let opts = SimulationOptions {
        solve: SolveOptions::default().rtol(1e-8).atol(1e-10).t_eval(grid),
        ..Default::default()
    };
    let run = cl.run((0.0, t1), &q0, &opts).unwrap();
    let norm = |i: usize| {
        let s = &run.samples[i];
        let y = to_power(&s.x).unwrap();
        (y.norm(), s.zeta.norm())
    };
    let (y0, _) = norm(0);
    let (y_end, u_end) = norm(600);
    assert!(y_end < 0.1 * y0, "|y| {y0} → {y_end}");
    assert!(u_end < 0.05, "|u(end)| = {u_end}");
}

#[test]
fn invalid_backstepping_parameters_are_rejected() {
    assert!(matches!(
        Backstepping::new(stabilizer(), 0.0, ReducedDynamics::identity()),
        Err(Error::InvalidParameter { name: "k", .. })
    ));
    let mut m = mass();
    m[(0, 1)] = 0.5;
    assert!(matches!(
        ReducedDynamics::new(m),
        Err(Error::InvalidParameter { name: "mass", .. })
    ));
    assert!(ReducedDynamics::new(-Matrix4::identity()).is_err());
    assert!(ReducedDynamics::new(Matrix4::repeat(f64::NAN)).is_err());
}

/// §5.2.3–5.2.4: the book takes V = ½yᵀy (5.21) as a Lyapunov function of the kinematic loop
/// (5.15) ("by the center manifold theorem V̇ is negative definite") and concludes
/// V̇_a ≤ −W(y) − k lᵀl (5.36). Along the real closed loop, V̇_a = yᵀg(y)H − k lᵀl exactly (the
/// identity holds, checked by differentiating along the run), but yᵀg(y)H takes positive values
/// and V_a is not monotone: the convergence is real (previous test) but not by this argument.
#[test]
fn erratum_sec_5_2_3_v_is_not_a_lyapunov_function() {
    let bs = controller(2.0);
    let tv = stabilizer();
    let cl = ClosedLoop::<_, 10, 4>::new(&bs, None).unwrap();
    let q0 = from_chained(&Vector6::new(-1.0, -0.5, 0.0, -0.5, 0.0, -0.5)).unwrap();
    let dt = 1e-3;
    let grid: Vec<f64> = (0..=2000)
        .map(|i| i as f64 * 0.1)
        .flat_map(|t| [t, t + dt])
        .collect();
    let opts = SimulationOptions {
        solve: SolveOptions::default().rtol(1e-11).atol(1e-13).t_eval(grid),
        ..Default::default()
    };
    let run = cl.run((0.0, 201.0), &q0, &opts).unwrap();
    let mut increases = 0;
    let mut positive_cross_term = 0;
    for pair in run.samples.chunks(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let (ya, yb) = (to_power(&a.x).unwrap(), to_power(&b.x).unwrap());
        let va = bs.lyapunov(a.t, &ya, &a.zeta);
        let vb = bs.lyapunov(b.t, &yb, &b.zeta);
        let vdot_fd = (vb - va) / dt;
        let h = tv.law(a.t, &ya);
        let l = a.zeta - h;
        let gh = power_dynamics(&ya, &h);
        let predicted = ya.dot(&gh) - 2.0 * l.norm_squared();
        let scale = 1.0 + predicted.abs();
        assert!(
            (vdot_fd - predicted).abs() < 1e-2 * scale,
            "t = {}: V̇_a {vdot_fd} vs {predicted}",
            a.t
        );
        if ya.dot(&gh) > 1e-6 {
            positive_cross_term += 1;
        }
        if vdot_fd > 1e-6 {
            increases += 1;
        }
    }
    assert!(
        positive_cross_term > 10 && increases > 10,
        "yᵀgH > 0 at {positive_cross_term}, V̇_a > 0 at {increases} of 2001 times"
    );
}

/// What does hold of V_a (eq. 5.32) along the nominal loop: sampled once per period of the
/// stabilizer's excitation (t = 2πk), it decreases from period to period, although it is not
/// monotone within a period (previous test).
#[test]
fn lyapunov_function_decreases_from_period_to_period() {
    let bs = controller(2.0);
    let cl = ClosedLoop::<_, 10, 4>::new(&bs, None).unwrap();
    let q0 = from_chained(&Vector6::new(-1.0, -0.5, 0.0, -0.5, 0.0, -0.5)).unwrap();
    let periods = 60;
    let grid: Vec<f64> = (0..=periods)
        .map(|k| k as f64 * std::f64::consts::TAU)
        .collect();
    let t1 = *grid.last().unwrap();
    let opts = SimulationOptions {
        solve: SolveOptions::default().rtol(1e-9).atol(1e-11).t_eval(grid),
        ..Default::default()
    };
    let run = cl.run((0.0, t1), &q0, &opts).unwrap();
    let va: Vec<f64> = run
        .samples
        .iter()
        .map(|s| bs.lyapunov(s.t, &to_power(&s.x).unwrap(), &s.zeta))
        .collect();
    for (k, w) in va.windows(2).enumerate() {
        assert!(w[1] < w[0], "period {k}: V_a {} → {}", w[0], w[1]);
    }
    assert!(va[periods] < 0.05 * va[0], "{} → {}", va[0], va[periods]);
}
