//! Unit tests of `chained_form.rs`.

use super::*;
use proptest::prelude::*;
use std::f64::consts::PI;

/// The inverse in its angle form (the fallback of [`from_chained_unchecked`]).
fn angle_form(x: &Vector6<f64>) -> Vector6<f64> {
    let psi = x[1].atan();
    let th = (-x[3] * psi.cos()).atan();
    let minus_beta = ((0.5 * psi).tan() * (0.5 * th).tan()).atan();
    let phi = wrap_angle(2.0 * (x[5].atan() + minus_beta));
    Vector6::new(x[0], x[2], x[4], phi, th, psi)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// The algebraic inverse equals the angle form to the angle form's rounding, over many
    /// orders of magnitude of the coordinates (and across φ = ±π, where both wrap). The
    /// angle form loses accuracy as ψ or θ nears ±π/2 (it takes cos ψ of a rounded ψ, a
    /// relative error of ε/cos ψ), so the bound grows with r = 1/cos ψ and s = 1/cos θ;
    /// the algebraic form's own accuracy is checked by the round trip below.
    #[test]
    fn algebraic_inverse_is_the_angle_form(
        e in prop::array::uniform3(-8.0f64..8.0),
        s in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let c = |k: usize| s[k] * 10f64.powf(e[k]);
        let x = Vector6::new(1.0, c(0), 2.0, c(1), 3.0, c(2));
        let (a, b) = (from_chained_unchecked(&x), angle_form(&x));
        let r = x[1].hypot(1.0);
        let s = (x[3] / r).hypot(1.0);
        for i in 3..6 {
            let d = wrap_angle(a[i] - b[i]).abs();
            prop_assert!(d <= 1e-15 * r * s + 1e-15, "x = {x:?}: q[{i}] {} vs {}", a[i], b[i]);
        }
        // Round trip: T(T⁻¹(x)) = x to the conditioning of the tangents (an angle error δ
        // moves tan by (1 + tan²)·δ), where q is in the domain (away from the rotation
        // by π).
        if let Ok(back) = to_chained(&a) {
            for i in [1, 3, 5] {
                let tol = 1e-15 * (1.0 + x[i] * x[i]) * r * s;
                prop_assert!((back[i] - x[i]).abs() <= tol, "x = {x:?}: x[{i}] -> {}", back[i]);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    /// The inverse with its half angles returns `from_chained` bit for bit, and half angles
    /// that are `HalfAngles::new` of it to rounding (absolute: they are at most 1; the
    /// angle φ from which `HalfAngles::new` starts is itself rounded to a few 1e-16), over
    /// many orders of magnitude of the coordinates and across φ = ±π.
    #[test]
    fn half_angles_of_the_inverse_are_those_of_its_result(
        e in prop::array::uniform3(-8.0f64..8.0),
        s in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let c = |k: usize| s[k] * 10f64.powf(e[k]);
        let x = Vector6::new(1.0, c(0), 2.0, c(1), 3.0, c(2));
        let (q, h) = from_chained_with_half_angles(&x).unwrap();
        prop_assert_eq!(q, from_chained(&x).unwrap());
        let h0 = HalfAngles::new(&q);
        let pairs = [(h.phi, h0.phi), (h.th, h0.th), (h.psi, h0.psi)];
        for (k, ((s, c), (s0, c0))) in pairs.into_iter().enumerate() {
            // At φ = ±π the half angle ±π/2 has either sign of the cosine's rounding.
            let flip = k == 0 && c.abs() < 1e-8 && s * s0 < 0.0;
            let (s, c) = if flip { (-s, -c) } else { (s, c) };
            prop_assert!((s - s0).abs() <= 1e-15 && (c - c0).abs() <= 1e-15,
                "x = {x:?}: half angle {k} ({s}, {c}) vs ({s0}, {c0})");
        }
    }
}

#[test]
fn half_angles_of_the_inverse_fail_as_it_does() {
    for x in [
        Vector6::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0),
        Vector6::new(f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0),
    ] {
        // (Compared as text: the errors hold the NaN.)
        assert_eq!(
            format!("{:?}", from_chained_with_half_angles(&x).map(|(q, _)| q)),
            format!("{:?}", from_chained(&x))
        );
    }
    let x = Vector6::new(0.0, 1e200, 0.0, -1e200, 0.0, 1e200);
    let (q, h) = from_chained_with_half_angles(&x).unwrap();
    assert_eq!(q, from_chained(&x).unwrap());
    assert_eq!(h.phi, HalfAngles::new(&q).phi);
}

/// Where `x₆p = 1` the tangent `t` of φ/2 is infinite (or huge, or of either sign by its
/// rounding): φ is ±π there, still equal to the angle form's (modulo 2π) and in (−π, π].
#[test]
fn the_inverse_at_phi_equal_to_pi() {
    let mut cases = 0;
    for (x2, x4) in [
        (0.3, -0.7),
        (-2.0, 5.0),
        (1e-3, -1e-4),
        (40.0, 0.02),
        (-1.0, 1.0),
    ] {
        let r = f64::hypot(1.0, x2);
        let big_r = (1.0 + x2 * x2 + x4 * x4).sqrt();
        let (n, d) = (-x2 * x4, (1.0 + r) * (r + big_r));
        let mut x6 = d / n;
        for _ in 0..8 {
            x6 = x6.next_down();
        }
        for _ in 0..16 {
            let x = Vector6::new(0.0, x2, 0.0, x4, 0.0, x6);
            let (a, b) = (from_chained(&x).unwrap(), angle_form(&x));
            assert!(a[3] > -PI && a[3] <= PI, "x = {x:?}: φ = {}", a[3]);
            assert!((a[3].abs() - PI).abs() < 1e-6, "x = {x:?}: φ = {}", a[3]);
            let tol = 1e-15 * r * (x4 / r).hypot(1.0) + 1e-15;
            for i in 3..6 {
                let e = wrap_angle(a[i] - b[i]).abs();
                assert!(e <= tol, "x = {x:?}: q[{i}] {} vs {}", a[i], b[i]);
            }
            cases += 1;
            x6 = x6.next_up();
        }
    }
    assert_eq!(cases, 80);
}

#[test]
fn extreme_coordinates_take_the_angle_form() {
    for v in [1e100, -1e200, f64::MAX, 1e300] {
        let x = Vector6::new(0.0, v, 0.0, -v, 0.0, v);
        assert_eq!(from_chained_unchecked(&x), angle_form(&x));
    }
}
