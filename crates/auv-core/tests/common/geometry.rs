//! Proptest strategies and helpers shared by the `geometry_*` tests.

use auv_core::Error;
use auv_core::geometry::{NOT_FINITE, Se2, Se3, se3};
use nalgebra::{
    Isometry2, Isometry3, Matrix3, Matrix4, Quaternion, Translation2, Translation3, UnitComplex,
    UnitQuaternion, Vector3, Vector6,
};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A vector with entries in `(−r, r)`.
pub fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// A twist `(ω, v)` with entries in `(−r, r)`.
pub fn vec6(r: f64) -> impl Strategy<Value = Vector6<f64>> {
    (vec3(r), vec3(r)).prop_map(|(a, b)| se3::twist(&a, &b))
}

/// A rotation vector with |ω| < `max` (and not too close to 0 in direction).
pub fn rotvec_below(max: f64) -> impl Strategy<Value = Vector3<f64>> {
    (vec3(1.0), 0.0..max).prop_filter_map("zero axis", |(a, t)| {
        let n = a.norm();
        (n > 1e-3).then(|| a * (t / n))
    })
}

/// A rotation, from a quaternion not too close to zero.
pub fn unit_quaternion() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_filter_map(
        "small",
        |(w, x, y, z)| {
            let q = Quaternion::new(w, x, y, z);
            (q.norm() > 1e-2).then(|| UnitQuaternion::from_quaternion(q))
        },
    )
}

/// An element of SE(3).
pub fn se3_element() -> impl Strategy<Value = Se3> {
    (unit_quaternion(), vec3(10.0))
        .prop_map(|(q, p)| Isometry3::from_parts(Translation3::from(p), q))
}

/// An element of SE(2).
pub fn se2_element() -> impl Strategy<Value = Se2> {
    (-PI..PI, -10.0..10.0f64, -10.0..10.0f64)
        .prop_map(|(a, x, y)| Isometry2::from_parts(Translation2::new(x, y), UnitComplex::new(a)))
}

/// `‖mᵀm − I‖∞`.
pub fn orthonormality_defect(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).amax()
}

/// A rejected non-finite input.
pub fn is_invalid_parameter(e: &Error) -> bool {
    matches!(e, Error::InvalidParameter { reason, .. } if *reason == NOT_FINITE)
}

/// An input outside the function's domain.
pub fn is_domain(e: &Error) -> bool {
    matches!(e, Error::Domain(_))
}

/// The rotation matrix of a unit quaternion.
pub fn rot3_of(q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    q.to_rotation_matrix().into_inner()
}

/// A smooth "random" body angular velocity ω(t).
pub fn omega_of(c: &[f64; 9], t: f64) -> Vector3<f64> {
    Vector3::new(
        c[0] + c[1] * (c[2] * t).sin(),
        c[3] + c[4] * (c[5] * t).cos(),
        c[6] + c[7] * (c[8] * t + 0.3).sin(),
    )
}

/// The aircraft's `X(u)` of §1.3.1 as a 4×4 matrix (the book's row-major entries).
pub fn book_aircraft(u1: f64, u2: f64, u3: f64, u4: f64) -> Matrix4<f64> {
    Matrix4::new(
        0.0, -u3, u2, u4, u3, 0.0, -u1, 0.0, -u2, u1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    )
}
