//! Problems and options shared by the `integrate_*` tests.

use auv_core::Error;
use auv_core::integrate::SolveOptions;
use nalgebra::{SVector, Vector2, Vector4};

/// The result of a right-hand side.
pub type R<const N: usize> = Result<SVector<f64, N>, Error>;

/// Options with the given tolerances.
pub fn opts(rtol: f64, atol: f64) -> SolveOptions {
    SolveOptions::default().rtol(rtol).atol(atol)
}

/// The harmonic oscillator `ÿ = −y`.
pub fn oscillator(_t: f64, y: &Vector2<f64>) -> R<2> {
    Ok(Vector2::new(y[1], -y[0]))
}

// The Arenstorf orbit: the literature values (Hairer, Nørsett & Wanner, §II.0), digits as
// published.

/// The mass ratio of the restricted three-body problem of the Arenstorf orbit.
pub const MU: f64 = 0.012277471;

/// The Arenstorf orbit's initial state.
#[allow(clippy::excessive_precision)]
pub const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_522_405_378_622_24];

/// The Arenstorf orbit's period.
#[allow(clippy::excessive_precision)]
pub const ARENSTORF_T: f64 = 17.065_216_560_157_962_558_891_720_624_9;

/// The restricted three-body problem whose periodic solution is the Arenstorf orbit.
pub fn arenstorf(_t: f64, y: &Vector4<f64>) -> R<4> {
    let (x, yy, vx, vy) = (y[0], y[1], y[2], y[3]);
    let mu1 = 1.0 - MU;
    let d1 = ((x + MU).powi(2) + yy.powi(2)).powf(1.5);
    let d2 = ((x - mu1).powi(2) + yy.powi(2)).powf(1.5);
    let ax = x + 2.0 * vy - mu1 * (x + MU) / d1 - MU * (x - mu1) / d2;
    let ay = yy - 2.0 * vx - mu1 * yy / d1 - MU * yy / d2;
    Ok(Vector4::new(vx, vy, ax, ay))
}
