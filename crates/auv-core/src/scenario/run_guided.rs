//! A line-of-sight scenario run: the [`GuidedClosedLoop`] of its `[mission]` and
//! `[controller] kind = "line-of-sight"`, each sample as a [`ScenarioSample`].

use nalgebra::{SVector, Vector4, Vector6};

use super::build::Built;
use super::build_remus100::Remus100Plant;
use super::run::{DynamicState, MAX_COMPENSATOR, ScenarioSample};
use crate::guidance::{PathErrors, PathFollower, Seabed};
use crate::simulate::{RunSummary, Sample, failed};
use crate::simulate_dynamic::{
    CommandFeedforward, DynamicSimulationOptions, GuidedClosedLoop, GuidedSample,
};
use crate::{Error, Failed};

/// The path following at one sample of a line-of-sight run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceState {
    /// The virtual target's arc length along the path (m).
    pub s: f64,
    /// The active leg: the index of the path's segment holding the target.
    pub segment: usize,
    /// The track errors relative to the target (along, cross, vertical; m).
    pub errors: PathErrors,
    /// The desired heading `ψ_d` (rad).
    pub heading: f64,
    /// The desired pitch `θ_d` (rad).
    pub pitch: f64,
    /// The horizontal and vertical laws' states (`e_i` or `β̂`; 0 for plain LOS).
    pub law_states: [f64; 2],
    /// The altitude above the `[seabed]` (m), if the scenario has one.
    pub altitude: Option<f64>,
}

fn scenario_sample(s: &GuidedSample) -> ScenarioSample {
    let nan4 = Vector4::repeat(f64::NAN);
    ScenarioSample {
        base: Sample {
            t: s.t,
            q: s.q,
            v: s.v_c,
            x: Vector6::repeat(f64::NAN),
            u: nan4,
            zeta: SVector::<f64, MAX_COMPENSATOR>::from_fn(
                |i, _| {
                    if i < 3 { s.follower[i] } else { 0.0 }
                },
            ),
            reference: None,
        },
        dynamics: Some(DynamicState {
            nu: s.nu,
            tau: s.tau,
            sideslip: s.nu[1].atan2(s.nu[0]),
            angle_of_attack: s.nu[2].atan2(s.nu[0]),
            actuators: Some(s.actuators),
        }),
        guidance: Some(GuidanceState {
            s: s.follower[0],
            segment: s.segment,
            errors: s.errors,
            heading: s.heading,
            pitch: s.pitch,
            law_states: [s.follower[1], s.follower[2]],
            altitude: s.altitude,
        }),
    }
}

/// Runs `follower` on the scenario's actuated plant.
#[allow(clippy::result_large_err)]
pub(super) fn run_guided(
    follower: &PathFollower,
    seabed: Option<Seabed>,
    built: &Built,
    on_sample: &mut impl FnMut(&ScenarioSample),
) -> Result<RunSummary, Failed<RunSummary>> {
    let Some(Remus100Plant::Actuated {
        plant,
        allocator,
        gains,
    }) = &built.remus100
    else {
        // The scenario's validation requires the actuated model.
        return failed(
            RunSummary::start(built.t_span.0),
            Error::InvalidParameter {
                name: "model",
                value: f64::NAN,
                reason: "line-of-sight guidance needs the actuated REMUS 100",
            },
        );
    };
    let mut cl = GuidedClosedLoop::new(follower, plant, *gains, allocator);
    if let Some(seabed) = seabed {
        cl = cl.with_seabed(seabed);
    }
    let options = DynamicSimulationOptions {
        simulation: built.options.clone(),
        feedforward: CommandFeedforward::default(),
    };
    cl.run_streaming(built.t_span, &built.q0, None, &options, |s| {
        on_sample(&scenario_sample(s));
    })
}
