//! The Butcher tableau of the Dormand–Prince 5(4) pair, with its dense-output matrix.
//!
//! The coefficients are those of Dormand & Prince (1980), written exactly as in scipy's
//! `scipy/integrate/_ivp/rk.py` (class `RK45`), so that the integrator reproduces scipy's
//! step sequence. The extended weights `E` are those of the embedded fourth-order formula minus
//! those of the fifth-order one, over the seven stages (the seventh stage is the derivative at
//! the new point, which the FSAL property gives for free). The dense-output matrix `P` is
//! Shampine's (1986) quartic interpolant with the optimal `c₆` as in scipy.
//!
//! References:
//! * J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!   *J. Comput. Appl. Math.* 6 (1), 19–26, 1980.
//! * L. F. Shampine, "Some practical Runge–Kutta formulas", *Math. Comp.* 46 (173), 135–150,
//!   1986.

/// An explicit Runge–Kutta pair with an embedded error estimator and a dense output, in the
/// notation of Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4, and of scipy.
///
/// The array sizes are fixed by the constants, so a tableau is described by a type with
/// associated constants; the integrator uses [`DormandPrince54`].
pub trait Tableau {
    /// Number of stages of the main method (the FSAL stage excluded).
    const N_STAGES: usize;
    /// Order of the propagated (main) formula.
    const ORDER: usize;
    /// Order of the embedded formula used for the error estimate; the step-size exponent is
    /// `-1 / (ERROR_ORDER + 1)`.
    const ERROR_ORDER: usize;
}

/// The Dormand–Prince 5(4) pair ("DOPRI5", MATLAB's `ode45`, scipy's `RK45`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DormandPrince54;

impl Tableau for DormandPrince54 {
    const N_STAGES: usize = 6;
    const ORDER: usize = 5;
    const ERROR_ORDER: usize = 4;
}

impl DormandPrince54 {
    /// Nodes `c_i`: stage `i` is evaluated at `t + c_i h`.
    pub const C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];

    /// Runge–Kutta matrix `a_ij` (strictly lower triangular; row `i` combines stages `0..i`).
    pub const A: [[f64; 5]; 6] = [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
        ],
    ];

    /// Weights `b_i` of the fifth-order formula that is propagated (local extrapolation).
    pub const B: [f64; 6] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ];

    /// Error weights over the seven stages: `ŷ − y = h Σ E_i k_i`, where `ŷ` is the embedded
    /// fourth-order solution (the seventh stage is `f(t + h, y_new)`).
    pub const E: [f64; 7] = [
        -71.0 / 57600.0,
        0.0,
        71.0 / 16695.0,
        -71.0 / 1920.0,
        17253.0 / 339200.0,
        -22.0 / 525.0,
        1.0 / 40.0,
    ];

    /// Dense-output matrix: with `Q = K P` (K the 7 stages as columns) and `x = (t − t_old)/h`,
    /// `y(t) ≈ y_old + h Q [x, x², x³, x⁴]ᵀ` (Shampine 1986, optimal `c₆`, as in scipy).
    pub const P: [[f64; 4]; 7] = [
        [
            1.0,
            -8048581381.0 / 2820520608.0,
            8663915743.0 / 2820520608.0,
            -12715105075.0 / 11282082432.0,
        ],
        [0.0, 0.0, 0.0, 0.0],
        [
            0.0,
            131558114200.0 / 32700410799.0,
            -68118460800.0 / 10900136933.0,
            87487479700.0 / 32700410799.0,
        ],
        [
            0.0,
            -1754552775.0 / 470086768.0,
            14199869525.0 / 1410260304.0,
            -10690763975.0 / 1880347072.0,
        ],
        [
            0.0,
            127303824393.0 / 49829197408.0,
            -318862633887.0 / 49829197408.0,
            701980252875.0 / 199316789632.0,
        ],
        [
            0.0,
            -282668133.0 / 205662961.0,
            2019193451.0 / 616988883.0,
            -1453857185.0 / 822651844.0,
        ],
        [
            0.0,
            40617522.0 / 29380423.0,
            -110615467.0 / 29380423.0,
            69997945.0 / 29380423.0,
        ],
    ];
}

#[cfg(test)]
mod tests {
    use super::{DormandPrince54 as Dp, Tableau};

    /// Weights of the embedded fourth-order formula over the seven stages, `b̂ = b + E`.
    fn b_hat() -> [f64; 7] {
        let mut b = [0.0; 7];
        for (i, bi) in b.iter_mut().enumerate() {
            *bi = Dp::B.get(i).copied().unwrap_or(0.0) + Dp::E[i];
        }
        b
    }

    fn c7() -> [f64; 7] {
        let mut c = [1.0; 7];
        c[..6].copy_from_slice(&Dp::C);
        c
    }

    #[test]
    fn weights_sum_to_one() {
        assert!((Dp::B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((b_hat().iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(Dp::E.iter().sum::<f64>().abs() < 1e-16);
    }

    #[test]
    fn row_sums_of_a_equal_c() {
        for (row, c) in Dp::A.iter().zip(Dp::C) {
            assert!(
                (row.iter().sum::<f64>() - c).abs() < 1e-14,
                "{row:?} vs {c}"
            );
        }
    }

    #[test]
    fn fsal_last_row_of_a_is_b() {
        // Stage 7 is evaluated at (t + h, y + h Σ b_j k_j), i.e. at the new point: a_7j = b_j.
        // The stored A has six rows; the seventh row is implicit, so check that the dense
        // output at x = 1 and the weights agree, and that c₆ = 1.
        assert_eq!(Dp::C[5], 1.0);
        for (j, &b) in Dp::B.iter().enumerate() {
            let p_at_1: f64 = Dp::P[j].iter().sum();
            assert!((p_at_1 - b).abs() < 1e-14, "stage {j}: {p_at_1} vs {b}");
        }
        let p7: f64 = Dp::P[6].iter().sum();
        assert!(p7.abs() < 1e-14);
    }

    #[test]
    fn order_conditions_quadrature() {
        // Σ b_i c_i^k = 1/(k+1) for k < ORDER, and for the embedded formula k < ERROR_ORDER.
        let c = c7();
        for k in 0..Dp::ORDER {
            let s: f64 = Dp::B.iter().zip(c).map(|(b, c)| b * c.powi(k as i32)).sum();
            assert!((s - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "b, k = {k}");
        }
        let bh = b_hat();
        for k in 0..Dp::ERROR_ORDER {
            let s: f64 = bh.iter().zip(c).map(|(b, c)| b * c.powi(k as i32)).sum();
            assert!((s - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "b̂, k = {k}");
        }
        // The embedded formula really differs at order 5 (otherwise E would be useless).
        let s: f64 = bh.iter().zip(c).map(|(b, c)| b * c.powi(4)).sum();
        assert!((s - 0.2).abs() > 1e-6);
        assert_eq!(Dp::N_STAGES, Dp::B.len());
    }

    #[test]
    fn order_condition_b_a_c() {
        // Σ b_i a_ij c_j = 1/6 (third-order tree).
        let mut s = 0.0;
        for (i, row) in Dp::A.iter().enumerate() {
            for (j, a) in row.iter().enumerate() {
                s += Dp::B[i] * a * Dp::C[j];
            }
        }
        assert!((s - 1.0 / 6.0).abs() < 1e-14);
    }
}
