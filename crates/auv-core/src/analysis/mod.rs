//! Nonlinear controllability analysis (book §3.2): Lie brackets, the Lie-algebra rank
//! condition and linearization about a reference trajectory.
