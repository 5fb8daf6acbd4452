//! The book's reduced dynamic model on the power-form inputs (eqs. 5.6, 5.12).

use nalgebra::{Matrix4, Vector4};

use crate::{Error, Result};

/// The reduced dynamic model of chapter 5: `M·u̇ = f(u, q) + u_c = ū` (eq. 5.12), where `u` are
/// the power-form (= chained) inputs of the kinematics (eq. 4.38) and `M` is a symmetric
/// positive definite 4×4 inertia.
///
/// The control `ū = f + u_c` is the generalized force after compensation of `f`; with the default
/// `f = 0` it is the applied force itself. (Chapter 6 studies the mismatch when `f` is not known
/// exactly; issue #6.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedDynamics {
    mass: Matrix4<f64>,
    mass_inv: Matrix4<f64>,
}

impl ReducedDynamics {
    /// The model with inertia `M`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `M` has a non-finite entry, is not symmetric (to 1e-12
    /// relative) or not positive definite (its Cholesky factorization fails).
    pub fn new(mass: Matrix4<f64>) -> Result<Self> {
        if let Some(&value) = mass.iter().find(|x| !x.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "mass",
                value,
                reason: "must be finite",
            });
        }
        let asym = (mass - mass.transpose()).amax();
        if asym > 1e-12 * mass.amax().max(f64::MIN_POSITIVE) {
            return Err(Error::InvalidParameter {
                name: "mass",
                value: asym,
                reason: "the inertia matrix must be symmetric (value: largest asymmetry)",
            });
        }
        let chol = nalgebra::Cholesky::new(mass).ok_or_else(|| Error::InvalidParameter {
            name: "mass",
            value: mass.symmetric_eigenvalues().min(),
            reason: "the inertia matrix must be positive definite (value: smallest eigenvalue)",
        })?;
        Ok(Self {
            mass,
            mass_inv: chol.inverse(),
        })
    }

    /// The unit inertia `M = I`.
    #[must_use]
    pub fn identity() -> Self {
        Self {
            mass: Matrix4::identity(),
            mass_inv: Matrix4::identity(),
        }
    }

    /// The inertia `M`.
    #[must_use]
    pub const fn mass(&self) -> &Matrix4<f64> {
        &self.mass
    }

    /// `u̇ = M⁻¹ū`.
    #[must_use]
    pub fn acceleration(&self, u_bar: &Vector4<f64>) -> Vector4<f64> {
        self.mass_inv * u_bar
    }
}
