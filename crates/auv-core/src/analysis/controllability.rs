//! Controllability tests: the Lie-algebra rank condition (book §3.2.1, eq. 3.15) and the
//! Kalman rank of the linearization about a reference trajectory (§3.2.2, eqs. 3.17–3.18).

use nalgebra::{DMatrix, SMatrix, SVector};

use super::lie_bracket::{Bracket, InputCombination, InputField, VectorField, jacobian};
use crate::models::{DriftlessSystem, check_finite};
use crate::{Error, Result};

/// Longest bracket [`lie_algebra_rank`] evaluates.
pub const MAX_BRACKET_LENGTH: usize = 4;

/// The rank of a set of vector fields evaluated at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct RankReport {
    /// Dimension `N` of the state space.
    pub dimension: usize,
    /// Rank of the accessibility distribution at the state.
    pub rank: usize,
    /// Longest bracket that was evaluated.
    pub max_length: usize,
    /// Singular values of the matrix of *all* evaluated fields, in decreasing order.
    pub singular_values: Vec<f64>,
    /// Labels of a basis of the distribution, chosen greedily, shortest brackets first
    /// (for the AUV: `g1 … g4, [g1, g3], [g1, g4]` as in eq. 3.15).
    pub basis: Vec<String>,
    /// The basis fields as columns (`N × rank`).
    pub basis_matrix: DMatrix<f64>,
    /// Singular values of [`basis_matrix`](Self::basis_matrix), in decreasing order: how far
    /// from losing rank the chosen basis is.
    pub basis_singular_values: Vec<f64>,
}

impl RankReport {
    /// Whether the Lie-algebra rank condition holds (rank = N).
    #[must_use]
    pub const fn is_full_rank(&self) -> bool {
        self.rank == self.dimension
    }
}

/// Evaluates the accessibility distribution `span{gᵢ, [gᵢ, gⱼ], [gᵢ, [gⱼ, gₖ]], …}` of a
/// driftless system at `q` with right-normed brackets up to `max_length` generators, and its
/// rank (the Lie-algebra rank condition, LARC; book eq. 3.15).
///
/// Right-normed brackets `[g_{i₁}, [g_{i₂}, … g_{iₖ}]]` span every bracket of the same length,
/// so the rank is that of the whole Lie algebra truncated at `max_length`. Derivatives are exact
/// (dual numbers). The rank counts singular values above `max(N, K)·ε·σ_max`, as
/// `numpy.linalg.matrix_rank`.
///
/// # Errors
/// The model's singularity at `q` (e.g. θ = ±π/2 for the AUV), a non-finite `q`, or
/// `max_length` outside `1..=`[`MAX_BRACKET_LENGTH`].
///
/// # Example
/// ```
/// use auv_core::analysis::lie_algebra_rank;
/// use auv_core::models::AuvKinematic;
/// use nalgebra::Vector6;
/// let report = lie_algebra_rank(&AuvKinematic, &Vector6::new(1.0, 2.0, 3.0, 0.4, 0.5, 0.6), 2)?;
/// assert_eq!(report.rank, 6);
/// assert_eq!(report.basis, ["g1", "g2", "g3", "g4", "[g1, g3]", "[g1, g4]"]);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn lie_algebra_rank<S, const N: usize, const M: usize>(
    system: &S,
    q: &SVector<f64, N>,
    max_length: usize,
) -> Result<RankReport>
where
    S: DriftlessSystem<N, M>,
{
    if !(1..=MAX_BRACKET_LENGTH).contains(&max_length) {
        return Err(Error::InvalidParameter {
            name: "max_length",
            value: max_length as f64,
            reason: "the bracket length must be between 1 and 4",
        });
    }
    system.check_state(q)?;
    let g: Vec<InputField<'_, S, M>> = (0..M).map(|i| InputField::new(system, i)).collect();
    let mut fields: Vec<(String, SVector<f64, N>)> = Vec::new();
    let mut push = |f: &dyn LabelledAt<N>| fields.push((f.label_dyn(), f.at_dyn(q)));
    for gi in &g {
        push(gi);
    }
    // Shortest brackets first, so the greedy basis below prefers them.
    if max_length >= 2 {
        for a in &g {
            for b in &g {
                push(&Bracket(*a, *b));
            }
        }
    }
    if max_length >= 3 {
        for a in &g {
            for b in &g {
                for c in &g {
                    push(&Bracket(*a, Bracket(*b, *c)));
                }
            }
        }
    }
    if max_length >= 4 {
        for a in &g {
            for b in &g {
                for c in &g {
                    for d in &g {
                        push(&Bracket(*a, Bracket(*b, Bracket(*c, *d))));
                    }
                }
            }
        }
    }
    let all = DMatrix::from_fn(N, fields.len(), |r, c| fields[c].1[r]);
    let singular_values = sorted_singular_values(&all);
    let tol = singular_values.first().copied().unwrap_or(0.0)
        * (N.max(fields.len()) as f64)
        * f64::EPSILON;
    let rank = singular_values.iter().filter(|&&s| s > tol).count();

    // Greedy basis, shortest brackets first (they come first in `fields`).
    let mut basis = Vec::new();
    let mut cols: Vec<SVector<f64, N>> = Vec::new();
    for (label, f) in &fields {
        if cols.len() == rank {
            break;
        }
        let mut trial = cols.clone();
        trial.push(*f);
        let m = DMatrix::from_fn(N, trial.len(), |r, c| trial[c][r]);
        let sv = sorted_singular_values(&m);
        if sv.last().copied().unwrap_or(0.0) > tol.max(f64::MIN_POSITIVE) {
            cols.push(*f);
            basis.push(label.clone());
        }
    }
    let basis_matrix = DMatrix::from_fn(N, cols.len(), |r, c| cols[c][r]);
    let basis_singular_values = sorted_singular_values(&basis_matrix);
    Ok(RankReport {
        dimension: N,
        rank,
        max_length,
        singular_values,
        basis,
        basis_matrix,
        basis_singular_values,
    })
}

/// Object-safe view of a vector field evaluated on `f64` (used to collect brackets of
/// different types in one list).
trait LabelledAt<const N: usize> {
    fn label_dyn(&self) -> String;
    fn at_dyn(&self, q: &SVector<f64, N>) -> SVector<f64, N>;
}

impl<const N: usize, F: VectorField<N>> LabelledAt<N> for F {
    fn label_dyn(&self) -> String {
        self.label()
    }
    fn at_dyn(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        self.at(q)
    }
}

/// The linearization `q̇ₑ = A(t) qₑ + B(t) vₑ` of `q̇ = G(q)v` about a reference `(q_d, v_d)`
/// (book eqs. 3.17–3.18): `A = Σᵢ (∂gᵢ/∂q)(q_d)·v_{d,i}`, `B = G(q_d)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization<const N: usize, const M: usize> {
    /// The state matrix `A`.
    pub a: SMatrix<f64, N, N>,
    /// The input matrix `B`.
    pub b: SMatrix<f64, N, M>,
}

impl<const N: usize, const M: usize> Linearization<N, M> {
    /// The Kalman controllability matrix `[B, AB, …, A^{N−1}B]` and its rank.
    ///
    /// For a reference with constant `A`, `B` (constant inputs along a straight line) this is
    /// the book's test after eq. (3.18); for a time-varying reference it is the frozen-time test
    /// at this instant.
    #[must_use]
    pub fn controllability(&self) -> ControllabilityReport {
        controllability(&self.a, &self.b)
    }
}

/// Linearizes a driftless system about the reference state `q_d` and input `v_d`
/// (book eqs. 3.17–3.18), with the exact Jacobian of `q ↦ G(q)·v_d`.
///
/// # Errors
/// The model's singularity at `q_d`, or non-finite `q_d`/`v_d`.
pub fn linearize<S, const N: usize, const M: usize>(
    system: &S,
    q_d: &SVector<f64, N>,
    v_d: &SVector<f64, M>,
) -> Result<Linearization<N, M>>
where
    S: DriftlessSystem<N, M>,
{
    check_finite("v_d", v_d.as_slice())?;
    let b = system.input_matrix(q_d)?;
    let a = jacobian(&InputCombination::new(system, v_d), q_d);
    Ok(Linearization { a, b })
}

/// Rank and singular values of a controllability matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllabilityReport {
    /// The Kalman matrix `[B, AB, …, A^{N−1}B]` (`N × N·M`).
    pub matrix: DMatrix<f64>,
    /// Its rank.
    pub rank: usize,
    /// Its singular values, in decreasing order.
    pub singular_values: Vec<f64>,
}

/// The Kalman controllability matrix `[B, AB, …, A^{N−1}B]` of `(A, B)` (python-control's
/// `ctrb`) with its rank and singular values.
#[must_use]
pub fn controllability<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
) -> ControllabilityReport {
    let mut matrix = DMatrix::zeros(N, N * M);
    let mut block = *b;
    for k in 0..N {
        matrix.view_mut((0, k * M), (N, M)).copy_from(&block);
        block = a * block;
    }
    let singular_values = sorted_singular_values(&matrix);
    let tol = singular_values.first().copied().unwrap_or(0.0) * ((N * M) as f64) * f64::EPSILON;
    let rank = singular_values.iter().filter(|&&s| s > tol).count();
    ControllabilityReport {
        matrix,
        rank,
        singular_values,
    }
}

fn sorted_singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    if m.ncols() == 0 {
        return Vec::new();
    }
    let mut sv: Vec<f64> = m.singular_values().iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    sv
}
