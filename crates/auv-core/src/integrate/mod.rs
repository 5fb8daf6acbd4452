//! Adaptive Dormand–Prince 5(4) integration with the semantics of scipy's
//! `solve_ivp(method="RK45")` and MATLAB's `ode45`.
//!
//! # Method
//! The explicit Runge–Kutta pair of Dormand & Prince (1980) advances the fifth-order solution
//! (local extrapolation) and estimates the local error with the embedded fourth-order one; the
//! seventh stage is the derivative at the new point and is reused as the first stage of the
//! next step (FSAL), so an accepted step costs six evaluations of the right-hand side. The
//! step size is controlled as in Hairer, Nørsett & Wanner, *Solving Ordinary Differential
//! Equations I* (2nd ed., 1993), §II.4, whose empirical rule also selects the first step. A
//! quartic interpolant (Shampine 1986) gives a continuous solution, used for `t_eval`, events
//! and [`OdeSolution`].
//!
//! The algorithm is a faithful port of scipy's `scipy/integrate/_ivp` (`rk.py`, `common.py`,
//! `base.py`, `ivp.py`): same coefficients, same controller constants (`SAFETY = 0.9`,
//! `MIN_FACTOR = 0.2`, `MAX_FACTOR = 10`, exponent `−1/5`, no growth right after a
//! rejection), same minimal step `10 · |nextafter(t) − t|`, same clamping of the last step to
//! `tf`, same event logic (Brent on the dense output, `xtol = rtol = 4ε`). The tests check
//! the number of steps, rejections and evaluations against scipy on several problems.
//!
//! # Dimension
//! Every type and driver is generic over the state dimension `D: nalgebra::Dim`, with states
//! in `OVector<f64, D>` (and the bound `DefaultAllocator: Allocator<D>`): `Const<N>` gives
//! stack-allocated `SVector<f64, N>` states and allocation-free steps, `Dyn` gives
//! `DVector<f64>` states whose length is known only at run time (the Python binding). There
//! is one implementation of the algorithm; for the same problem both take the same steps, bit
//! for bit.
//!
//! # Layout
//! * [`tableau`]: the coefficients ([`DormandPrince54`]);
//! * [`step_control`]: error norm, step-size factors, initial step;
//! * [`options`]: [`SolveOptions`] and its validation;
//! * [`solver`]: the stepper [`Rk45`];
//! * [`dense_output`]: [`DenseSegment`], [`OdeSolution`];
//! * [`events`]: [`Event`], [`Direction`], [`brentq`](events::brentq);
//! * [`solve_ivp`](mod@solve_ivp): the drivers [`solve_ivp()`], [`solve_ivp_streaming`],
//!   [`solve_ivp_observe`].
//!
//! # Differences from scipy
//! * A right-hand side returning a NaN or an infinity is an error
//!   ([`IntegrationError::NonFinite`]), even at a trial stage; scipy silently rejects such a
//!   step and retries with a smaller one. A right-hand side can also fail with a typed error
//!   ([`IntegrationError::Rhs`]).
//! * There is a step limit ([`SolveOptions::max_steps`]); an infinite `tf` (allowed, as in
//!   scipy) without a terminal event ends there with [`IntegrationError::MaxSteps`].
//! * `rtol ≤ 0` is rejected (scipy raises it to `100ε`; this crate raises only positive values
//!   below `100ε`).
//! * `Stats::naccept` counts real steps; for an empty span (`t0 = tf`) it is 0 (scipy's
//!   `len(sol.t) − 1` is 1 there).
//!
//! # References
//! * J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!   *J. Comput. Appl. Math.* 6 (1980) 19–26.
//! * E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I:
//!   Nonstiff Problems*, 2nd ed., Springer 1993, §II.4 (step-size control, starting step)
//!   and §II.6 (dense output).
//! * L. F. Shampine, "Some practical Runge–Kutta formulas", *Math. Comp.* 46 (1986) 135–150.
//! * P. Virtanen et al., "SciPy 1.0", *Nature Methods* 17 (2020) 261–272;
//!   `scipy/integrate/_ivp/rk.py`.

pub mod dense_output;
mod error;
pub mod events;
mod failed;
mod fifth_root;
pub mod options;
pub mod solve_ivp;
pub mod solver;
pub mod step_control;
pub mod tableau;

pub use dense_output::{DenseSegment, OdeSolution};
pub use error::IntegrationError;
pub use events::{Direction, Event};
pub use failed::Failed;
pub use options::{Atol, DEFAULT_MAX_STEPS, OutputTimes, Rtol, SolveOptions, Tolerance};
pub use solve_ivp::{
    KEEP_GOING_EVERY, Observer, Solution, Status, Summary, infallible, solve_ivp,
    solve_ivp_observe, solve_ivp_streaming,
};
pub use solver::{Rk45, Stats, StepStatus};
pub use tableau::{DormandPrince54, Tableau};
