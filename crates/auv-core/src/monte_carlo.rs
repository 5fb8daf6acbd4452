//! Monte Carlo studies: many perturbed runs of one scenario, in parallel, deterministic.
//!
//! Run `i` of a study with seed `s` perturbs the scenario with random numbers that are a pure
//! function of `(s, i)` (a counter-based SplitMix64 stream, [`crate::disturbance::splitmix64`]),
//! so the results are identical whatever the number of threads and the order in which runs
//! finish. Each run streams its samples into its metrics (no samples are kept: memory per run is
//! constant), and a failing run — a singularity, an integrator failure, a perturbation that makes
//! the scenario invalid — records its typed error in its slot without stopping the others.
//!
//! What is perturbed ([`Perturbation`]):
//! * the initial configuration q₀, uniformly within `±initial_spread` per component;
//! * the reduced model's inertia `M → D M D`, `D = diag(√(1 + δᵢ))`, `δᵢ` uniform in
//!   `±mass_spread` (congruence keeps M symmetric positive definite);
//! * on the REMUS 100 model, the plant's `added_mass_scale` and `damping_scale`, each multiplied
//!   by an independent uniform factor in `[1 − hydrodynamics_spread, 1 + hydrodynamics_spread]`
//!   (the inner loop's design model stays nominal: this is model error);
//! * the seeds of every band-limited random disturbance in the scenario (a new, independent
//!   signal per run) when `reseed_disturbances` is set.

use nalgebra::{Vector4, Vector6};
use rayon::prelude::*;

use crate::disturbance::splitmix64;
use crate::geometry::so2::wrap_angle;
use crate::integrate::IntegrationError;
use crate::scenario::schema::{DisturbanceSpec, InitialSpec, ModelSpec, ScenarioSpec};
use crate::scenario::{RunOverrides, Scenario, ScenarioSample};
use crate::simulate::Interrupt;
use crate::{Error, Result};

/// What a Monte Carlo study varies from run to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Half-widths of the uniform perturbation of `q₀ = [x, y, z, φ, θ, ψ]` (m, rad).
    pub initial_spread: [f64; 6],
    /// Relative half-width of the perturbation of the reduced model's inertia (e.g. 0.2 = ±20 %).
    pub mass_spread: f64,
    /// Relative half-width of the perturbation of the REMUS 100 plant's added mass and
    /// hydrodynamic damping (e.g. 0.2: `added_mass_scale` and `damping_scale` each multiplied
    /// by an independent factor uniform in `[0.8, 1.2]`). Plant only; needs
    /// `[model] kind = "remus100"` when nonzero.
    pub hydrodynamics_spread: f64,
    /// Give every band-limited random disturbance a new seed in each run.
    pub reseed_disturbances: bool,
}

impl Default for Perturbation {
    fn default() -> Self {
        Self {
            initial_spread: [0.0; 6],
            mass_spread: 0.0,
            hydrodynamics_spread: 0.0,
            reseed_disturbances: true,
        }
    }
}

/// A Monte Carlo study: `runs` perturbed copies of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarlo {
    /// Number of runs.
    pub runs: usize,
    /// Seed of the study.
    pub seed: u64,
    /// What varies.
    pub perturbation: Perturbation,
    /// Worker threads (`None`: rayon's default, one per core).
    pub threads: Option<usize>,
}

/// The metrics of one run. The error is the configuration error `e = q − q_d` (angles wrapped;
/// `q_d = 0` for point stabilization), or for a line-of-sight run the cross- and vertical-track
/// error; the effort is that of the body inputs v (the guidance's command `[u, p, q, r]`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunMetrics {
    /// Index of the run in the study.
    pub index: usize,
    /// The perturbed initial configuration.
    pub q0: Vector6<f64>,
    /// `‖e‖` at the last sample.
    pub final_error: f64,
    /// `max ‖e‖` over the samples.
    pub max_error: f64,
    /// `∫‖e‖² dt` (trapezoidal rule on the output grid).
    pub integral_squared_error: f64,
    /// `∫‖v‖² dt` (trapezoidal rule on the output grid).
    pub control_effort: f64,
    /// Time reached.
    pub t_end: f64,
    /// Right-hand-side evaluations.
    pub nfev: usize,
    /// The run's (perturbed) model: the reduced model's inertia, or the REMUS 100 plant's
    /// `added_mass_scale` and `damping_scale` (to match failures with parameters).
    pub model: ModelSpec,
    /// Why the run failed, if it did (the metrics then cover the samples up to the failure).
    pub failure: Option<Error>,
}

impl RunMetrics {
    /// The REMUS 100 plant's `(added_mass_scale, damping_scale)` of this run, if the model is
    /// `remus100`.
    #[must_use]
    pub const fn hydrodynamic_scales(&self) -> Option<(f64, f64)> {
        match self.model {
            ModelSpec::Remus100 {
                added_mass_scale,
                damping_scale,
                ..
            } => Some((added_mass_scale, damping_scale)),
            _ => None,
        }
    }
}

/// Summary statistics of a study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Runs in the study.
    pub runs: usize,
    /// Runs that failed.
    pub failures: usize,
    /// Mean of the final error over the successful runs.
    pub mean_final_error: f64,
    /// Median of the final error over the successful runs.
    pub median_final_error: f64,
    /// 95th percentile of the final error over the successful runs.
    pub p95_final_error: f64,
    /// Largest final error over the successful runs.
    pub worst_final_error: f64,
    /// Mean of the integral of squared error over the successful runs.
    pub mean_integral_squared_error: f64,
    /// Mean control effort over the successful runs.
    pub mean_control_effort: f64,
}

/// A uniform number in `[−1, 1)` for draw `k` of run `index` of a study with `seed`.
fn draw(seed: u64, index: usize, k: u64) -> f64 {
    let h = splitmix64(seed ^ splitmix64((index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03) ^ k));
    ((h >> 11) as f64).mul_add(2.0 / (1u64 << 53) as f64, -1.0)
}

impl MonteCarlo {
    /// A study of `runs` runs with `seed`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for zero runs, zero threads, a negative or non-finite spread,
    /// or a mass or hydrodynamics spread outside `[0, 1)`.
    pub fn new(
        runs: usize,
        seed: u64,
        perturbation: Perturbation,
        threads: Option<usize>,
    ) -> Result<Self> {
        if runs == 0 {
            return Err(Error::InvalidParameter {
                name: "runs",
                value: 0.0,
                reason: "a study needs at least one run",
            });
        }
        if threads == Some(0) {
            return Err(Error::InvalidParameter {
                name: "threads",
                value: 0.0,
                reason: "at least one thread",
            });
        }
        if let Some(&value) = perturbation
            .initial_spread
            .iter()
            .find(|s| !(s.is_finite() && **s >= 0.0))
        {
            return Err(Error::InvalidParameter {
                name: "initial_spread",
                value,
                reason: "spreads must be finite and nonnegative",
            });
        }
        let m = perturbation.mass_spread;
        if !(m.is_finite() && (0.0..1.0).contains(&m)) {
            return Err(Error::InvalidParameter {
                name: "mass_spread",
                value: m,
                reason: "the relative inertia spread must lie in [0, 1)",
            });
        }
        let h = perturbation.hydrodynamics_spread;
        if !(h.is_finite() && (0.0..1.0).contains(&h)) {
            return Err(Error::InvalidParameter {
                name: "hydrodynamics_spread",
                value: h,
                reason: "the relative added-mass and damping spread must lie in [0, 1)",
            });
        }
        Ok(Self {
            runs,
            seed,
            perturbation,
            threads,
        })
    }

    /// The scenario of run `index`: `base` with its perturbations applied.
    ///
    /// # Errors
    /// The base scenario's initial state is invalid (its own validation would have caught it).
    pub fn perturbed_spec(&self, base: &Scenario, index: usize) -> Result<ScenarioSpec> {
        let mut spec = base.spec().clone();
        let p = &self.perturbation;
        let q0 = base.initial_configuration()?;
        let q =
            Vector6::from_fn(|i, _| q0[i] + p.initial_spread[i] * draw(self.seed, index, i as u64));
        spec.initial = InitialSpec {
            q: Some(q.into()),
            chained: None,
            power: None,
        };
        if let ModelSpec::ReducedDynamics { mass } = &mut spec.model {
            let d = Vector4::from_fn(|i, _| {
                (1.0 + p.mass_spread * draw(self.seed, index, 10 + i as u64)).sqrt()
            });
            for (i, row) in mass.iter_mut().enumerate() {
                for (j, m) in row.iter_mut().enumerate() {
                    *m *= d[i] * d[j];
                }
            }
        }
        if let ModelSpec::Remus100 {
            added_mass_scale,
            damping_scale,
            ..
        } = &mut spec.model
        {
            let h = p.hydrodynamics_spread;
            *added_mass_scale *= h.mul_add(draw(self.seed, index, 20), 1.0);
            *damping_scale *= h.mul_add(draw(self.seed, index, 21), 1.0);
        }
        if p.reseed_disturbances {
            let reseed = |d: &mut Option<DisturbanceSpec>, k: u64| {
                if let Some(r) = d.as_mut().and_then(|d| d.random.as_mut()) {
                    // 63 bits: a TOML integer holds it, so a perturbed scenario still writes itself out.
                    r.seed = splitmix64(self.seed ^ splitmix64(index as u64 ^ (k << 56))) >> 1;
                }
            };
            reseed(&mut spec.disturbance, 1);
            if let Some(u) = spec.uncertainty.as_mut() {
                reseed(&mut u.input, 2);
                reseed(&mut u.force, 3);
            }
        }
        Ok(spec)
    }

    /// Runs the study on `base`, returning one [`RunMetrics`] per run, in run order.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the thread pool cannot be built, or for a nonzero
    /// `hydrodynamics_spread` on a scenario whose model is not `remus100` (it would perturb
    /// nothing). Failures of single runs are in their metrics, never here.
    pub fn run(&self, base: &Scenario) -> Result<Vec<RunMetrics>> {
        self.run_with_progress(base, |_| {})
    }

    /// [`run`](Self::run), calling `on_done(&metrics)` from the worker thread as each run
    /// finishes (in completion order; e.g. to drive a progress bar).
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn run_with_progress(
        &self,
        base: &Scenario,
        on_done: impl Fn(&RunMetrics) + Sync,
    ) -> Result<Vec<RunMetrics>> {
        self.run_interruptible(base, None, on_done)
    }

    /// [`run_with_progress`](Self::run_with_progress) that `interrupt` can stop (Ctrl-C): once
    /// it asks to, the runs in progress end as [`IntegrationError::Interrupted`] and those not
    /// started yet fail with it at their start time, so the metrics of the finished runs are
    /// kept and every run says what became of it.
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn run_interruptible(
        &self,
        base: &Scenario,
        interrupt: Option<&Interrupt>,
        on_done: impl Fn(&RunMetrics) + Sync,
    ) -> Result<Vec<RunMetrics>> {
        self.run_part(base, 0..self.runs, interrupt, on_done)
    }

    /// Runs `indices` of the study only (a part of it, for a study spread over processes or
    /// machines): run `i` here is run `i` of the whole study, bit for bit, since its
    /// perturbation is a function of `(seed, i)` alone.
    ///
    /// # Errors
    /// As [`run`](Self::run), and [`Error::InvalidParameter`] (`indices`) when the range
    /// reaches past the study's runs.
    pub fn run_part(
        &self,
        base: &Scenario,
        indices: std::ops::Range<usize>,
        interrupt: Option<&Interrupt>,
        on_done: impl Fn(&RunMetrics) + Sync,
    ) -> Result<Vec<RunMetrics>> {
        if indices.end > self.runs {
            return Err(Error::InvalidParameter {
                name: "indices",
                value: indices.end as f64,
                reason: "the part must lie within the study's runs (value = its end)",
            });
        }
        if self.perturbation.hydrodynamics_spread > 0.0
            && !matches!(base.spec().model, ModelSpec::Remus100 { .. })
        {
            return Err(Error::InvalidParameter {
                name: "hydrodynamics_spread",
                value: self.perturbation.hydrodynamics_spread,
                reason: "perturbs the added mass and damping of the REMUS 100 model; this \
                         scenario's model is not [model] kind = \"remus100\"",
            });
        }
        let pool = crate::parallel::pool(self.threads)?;
        Ok(pool.install(|| {
            indices
                .into_par_iter()
                .map(|i| {
                    let m = self.run_one(base, i, interrupt);
                    on_done(&m);
                    m
                })
                .collect()
        }))
    }

    fn run_one(&self, base: &Scenario, index: usize, interrupt: Option<&Interrupt>) -> RunMetrics {
        let mut m = RunMetrics {
            index,
            q0: Vector6::from_element(f64::NAN),
            final_error: f64::NAN,
            max_error: f64::NAN,
            integral_squared_error: 0.0,
            control_effort: 0.0,
            t_end: base.spec().time.start,
            nfev: 0,
            model: base.spec().model,
            failure: None,
        };
        if interrupt.is_some_and(Interrupt::requested) {
            m.failure = Some(IntegrationError::Interrupted { t: m.t_end }.into());
            return m;
        }
        let scenario = match self
            .perturbed_spec(base, index)
            .and_then(|spec| Scenario::from_spec(spec).map_err(Error::Scenario))
        {
            Ok(s) => s,
            Err(e) => {
                m.failure = Some(e);
                return m;
            }
        };
        if let Some(q) = scenario.spec().initial.q {
            m.q0 = Vector6::from(q);
        }
        m.model = scenario.spec().model;
        let mut acc = Accumulator::default();
        let overrides = RunOverrides {
            interrupt,
            ..RunOverrides::default()
        };
        let result = scenario.run_streaming_with(&overrides, |s| acc.push(s));
        let summary = match result {
            Ok(s) => s,
            Err(f) => {
                m.failure = Some(f.error);
                f.partial
            }
        };
        m.nfev = summary.stats.nfev;
        m.t_end = summary.t;
        m.final_error = acc.last_error;
        m.max_error = acc.max_error;
        m.integral_squared_error = acc.ise;
        m.control_effort = acc.effort;
        m
    }
}

/// Streaming accumulation of the metrics.
#[derive(Debug, Clone, Copy)]
struct Accumulator {
    last: Option<(f64, f64, f64)>,
    last_error: f64,
    max_error: f64,
    ise: f64,
    effort: f64,
}

impl Default for Accumulator {
    fn default() -> Self {
        Self {
            last: None,
            last_error: f64::NAN,
            max_error: f64::NAN,
            ise: 0.0,
            effort: 0.0,
        }
    }
}

impl Accumulator {
    fn push(&mut self, s: &ScenarioSample) {
        // A line-of-sight run's error is its cross- and vertical-track error (the path has no
        // time); a tracker's `q − q_d`; a stabilizer's distance to the origin.
        let e = s.guidance.map(|g| {
            let mut e = nalgebra::Vector6::zeros();
            e[1] = g.errors.cross;
            e[2] = g.errors.vertical;
            e
        });
        let e = e.or_else(|| s.q_error()).unwrap_or_else(|| {
            let mut e = s.q;
            for i in 3..6 {
                e[i] = wrap_angle(e[i]);
            }
            e
        });
        let (e2, v2) = (e.norm_squared(), s.v.norm_squared());
        if let Some((t0, e0, v0)) = self.last {
            let dt = s.t - t0;
            self.ise += 0.5 * dt * (e0 + e2);
            self.effort += 0.5 * dt * (v0 + v2);
        }
        self.last = Some((s.t, e2, v2));
        self.last_error = e2.sqrt();
        self.max_error = self.max_error.max(e2.sqrt());
        if self.max_error.is_nan() {
            self.max_error = e2.sqrt();
        }
    }
}

/// Summary statistics of a study's metrics.
#[must_use]
pub fn summarize(metrics: &[RunMetrics]) -> Summary {
    let ok: Vec<&RunMetrics> = metrics.iter().filter(|m| m.failure.is_none()).collect();
    let mut finals: Vec<f64> = ok.iter().map(|m| m.final_error).collect();
    finals.sort_by(f64::total_cmp);
    let n = finals.len();
    let mean = |f: &dyn Fn(&RunMetrics) -> f64| {
        if n == 0 {
            f64::NAN
        } else {
            ok.iter().map(|m| f(m)).sum::<f64>() / n as f64
        }
    };
    let quantile = |q: f64| {
        if n == 0 {
            f64::NAN
        } else {
            finals[((q * (n - 1) as f64).round() as usize).min(n - 1)]
        }
    };
    Summary {
        runs: metrics.len(),
        failures: metrics.len() - n,
        mean_final_error: mean(&|m| m.final_error),
        median_final_error: quantile(0.5),
        p95_final_error: quantile(0.95),
        worst_final_error: finals.last().copied().unwrap_or(f64::NAN),
        mean_integral_squared_error: mean(&|m| m.integral_squared_error),
        mean_control_effort: mean(&|m| m.control_effort),
    }
}
