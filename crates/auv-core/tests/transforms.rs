//! Transforms: chained form (3.23), its input map (3.25), power form (4.37), with round trips
//! and exact derivatives along the true kinematics.

mod common;

use auv_core::analysis::{InputCombination, VectorField, directional_derivative, jacobian};
use auv_core::models::{AuvKinematic, DriftlessSystem};
use auv_core::scalar::Real;
use auv_core::transforms::chained_form::{check_domain, to_chained_generic};
use auv_core::transforms::power_form::to_power_generic;
use auv_core::transforms::{
    ChainedSystem, PowerSystem, body_inputs, chained_dynamics, chained_inputs, from_chained,
    from_power, input_matrix, inverse_input_matrix, power_dynamics, rows, to_chained, to_power,
};
use auv_core::{Error, SingularityKind};
use common::{body_input, chained_domain_state, rel_diff, rotation_zyx};
use nalgebra::{Matrix4, Rotation3, Vector4, Vector6};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// The chained map T as a "vector field" so that `jacobian` differentiates it exactly.
struct ChainedMap;
impl VectorField<6> for ChainedMap {
    fn eval<T: Real>(&self, q: &[T; 6]) -> [T; 6] {
        to_chained_generic(q)
    }
    fn label(&self) -> String {
        "T".into()
    }
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn chained_round_trip_q_x_q(q in chained_domain_state()) {
        let back = from_chained(&to_chained(&q).unwrap()).unwrap();
        for i in [0, 1, 2, 4, 5] {
            prop_assert!((back[i] - q[i]).abs() < 1e-12 * (1.0 + q[i].abs()), "component {i}: {back} vs {q}");
        }
        prop_assert!(angle_diff(back[3], q[3]) < 1e-12, "roll {} vs {}", back[3], q[3]);
        prop_assert!(back[3] > -PI && back[3] <= PI);
    }

    /// The fast f64 evaluation (half angles, quaternion) and the generic one (tan, atan) agree.
    #[test]
    fn fast_and_generic_chained_maps_agree(q in chained_domain_state()) {
        let fast = to_chained(&q).unwrap();
        let generic = to_chained_generic(&q.data.0[0]);
        prop_assert!(rel_diff(fast.as_slice(), &generic) < 1e-13, "{fast} vs {generic:?}");
    }

    #[test]
    fn chained_round_trip_x_q_x(x in prop::array::uniform6(-20.0..20.0f64)) {
        let x = Vector6::from(x);
        let q = from_chained(&x).unwrap();
        let again = to_chained(&q).unwrap();
        prop_assert!(rel_diff(again.as_slice(), x.as_slice()) < 1e-12, "{again} vs {x}");
    }

    /// x₆ = (r₃₂ − r₂₃)/(1 + tr R) (eq. 3.23) with R from nalgebra, and the closed form agree.
    #[test]
    fn x6_closed_form_matches_rotation_matrix(q in chained_domain_state()) {
        let r = Rotation3::from_euler_angles(q[3], q[4], q[5]);
        let m = r.matrix();
        let x6 = (m[(2, 1)] - m[(1, 2)]) / (1.0 + m.trace());
        let x = to_chained(&q).unwrap();
        prop_assert!((x[5] - x6).abs() < 1e-12 * (1.0 + x6.abs()));
    }

    /// F(q) = rows 1, 2, 4, 6 of ∂T/∂q · G(q): the closed form of the input map against the exact Jacobian of T.
    #[test]
    fn input_matrix_is_jacobian_times_g(q in chained_domain_state()) {
        let f = input_matrix(&q).unwrap();
        let jt = jacobian(&ChainedMap, &q);
        let xdot = jt * AuvKinematic.input_matrix(&q).unwrap();
        // u = [ẋ₁, ẋ₂, ẋ₄, ẋ₆] (3.25); ẋ₃, ẋ₅ are the chains x₂u₁, x₄u₁.
        let expect = Matrix4::from_fn(|i, j| xdot[([0, 1, 3, 5][i], j)]);
        let scale = 1.0 + expect.norm();
        prop_assert!((f - expect).norm() < 1e-12 * scale, "F = {f}, ∂T/∂q·G = {expect}");
    }

    #[test]
    fn input_map_round_trips(q in chained_domain_state(), v in body_input()) {
        let u = chained_inputs(&q, &v).unwrap();
        let back = body_inputs(&q, &u).unwrap();
        prop_assert!(rel_diff(back.as_slice(), v.as_slice()) < 1e-10, "{back} vs {v}");
        let prod = input_matrix(&q).unwrap() * inverse_input_matrix(&q).unwrap();
        prop_assert!((prod - Matrix4::identity()).norm() < 1e-9 * (1.0 + input_matrix(&q).unwrap().norm()));
    }

    /// d/dt of the chained coordinates along the TRUE kinematics q̇ = G(q)·F(q)⁻¹u equals the
    /// chained dynamics (3.24), exactly (dual numbers) to ~1e-12 relative.
    #[test]
    fn chained_dynamics_hold_along_true_kinematics(q in chained_domain_state(), u in body_input()) {
        let v = body_inputs(&q, &u).unwrap();
        let qdot = AuvKinematic.velocity(&q, &v).unwrap();
        let xdot = directional_derivative(&ChainedMap, &q.data.0[0], &qdot.data.0[0]);
        let x = to_chained(&q).unwrap();
        let expect = chained_dynamics(&x, &u);
        prop_assert!(rel_diff(&xdot, expect.as_slice()) < 1e-12, "{xdot:?} vs {expect}");
        // The same through the ChainedSystem model.
        let model = ChainedSystem.velocity(&x, &u).unwrap();
        prop_assert!((model - expect).norm() == 0.0);
    }

    /// The power form (4.38) holds along the chained dynamics.
    #[test]
    fn power_dynamics_hold_along_chained_dynamics(x in prop::array::uniform6(-5.0..5.0f64), u in body_input()) {
        let x = Vector6::from(x);
        let xdot = chained_dynamics(&x, &u);
        struct PowerMap;
        impl VectorField<6> for PowerMap {
            fn eval<T: Real>(&self, x: &[T; 6]) -> [T; 6] { to_power_generic(x) }
            fn label(&self) -> String { "P".into() }
        }
        let pdot = directional_derivative(&PowerMap, &x.data.0[0], &xdot.data.0[0]);
        let p = to_power(&x).unwrap();
        prop_assert!(rel_diff(&pdot, power_dynamics(&p, &u).as_slice()) < 1e-13);
        prop_assert!((PowerSystem.velocity(&p, &u).unwrap() - power_dynamics(&p, &u)).norm() == 0.0);
        prop_assert!(rel_diff(from_power(&p).unwrap().as_slice(), x.as_slice()) < 1e-14);
    }

    /// Every finite state either maps to finite chained coordinates or yields a typed error.
    #[test]
    fn chained_form_never_returns_nan(q in prop::array::uniform6(-7.0..7.0f64), v in body_input()) {
        let q = Vector6::from(q);
        match to_chained(&q) {
            Ok(x) => {
                prop_assert!(x.iter().all(|c| c.is_finite()));
                prop_assert!(chained_inputs(&q, &v).unwrap().iter().all(|c| c.is_finite()));
                prop_assert!(body_inputs(&q, &v).unwrap().iter().all(|c| c.is_finite()));
            }
            Err(e) => {
                prop_assert!(matches!(e, Error::Singularity(_) | Error::Domain(_)), "{e}");
                prop_assert!(chained_inputs(&q, &v).is_err() && body_inputs(&q, &v).is_err());
            }
        }
    }

    /// Near cos ψ cos θ = 0 the chained maps return the typed singularity, never NaN.
    #[test]
    fn cos_psi_cos_theta_zero_is_a_typed_error(off in -5e-10..5e-10f64, th in -1.4..1.4f64, sign in prop::bool::ANY) {
        let psi = if sign { FRAC_PI_2 } else { -FRAC_PI_2 } + off;
        let q = Vector6::new(0.0, 0.0, 0.0, 0.1, th, psi);
        for r in [to_chained(&q).map(|_| ()), input_matrix(&q).map(|_| ()), body_inputs(&q, &Vector4::zeros()).map(|_| ())] {
            match r {
                Err(Error::Singularity(e)) => prop_assert_eq!(e.kind, SingularityKind::CosPsiCosThetaZero),
                other => prop_assert!(false, "expected cos ψ cos θ = 0, got {other:?}"),
            }
        }
    }
}

#[test]
fn domain_errors_name_the_condition_and_value() {
    let q = Vector6::new(0.0, 0.0, 0.0, 0.0, FRAC_PI_2, 0.3);
    let e = to_chained(&q).unwrap_err();
    assert!(
        matches!(&e, Error::Singularity(s) if s.kind == SingularityKind::PitchGimbalLock),
        "{e}"
    );
    let q = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.2, 2.0);
    match to_chained(&q).unwrap_err() {
        Error::Domain(d) => {
            assert_eq!((d.quantity, d.value), ("ψ", 2.0));
            assert!(d.to_string().contains("|ψ| < π/2"), "{d}");
        }
        other => panic!("expected a domain error, got {other}"),
    }
    let q = Vector6::new(0.0, 0.0, 0.0, 0.0, -2.0, 0.2);
    assert!(matches!(to_chained(&q), Err(Error::Domain(d)) if d.quantity == "θ"));
    // Roll by π with θ = ψ = 0 is a rotation by π: x₆ = tan(π/2) is undefined.
    let q = Vector6::new(0.0, 0.0, 0.0, PI, 0.0, 0.0);
    assert!(
        matches!(to_chained(&q), Err(Error::Singularity(s)) if s.kind == SingularityKind::RotationByPi)
    );
    assert!(matches!(
        from_chained(&Vector6::repeat(f64::NAN)),
        Err(Error::InvalidParameter { name: "x", .. })
    ));
    assert!(matches!(
        to_power(&Vector6::repeat(f64::INFINITY)),
        Err(Error::InvalidParameter { name: "x", .. })
    ));
    assert!(matches!(
        from_power(&Vector6::repeat(f64::NAN)),
        Err(Error::InvalidParameter { name: "p", .. })
    ));
    assert!(matches!(
        chained_inputs(&Vector6::zeros(), &Vector4::repeat(f64::NAN)),
        Err(Error::InvalidParameter { name: "v", .. })
    ));
    assert!(check_domain(&Vector6::zeros()).is_ok());
    // Finite inputs whose result overflows are typed errors too, never inf or NaN.
    assert!(matches!(
        to_power(&Vector6::repeat(1e300)),
        Err(Error::InvalidParameter { name: "x", .. })
    ));
    assert!(matches!(
        from_power(&Vector6::repeat(1e300)),
        Err(Error::InvalidParameter { name: "p", .. })
    ));
    let big = Vector4::repeat(1.7e308);
    let q = Vector6::new(0.0, 0.0, 0.0, 0.3, 0.4, 0.5);
    assert!(matches!(
        chained_inputs(&q, &big),
        Err(Error::InvalidParameter { name: "v", .. })
    ));
    assert!(matches!(
        body_inputs(&q, &big),
        Err(Error::InvalidParameter { name: "u", .. })
    ));
    // Angles are taken modulo 2π: the inverse returns the principal values.
    let q = Vector6::new(0.0, 0.0, 0.0, 0.3, 0.4, 0.5 + 2.0 * PI);
    let back = from_chained(&to_chained(&q).unwrap()).unwrap();
    assert!((back[5] - 0.5).abs() < 1e-12);
    // +0.0, not −0.0, at θ = 0.
    assert!(to_chained(&Vector6::zeros()).unwrap()[3].is_sign_positive());
}

/// The rotation-by-π set is where x₆ blows up; the roll that produces it depends on θ and ψ:
/// φ = π − 2β with β = −atan(tan(ψ/2) tan(θ/2)).
#[test]
fn rotation_by_pi_set_in_closed_form() {
    for (th, psi) in [(0.3f64, -0.5f64), (-1.2, 1.0), (0.7, 0.7)] {
        let beta = -((psi / 2.0).tan() * (th / 2.0).tan()).atan();
        let phi = PI - 2.0 * beta;
        let q = Vector6::new(0.0, 0.0, 0.0, phi, th, psi);
        assert!(
            matches!(to_chained(&q), Err(Error::Singularity(s)) if s.kind == SingularityKind::RotationByPi)
        );
        let r = rotation_zyx(phi, th, psi);
        let trace = r[0][0] + r[1][1] + r[2][2];
        assert!((1.0 + trace).abs() < 1e-12);
    }
}

/// The chained form at the origin: T(0) = 0, F(0) = diag(1, 1, −1, ½) (up to zero entries).
#[test]
fn chained_form_at_the_origin() {
    let q = Vector6::zeros();
    assert_eq!(to_chained(&q).unwrap(), Vector6::zeros());
    let f = input_matrix(&q).unwrap();
    #[rustfmt::skip]
    let expect = Matrix4::new(
        1.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        0.0, 0.0, -1.0, 0.0,
        0.0, 0.5, 0.0, 0.0,
    );
    assert!((f - expect).norm() < 1e-15, "{f}");
    let _ = InputCombination::new(&AuvKinematic, &Vector4::zeros());
}

/// Along integrated trajectories: the nonlinear vehicle driven by v = F(q)⁻¹u(t) and the chained
/// system (3.24) driven by the same u(t), integrated separately with RK45, stay the same point:
/// T(q(t)) = x(t) to integration tolerance, and q(t) = T⁻¹(x(t)).
#[test]
fn chained_form_holds_along_integrated_trajectories() {
    use auv_core::integrate::{SolveOptions, infallible, solve_ivp};
    use auv_core::transforms::chained_input::body_inputs_unchecked;
    let u = |t: f64| {
        Vector4::new(
            1.0 + 0.3 * t.sin(),
            0.4 * (0.7 * t).cos(),
            -0.3 * (1.3 * t).sin(),
            0.5 * t.cos(),
        )
    };
    let q0 = Vector6::new(0.5, -1.0, 2.0, 0.3, -0.2, 0.4);
    let x0 = to_chained(&q0).unwrap();
    let t_eval: Vec<f64> = (0..=40).map(|i| 0.1 * i as f64).collect();
    let opts = SolveOptions::default()
        .rtol(1e-11)
        .atol(1e-12)
        .t_eval(t_eval);
    let vehicle = solve_ivp(
        infallible(|t, q: &Vector6<f64>| {
            AuvKinematic.input_matrix_unchecked(q) * body_inputs_unchecked(q, &u(t))
        }),
        (0.0, 4.0),
        q0,
        &opts,
        &mut [],
    )
    .unwrap();
    let chained = solve_ivp(
        infallible(|t, x: &Vector6<f64>| chained_dynamics(x, &u(t))),
        (0.0, 4.0),
        x0,
        &opts,
        &mut [],
    )
    .unwrap();
    assert_eq!(vehicle.t.len(), 41);
    for (q, x) in vehicle.y.iter().zip(&chained.y) {
        let tq = to_chained(q).unwrap();
        assert!(
            rel_diff(tq.as_slice(), x.as_slice()) < 1e-8,
            "T(q) = {tq}, x = {x}"
        );
        let back = from_chained(x).unwrap();
        assert!((back - q).norm() < 1e-8 * (1.0 + q.norm()));
    }
    // The motion is not trivial: the attitude moved by more than a radian in total.
    let last = vehicle.y.last().unwrap();
    assert!(
        (last - q0).fixed_rows::<3>(3).norm() > 0.3 && (last - q0).fixed_rows::<3>(0).norm() > 3.0
    );
}

/// A row of any kind for the batch maps: in the domain, anywhere (mostly outside it), at a
/// singularity, or with a non-finite component.
fn any_row() -> impl Strategy<Value = Vector6<f64>> {
    let anywhere = proptest::array::uniform6(-1.0e3..1.0e3f64).prop_map(Vector6::from);
    let special = (
        0..6usize,
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            FRAC_PI_2,
            -FRAC_PI_2,
            PI,
            1.0e300,
            -1.0e150,
            1.0e99,
            0.0,
        ]),
        chained_domain_state(),
    )
        .prop_map(|(k, v, mut q)| {
            q[k] = v;
            q
        });
    // On the rotation-by-π set φ = π − 2β (x₆ undefined), which random angles never hit.
    let rotation_by_pi = chained_domain_state().prop_map(|mut q| {
        q[3] = PI + 2.0 * ((0.5 * q[5]).tan() * (0.5 * q[4]).tan()).atan();
        q
    });
    prop_oneof![4 => chained_domain_state(), 1 => anywhere, 1 => special, 1 => rotation_by_pi]
}

/// An input row for the batch input maps: mostly moderate, sometimes huge or not finite.
fn any_input() -> impl Strategy<Value = Vector4<f64>> {
    let special = (
        0..4usize,
        prop::sample::select(vec![f64::NAN, f64::INFINITY, -1.0e300, 1.0e200, -0.0]),
        body_input(),
    )
        .prop_map(|(k, v, mut w)| {
            w[k] = v;
            w
        });
    prop_oneof![6 => body_input(), 1 => special]
}

/// Bit-for-bit equality of two results of a map (errors by their debug form, which shows every
/// field: a NaN value would make `==` false).
fn same<const N: usize>(
    a: &Result<nalgebra::SVector<f64, N>, Error>,
    b: &Result<nalgebra::SVector<f64, N>, Error>,
) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => a
            .iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits()),
        (Err(a), Err(b)) => format!("{a:?}") == format!("{b:?}"),
        _ => false,
    }
}

/// A value no map returns, in the output rows before a batch map is called: a row still
/// holding it was not written.
const UNWRITTEN: f64 = -7.25e-301;

/// Every row's result of a batch map `call(first, out)` over `rows` rows from row `first` on
/// (writing `M` values a row into `out`): after a failing row the batch is called again from
/// the next row, so every row gets its result or its error. Checks on the way that a call
/// writes the rows before its failing row and not the failing row nor any after it.
fn every_row<const M: usize>(
    rows: usize,
    call: impl Fn(usize, &mut [f64]) -> Result<(), rows::RowFailure>,
) -> Result<Vec<Result<nalgebra::SVector<f64, M>, Error>>, TestCaseError> {
    let mut results = Vec::new();
    while results.len() < rows {
        let first = results.len();
        let mut out = vec![UNWRITTEN; M * (rows - first)];
        let outcome = call(first, &mut out);
        let written = match &outcome {
            Ok(()) => rows - first,
            Err(f) => f.row,
        };
        prop_assert!(written < rows - first || outcome.is_ok(), "{outcome:?}");
        let mut out = out.chunks_exact(M);
        for r in out.by_ref().take(written) {
            prop_assert!(r.iter().all(|v| v.to_bits() != UNWRITTEN.to_bits()));
            results.push(Ok(nalgebra::SVector::from_column_slice(r)));
        }
        if let Err(f) = outcome {
            prop_assert!(out.all(|r| r.iter().all(|v| v.to_bits() == UNWRITTEN.to_bits())));
            results.push(Err(f.error));
        }
    }
    Ok(results)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The batch forms of `transforms::rows` give every row the one-state map's result, bit for
    /// bit and errors included, across several blocks of rows (and blocks starting after each
    /// failing row); a batch stops at its first failing row.
    #[test]
    fn batch_maps_equal_the_one_state_maps(
        rows in prop::collection::vec((any_row(), any_input()), 0..3 * rows::BLOCK + 5),
    ) {
        let q: Vec<f64> = rows.iter().flat_map(|(q, _)| q.iter().copied()).collect();
        let w: Vec<f64> = rows.iter().flat_map(|(_, w)| w.iter().copied()).collect();
        let n = rows.len();
        // Any six numbers are chained coordinates: the rows of q serve as x too.
        let inverse = every_row::<6>(n, |i, out| rows::from_chained_into(&q[6 * i..], out))?;
        for ((x, _), r) in rows.iter().zip(&inverse) {
            prop_assert!(same(r, &from_chained(x)), "from_chained({x:?}): {r:?}");
        }
        let got = every_row::<6>(n, |i, out| rows::to_chained_into(&q[6 * i..], out))?;
        for ((q, _), r) in rows.iter().zip(&got) {
            prop_assert!(same(r, &to_chained(q)), "to_chained({q:?}): {r:?}");
        }
        let u = every_row::<4>(n, |i, out| {
            rows::chained_inputs_into(&q[6 * i..], &w[4 * i..], out)
        })?;
        let v = every_row::<4>(n, |i, out| rows::body_inputs_into(&q[6 * i..], &w[4 * i..], out))?;
        for (((q, w), u), v) in rows.iter().zip(&u).zip(&v) {
            prop_assert!(same(u, &chained_inputs(q, w)), "chained_inputs({q:?}, {w:?})");
            prop_assert!(same(v, &body_inputs(q, w)), "body_inputs({q:?}, {w:?})");
        }
    }
}

/// Rows beyond the shortest argument of a batch map are ignored, and a trailing partial row
/// is not a row.
#[test]
fn batch_maps_take_the_rows_every_argument_has() {
    let q = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3].repeat(3);
    let w = [1.0, 0.1, 0.2, 0.3].repeat(2);
    let mut u = [UNWRITTEN; 13];
    rows::chained_inputs_into(&q, &w, &mut u).unwrap();
    assert!(u[..8].iter().all(|&u| u != UNWRITTEN));
    assert!(u[8..].iter().all(|&u| u == UNWRITTEN));
    let mut u = [UNWRITTEN; 7];
    rows::body_inputs_into(&q, &w.repeat(2), &mut u).unwrap();
    assert!(u[..4].iter().all(|&u| u != UNWRITTEN) && u[4..].iter().all(|&u| u == UNWRITTEN));
    let mut x = [UNWRITTEN; 18];
    rows::to_chained_into(&q[..15], &mut x).unwrap();
    assert!(x[..12].iter().all(|&x| x != UNWRITTEN) && x[12..].iter().all(|&x| x == UNWRITTEN));
    let mut q2 = [UNWRITTEN; 12];
    rows::from_chained_into(&x[..17], &mut q2[..11]).unwrap();
    assert!(q2[..6].iter().all(|&q| q != UNWRITTEN) && q2[6..].iter().all(|&q| q == UNWRITTEN));
    // Over several blocks, with the output longer than the input: the last block's rows only.
    let n = 2 * rows::BLOCK + 3;
    let q = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3].repeat(n + 5);
    let w = [1.0, 0.1, 0.2, 0.3].repeat(n);
    let written = |out: &[f64], values: usize| {
        assert!(out[..values].iter().all(|&v| v != UNWRITTEN));
        assert!(out[values..].iter().all(|&v| v == UNWRITTEN));
    };
    for into in [rows::chained_inputs_into, rows::body_inputs_into] {
        let mut u = vec![UNWRITTEN; 4 * (n + rows::BLOCK)];
        into(&q, &w, &mut u).unwrap();
        written(&u, 4 * n);
    }
    for into in [rows::to_chained_into, rows::from_chained_into] {
        let mut x = vec![UNWRITTEN; 6 * (n + rows::BLOCK)];
        into(&q[..6 * n], &mut x).unwrap();
        written(&x, 6 * n);
    }
}
