//! [`ActuatedClosedLoop`]: a kinematic controller on a craft driven by its propeller and fins,
//! the velocity loop's demand allocated to shaft-speed and fin-angle commands within their
//! limits.

use nalgebra::{SVector, Vector4, Vector6};

use super::command::{Command, Commander};
use super::driven::{Driven, run_collecting};
use super::{CommandFeedforward, DynamicRun, DynamicSample, DynamicSimulationOptions};
use crate::controllers::{
    ActuatorSaturation, Allocation, Allocator, Controller, VelocityLoopGains,
};
use crate::disturbance::InputDisturbance;
use crate::models::{ACTUATED_STATE, ActuatedCraft, ActuatorCommand, FIN, SHAFT};
use crate::reference::FlatTrajectory;
use crate::simulate::RunSummary;
use crate::transforms::chained_form::to_chained;
use crate::{Failed, Result};

/// The actuators of an [`ActuatedClosedLoop`] at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorSample {
    /// Shaft speed `n` (rev/s).
    pub shaft_speed: f64,
    /// Applied fin angles `δ` (rad): upper and lower rudder, port and starboard stern plane.
    pub fins: [f64; 4],
    /// The commands the allocation gives the actuators.
    pub command: ActuatorCommand,
    /// The velocity loop's wanted force on the actuated rows `[X, K, M, N]` (N, N m), as an
    /// equivalent force (see [`crate::controllers::Allocator`]).
    pub tau_wanted: Vector4<f64>,
    /// The force the actuators give in their present state, on the same rows and terms.
    pub tau_achieved: Vector4<f64>,
    /// Which actuators are at a limit: the allocation's bounds and the fins' rate limit.
    pub saturation: ActuatorSaturation,
}

/// The time (s) the actuators spend at a limit, accumulated one sample at a time: the sum of
/// the output intervals that start at a saturated sample. As fine as the output grid.
///
/// ```
/// use auv_core::simulate_dynamic::SaturationTime;
/// let mut time = SaturationTime::default();
/// for (t, saturated) in [(0.0, true), (0.5, true), (1.0, false), (1.5, true)] {
///     time.push(t, saturated);
/// }
/// assert_eq!(time.total(), 1.0); // [0, 0.5] and [0.5, 1]; the last sample opens no interval
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SaturationTime {
    total: f64,
    /// The previous sample's time, if it was saturated.
    open: Option<f64>,
}

impl SaturationTime {
    /// Adds the sample at `t`, saturated or not.
    pub fn push(&mut self, t: f64, saturated: bool) {
        if let Some(t0) = self.open {
            self.total += t - t0;
        }
        self.open = saturated.then_some(t);
    }

    /// The time so far (s).
    #[must_use]
    pub const fn total(&self) -> f64 {
        self.total
    }
}

/// The initial state `[q₀; ν₀; n₀; 0; extra]` of a loop on the actuated craft: the fins
/// centred, the shaft at its trim speed (see [`trim_shaft_speed`]), then the loop's own states.
pub(super) fn initial_actuated_state<const N: usize>(
    allocator: &Allocator,
    q0: &Vector6<f64>,
    nu0: &Vector6<f64>,
    extra: &[f64],
) -> SVector<f64, N> {
    let n0 = trim_shaft_speed(allocator, q0, nu0);
    SVector::from_fn(|i, _| match i {
        0..6 => q0[i],
        6..12 => nu0[i - 6],
        SHAFT => n0,
        FIN..ACTUATED_STATE => 0.0,
        _ => extra[i - ACTUATED_STATE],
    })
}

/// The shaft speed whose thrust balances the surge force on the allocator's design model at
/// the pose `q0` and body velocity `nu0`, within the shaft limit: trim at the initial speed.
fn trim_shaft_speed(allocator: &Allocator, q0: &Vector6<f64>, nu0: &Vector6<f64>) -> f64 {
    let design = allocator.design();
    let drag = design.hull().generalized_forces(q0, nu0)[0]
        + design.actuator_force(q0, nu0, 0.0, &[0.0; 4])[0];
    let u_r = design.hull().relative_velocity(q0, nu0)[0];
    design
        .propeller()
        .shaft_speed_for(-drag, u_r, design.limits().shaft_speed)
}

/// The actuators at the craft state `craft` (`[η; ν; n; δ]`), given the allocation there and
/// the force the actuators give: the saturation flags with the fins' rate limit added.
pub(super) fn actuator_sample(
    plant: &ActuatedCraft,
    allocator: &Allocator,
    craft: &SVector<f64, ACTUATED_STATE>,
    allocation: &Allocation,
    tau: &Vector6<f64>,
) -> ActuatorSample {
    let limits = plant.limits();
    let mut saturation = allocation.saturation;
    saturation.fin_rate = std::array::from_fn(|i| {
        limits.fin_rate_limited(craft[FIN + i], allocation.command.fins[i])
    });
    ActuatorSample {
        shaft_speed: craft[SHAFT],
        fins: plant.applied_fins(craft),
        command: allocation.command,
        tau_wanted: allocation.wanted,
        tau_achieved: allocator.equivalent_force(tau),
        saturation,
    }
}

/// A kinematic controller driving a craft through its propeller and four fins.
///
/// The state is `s = [η; ν; n; δ₁ … δ₄; ζ]`, `N = 17 + NC` (checked at compile time). At every
/// evaluation the kinematic controller gives the command `v_c` and its derivative along the
/// motion as for [`DynamicClosedLoop`](super::DynamicClosedLoop); the velocity loop's gains
/// turn them into the demanded accelerations `a_d = v̇_c + K(v_c − ν_a)` of `[u, p, q, r]`;
/// the [`Allocator`] turns those into shaft-speed and fin-angle commands within the limits; and
/// the plant ([`ActuatedCraft::derivative`]) moves with the force its actuators give in their
/// present state, behind their lags and rate limits.
///
/// The allocator holds its own design model, which may differ from the plant (model error).
/// There is no integrator in the velocity loop or the allocation, so saturation winds nothing
/// up there; the kinematic controller's compensator `ζ` (if any) is integrated as its law
/// says. For dynamic feedback linearization, bound it with
/// [`DynamicLinearization::with_speed_bounds`](crate::controllers::DynamicLinearization::with_speed_bounds)
/// (scenarios on the actuated REMUS 100 do so by default, [`crate::controllers::SpeedBounds`]).
///
/// # Example
/// ```
/// use auv_core::controllers::{AllocationWeights, Allocator, ApproxLinearization,
///     ApproxLinearizationGains, RollControl, VelocityLoopGains};
/// use auv_core::models::{ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated,
///     remus100_actuator_limits};
/// use auv_core::reference::StraightLine;
/// use auv_core::simulate_dynamic::{ActuatedClosedLoop, DynamicSimulationOptions};
/// use nalgebra::{Vector3, Vector6};
/// let (hull, propeller, fins) = remus100_actuated(Remus100Set::FieldAdjusted)?;
/// let craft = ActuatedCraft::new(MarineCraft::new(hull)?, propeller, fins,
///     remus100_actuator_limits()?)?;
/// let allocator = Allocator::new(craft, AllocationWeights::default(), RollControl::Passive)?;
/// // A line at 1.2 m/s, within the propeller's reach (1500 rpm gives 1.54 m/s).
/// let line = StraightLine::new(Vector3::new(0.0, 0.0, 5.0), Vector3::new(1.2, 0.0, 0.0))?;
/// let outer = ApproxLinearization::new(ApproxLinearizationGains::new([0.3, 0.6, 0.6, 0.6, 0.6, 0.3])?);
/// let gains = VelocityLoopGains::new([1.0, 2.0, 2.0, 2.0])?;
/// let cl = ActuatedClosedLoop::<_, 17, 0>::new(&outer, Some(&line), &craft, gains, &allocator)?;
/// let q0 = Vector6::new(0.0, 1.0, 5.0, 0.0, 0.0, 0.0);
/// let run = cl.run((0.0, 40.0), &q0, None, &DynamicSimulationOptions::default())
///     .map_err(|f| f.error)?;
/// let last = run.samples.last().unwrap();
/// let fins = last.actuators.unwrap().fins;
/// assert!(fins.iter().all(|d| d.abs() <= 13.6_f64.to_radians()));
/// assert!(last.position_error() < 0.2 * run.samples[0].position_error());
/// assert!(!last.actuators.unwrap().saturation.any());
/// # Ok::<(), auv_core::Error>(())
/// ```
pub struct ActuatedClosedLoop<'a, C, const N: usize, const NC: usize> {
    commander: Commander<'a, C, NC>,
    plant: &'a ActuatedCraft,
    gains: VelocityLoopGains,
    allocator: &'a Allocator,
}

/// Everything at one `(t, s)`.
struct Evaluation<const N: usize, const NC: usize> {
    command: Command<NC>,
    allocation: Allocation,
    tau: Vector6<f64>,
    s_dot: SVector<f64, N>,
}

impl<'a, C: Controller<NC>, const N: usize, const NC: usize> ActuatedClosedLoop<'a, C, N, NC> {
    const DIMENSIONS_MATCH: () = assert!(
        N == ACTUATED_STATE + NC,
        "actuated closed-loop state is [η; ν; n; δ; ζ]"
    );

    /// The loop of the kinematic `controller` tracking `reference` (or stabilizing, with
    /// `None`) on `plant`, with the velocity-loop gains `gains` and the allocation `allocator`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] when a tracking controller gets no reference.
    pub fn new(
        controller: &'a C,
        reference: Option<&'a dyn FlatTrajectory>,
        plant: &'a ActuatedCraft,
        gains: VelocityLoopGains,
        allocator: &'a Allocator,
    ) -> Result<Self> {
        let () = Self::DIMENSIONS_MATCH;
        Ok(Self {
            commander: Commander::new(controller, reference)?,
            plant,
            gains,
            allocator,
        })
    }

    /// The same loop with an additive disturbance `d(t)` on the body inputs, as
    /// [`DynamicClosedLoop::with_disturbance`](super::DynamicClosedLoop::with_disturbance).
    #[must_use]
    pub const fn with_disturbance(mut self, disturbance: Option<InputDisturbance>) -> Self {
        self.commander.disturbance = disturbance;
        self
    }

    fn craft_state(s: &SVector<f64, N>) -> SVector<f64, ACTUATED_STATE> {
        SVector::from_fn(|i, _| s[i])
    }

    fn evaluate(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        feedforward: CommandFeedforward,
    ) -> Result<Evaluation<N, NC>> {
        let q = s.fixed_rows::<6>(0).into_owned();
        let nu = s.fixed_rows::<6>(6).into_owned();
        let zeta = SVector::<f64, NC>::from_fn(|i, _| s[ACTUATED_STATE + i]);
        let command = self.commander.command(t, &q, &zeta)?;
        let plant_state = SVector::<f64, 12>::from_fn(|i, _| s[i]);
        // η̇ = J(η)ν does not depend on the force: the derivative under τ = 0 gives it.
        let q_dot = self
            .plant
            .hull()
            .derivative(&plant_state, &Vector6::zeros())?
            .fixed_rows::<6>(0)
            .into_owned();
        let v_c_dot =
            self.commander
                .command_rate(t, &q, &q_dot, &zeta, &command.zeta_dot, feedforward)?;
        let a_d = self
            .gains
            .demanded_acceleration(&nu, &command.target, &v_c_dot);
        let craft_state = Self::craft_state(s);
        let fins = self.plant.applied_fins(&craft_state);
        let allocation = self.allocator.allocate(&q, &nu, s[SHAFT], &fins, &a_d)?;
        let (d, tau) = self.plant.derivative(&craft_state, &allocation.command)?;
        let s_dot = SVector::from_fn(|i, _| {
            if i < ACTUATED_STATE {
                d[i]
            } else {
                command.zeta_dot[i - ACTUATED_STATE]
            }
        });
        Ok(Evaluation {
            command,
            allocation,
            tau,
            s_dot,
        })
    }

    /// The initial state `[q₀; ν₀; n₀; 0; ζ₀]` at `t0`: `ν₀` if given, else straight flight
    /// at the commanded surge speed `[v_c,u(t₀), 0, 0, 0, 0, 0]`; the fins centred; and the
    /// shaft at the speed whose thrust balances the surge force on the design model at `ν₀`
    /// (trim at the initial speed, within the shaft limit).
    ///
    /// # Errors
    /// A singular `q₀`, reference or compensator at `t0`; a non-finite `nu0`.
    pub fn initial_state(
        &self,
        t0: f64,
        q0: &Vector6<f64>,
        nu0: Option<&Vector6<f64>>,
    ) -> Result<SVector<f64, N>> {
        let (zeta0, commanded) = self.commander.start(t0, q0, nu0)?;
        // Without `nu0`, straight flight at the commanded surge speed: the angular rates the law
        // asks for at once (tens of degrees a second to take up an offset) are the fins' to build.
        let nu0 = match nu0 {
            Some(nu) => *nu,
            None => Vector6::new(commanded[0], 0.0, 0.0, 0.0, 0.0, 0.0),
        };
        Ok(initial_actuated_state(
            self.allocator,
            q0,
            &nu0,
            zeta0.as_slice(),
        ))
    }

    /// The closed loop at `(t, s)`: every recorded quantity.
    ///
    /// # Errors
    /// A singular state, reference or controller.
    pub fn sample(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        feedforward: CommandFeedforward,
    ) -> Result<DynamicSample<NC>> {
        let q = s.fixed_rows::<6>(0).into_owned();
        let nu = s.fixed_rows::<6>(6).into_owned();
        let x = to_chained(&q)?;
        let e = self.evaluate(t, s, feedforward)?;
        let actuators = actuator_sample(
            self.plant,
            self.allocator,
            &Self::craft_state(s),
            &e.allocation,
            &e.tau,
        );
        Ok(DynamicSample {
            t,
            q,
            nu,
            v_c: e.command.v_c,
            tau: e.tau,
            x,
            u: e.command.u,
            zeta: SVector::from_fn(|i, _| s[ACTUATED_STATE + i]),
            reference: e.command.reference,
            sideslip: nu[1].atan2(nu[0]),
            angle_of_attack: nu[2].atan2(nu[0]),
            actuators: Some(actuators),
        })
    }

    /// The right-hand side `ṡ = [J(η)ν; M⁻¹(τ_act + n(η, ν)); ṅ; δ̇; ζ̇]`.
    ///
    /// # Errors
    /// A singular reference, controller or attitude.
    pub fn rhs(
        &self,
        t: f64,
        s: &SVector<f64, N>,
        feedforward: CommandFeedforward,
    ) -> Result<SVector<f64, N>> {
        self.evaluate(t, s, feedforward).map(|e| e.s_dot)
    }

    /// Runs the closed loop from pose `q0` (and body velocity `nu0`, see
    /// [`initial_state`](Self::initial_state)) over `t_span`, handing each sample to
    /// `on_sample` as it is computed.
    ///
    /// # Errors
    /// On invalid options, a singularity or an integrator failure, the error with the partial
    /// summary; every sample up to the failure has been delivered.
    #[allow(clippy::result_large_err)]
    pub fn run_streaming(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        nu0: Option<&Vector6<f64>>,
        options: &DynamicSimulationOptions,
        on_sample: impl FnMut(&DynamicSample<NC>),
    ) -> Result<RunSummary, Failed<RunSummary>> {
        Driven::<C, _, _>::new(
            self.commander.reference,
            ACTUATED_STATE,
            options.feedforward,
            |t, s: &SVector<f64, N>, ff| self.rhs(t, s, ff),
            |t, s: &SVector<f64, N>, ff| self.sample(t, s, ff),
        )
        .run(
            t_span,
            options,
            || self.initial_state(t_span.0, q0, nu0),
            on_sample,
        )
    }

    /// Runs the closed loop and collects every sample.
    ///
    /// # Errors
    /// As [`run_streaming`](Self::run_streaming), with the partial [`DynamicRun`].
    #[allow(clippy::result_large_err)]
    pub fn run(
        &self,
        t_span: (f64, f64),
        q0: &Vector6<f64>,
        nu0: Option<&Vector6<f64>>,
        options: &DynamicSimulationOptions,
    ) -> Result<DynamicRun<NC>, Failed<DynamicRun<NC>>> {
        run_collecting(options, |on_sample| {
            self.run_streaming(t_span, q0, nu0, options, on_sample)
        })
    }
}
