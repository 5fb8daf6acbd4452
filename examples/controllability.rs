//! Nonlinear controllability of the book's vehicles (§2.7, §3.2) and the chained form (§3.3):
//! the Lie-algebra rank condition with exact brackets, the linearization about a straight line,
//! and the chained coordinates of a state and back.
//!
//! `cargo run --release --example controllability`

use auv_core::analysis::{lie_algebra_rank, linearize};
use auv_core::models::{AuvKinematic, Car, Unicycle};
use auv_core::transforms::{from_chained, to_chained, to_power};
use nalgebra::{Vector3, Vector4, Vector6};

fn main() -> Result<(), auv_core::Error> {
    let r = lie_algebra_rank(&Unicycle, &Vector3::new(0.0, 0.0, 0.3), 2)?;
    println!("unicycle (2.17): rank {} of 3, basis {:?}", r.rank, r.basis);
    let car = Car::new(1.5)?;
    let r = lie_algebra_rank(&car, &Vector4::new(0.0, 0.0, 0.3, -0.2), 3)?;
    println!("car (2.19):      rank {} of 4, basis {:?}", r.rank, r.basis);

    let q = Vector6::new(1.0, 2.0, 3.0, 0.4, -0.5, 0.6);
    let r = lie_algebra_rank(&AuvKinematic, &q, 2)?;
    println!("AUV (3.15):      rank {} of 6, basis {:?}", r.rank, r.basis);
    println!(
        "  singular values of the basis: {:.4?}",
        r.basis_singular_values
    );
    // Towards gimbal lock g₃ and g₄ blow up along the same direction: the basis keeps rank 6
    // but its condition number grows like 1/cos θ.
    for gap in [0.5, 1e-2, 1e-4, 1e-6] {
        let theta = std::f64::consts::FRAC_PI_2 - gap;
        let q = Vector6::new(0.0, 0.0, 0.0, 0.4, theta, 0.6);
        let sv = lie_algebra_rank(&AuvKinematic, &q, 2)?.basis_singular_values;
        println!(
            "  π/2 − θ = {gap:<7.0e} condition number {:.3e}",
            sv[0] / sv[5]
        );
    }
    let at_lock = Vector6::new(0.0, 0.0, 0.0, 0.4, std::f64::consts::FRAC_PI_2, 0.6);
    println!(
        "  θ = π/2:   {}",
        lie_algebra_rank(&AuvKinematic, &at_lock, 2).unwrap_err()
    );

    for v in [1.0, 0.0] {
        let lin = linearize(&AuvKinematic, &q, &Vector4::new(v, 0.0, 0.0, 0.0))?;
        println!(
            "linearization about a straight line at v_d1 = {v}: Kalman rank {}",
            lin.controllability().rank
        );
    }

    let x = to_chained(&q)?;
    println!(
        "\nq = {:.4?}\nchained x = T(q) (3.23) = {:.4?}",
        q.as_slice(),
        x.as_slice()
    );
    println!("power form p (4.37) = {:.4?}", to_power(&x)?.as_slice());
    println!("T⁻¹(x) − q = {:.1e}", (from_chained(&x)? - q).norm());
    Ok(())
}
