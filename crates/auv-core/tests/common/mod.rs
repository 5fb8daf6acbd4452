//! Shared proptest strategies and helpers for the integration tests.
#![allow(dead_code)]

pub mod actuated;
pub mod geometry;
pub mod ode;

use auv_core::scalar::{Real, cst};
use nalgebra::{Vector4, Vector6};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

/// A state `q = [x, y, z, φ, θ, ψ]` well inside the domain of the chained form:
/// φ ∈ (−π, π), |θ|, |ψ| ≤ π/2 − margin, and away from the rotation-by-π set.
pub fn chained_domain_state() -> impl Strategy<Value = Vector6<f64>> {
    let m = 0.05;
    (
        -10.0..10.0f64,
        -10.0..10.0f64,
        -10.0..10.0f64,
        -3.0..3.0f64,
        (-FRAC_PI_2 + m)..(FRAC_PI_2 - m),
        (-FRAC_PI_2 + m)..(FRAC_PI_2 - m),
    )
        .prop_map(|(x, y, z, phi, th, psi)| Vector6::new(x, y, z, phi, th, psi))
        .prop_filter("away from rotation by π", |q| {
            auv_core::transforms::chained_form::check_domain(q).is_ok()
                && quaternion_w(q).abs() > 0.05
        })
}

/// Any state away from gimbal lock (|θ| ≤ π/2 − 0.05), any roll and yaw.
pub fn regular_state() -> impl Strategy<Value = Vector6<f64>> {
    (
        -10.0..10.0f64,
        -10.0..10.0f64,
        -10.0..10.0f64,
        -3.2..3.2f64,
        (-FRAC_PI_2 + 0.05)..(FRAC_PI_2 - 0.05),
        -3.2..3.2f64,
    )
        .prop_map(|(x, y, z, phi, th, psi)| Vector6::new(x, y, z, phi, th, psi))
}

/// Body inputs `v = [v_x, ω_x, ω_y, ω_z]`.
pub fn body_input() -> impl Strategy<Value = Vector4<f64>> {
    (-3.0..3.0f64, -2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64)
        .prop_map(|(a, b, c, d)| Vector4::new(a, b, c, d))
}

/// `cos(α/2)` of the rotation `Rz(ψ)Ry(θ)Rx(φ)`, computed from nalgebra's quaternion.
pub fn quaternion_w(q: &Vector6<f64>) -> f64 {
    nalgebra::UnitQuaternion::from_euler_angles(q[3], q[4], q[5]).w
}

/// `R = Rz(ψ)·Ry(θ)·Rx(φ)` as a product of elementary rotations, over any scalar (row-major).
/// Written independently of the book's entry list (3.2) so it can check it.
pub fn rotation_zyx<T: Real>(phi: T, th: T, psi: T) -> [[T; 3]; 3] {
    let (o, l) = (cst::<T>(0.0), cst::<T>(1.0));
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = th.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let rz = [[cp, -sp, o], [sp, cp, o], [o, o, l]];
    let ry = [[ct, o, st], [o, l, o], [-st, o, ct]];
    let rx = [[l, o, o], [o, cf, -sf], [o, sf, cf]];
    matmul(&matmul(&rz, &ry), &rx)
}

/// 3×3 product over any scalar.
pub fn matmul<T: Real>(a: &[[T; 3]; 3], b: &[[T; 3]; 3]) -> [[T; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).fold(cst::<T>(0.0), |acc, k| acc + a[i][k] * b[k][j]))
    })
}

/// Max-norm relative difference `|a − b|∞ / max(1, |b|∞)`.
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}
