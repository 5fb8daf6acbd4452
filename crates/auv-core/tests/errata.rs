//! One test per entry of `docs/errata.md`: each evaluates the book's printed expression and the
//! corrected one at generic states, shows that the printed one is wrong (or the claim false),
//! and that the crate implements the corrected one.

mod common;

use auv_core::analysis::{Bracket, InputField, VectorField, linearize};
use auv_core::models::{AuvKinematic, DriftlessSystem, Pfaffian};
use auv_core::transforms::{body_inputs, chained_inputs, input_matrix, to_chained};
use common::rotation_zyx;
use nalgebra::{Vector4, Vector6};

/// Generic states (no special angles) used throughout.
const STATES: [[f64; 6]; 3] = [
    [0.0, 0.0, 0.0, 0.4, -0.3, 0.6],
    [1.0, -2.0, 0.5, -1.1, 0.7, -0.2],
    [0.0, 0.0, 0.0, 2.0, 0.2, 1.0],
];

fn trig(q: &[f64; 6]) -> (f64, f64, f64, f64, f64, f64) {
    let (sf, cf) = q[3].sin_cos();
    let (st, ct) = q[4].sin_cos();
    let (sp, cp) = q[5].sin_cos();
    (sf, cf, st, ct, sp, cp)
}

/// Eq. (3.2): r₁₃ is printed `sin θ cos φ cos ψ`; for R = Rz(ψ)Ry(θ)Rx(φ) it is
/// `cos ψ sin θ cos φ + sin ψ sin φ`.
#[test]
fn erratum_eq_3_2_r13() {
    for q in STATES {
        let (sf, cf, st, _ct, sp, cp) = trig(&q);
        let r = rotation_zyx(q[3], q[4], q[5]);
        let printed = st * cf * cp;
        let correct = cp * st * cf + sp * sf;
        assert!((r[0][2] - correct).abs() < 1e-15);
        assert!(
            (r[0][2] - printed).abs() > 1e-2,
            "printed r13 should differ at {q:?}"
        );
        // The crate's constraint matrix (3.10) uses the correct r₁₃ in row 2, column 1.
        let a = AuvKinematic.constraint_matrix(&Vector6::from(q)).unwrap();
        assert!((a[(1, 0)] - correct).abs() < 1e-15);
    }
}

/// Eq. (3.9), expanded form: the coefficient of ẋ in the second constraint is printed
/// `sin ψ sin θ cos φ − sin ψ sin φ`; it is r₁₃ = `cos ψ sin θ cos φ + sin ψ sin φ`. With the
/// printed coefficient the constraint does not annihilate the admissible velocity g₁.
#[test]
fn erratum_eq_3_9_second_constraint() {
    for q in STATES {
        let (sf, cf, st, ct, sp, cp) = trig(&q);
        let g1 = [ct * cp, ct * sp, -st];
        let printed = [sp * st * cf - sp * sf, sp * st * cf - cp * sf, ct * cf];
        let correct = [cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf];
        let dot = |a: [f64; 3]| a[0] * g1[0] + a[1] * g1[1] + a[2] * g1[2];
        assert!(dot(correct).abs() < 1e-15);
        assert!(
            dot(printed).abs() > 1e-2,
            "printed constraint should fail at {q:?}"
        );
    }
}

/// §3.2.1 claims the Lie algebra of g₁…g₄ is nilpotent of order 2 ("all Lie brackets of order
/// more than two are zero"). It is not: `[g₃, [g₁, g₃]] = n` (the body x axis, the position part
/// of g₁), and `[g₂, [g₁, g₃]] = −s`. The rank condition (3.15) itself holds.
#[test]
fn erratum_sec_3_2_1_not_nilpotent() {
    let g = |i| InputField::new(&AuvKinematic, i);
    for q in STATES {
        let qv = Vector6::from(q);
        let b = Bracket(g(2), Bracket(g(0), g(2))).at(&qv);
        let g1 = g(0).at(&qv);
        assert!((b - g1).norm() < 1e-14, "[g3,[g1,g3]] = {b}, g1 = {g1}");
        assert!(b.norm() > 0.99);
        let r = rotation_zyx(q[3], q[4], q[5]);
        let b2 = Bracket(g(1), Bracket(g(0), g(2))).at(&qv);
        for i in 0..3 {
            assert!((b2[i] + r[i][1]).abs() < 1e-14);
        }
    }
}

/// Eq. (3.18): in A₁(t) the entry (3, 2) = ∂ż/∂θ is printed `cos θ_d v_d1`; ż = −sin θ v₁, so it
/// is `−cos θ_d v_d1`. In A₂(t) the entry (3, 1) = ∂ψ̇/∂φ is printed
/// `−cos φ sec θ v_d3 − sin φ sec θ v_d4`; it is `cos φ sec θ v_d3 − sin φ sec θ v_d4`.
#[test]
fn erratum_eq_3_18_linearization_entries() {
    let v = Vector4::new(1.3, 0.2, -0.7, 0.4);
    for q in STATES {
        let (sf, cf, _st, ct, _sp, _cp) = trig(&q);
        let lin = linearize(&AuvKinematic, &Vector6::from(q), &v).unwrap();
        let dz_dth = lin.a[(2, 4)];
        assert!((dz_dth - (-ct * v[0])).abs() < 1e-15);
        assert!(
            (dz_dth - ct * v[0]).abs() > 1.0,
            "printed A1(3,2) should differ"
        );
        let dpsi_dphi = lin.a[(5, 3)];
        let correct = (cf * v[2] - sf * v[3]) / ct;
        let printed = (-cf * v[2] - sf * v[3]) / ct;
        assert!((dpsi_dphi - correct).abs() < 1e-14);
        assert!(
            (dpsi_dphi - printed).abs() > 1e-2,
            "printed A2(3,1) should differ at {q:?}"
        );
    }
}

/// Eq. (3.25), u₃: the ω_z coefficient is printed `−(sin ψ cos φ sin θ + cos ψ sin φ)/(cos²ψ cos²θ)`;
/// it is `(cos ψ sin φ − sin ψ sin θ cos φ)/(cos²ψ cos²θ)` (derived from u₃ = d/dt(−tan θ sec ψ)).
#[test]
fn erratum_eq_3_25_u3() {
    for q in STATES {
        let (sf, cf, st, ct, sp, cp) = trig(&q);
        let f = input_matrix(&Vector6::from(q)).unwrap();
        let d = cp * cp * ct * ct;
        let printed = -(sp * cf * st + cp * sf) / d;
        let correct = (cp * sf - sp * st * cf) / d;
        assert!((f[(2, 3)] - correct).abs() < 1e-13 * (1.0 + correct.abs()));
        assert!(
            (f[(2, 3)] - printed).abs() > 1e-2,
            "printed u3 coefficient should differ at {q:?}"
        );
        // The ω_y coefficient is printed correctly.
        assert!((f[(2, 2)] + (sp * sf * st + cp * cf) / d).abs() < 1e-13 * (1.0 + f[(2, 2)].abs()));
    }
}

/// Eq. (3.25), u₄ = ẋ₆, is printed
/// `[(1 + cψcθ)v₂ + (cψsθsφ − sψcφ)v₃ + (sψsθcφ + sψsφ)v₄] / (1 + cψcθ + sψsφ + cψcφ + cθcφ)`.
/// It has two typos: the ω_z coefficient is r₁₃ = `cψsθcφ + sψsφ` (the r₁₃ slip of eq. 3.2),
/// and the denominator's `sψsφ` is r₂₂'s `sψsθsφ`. With those fixed it reads
/// `u₄ = [(1 + r₁₁)ω_x + r₁₂ω_y + r₁₃ω_z] / (1 + tr R)`, which is exact: the derivative of
/// x₆ = (r₃₂ − r₂₃)/(1 + tr R) along the motion, and the crate's map. As printed it is wrong
/// wherever θ ≠ 0 and the attitude is not trivial (it happens to be right at the origin).
#[test]
fn erratum_eq_3_25_u4() {
    let v = Vector4::new(0.8, 0.3, -0.5, 0.6);
    let printed = |q: &[f64; 6]| {
        let (sf, cf, st, ct, sp, cp) = trig(q);
        ((1.0 + cp * ct) * v[1] + (cp * st * sf - sp * cf) * v[2] + (sp * st * cf + sp * sf) * v[3])
            / (1.0 + cp * ct + sp * sf + cp * cf + ct * cf)
    };
    // The same with exactly the two typos fixed: r₁₃ in the numerator, sθ in the denominator.
    let fixed = |q: &[f64; 6]| {
        let (sf, cf, st, ct, sp, cp) = trig(q);
        ((1.0 + cp * ct) * v[1] + (cp * st * sf - sp * cf) * v[2] + (cp * st * cf + sp * sf) * v[3])
            / (1.0 + cp * ct + sp * st * sf + cp * cf + ct * cf)
    };
    // x₆ along the true motion, by a central difference of the definition through R.
    let x6 = |q: &Vector6<f64>| {
        let r = rotation_zyx(q[3], q[4], q[5]);
        (r[2][1] - r[1][2]) / (1.0 + r[0][0] + r[1][1] + r[2][2])
    };
    for q in STATES {
        let qv = Vector6::from(q);
        let qdot = AuvKinematic.velocity(&qv, &v).unwrap();
        let h = 1e-6;
        let fd = (x6(&(qv + qdot * h)) - x6(&(qv - qdot * h))) / (2.0 * h);
        let u4 = chained_inputs(&qv, &v).unwrap()[3];
        assert!((u4 - fd).abs() < 1e-8, "u4 = {u4}, finite difference {fd}");
        assert!(
            (fixed(&q) - u4).abs() < 1e-14,
            "the fixed form is exact at {q:?}"
        );
        assert!(
            (printed(&q) - fd).abs() > 1e-3,
            "printed u4 should differ at {q:?}"
        );
    }
    // Over a spread of states in the chained form's domain, the fixed form is the map (to the
    // rounding of 1 + tr R, which is small near a rotation by π).
    for i in 0..2000_u32 {
        let f = |k: u32| (f64::from(i * 7919 + k * 104_729) * 0.618_033_988_75).fract();
        let q = [
            0.0,
            0.0,
            0.0,
            6.0 * f(1) - 3.0,
            3.0 * f(2) - 1.5,
            3.0 * f(3) - 1.5,
        ];
        let u4 = chained_inputs(&Vector6::from(q), &v).unwrap()[3];
        let fixed = fixed(&q);
        assert!(
            (fixed - u4).abs() < 1e-9 * (1.0 + u4.abs()),
            "{q:?}: {fixed}, {u4}"
        );
    }
    // At the origin the printed form happens to be right: u₄ = ω_x / 2.
    let u4 = chained_inputs(&Vector6::zeros(), &v).unwrap()[3];
    assert!((u4 - printed(&[0.0; 6])).abs() < 1e-15 && (u4 - v[1] / 2.0).abs() < 1e-15);
}

/// Inverse of (3.25): ω_z is printed `cψcθ{(sψsθsφ + cψcφ)u₂ − (sφcθ)u₃}`; the sign of the u₃
/// term is wrong: ω_z = cψcθ{(sψsθsφ + cψcφ)u₂ + sφcθ u₃}. ω_y is printed correctly. The printed
/// ω_x, `(1/cψcθ)[(1 + tr R)u₄ − (cψsφ − sψcφ)ω_y − (sψsθsφ + sψsφ)ω_z]`, is the inverse of the
/// fixed u₄ with three slips: the divisor is 1 + r₁₁ = 1 + cψcθ, and the coefficients are
/// r₁₂ = `cψsθsφ − sψcφ` and r₁₃ = `cψsθcφ + sψsφ`; so fixed, it is exact.
#[test]
fn erratum_eq_3_25_inverse() {
    let u = Vector4::new(0.7, -0.4, 0.9, 0.3);
    for q in STATES {
        let (sf, cf, st, ct, sp, cp) = trig(&q);
        let v = body_inputs(&Vector6::from(q), &u).unwrap();
        let wy = cp * ct * ((cp * sf - sp * st * cf) * u[1] - cf * ct * u[2]);
        let wz_printed = cp * ct * ((sp * st * sf + cp * cf) * u[1] - sf * ct * u[2]);
        let wz_correct = cp * ct * ((sp * st * sf + cp * cf) * u[1] + sf * ct * u[2]);
        assert!((v[2] - wy).abs() < 1e-14);
        assert!((v[3] - wz_correct).abs() < 1e-14);
        assert!(
            (v[3] - wz_printed).abs() > 1e-2,
            "printed ω_z should differ at {q:?}"
        );
        let wx_printed = ((1.0 + cp * ct + sp * st * sf + cp * cf + ct * cf) * u[3]
            - (cp * sf - sp * cf) * wy
            - (sp * st * sf + sp * sf) * wz_printed)
            / (cp * ct);
        assert!(
            (v[1] - wx_printed).abs() > 1e-2,
            "printed ω_x should differ at {q:?}"
        );
        let (r11, r12, r13) = (cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf);
        let trace = r11 + (sp * st * sf + cp * cf) + ct * cf;
        let wx_fixed = ((1.0 + trace) * u[3] - r12 * wy - r13 * wz_correct) / (1.0 + r11);
        assert!(
            (v[1] - wx_fixed).abs() < 1e-13,
            "the fixed ω_x is exact at {q:?}"
        );
        // And the crate's v reproduces u exactly.
        let back = chained_inputs(&Vector6::from(q), &v).unwrap();
        assert!((back - u).norm() < 1e-13);
    }
}

/// Eqs. (3.19) and (3.24) as printed list a chain equation twice (`η̇₀` twice in 3.19 with
/// `γ̇₀ = u₃`; `ẋ₃ = x₂u₁` twice in 3.24) and omit one. The chained system is
/// ẋ = [u₁, u₂, x₂u₁, u₃, x₄u₁, u₄] (as the book's own summary after 3.25 states); this checks
/// it along the true kinematics at the sample states (the proptest version is in
/// `transforms.rs`).
#[test]
fn erratum_eq_3_24_chain_equations() {
    let u = Vector4::new(0.7, -0.4, 0.9, 0.3);
    for q in STATES {
        let qv = Vector6::from(q);
        let v = body_inputs(&qv, &u).unwrap();
        let qdot = AuvKinematic.velocity(&qv, &v).unwrap();
        let h = 1e-6;
        let x = to_chained(&qv).unwrap();
        let xdot = (to_chained(&(qv + qdot * h)).unwrap() - to_chained(&(qv - qdot * h)).unwrap())
            / (2.0 * h);
        let expect = [u[0], u[1], x[1] * u[0], u[2], x[3] * u[0], u[3]];
        for i in 0..6 {
            assert!(
                (xdot[i] - expect[i]).abs() < 1e-7,
                "ẋ{} = {} ≠ {}",
                i + 1,
                xdot[i],
                expect[i]
            );
        }
    }
}

/// After (3.18) the book states the straight-line linearization is controllable "as long as
/// v_d1 = v_d3 = v_d4 ≠ 4" (garbled). The correct condition, for constant orientation and
/// v_d = [v_d1, 0, 0, 0], is v_d1 ≠ 0 (and θ_d ≠ ±π/2).
#[test]
fn erratum_sec_3_2_2_straight_line_condition() {
    for q in STATES {
        let qv = Vector6::from(q);
        for (v1, rank) in [(4.0, 6), (1.0, 6), (-0.5, 6), (0.0, 4)] {
            let lin = linearize(&AuvKinematic, &qv, &Vector4::new(v1, 0.0, 0.0, 0.0)).unwrap();
            assert_eq!(lin.controllability().rank, rank, "v_d1 = {v1} at {q:?}");
        }
    }
    let _ = AuvKinematic.input_matrix(&Vector6::zeros()).unwrap();
}

/// Eq. (4.19): the printed closed-loop matrix has `+k₁`, `+k₆` on the diagonal and `+x_d2k₁`,
/// `+x_d4k₁` in the chain rows, so it would be unstable. Linearizing the real closed loop
/// (chained system (3.24) with the law (4.17)) about the reference gives
/// `A_cl = [[−k₁,0,0,0,0,0], [0,−k₂,−k₃/u_d1,0,0,0], [−x_d2k₁,u_d1,0,0,0,0], [0,0,0,−k₄,−k₅/u_d1,0],
/// [−x_d4k₁,0,0,u_d1,0,0], [0,0,0,0,0,−k₆]]`, with all six eigenvalues at −2 for the book's gains.
#[test]
fn erratum_eq_4_19_closed_loop_matrix() {
    use auv_core::controllers::{ApproxLinearization, ApproxLinearizationGains, Controller};
    use auv_core::reference::{FlatTrajectory, Sinusoid};
    use auv_core::transforms::chained_dynamics;
    let ctrl =
        ApproxLinearization::new(ApproxLinearizationGains::from_repeated_pole(-2.0).unwrap());
    let k = ctrl.gains().k();
    for t in [0.3, 1.2, 2.9] {
        let r = Sinusoid::book().reference_point(t).unwrap();
        // The closed-loop error field eₑ ↦ f(x_d + eₑ, u(x_d + eₑ)) − f(x_d, u_d) is affine in u; its
        // Jacobian at 0 is A_cl. The law is linear in x, so a central difference is exact up to
        // rounding in the linear terms and O(h²) in the bilinear ones.
        let f = |e: &Vector6<f64>| {
            let x = r.x + e;
            let (u, _) = ctrl
                .control(t, &x, &nalgebra::SVector::zeros(), Some(&r))
                .unwrap();
            chained_dynamics(&x, &u) - chained_dynamics(&r.x, &r.u)
        };
        let h = 1e-6;
        let a_cl = nalgebra::Matrix6::from_fn(|i, j| {
            let mut e = Vector6::zeros();
            e[j] = h;
            (f(&e) - f(&-e))[i] / (2.0 * h)
        });
        let (ud1, xd2, xd4) = (r.u[0], r.x[1], r.x[3]);
        #[rustfmt::skip]
        let correct = nalgebra::Matrix6::new(
            -k[0], 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, -k[1], -k[2] / ud1, 0.0, 0.0, 0.0,
            -xd2 * k[0], ud1, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, -k[3], -k[4] / ud1, 0.0,
            -xd4 * k[0], 0.0, 0.0, ud1, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, -k[5],
        );
        assert!((a_cl - correct).norm() < 1e-6, "t = {t}: {a_cl}");
        let eig = correct.complex_eigenvalues();
        assert!(
            eig.iter()
                .all(|l| (l.re + 2.0).abs() < 1e-3 && l.im.abs() < 1e-3),
            "{eig}"
        );
        let mut printed = correct;
        printed[(0, 0)] = k[0];
        printed[(5, 5)] = k[5];
        printed[(2, 0)] = xd2 * k[0];
        printed[(4, 0)] = xd4 * k[0];
        assert!(
            printed.complex_eigenvalues().iter().any(|l| l.re > 1.0),
            "printed (4.19) is unstable"
        );
    }
}
