//! Chapter 6: Lyapunov redesign and robust backstepping, in closed loop with the real vehicle
//! kinematics under bounded input uncertainty; and the disturbance models.

use auv_core::Error;
use auv_core::controllers::{
    Backstepping, DynamicLinearization, PdGains, PointStabilizerRedesign, REDESIGN_RESIDUAL,
    RedesignBound, Saturation, StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams,
    TrackingRedesign,
};
use auv_core::disturbance::{
    BandLimitedNoise, InputDisturbance, KNOT_SPACING_HALF_POWER, UncertainInputs,
};
use auv_core::integrate::SolveOptions;
use auv_core::models::ReducedDynamics;
use auv_core::reference::Sinusoid;
use auv_core::simulate::{ClosedLoop, Run, Sample, SimulationOptions};
use auv_core::transforms::{from_chained, power_dynamics, to_power};
use nalgebra::{Matrix4, Vector3, Vector4, Vector6};
use proptest::prelude::*;

fn stabilizer() -> TimeVaryingStabilizer {
    let sat = Saturation::new(0.25, 0.5).unwrap();
    TimeVaryingStabilizer::new(
        TimeVaryingStabilizerParams::new(2.0, 2.0, sat, StabilizerForm::Corrected).unwrap(),
    )
}

fn dynamics() -> ReducedDynamics {
    ReducedDynamics::new(Matrix4::new(
        2.0, 0.1, 0.0, 0.0, 0.1, 1.5, 0.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.2, 0.0, 1.2,
    ))
    .unwrap()
}

/// Output grid `0, dt, 2dt, …, t1`, each time paired with `t + h` when `h > 0` (for finite
/// differences along the run).
fn opts(t1: f64, dt: f64, h: f64) -> SimulationOptions {
    let rtol = if h > 0.0 { 1e-9 } else { 1e-7 };
    let n = (t1 / dt).round() as usize;
    let grid = (0..=n).map(|i| i as f64 * dt);
    let grid: Vec<f64> = if h > 0.0 {
        grid.filter(|t| t + h <= t1)
            .flat_map(|t| [t, t + h])
            .collect()
    } else {
        grid.collect()
    };
    SimulationOptions {
        solve: SolveOptions::default()
            .rtol(rtol)
            .atol(rtol * 1e-2)
            .t_eval(grid),
        ..Default::default()
    }
}

/// The point-stabilization start of the book's §4.5 simulations.
fn q0_point() -> Vector6<f64> {
    from_chained(&Vector6::new(-1.0, -0.5, 0.0, -0.5, 0.0, -0.5)).unwrap()
}

/// A bias + sinusoid on all four chained inputs, `‖θ‖ ≤ 0.5`.
fn theta_all() -> InputDisturbance {
    InputDisturbance::new(
        Vector4::new(0.15, 0.15, -0.15, 0.15),
        Vector4::new(0.1, 0.1, 0.1, 0.1),
        1.3,
        Vector4::new(0.0, 1.0, 2.0, 3.0),
    )
    .unwrap()
}

/// Largest `‖y‖` over the last quarter of a point-stabilization run.
fn tail_y<const NC: usize>(run: &Run<NC>) -> f64 {
    let n = run.samples.len();
    run.samples[n * 3 / 4..]
        .iter()
        .map(|s| to_power(&s.x).unwrap().norm())
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------------
// The redesign term

proptest! {
    /// Whatever θ within `‖θ‖ ≤ ρ + κ₀‖v‖`, including the worst case θ ∥ w, the redesign
    /// term keeps `wᵀ(v + θ) ≤ φ^{−5/2} ε`.
    #[test]
    fn redesign_term_bounds_the_disturbance_contribution(
        w in prop::array::uniform4(-3.0..3.0f64),
        dir in prop::array::uniform4(-1.0..1.0f64),
        rho in 0.0..2.0f64,
        kappa0 in 0.0..0.9f64,
        eps in 1e-3..1.0f64,
        fill in 0.0..=1.0f64,
    ) {
        let b = RedesignBound::new(rho, kappa0, eps).unwrap();
        let v = Vector4::from(b.term(rho, &w));
        let w = Vector4::from(w);
        let size = fill * (rho + kappa0 * v.norm());
        let worst = if w.norm() > 0.0 { w / w.norm() * size } else { Vector4::zeros() };
        let d = Vector4::from(dir);
        let other = if d.norm() > 0.0 { d / d.norm() * size } else { Vector4::zeros() };
        for theta in [worst, other] {
            let s = w.dot(&(v + theta));
            prop_assert!(s <= b.residual() * (1.0 + 1e-12) + 1e-15, "{s} > {}", b.residual());
        }
    }
}

/// The constant is tight: at `η‖w‖ = ε sinh τ*`, `tanh τ* = 1/φ`, the worst θ reaches it.
#[test]
fn redesign_residual_is_attained() {
    let phi = (1.0 + 5.0_f64.sqrt()) / 2.0;
    assert!((REDESIGN_RESIDUAL - phi.powf(-2.5)).abs() < 1e-15);
    let (rho, eps) = (0.7, 0.05);
    let b = RedesignBound::new(rho, 0.0, eps).unwrap();
    let s = eps * (1.0 / phi).atanh().sinh();
    let w = [s / rho, 0.0, 0.0, 0.0];
    let v = b.term(rho, &w);
    let worst = w[0] * (v[0] + rho);
    assert!(
        (worst - b.residual()).abs() < 1e-12 * eps,
        "{worst} vs {}",
        b.residual()
    );
}

#[test]
fn invalid_redesign_bounds_are_rejected() {
    for (rho, kappa0, eps, name) in [
        (-0.1, 0.0, 0.1, "rho"),
        (f64::NAN, 0.0, 0.1, "rho"),
        (0.1, 1.0, 0.1, "kappa0"),
        (0.1, -0.1, 0.1, "kappa0"),
        (0.1, 0.0, 0.0, "epsilon"),
        (0.1, 0.0, f64::INFINITY, "epsilon"),
    ] {
        assert!(
            matches!(RedesignBound::new(rho, kappa0, eps), Err(Error::InvalidParameter { name: n, .. }) if n == name),
            "{rho} {kappa0} {eps}"
        );
    }
    let nominal = DynamicLinearization::new(PdGains::uniform(4.0, 4.0).unwrap());
    assert!(matches!(
        TrackingRedesign::new(nominal, RedesignBound::new(0.1, 0.5, 0.1).unwrap()),
        Err(Error::InvalidParameter { name: "kappa0", .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// Lyapunov redesign on the kinematic model (§6.1)

/// The chain Lyapunov matrices solve `AᵀP + PA = −I`.
#[test]
fn tracking_redesign_lyapunov_matrices_solve_the_lyapunov_equation() {
    let nominal = DynamicLinearization::new(
        PdGains::new([4.0, 2.0, 9.0, 1.5], [4.0, 3.0, 1.0, 7.0]).unwrap(),
    );
    let r = TrackingRedesign::new(nominal, RedesignBound::new(0.1, 0.0, 0.1).unwrap()).unwrap();
    for (i, p) in r.lyapunov_matrices().iter().enumerate() {
        let (kv, kp) = (nominal.gains().kv()[i], nominal.gains().kp()[i]);
        let a = nalgebra::Matrix2::new(0.0, 1.0, -kp, -kv);
        let res = a.transpose() * p + p * a + nalgebra::Matrix2::identity();
        assert!(res.amax() < 1e-13, "chain {i}: {res}");
    }
}

/// The redesigned tracker (book scenario §4.4.3) under a bias + sinusoid + random error on u₂,
/// u₃ stays within its predicted ultimate bound, and its error is at most a quarter of the
/// nominal tracker's under the same disturbance.
#[test]
fn tracking_redesign_stays_within_its_ultimate_bound() {
    let reference =
        Sinusoid::new(1.0, std::f64::consts::PI, 1.0, Vector3::new(0.0, 0.0, 1.0)).unwrap();
    let nominal = DynamicLinearization::new(PdGains::uniform(4.0, 4.0).unwrap());
    let theta = InputDisturbance::new(
        Vector4::new(0.0, 0.3, -0.2, 0.0),
        Vector4::new(0.0, 0.2, 0.2, 0.0),
        2.0,
        Vector4::new(0.0, 0.0, 1.0, 0.0),
    )
    .unwrap()
    .with_noise(Some(
        BandLimitedNoise::new(Vector4::new(0.0, 0.1, 0.1, 0.0), 5.0, 7).unwrap(),
    ));
    let robust = TrackingRedesign::new(
        nominal,
        RedesignBound::new(theta.norm_bound(), 0.0, 0.01).unwrap(),
    )
    .unwrap();
    let q0 = from_chained(&Vector6::new(1.0, 1.0, 2.0, 0.0, -3.0, -2.0)).unwrap();
    let o = opts(20.0, 0.01, 0.0);
    let xi = |s: &Sample<2>| {
        let xi = TrackingRedesign::error(&s.x, &s.zeta, s.reference.as_ref().unwrap());
        xi.iter().map(|v| v.norm_squared()).sum::<f64>().sqrt()
    };
    let tail = |r: &Run<2>| r.samples[1000..].iter().map(xi).fold(0.0, f64::max);
    let a = UncertainInputs::new(nominal, theta);
    let b = UncertainInputs::new(robust, theta);
    let ra = ClosedLoop::<_, 8, 2>::new(&a, Some(&reference))
        .unwrap()
        .run((0.0, 20.0), &q0, &o)
        .unwrap();
    let rb = ClosedLoop::<_, 8, 2>::new(&b, Some(&reference))
        .unwrap()
        .run((0.0, 20.0), &q0, &o)
        .unwrap();
    let (nominal_tail, robust_tail) = (tail(&ra), tail(&rb));
    let bound = robust.ultimate_bound();
    assert!(
        robust_tail <= bound,
        "‖ξ‖ {robust_tail} above the bound {bound}"
    );
    assert!(
        robust_tail < 0.25 * nominal_tail,
        "robust {robust_tail} vs nominal {nominal_tail}"
    );
    // The nominal tracker is within its own (much larger) bound, ζ₁ ≤ 1.5 along the run.
    assert!(ra.samples.iter().all(|s| s.zeta[0].abs() <= 1.5));
    assert!(nominal_tail <= robust.nominal_ultimate_bound(1.5));
}

/// §6.1 made well-posed on the book's point stabilizer: along the uncertain loop the redesign
/// keeps `V̇ ≤ yᵀg(y)H + φ^{−5/2}ε` (checked by differences along the run; V = ½yᵀy), and the
/// final error is well below the nominal law's under the same disturbance.
#[test]
fn point_stabilizer_redesign_cancels_the_disturbance_in_v_dot() {
    let theta = theta_all();
    let eps = 0.1;
    let bound = RedesignBound::new(theta.norm_bound(), 0.0, eps).unwrap();
    let robust = PointStabilizerRedesign::new(stabilizer(), bound);
    let t1 = 300.0;
    let h = 1e-4;
    let b = UncertainInputs::new(robust, theta);
    let run = |o: &SimulationOptions, t1: f64| {
        ClosedLoop::<_, 6, 0>::new(&b, None)
            .unwrap()
            .run((0.0, t1), &q0_point(), o)
            .unwrap()
    };
    let fd = run(&opts(60.0, 0.1, h), 60.0);
    let rb = run(&opts(t1, 0.5, 0.0), t1);
    let mut checked = 0;
    for pair in fd.samples.chunks(2) {
        let (p0, p1) = (to_power(&pair[0].x).unwrap(), to_power(&pair[1].x).unwrap());
        let vdot = (p1.norm_squared() - p0.norm_squared()) / (2.0 * h);
        let h_nom = stabilizer().law(pair[0].t, &p0);
        let allowed = p0.dot(&power_dynamics(&p0, &h_nom)) + bound.residual();
        // O(h) truncation of the one-sided difference.
        assert!(
            vdot <= allowed + 1e-3,
            "t = {}: V̇ {vdot} > {allowed}",
            pair[0].t
        );
        checked += 1;
    }
    assert!(checked > 500);
    let a = UncertainInputs::new(stabilizer(), theta);
    let ra = ClosedLoop::<_, 6, 0>::new(&a, None)
        .unwrap()
        .run((0.0, t1), &q0_point(), &opts(t1, 0.5, 0.0))
        .unwrap();
    let (nominal, robust) = (tail_y(&ra), tail_y(&rb));
    assert!(
        robust < 0.4 * nominal,
        "robust {robust} vs nominal {nominal}"
    );
}

// ---------------------------------------------------------------------------------------------
// Robust backstepping on the reduced dynamic model (§6.2)

fn run_bs<C: auv_core::controllers::Controller<4>>(c: &C, o: &SimulationOptions) -> Run<4> {
    ClosedLoop::<_, 10, 4>::new(c, None)
        .unwrap()
        .run((0.0, 300.0), &q0_point(), o)
        .unwrap()
}

/// A force disturbance `‖θ₁‖ ≤ 2` (bias + sinusoid).
fn theta_force() -> InputDisturbance {
    InputDisturbance::new(
        Vector4::new(0.6, 0.6, -0.6, 0.6),
        Vector4::new(0.4, 0.4, 0.4, 0.4),
        1.3,
        Vector4::new(0.0, 1.0, 2.0, 3.0),
    )
    .unwrap()
}

/// Matched (6.45–6.56), unmatched (6.28–6.44) and both (6.57–6.64): under the same
/// disturbances, the robust laws' final error is at most 40 % of the nominal backstepping's,
/// and within 1.8× of the undisturbed nominal loop's (the slow, algebraic convergence of the
/// time-varying stabilizer sets that floor).
#[test]
fn robust_backstepping_beats_the_nominal_law() {
    let o = opts(300.0, 0.5, 0.0);
    let base = Backstepping::new(stabilizer(), 2.0, dynamics()).unwrap();
    let floor = tail_y(&run_bs(&base, &o));
    let (th1, th2) = (theta_force(), theta_all());
    let b1 = RedesignBound::new(th1.norm_bound(), 0.0, 0.1).unwrap();
    let b2 = RedesignBound::new(th2.norm_bound(), 0.0, 0.1).unwrap();
    let with1 = base.with_force_disturbance(Some(th1));
    let cases = [
        (
            "matched",
            tail_y(&run_bs(&with1, &o)),
            tail_y(&run_bs(&with1.with_matched(Some(b1)), &o)),
        ),
        (
            "unmatched",
            tail_y(&run_bs(&UncertainInputs::new(base, th2), &o)),
            tail_y(&run_bs(
                &UncertainInputs::new(base.with_unmatched(Some(b2)), th2),
                &o,
            )),
        ),
        (
            "both",
            tail_y(&run_bs(&UncertainInputs::new(with1, th2), &o)),
            tail_y(&run_bs(
                &UncertainInputs::new(with1.with_matched(Some(b1)).with_unmatched(Some(b2)), th2),
                &o,
            )),
        ),
    ];
    for (name, nominal, robust) in cases {
        assert!(
            robust < 0.4 * nominal,
            "{name}: robust {robust} vs nominal {nominal}"
        );
        assert!(
            robust < 1.8 * floor,
            "{name}: robust {robust} vs undisturbed {floor}"
        );
    }
}

/// Along the uncertain loop with both uncertainties, the robust terms keep
/// `V̇_a ≤ yᵀg(y)H − k‖l‖² + φ^{−5/2}(ε₁ + 2ε₂)` (the nominal loop's identity, up to the
/// residual), checked by differences along the run; the nominal law under the same
/// disturbances exceeds it.
#[test]
fn robust_backstepping_keeps_the_nominal_lyapunov_inequality() {
    let (th1, th2) = (theta_force(), theta_all());
    let b1 = RedesignBound::new(th1.norm_bound(), 0.0, 0.1).unwrap();
    let b2 = RedesignBound::new(th2.norm_bound(), 0.0, 0.1).unwrap();
    let base = Backstepping::new(stabilizer(), 2.0, dynamics()).unwrap();
    let robust = base.with_matched(Some(b1)).with_unmatched(Some(b2));
    let h = 1e-4;
    let o = opts(40.0, 0.2, h);
    let mut excess = [0.0_f64; 2];
    for (i, c) in [robust, base].iter().enumerate() {
        let plant = UncertainInputs::new(c.with_force_disturbance(Some(th1)), th2);
        let run = run_bs(&plant, &SimulationOptions { ..o.clone() });
        for pair in run.samples.chunks(2) {
            let (s0, s1) = (&pair[0], &pair[1]);
            let (y0, y1) = (to_power(&s0.x).unwrap(), to_power(&s1.x).unwrap());
            let vdot = (c.lyapunov(s1.t, &y1, &s1.zeta) - c.lyapunov(s0.t, &y0, &s0.zeta)) / h;
            let h_nom = stabilizer().law(s0.t, &y0);
            let l = s0.zeta - c.conceptual(s0.t, &y0, &s0.zeta).0;
            let allowed = y0.dot(&power_dynamics(&y0, &h_nom)) - c.gain() * l.norm_squared()
                + c.lyapunov_residual();
            excess[i] = excess[i].max(vdot - allowed);
        }
    }
    assert!(
        excess[0] < 2e-3,
        "robust: V̇_a exceeds the bound by {}",
        excess[0]
    );
    assert!(excess[1] > 0.05, "nominal: largest excess {}", excess[1]);
}

// ---------------------------------------------------------------------------------------------
// Disturbance models

proptest! {
    /// The band-limited noise never leaves its bound, and InputDisturbance::bound holds.
    #[test]
    fn band_limited_noise_is_bounded(t in -1e4..1e4f64, seed in any::<u64>(), wc in 0.01..50.0f64) {
        let a = Vector4::new(0.3, 0.0, 1.0, 2.5);
        let n = BandLimitedNoise::new(a, wc, seed).unwrap();
        let v = n.at(t);
        for i in 0..4 {
            prop_assert!(v[i].abs() <= a[i]);
        }
        let d = theta_all().with_noise(Some(n));
        let b = d.bound();
        let x = d.at(t);
        for i in 0..4 {
            prop_assert!(x[i].abs() <= b[i] * (1.0 + 1e-15));
        }
        prop_assert!(x.norm() <= d.norm_bound() * (1.0 + 1e-15));
    }
}

/// Deterministic for a seed, different across seeds and channels, C¹ (the spline's derivative
/// is continuous across knots), RMS ≈ 0.4 a, zero mean, and the knot spacing constant puts the
/// half-power point at the cutoff.
#[test]
fn band_limited_noise_statistics_and_smoothness() {
    let a = Vector4::new(1.0, 1.0, 1.0, 1.0);
    let wc = 2.0;
    let n = BandLimitedNoise::new(a, wc, 42).unwrap();
    assert_eq!(n.at(3.7), BandLimitedNoise::new(a, wc, 42).unwrap().at(3.7));
    assert_ne!(n.at(3.7), n.with_seed(43).at(3.7));
    let v = n.at(3.7);
    assert!(v[0] != v[1] && v[1] != v[2]);
    // Derivative continuity: one-sided differences at a knot agree.
    let h_knot = KNOT_SPACING_HALF_POWER / wc;
    for k in [3.0, 10.0, -4.0] {
        let tk = k * h_knot;
        let d = 1e-6;
        let left = (n.at(tk) - n.at(tk - d)) / d;
        let right = (n.at(tk + d) - n.at(tk)) / d;
        assert!(
            (left - right).norm() < 1e-4 * (1.0 + left.norm()),
            "{left} vs {right}"
        );
    }
    // Statistics over 20 000 knot intervals.
    let samples: Vec<Vector4<f64>> = (0..200_000)
        .map(|i| n.at(i as f64 * 0.1 * h_knot))
        .collect();
    let mean: Vector4<f64> = samples.iter().sum::<Vector4<f64>>() / samples.len() as f64;
    let rms = (samples
        .iter()
        .map(|s| s.component_mul(s))
        .sum::<Vector4<f64>>()
        / samples.len() as f64)
        .map(f64::sqrt);
    for i in 0..4 {
        assert!(mean[i].abs() < 0.02, "mean {mean}");
        assert!((0.37..0.43).contains(&rms[i]), "rms {rms}");
    }
    // sinc⁸(H/2π) = ½ with sinc x = sin(πx)/(πx).
    let x = KNOT_SPACING_HALF_POWER / 2.0;
    assert!(((x.sin() / x).powi(8) - 0.5).abs() < 1e-14);
}

#[test]
fn invalid_noise_parameters_are_rejected() {
    assert!(BandLimitedNoise::new(Vector4::new(-1.0, 0.0, 0.0, 0.0), 1.0, 0).is_err());
    assert!(BandLimitedNoise::new(Vector4::repeat(f64::NAN), 1.0, 0).is_err());
    assert!(BandLimitedNoise::new(Vector4::repeat(1.0), 0.0, 0).is_err());
    assert!(BandLimitedNoise::new(Vector4::repeat(1.0), f64::INFINITY, 0).is_err());
}

/// Eq. (6.43) (and 6.62): with `ẏ = g(y)(u + θ)`, the error `l = u − H̄` obeys
/// `l̇ = M⁻¹ū − Ḣ̄(t, y, u) − A θ`, `A = ∂H̄/∂y · g(y)`: the uncertainty reaches l̇, which the
/// book's design (built on `l̇ = u_n`) ignores. Checked by differences along an unmatched run:
/// the book's l̇ misses by O(‖Aθ‖), ours matches to the difference error.
#[test]
fn erratum_eq_6_43_the_uncertainty_enters_l_dot() {
    let theta = theta_all();
    let b2 = RedesignBound::new(theta.norm_bound(), 0.0, 0.1).unwrap();
    let c = Backstepping::new(stabilizer(), 2.0, dynamics())
        .unwrap()
        .with_unmatched(Some(b2));
    let plant = UncertainInputs::new(c, theta);
    let h = 1e-5;
    let run = ClosedLoop::<_, 10, 4>::new(&plant, None)
        .unwrap()
        .run((0.0, 20.0), &q0_point(), &opts(20.0, 0.1, h))
        .unwrap();
    let (mut book_miss, mut ours_miss) = (0.0_f64, 0.0_f64);
    for pair in run.samples.chunks(2) {
        let (s0, s1) = (&pair[0], &pair[1]);
        let (y0, y1) = (to_power(&s0.x).unwrap(), to_power(&s1.x).unwrap());
        // The vehicle's inputs are u + θ (recorded); the dynamic state is ζ = u.
        let l = |t: f64, y: &Vector6<f64>, u: &Vector4<f64>| u - c.conceptual(t, y, u).0;
        let l_dot = (l(s1.t, &y1, &s1.zeta) - l(s0.t, &y0, &s0.zeta)) / h;
        let u = s0.zeta;
        let book = dynamics().acceleration(&c.force(s0.t, &y0, &u)) - c.conceptual(s0.t, &y0, &u).1;
        let th = theta.at(s0.t);
        let a_theta = c.conceptual(s0.t, &y0, &th).1 - c.conceptual(s0.t, &y0, &Vector4::zeros()).1;
        book_miss = book_miss.max((l_dot - book).norm());
        ours_miss = ours_miss.max((l_dot - (book - a_theta)).norm());
    }
    assert!(ours_miss < 1e-3, "l̇ off by {ours_miss}");
    assert!(book_miss > 0.05, "the book's l̇ misses by {book_miss}");
}
