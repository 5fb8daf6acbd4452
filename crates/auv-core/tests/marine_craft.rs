//! The 6-DOF marine craft in Fossen's form with the REMUS 100 parameters (Prestero 2001).

use auv_core::Error;
use auv_core::integrate::{SolveOptions, solve_ivp};
use auv_core::models::{
    MarineCraft, MarineCraftParams, Remus100Set, TorpedoHydrodynamics, remus100,
};
use nalgebra::{SVector, Vector3, Vector6};
use proptest::prelude::*;

fn craft() -> MarineCraft {
    MarineCraft::new(remus100(Remus100Set::FieldAdjusted).unwrap()).unwrap()
}

/// No damping, restoring or forcing: only inertia and Coriolis–centripetal terms.
fn conservative() -> MarineCraft {
    let mut p = remus100(Remus100Set::Derived).unwrap();
    p.hydrodynamics = TorpedoHydrodynamics::default();
    p.weight = 0.0;
    p.buoyancy = 0.0;
    MarineCraft::new(p).unwrap()
}

/// Neutral buoyancy with the CG moved onto the CB: no restoring at all, and no coupling of surge
/// into pitch through the CG offset (with Prestero's CG 1.96 cm below the CB, accelerating in
/// surge pitches the vehicle, and the Munk moment then makes the straight run unstable: a real
/// property of the model, which `straight_run_with_the_real_cg_pitches_away` shows).
fn neutral() -> MarineCraft {
    let mut p = remus100(Remus100Set::FieldAdjusted).unwrap();
    p.buoyancy = p.weight;
    p.r_g = Vector3::zeros();
    MarineCraft::new(p).unwrap()
}

fn state(eta: [f64; 6], nu: [f64; 6]) -> SVector<f64, 12> {
    SVector::from_fn(|i, _| if i < 6 { eta[i] } else { nu[i - 6] })
}

proptest! {
    /// Both Coriolis–centripetal matrices do no work: νᵀC(ν)ν = 0.
    #[test]
    fn coriolis_matrices_do_no_work(nu in prop::array::uniform6(-3.0..3.0f64)) {
        let c = craft();
        let nu = Vector6::from(nu);
        let w_rb = nu.dot(&(c.coriolis_rigid_body(&nu) * nu));
        let w_a = nu.dot(&(c.coriolis_added_mass(&nu) * nu));
        prop_assert!(w_rb.abs() < 1e-10 && w_a.abs() < 1e-10, "{w_rb} {w_a}");
    }
}

#[test]
fn kinetic_energy_is_conserved_without_damping_restoring_or_forcing() {
    let c = conservative();
    let s0 = state(
        [0.0, 0.0, 0.0, 0.1, 0.2, 0.3],
        [1.2, 0.3, -0.2, 0.5, -0.4, 0.3],
    );
    let e0 = c.kinetic_energy(&Vector6::from_fn(|i, _| s0[6 + i]));
    let opts = SolveOptions::default()
        .rtol(1e-11)
        .atol(1e-12)
        .t_eval((0..=20).map(f64::from).collect());
    let sol = solve_ivp(
        |_t, s: &SVector<f64, 12>| c.derivative(s, &Vector6::zeros()),
        (0.0, 20.0),
        s0,
        &opts,
        &mut [],
    )
    .unwrap();
    for (t, s) in sol.t.iter().zip(&sol.y) {
        let e = c.kinetic_energy(&Vector6::from_fn(|i, _| s[6 + i]));
        assert!((e - e0).abs() < 1e-8 * e0, "t = {t}: E = {e} vs {e0}");
    }
    // The motion was not trivial.
    assert!((sol.y[20] - s0).norm() > 1.0);
}

/// C_A(ν_r) built from M_A reproduces Prestero's added-mass cross-terms (Tables C.6–C.8):
/// e.g. the Munk moment Muwa = −(Zẇ − Xu̇) = 34.57 kg, Nuva = −34.57, Xwq = Zẇ, Xqq = Zq̇,
/// Xvr = −Yv̇, Xrr = −Yṙ, Yura = Xu̇, Mrp = Kṗ − Nṙ (derived set).
#[test]
fn added_mass_coriolis_reproduces_prestero_cross_terms() {
    let c = MarineCraft::new(remus100(Remus100Set::Derived).unwrap()).unwrap();
    // Force on the right-hand side: −C_A(ν)ν, for a velocity with only the named components.
    let force = |nu: [f64; 6]| {
        let nu = Vector6::from(nu);
        -(c.coriolis_added_mass(&nu) * nu)
    };
    let tol = 0.02;
    let close = |a: f64, b: f64, what: &str| {
        assert!((a - b).abs() < tol * b.abs().max(1.0), "{what}: {a} vs {b}")
    };
    close(force([1.0, 0.0, 1.0, 0.0, 0.0, 0.0])[4], 34.6, "Muwa");
    close(force([1.0, 1.0, 0.0, 0.0, 0.0, 0.0])[5], -34.6, "Nuva");
    close(
        force([0.0, 0.0, 1.0, 0.0, 1.0, 0.0])[0] - force([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])[0],
        -35.5,
        "Xwq",
    );
    close(force([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])[0], -1.93, "Xqq");
    close(
        force([0.0, 1.0, 0.0, 0.0, 0.0, 1.0])[0] - force([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])[0],
        35.5,
        "Xvr",
    );
    close(force([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])[0], -1.93, "Xrr");
    close(force([1.0, 0.0, 0.0, 0.0, 0.0, 1.0])[1], -0.93, "Yura");
    close(force([0.0, 0.0, 0.0, 1.0, 0.0, 1.0])[4], 4.86, "Mrp");
}

#[test]
fn restoring_moments_right_a_tilted_vehicle() {
    let c = craft(); // CG 1.96 cm below the CB
    let pitched = c
        .derivative(
            &state([0.0, 0.0, 0.0, 0.0, 0.3, 0.0], [0.0; 6]),
            &Vector6::zeros(),
        )
        .unwrap();
    assert!(
        pitched[10] < 0.0,
        "nose-up pitch must give a nose-down pitch acceleration: {}",
        pitched[10]
    );
    let rolled = c
        .derivative(
            &state([0.0, 0.0, 0.0, 0.3, 0.0, 0.0], [0.0; 6]),
            &Vector6::zeros(),
        )
        .unwrap();
    assert!(rolled[9] < 0.0, "{}", rolled[9]);
    // Positively buoyant (B = 306 N > W = 299 N): at rest and level it rises (ẇ < 0 in NED).
    let level = c
        .derivative(&state([0.0; 6], [0.0; 6]), &Vector6::zeros())
        .unwrap();
    assert!(level[8] < 0.0);
}

/// A straight run at Prestero's constant thrust (3.86 N) settles where the axial drag balances
/// it: u = √(X_prop / −Xuu) = 1.54 m/s (Prestero's cruise speed).
#[test]
fn straight_run_reaches_the_drag_limited_speed() {
    let c = neutral();
    let xuu = c.params().hydrodynamics.xuu;
    let thrust = 3.86;
    let expected = (thrust / -xuu).sqrt();
    assert!((expected - 1.54).abs() < 0.01);
    let tau = Vector6::new(thrust, 0.0, 0.0, 0.0, 0.0, 0.0);
    let opts = SolveOptions::default().rtol(1e-8).atol(1e-10);
    let sol = solve_ivp(
        |_t, s: &SVector<f64, 12>| c.derivative(s, &tau),
        (0.0, 200.0),
        state([0.0; 6], [0.0; 6]),
        &opts,
        &mut [],
    )
    .unwrap();
    let end = sol.y.last().unwrap();
    assert!(
        (end[6] - expected).abs() < 1e-3 * expected,
        "u = {}",
        end[6]
    );
    assert!(
        end.fixed_rows::<5>(7).norm() < 1e-9,
        "no sideways motion: {}",
        end.fixed_rows::<5>(7)
    );
}

/// In a steady current, a vehicle with no thrust is carried along: its NED velocity tends to the
/// current. With quadratic drag only the approach is algebraic (∝ 1/t), not exponential.
#[test]
fn an_unpowered_vehicle_drifts_with_a_constant_current() {
    let current = Vector3::new(0.3, -0.2, 0.0);
    let c = neutral().with_current(current).unwrap();
    let t_eval = vec![0.0, 100.0, 300.0, 1000.0];
    let opts = SolveOptions::default()
        .rtol(1e-8)
        .atol(1e-10)
        .t_eval(t_eval);
    let sol = solve_ivp(
        |_t, s: &SVector<f64, 12>| c.derivative(s, &Vector6::zeros()),
        (0.0, 1000.0),
        state([0.0; 6], [0.0; 6]),
        &opts,
        &mut [],
    )
    .unwrap();
    let slip: Vec<f64> = sol
        .y
        .iter()
        .map(|s| {
            (c.derivative(s, &Vector6::zeros())
                .unwrap()
                .fixed_rows::<3>(0)
                - current)
                .norm()
        })
        .collect();
    assert!(slip.windows(2).all(|w| w[1] < w[0]), "{slip:?}");
    assert!(
        slip[3] < 0.1 * slip[0] && slip[3] * 1000.0 > 1.0,
        "algebraic approach: {slip:?}"
    );
}

#[test]
fn invalid_craft_parameters_are_typed_errors() {
    let base = remus100(Remus100Set::FieldAdjusted).unwrap();
    let mut p: MarineCraftParams = base;
    p.hydrodynamics.xuu = 1.0;
    assert!(matches!(
        MarineCraft::new(p),
        Err(Error::InvalidParameter { name: "Xuu", .. })
    ));
    let mut p = base;
    p.added_mass[(0, 0)] = -1000.0;
    assert!(matches!(
        MarineCraft::new(p),
        Err(Error::InvalidParameter {
            name: "added_mass",
            ..
        })
    ));
    let mut p = base;
    p.added_mass[(1, 5)] = 5.0;
    assert!(matches!(
        MarineCraft::new(p),
        Err(Error::InvalidParameter {
            name: "added_mass",
            ..
        })
    ));
    let mut p = base;
    p.mass = f64::NAN;
    assert!(MarineCraft::new(p).is_err());
    let c = MarineCraft::new(base).unwrap();
    let at_lock = state(
        [0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0],
        [0.0; 6],
    );
    assert!(matches!(
        c.derivative(&at_lock, &Vector6::zeros()),
        Err(Error::Singularity(_))
    ));
    assert!(
        c.derivative(&state([0.0; 6], [0.0; 6]), &Vector6::repeat(f64::NAN))
            .is_err()
    );
}

#[test]
fn straight_run_with_the_real_cg_pitches_away() {
    let c = craft();
    let tau = Vector6::new(3.86, 0.0, 0.0, 0.0, 0.0, 0.0);
    let opts = SolveOptions::default().rtol(1e-8).atol(1e-10);
    let sol = solve_ivp(
        |_t, s: &SVector<f64, 12>| c.derivative(s, &tau),
        (0.0, 60.0),
        state([0.0; 6], [0.0; 6]),
        &opts,
        &mut [],
    )
    .unwrap();
    let end = sol.y.last().unwrap();
    assert!(
        end[4].abs() > 0.05 || end[2].abs() > 1.0,
        "the open-loop run does not stay level: θ = {}, z = {}",
        end[4],
        end[2]
    );
}
