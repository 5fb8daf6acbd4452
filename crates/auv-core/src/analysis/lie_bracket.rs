//! Vector fields, their exact Jacobians and Lie brackets (book eq. 3.16).
//!
//! Derivatives are computed with forward-mode dual numbers: the directional derivative
//! `Dh(q)·w` is the ε-part of `h(q + ε w)`. Brackets nest ([`Bracket`] of brackets), each level
//! of nesting adding one level of dual numbers, so brackets of any length are exact up to
//! rounding — no finite differences anywhere.

use nalgebra::{SMatrix, SVector};

use crate::models::DriftlessSystem;
use crate::scalar::{Dual, Real};

/// A smooth vector field on ℝᴺ, written once over a generic [`Real`] scalar.
pub trait VectorField<const N: usize> {
    /// The field at `q`.
    fn eval<T: Real>(&self, q: &[T; N]) -> [T; N];

    /// A label for reports, e.g. `"g1"` or `"[g1, g3]"`.
    fn label(&self) -> String;

    /// The field at `q` as a vector.
    #[must_use]
    fn at(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from(self.eval(&q.data.0[0]))
    }
}

/// The `index`-th input field gᵢ of a [`DriftlessSystem`] (0-based; labelled 1-based as in the
/// book).
#[derive(Debug)]
pub struct InputField<'a, S, const M: usize> {
    system: &'a S,
    index: usize,
}

impl<S, const M: usize> Clone for InputField<'_, S, M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S, const M: usize> Copy for InputField<'_, S, M> {}

impl<'a, S, const M: usize> InputField<'a, S, M> {
    /// The input field g_{index+1} of `system`.
    ///
    /// An `index` that is out of range for the system is reported by [`VectorField::eval`]
    /// returning the zero field; use [`InputField::try_new`] to have it checked.
    pub const fn new(system: &'a S, index: usize) -> Self {
        Self { system, index }
    }

    /// The input field with a checked index.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] when `index ≥ M`.
    pub fn try_new<const N: usize>(system: &'a S, index: usize) -> crate::Result<Self>
    where
        S: DriftlessSystem<N, M>,
    {
        if index >= M {
            return Err(crate::Error::InvalidParameter {
                name: "index",
                value: index as f64,
                reason: "the input index must be below the number of inputs",
            });
        }
        Ok(Self::new(system, index))
    }
}

impl<const N: usize, const M: usize, S: DriftlessSystem<N, M>> VectorField<N>
    for InputField<'_, S, M>
{
    fn eval<T: Real>(&self, q: &[T; N]) -> [T; N] {
        let fields = self.system.input_fields(q);
        fields.get(self.index).copied().unwrap_or([T::from(0.0); N])
    }

    fn label(&self) -> String {
        format!("g{}", self.index + 1)
    }
}

/// A linear combination `Σᵢ vᵢ gᵢ(q)` = `G(q)·v` of the input fields of a system with fixed
/// input values `v`.
#[derive(Debug)]
pub struct InputCombination<'a, S, const M: usize> {
    system: &'a S,
    v: [f64; M],
}

impl<'a, S, const M: usize> InputCombination<'a, S, M> {
    /// The field `q ↦ G(q)·v`.
    pub fn new(system: &'a S, v: &SVector<f64, M>) -> Self {
        Self {
            system,
            v: v.data.0[0],
        }
    }
}

impl<const N: usize, const M: usize, S: DriftlessSystem<N, M>> VectorField<N>
    for InputCombination<'_, S, M>
{
    fn eval<T: Real>(&self, q: &[T; N]) -> [T; N] {
        let fields = self.system.input_fields(q);
        std::array::from_fn(|r| {
            fields
                .iter()
                .zip(self.v)
                .fold(T::from(0.0), |acc, (g, vi)| acc + g[r] * vi)
        })
    }

    fn label(&self) -> String {
        format!("G(q)·{:?}", self.v)
    }
}

/// The Lie bracket `[f, g] = (∂g/∂q)·f − (∂f/∂q)·g` (book eq. 3.16), itself a vector field.
///
/// # Example
/// The unicycle's bracket `[g₁, g₂] = [sin θ, −cos θ, 0]` is the sideways direction the wheel
/// cannot move in directly:
/// ```
/// use auv_core::analysis::{Bracket, InputField, VectorField};
/// use auv_core::models::Unicycle;
/// use nalgebra::Vector3;
/// let b = Bracket(InputField::new(&Unicycle, 0), InputField::new(&Unicycle, 1));
/// let theta = 0.3_f64;
/// let v = b.at(&Vector3::new(1.0, 2.0, theta));
/// assert!((v - Vector3::new(theta.sin(), -theta.cos(), 0.0)).norm() < 1e-15);
/// assert_eq!(b.label(), "[g1, g2]");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Bracket<A, B>(pub A, pub B);

impl<const N: usize, A: VectorField<N>, B: VectorField<N>> VectorField<N> for Bracket<A, B> {
    fn eval<T: Real>(&self, q: &[T; N]) -> [T; N] {
        let fa = self.0.eval(q);
        let fb = self.1.eval(q);
        let db_fa = directional_derivative(&self.1, q, &fa);
        let da_fb = directional_derivative(&self.0, q, &fb);
        std::array::from_fn(|i| db_fa[i] - da_fb[i])
    }

    fn label(&self) -> String {
        format!("[{}, {}]", self.0.label(), self.1.label())
    }
}

/// The directional derivative `(∂f/∂q)(q)·w`, exact (one dual-number evaluation).
pub fn directional_derivative<const N: usize, T: Real, F: VectorField<N> + ?Sized>(
    f: &F,
    q: &[T; N],
    w: &[T; N],
) -> [T; N] {
    let qd: [Dual<T>; N] = std::array::from_fn(|i| Dual::new(q[i], w[i]));
    let out = f.eval(&qd);
    std::array::from_fn(|i| out[i].eps)
}

/// The Jacobian `∂f/∂q` at `q`, exact (N dual-number evaluations).
#[must_use]
pub fn jacobian<const N: usize, F: VectorField<N> + ?Sized>(
    f: &F,
    q: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let q = q.data.0[0];
    let mut jac = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let mut e = [0.0; N];
        e[j] = 1.0;
        let col = directional_derivative(f, &q, &e);
        for (i, c) in col.iter().enumerate() {
            jac[(i, j)] = *c;
        }
    }
    jac
}
