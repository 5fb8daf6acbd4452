//! Building a scenario's run from its spec: the controller, the reference, the initial state,
//! the options, the disturbances and the 6-DOF plant, each value validated and an invalid one
//! reported with its key.

use nalgebra::{Vector4, Vector6};

use super::Scenario;
use super::build_remus100::Remus100Plant;
use super::error::ScenarioError;
use super::schema::{
    ControllerSpec, DisturbanceSpec, FormSpec, InitialSpec, ModelSpec, RedesignSpec,
};
use crate::Error;
use crate::controllers::{
    ApproxLinearization, ApproxLinearizationGains, Backstepping, DynamicLinearization, PdGains,
    PointStabilizerRedesign, Pole, RedesignBound, Saturation, StabilizerForm,
    TimeVaryingStabilizer, TimeVaryingStabilizerParams, TrackingRedesign, place_chained,
};
use crate::disturbance::{BandLimitedNoise, InputDisturbance};
use crate::guidance::{PathFollower, Seabed};
use crate::integrate::SolveOptions;
use crate::models::ReducedDynamics;
use crate::reference::FlatTrajectory;
use crate::simulate::SimulationOptions;
use crate::transforms::{from_chained, from_power, to_chained};

/// A controller built from its spec.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)] // built once per run; boxing buys nothing
pub(crate) enum BuiltController {
    Approx(ApproxLinearization),
    Dynamic(DynamicLinearization),
    TimeVarying(TimeVaryingStabilizer),
    TrackingRedesign(TrackingRedesign),
    PointRedesign(PointStabilizerRedesign),
    Backstepping(Backstepping),
    /// Line-of-sight guidance: flown by its own loop, without chained coordinates.
    Guidance(PathFollower, Option<Seabed>),
}

impl BuiltController {
    /// Whether the controller tracks a reference.
    const fn tracks(&self) -> bool {
        matches!(
            self,
            Self::Approx(_) | Self::Dynamic(_) | Self::TrackingRedesign(_)
        )
    }
}

/// Everything a run needs, validated.
pub(crate) struct Built {
    pub(crate) controller: BuiltController,
    pub(crate) reference: Option<Box<dyn FlatTrajectory>>,
    pub(crate) q0: Vector6<f64>,
    pub(crate) t_span: (f64, f64),
    pub(crate) options: SimulationOptions,
    pub(crate) disturbance: Option<InputDisturbance>,
    /// θ on the chained inputs (`[uncertainty.input]`).
    pub(crate) input_uncertainty: Option<InputDisturbance>,
    /// The 6-DOF plant, for `[model] kind = "remus100"`.
    pub(crate) remus100: Option<Remus100Plant>,
}

impl Built {
    /// The reference a run follows: the override's, for a scenario that has one (a point
    /// stabilizer has none and takes none), else the scenario's own.
    pub(crate) fn reference_with<'a>(
        &'a self,
        overrides: &super::RunOverrides<'a>,
    ) -> Option<&'a dyn FlatTrajectory> {
        match (overrides.reference, self.reference.as_deref()) {
            (Some(r), Some(_)) => Some(r),
            (_, own) => own,
        }
    }
}

impl Scenario {
    pub(super) fn key_error(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError::at_key(key, message, self.source.as_deref())
    }

    /// A core error while building the part at `table`, as a scenario error naming its key.
    pub(super) fn core_error(&self, table: &str, e: Error) -> ScenarioError {
        match e {
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => {
                // `velocity.x` stays dotted; a name that repeats the table is not doubled.
                let field = name
                    .strip_prefix(table)
                    .and_then(|rest| rest.strip_prefix('.'))
                    .unwrap_or(name);
                // `initial.q` with a bad `q` is the key `initial.q` itself.
                let key = if table.rsplit('.').next() == Some(field) {
                    table.to_owned()
                } else {
                    format!("{table}.{field}")
                };
                self.key_error(&key, format!("{value} is invalid: {reason}"))
            }
            other => self.key_error(table, other.to_string()),
        }
    }

    /// [`Self::core_error`] for a core angle given in degrees under the key `<name>_deg`.
    pub(super) fn degrees_error(&self, table: &str, e: Error) -> ScenarioError {
        match e {
            Error::InvalidParameter {
                name,
                value,
                reason,
            } if name.ends_with("angle") || name.ends_with("change") => self.key_error(
                &format!("{table}.{name}_deg"),
                format!("{} is invalid: {reason}", value.to_degrees()),
            ),
            other => self.core_error(table, other),
        }
    }

    pub(crate) fn build(&self) -> Result<Built, ScenarioError> {
        let s = &self.spec;
        if s.name.trim().is_empty() {
            return Err(self.key_error("name", "the scenario needs a non-empty name"));
        }
        let controller = self.build_controller(&s.controller)?;
        let dynamic = matches!(controller, BuiltController::Backstepping(_));
        let remus100 = self.build_remus100()?;
        let guided = matches!(controller, BuiltController::Guidance(..));
        self.check_guidance(guided, remus100.as_ref())?;
        if remus100.is_some() && s.uncertainty.is_some_and(|u| u.force.is_some()) {
            return Err(self.key_error(
                "uncertainty.force",
                "[uncertainty.force] is θ on the generalized force of the reduced dynamics \
                 (eq. 6.45); with [model] kind = \"remus100\" use [uncertainty.input], \
                 [disturbance] or the model's added_mass_scale and damping_scale",
            ));
        }
        if !dynamic && matches!(s.model, ModelSpec::ReducedDynamics { .. }) {
            return Err(self.key_error(
                "model",
                "the reduced dynamic model is driven by the backstepping controller only: \
                 use [controller] kind = \"backstepping\" or remove the [model] table",
            ));
        }
        if !dynamic && s.uncertainty.is_some_and(|u| u.force.is_some()) {
            return Err(self.key_error(
                "uncertainty.force",
                "a force uncertainty needs the dynamic model and the backstepping controller",
            ));
        }
        let tracks = controller.tracks();
        let reference = match (&s.reference, tracks) {
            (None, false) if guided => None,
            (Some(r), true) => Some(self.build_reference(r)?),
            (None, true) => {
                return Err(self.key_error(
                    "reference",
                    "this controller tracks a reference: add a [reference] table",
                ));
            }
            (Some(_), false) => {
                return Err(self.key_error(
                    "reference",
                    "a point stabilizer has no reference: remove the [reference] table",
                ));
            }
            (None, false) => None,
        };
        let q0 = if guided {
            self.build_guided_initial(&s.initial)?
        } else {
            self.build_initial(&s.initial)?
        };
        let t = &s.time;
        for (key, v) in [("time.start", t.start), ("time.end", t.end)] {
            if !v.is_finite() {
                return Err(self.key_error(key, format!("{v} is invalid: must be finite")));
            }
        }
        if t.end <= t.start {
            return Err(self.key_error(
                "time.end",
                format!("must be after time.start = {}", t.start),
            ));
        }
        let mut solve = SolveOptions::default()
            .rtol(s.solver.rtol)
            .atol(s.solver.atol);
        if let Some(step) = t.step {
            if !(step.is_finite() && step > 0.0) {
                return Err(self.key_error(
                    "time.step",
                    format!("{step} is invalid: must be finite and positive"),
                ));
            }
            let n = ((t.end - t.start) / step).round();
            if n > 1e8 {
                return Err(self.key_error(
                    "time.step",
                    format!("{step} gives {n} output points; at most 1e8"),
                ));
            }
        }
        if let Some(grid) = t.output_times() {
            solve = solve.output_times(grid);
        }
        if let Some(m) = s.solver.max_step {
            solve = solve.max_step(m);
        }
        if let Some(f) = s.solver.first_step {
            solve = solve.first_step(f);
        }
        if let Some(n) = s.solver.max_steps {
            solve = solve.max_steps(usize::try_from(n).unwrap_or(usize::MAX));
        }
        solve
            .validate((t.start, t.end), &Vector6::<f64>::zeros())
            .map_err(|e| self.core_error("solver", e))?;
        let margin = s.solver.singularity_margin;
        if !(margin.is_finite() && margin > 0.0 && margin < 0.5) {
            return Err(self.key_error(
                "solver.singularity_margin",
                format!("{margin} is invalid: must be in (0, 0.5)"),
            ));
        }
        let controller = self.default_speed_bounds(
            controller,
            remus100.as_ref(),
            reference.as_deref(),
            (t.start, t.end),
        )?;
        let disturbance = s
            .disturbance
            .as_ref()
            .map(|d| self.build_disturbance("disturbance", d))
            .transpose()?;
        let uncertainty = s.uncertainty.unwrap_or_default();
        let input_uncertainty = uncertainty
            .input
            .as_ref()
            .map(|d| self.build_disturbance("uncertainty.input", d))
            .transpose()?;
        Ok(Built {
            controller,
            reference,
            q0,
            t_span: (t.start, t.end),
            options: SimulationOptions {
                solve,
                singularity_margin: margin,
                interrupt: None,
            },
            disturbance,
            input_uncertainty,
            remus100,
        })
    }

    fn build_disturbance(
        &self,
        table: &str,
        d: &DisturbanceSpec,
    ) -> Result<InputDisturbance, ScenarioError> {
        // The core names its parameters `disturbance.*`; report them under this table.
        let err = |e: Error| match e {
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => {
                let field = name.strip_prefix("disturbance.").unwrap_or(name);
                self.key_error(
                    &format!("{table}.{field}"),
                    format!("{value} is invalid: {reason}"),
                )
            }
            other => self.key_error(table, other.to_string()),
        };
        let noise = d
            .random
            .map(|r| BandLimitedNoise::new(Vector4::from(r.amplitude), r.cutoff, r.seed))
            .transpose()
            .map_err(err)?;
        Ok(InputDisturbance::new(
            Vector4::from(d.bias),
            Vector4::from(d.amplitude),
            d.omega,
            Vector4::from(d.phase),
        )
        .map_err(err)?
        .with_noise(noise))
    }

    fn build_redesign(&self, key: &str, r: &RedesignSpec) -> Result<RedesignBound, ScenarioError> {
        RedesignBound::new(r.rho, r.kappa0, r.epsilon).map_err(|e| self.core_error(key, e))
    }

    fn build_stabilizer(
        &self,
        c1: f64,
        c2: f64,
        epsilon: f64,
        delta: f64,
        form: FormSpec,
    ) -> Result<TimeVaryingStabilizer, ScenarioError> {
        let err = |e| self.core_error("controller", e);
        let sat = Saturation::new(epsilon, delta).map_err(err)?;
        let form = match form {
            FormSpec::Corrected => StabilizerForm::Corrected,
            FormSpec::Printed => StabilizerForm::Printed,
        };
        let params = TimeVaryingStabilizerParams::new(c1, c2, sat, form).map_err(err)?;
        Ok(TimeVaryingStabilizer::new(params))
    }

    fn build_controller(&self, c: &ControllerSpec) -> Result<BuiltController, ScenarioError> {
        let err = |e| self.core_error("controller", e);
        Ok(match c {
            ControllerSpec::LineOfSight(g) => {
                let Some(m) = &self.spec.mission else {
                    return Err(self.key_error(
                        "mission",
                        "a line-of-sight controller follows a path: add a [mission] table",
                    ));
                };
                let path = self.build_mission(m)?;
                BuiltController::Guidance(self.build_follower(g, path)?, self.build_seabed()?)
            }
            ControllerSpec::ApproximateLinearization { poles, gains } => {
                let k = match (poles, gains) {
                    (Some(p), None) => place_chained(
                        p[0],
                        &[Pole::Real(p[1]), Pole::Real(p[2])],
                        &[Pole::Real(p[3]), Pole::Real(p[4])],
                        p[5],
                    )
                    .map_err(|e| match e {
                        Error::InvalidParameter { reason, .. } => {
                            self.key_error("controller.poles", reason)
                        }
                        other => err(other),
                    })?,
                    (None, Some(k)) => *k,
                    _ => {
                        return Err(
                            self.key_error("controller", "give exactly one of `poles` and `gains`")
                        );
                    }
                };
                let gains = ApproxLinearizationGains::new(k).map_err(|e| match e {
                    Error::InvalidParameter {
                        name,
                        value,
                        reason,
                    } => self.key_error("controller.gains", format!("{name} = {value}: {reason}")),
                    other => err(other),
                })?;
                BuiltController::Approx(ApproxLinearization::new(gains))
            }
            ControllerSpec::DynamicFeedbackLinearization {
                kv,
                kp,
                redesign,
                speed_bounds,
            } => {
                let gains = PdGains::new(kv.expand(), kp.expand()).map_err(err)?;
                let nominal = DynamicLinearization::new(gains)
                    .with_speed_bounds(self.build_speed_bounds(*speed_bounds)?);
                match redesign {
                    None => BuiltController::Dynamic(nominal),
                    Some(r) => {
                        let bound = self.build_redesign("controller.redesign", r)?;
                        BuiltController::TrackingRedesign(
                            TrackingRedesign::new(nominal, bound)
                                .map_err(|e| self.core_error("controller.redesign", e))?,
                        )
                    }
                }
            }
            ControllerSpec::TimeVaryingPointStabilization {
                c1,
                c2,
                epsilon,
                delta,
                form,
                redesign,
            } => {
                let nominal = self.build_stabilizer(*c1, *c2, *epsilon, *delta, *form)?;
                match redesign {
                    None => BuiltController::TimeVarying(nominal),
                    Some(r) => BuiltController::PointRedesign(PointStabilizerRedesign::new(
                        nominal,
                        self.build_redesign("controller.redesign", r)?,
                    )),
                }
            }
            ControllerSpec::Backstepping {
                c1,
                c2,
                epsilon,
                delta,
                k,
                initial_inputs,
                matched,
                unmatched,
            } => {
                if matches!(self.spec.model, ModelSpec::Remus100 { .. }) {
                    return Err(self.key_error(
                        "model.kind",
                        "backstepping (§5.2) drives the reduced dynamic model, not the REMUS 100 \
                         model: use [model] kind = \"reduced-dynamics\", or a chapter-4 \
                         controller (approximate-linearization, dynamic-feedback-linearization, \
                         time-varying-point-stabilization) with remus100",
                    ));
                }
                let ModelSpec::ReducedDynamics { mass } = self.spec.model else {
                    return Err(self.key_error(
                        "model",
                        "backstepping needs the dynamic model: [model] kind = \"reduced-dynamics\"",
                    ));
                };
                let mass = nalgebra::Matrix4::from_fn(|i, j| mass[i][j]);
                let dynamics =
                    ReducedDynamics::new(mass).map_err(|e| self.core_error("model", e))?;
                let stabilizer =
                    self.build_stabilizer(*c1, *c2, *epsilon, *delta, FormSpec::Corrected)?;
                let matched = matched
                    .as_ref()
                    .map(|r| self.build_redesign("controller.matched", r))
                    .transpose()?;
                let unmatched = unmatched
                    .as_ref()
                    .map(|r| self.build_redesign("controller.unmatched", r))
                    .transpose()?;
                let force = self
                    .spec
                    .uncertainty
                    .and_then(|u| u.force)
                    .map(|d| self.build_disturbance("uncertainty.force", &d))
                    .transpose()?;
                BuiltController::Backstepping(
                    Backstepping::new(stabilizer, *k, dynamics)
                        .map_err(|e| self.core_error("controller", e))?
                        .with_initial_inputs(Vector4::from(*initial_inputs))
                        .map_err(|e| self.core_error("controller", e))?
                        .with_matched(matched)
                        .with_unmatched(unmatched)
                        .with_force_disturbance(force),
                )
            }
        })
    }

    fn build_initial(&self, i: &InitialSpec) -> Result<Vector6<f64>, ScenarioError> {
        let q = match (i.q, i.chained, i.power) {
            (Some(q), None, None) => {
                let q = Vector6::from(q);
                to_chained(&q).map_err(|e| self.core_error("initial.q", e))?;
                q
            }
            (None, Some(x), None) => from_chained(&Vector6::from(x))
                .map_err(|e| self.core_error("initial.chained", e))?,
            (None, None, Some(p)) => {
                let x = from_power(&Vector6::from(p))
                    .map_err(|e| self.core_error("initial.power", e))?;
                from_chained(&x).map_err(|e| self.core_error("initial.power", e))?
            }
            _ => {
                return Err(
                    self.key_error("initial", "give exactly one of `q`, `chained` and `power`")
                );
            }
        };
        Ok(q)
    }
}
