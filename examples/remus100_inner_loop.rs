//! The book's chapter-4 scenarios on the REMUS 100 6-DOF model (Prestero 2001, field-adjusted
//! set) through the computed-torque velocity loop, against the kinematic model they were
//! designed on. Prints the table of `docs/robustness.md`.
//!
//! `cargo run --release -p auv-core --example remus100_inner_loop`

use auv_core::controllers::{
    ApproxLinearization, ApproxLinearizationGains, Controller, DynamicLinearization, PdGains, Pole,
    Saturation, StabilizerForm, TimeVaryingStabilizer, TimeVaryingStabilizerParams, VelocityLoop,
    VelocityLoopGains, place_chained,
};
use auv_core::integrate::SolveOptions;
use auv_core::models::{MarineCraft, Remus100Set, remus100};
use auv_core::reference::{FlatTrajectory, Helix, Sinusoid, StraightLine};
use auv_core::scenario::Scenario;
use auv_core::scenario::schema::{ControllerSpec, FormSpec, ReferenceSpec};
use auv_core::simulate::SimulationOptions;
use auv_core::simulate_dynamic::{
    CommandFeedforward, DynamicClosedLoop, DynamicSample, DynamicSimulationOptions,
};
use nalgebra::{Vector3, Vector6};

type BoxError = Box<dyn std::error::Error>;

/// Metrics of one run.
struct Metrics {
    final_error: f64,
    max_error_second_half: f64,
    max_sideslip_deg: f64,
    max_velocity_error: f64,
    max_v: f64,
    max_w: f64,
    max_x: f64,
    max_moment: f64,
    t_end: f64,
    failure: Option<String>,
}

fn metrics<const NC: usize>(samples: &[DynamicSample<NC>], t_half: f64) -> Metrics {
    let mut m = Metrics {
        final_error: samples
            .last()
            .map_or(f64::NAN, DynamicSample::position_error),
        max_error_second_half: 0.0,
        max_sideslip_deg: 0.0,
        max_velocity_error: 0.0,
        max_v: 0.0,
        max_w: 0.0,
        max_x: 0.0,
        max_moment: 0.0,
        t_end: samples.last().map_or(f64::NAN, |s| s.t),
        failure: None,
    };
    for s in samples {
        if s.t >= t_half {
            m.max_error_second_half = m.max_error_second_half.max(s.position_error());
        }
        // β over the second half, past the start-up transient (where u may be small and the
        // point stabilizer backs up, β → ±π).
        if s.t >= t_half && s.nu[0] > 0.0 {
            m.max_sideslip_deg = m.max_sideslip_deg.max(s.sideslip.abs().to_degrees());
        }
        m.max_velocity_error = m.max_velocity_error.max(s.velocity_error().amax());
        m.max_v = m.max_v.max(s.nu[1].abs());
        m.max_w = m.max_w.max(s.nu[2].abs());
        m.max_x = m.max_x.max(s.tau[0].abs());
        m.max_moment = m
            .max_moment
            .max(Vector3::new(s.tau[3], s.tau[4], s.tau[5]).norm());
    }
    m
}

fn run_on<C: Controller<NC>, const N: usize, const NC: usize>(
    controller: &C,
    reference: Option<&dyn FlatTrajectory>,
    plant: &MarineCraft,
    q0: &Vector6<f64>,
    t_span: (f64, f64),
    options: &DynamicSimulationOptions,
) -> Result<Metrics, BoxError> {
    let inner = VelocityLoop::new(*plant, VelocityLoopGains::uniform(10.0)?)?;
    let cl = DynamicClosedLoop::<C, N, NC>::new(controller, reference, plant, &inner)?;
    let half = 0.5 * (t_span.0 + t_span.1);
    Ok(match cl.run(t_span, q0, None, options) {
        Ok(run) => metrics(&run.samples, half),
        Err(failed) => {
            let mut m = metrics(&failed.partial.samples, half);
            m.failure = Some(failed.error.to_string());
            m
        }
    })
}

fn main() -> Result<(), BoxError> {
    let measured = remus100(Remus100Set::FieldAdjusted)?;
    let mut neutral = measured;
    neutral.buoyancy = neutral.weight;
    let plants = [
        ("REMUS 100 (B − W = 7 N)", MarineCraft::new(measured)?),
        ("REMUS 100, trimmed B = W", MarineCraft::new(neutral)?),
    ];
    let names = [
        "book-4.3-approximate-linearization",
        "book-4.4-dynamic-feedback",
        "book-4.5-point-stabilization",
    ];
    println!(
        "| scenario | model | final error (m) | max error, 2nd half (m) | max β, 2nd half (°) | max \\|v\\| (m/s) | max \\|w\\| (m/s) | max \\|ν_a − v_c\\| | max \\|X\\| (N) | max \\|(K, M, N)\\| (N m) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for name in names {
        let scenario = Scenario::builtin(name)?;
        let spec = scenario.spec();
        let kinematic = scenario.run().map_err(|f| f.error)?;
        let t_span = (spec.time.start, spec.time.end);
        let half = 0.5 * (t_span.0 + t_span.1);
        let kin_final = kinematic.samples.last().map_or(f64::NAN, |s| {
            let p = s.q.fixed_rows::<3>(0);
            s.reference
                .map_or_else(|| p.norm(), |r| (p - r.q.fixed_rows::<3>(0)).norm())
        });
        let kin_max = kinematic
            .samples
            .iter()
            .filter(|s| s.t >= half)
            .map(|s| {
                let p = s.q.fixed_rows::<3>(0);
                s.reference
                    .map_or_else(|| p.norm(), |r| (p - r.q.fixed_rows::<3>(0)).norm())
            })
            .fold(0.0, f64::max);
        println!(
            "| {name} | kinematic | {kin_final:.3e} | {kin_max:.3e} | 0 | 0 | 0 | 0 | — | — |"
        );
        let q0 = kinematic.samples[0].q;
        let grid: Vec<f64> = kinematic.samples.iter().map(|s| s.t).collect();
        let options = DynamicSimulationOptions {
            simulation: SimulationOptions {
                solve: SolveOptions::default()
                    .rtol(spec.solver.rtol)
                    .atol(spec.solver.atol)
                    .t_eval(grid),
                singularity_margin: spec.solver.singularity_margin,
                ..SimulationOptions::default()
            },
            feedforward: CommandFeedforward::default(),
        };
        let reference: Option<Box<dyn FlatTrajectory>> = match spec.reference {
            None => None,
            Some(ReferenceSpec::Sinusoid {
                amplitude,
                omega,
                speed,
                origin,
            }) => Some(Box::new(Sinusoid::new(
                amplitude,
                omega,
                speed,
                Vector3::from(origin),
            )?)),
            Some(ReferenceSpec::Line { start, velocity }) => Some(Box::new(StraightLine::new(
                Vector3::from(start),
                Vector3::from(velocity),
            )?)),
            Some(ReferenceSpec::Helix {
                radius,
                omega,
                speed,
                origin,
            }) => Some(Box::new(Helix::new(
                radius,
                omega,
                speed,
                Vector3::from(origin),
            )?)),
        };
        let reference = reference.as_deref();
        for (label, plant) in &plants {
            let m = match &spec.controller {
                ControllerSpec::ApproximateLinearization { poles, gains } => {
                    let k = match (poles, gains) {
                        (Some(p), _) => place_chained(
                            p[0],
                            &[Pole::Real(p[1]), Pole::Real(p[2])],
                            &[Pole::Real(p[3]), Pole::Real(p[4])],
                            p[5],
                        )?,
                        (None, Some(k)) => *k,
                        (None, None) => return Err("no gains".into()),
                    };
                    let c = ApproxLinearization::new(ApproxLinearizationGains::new(k)?);
                    run_on::<_, 12, 0>(&c, reference, plant, &q0, t_span, &options)?
                }
                ControllerSpec::DynamicFeedbackLinearization { kv, kp, .. } => {
                    let c = DynamicLinearization::new(PdGains::new(kv.expand(), kp.expand())?);
                    run_on::<_, 14, 2>(&c, reference, plant, &q0, t_span, &options)?
                }
                ControllerSpec::TimeVaryingPointStabilization {
                    c1,
                    c2,
                    epsilon,
                    delta,
                    form,
                    ..
                } => {
                    let form = match form {
                        FormSpec::Corrected => StabilizerForm::Corrected,
                        FormSpec::Printed => StabilizerForm::Printed,
                    };
                    let sat = Saturation::new(*epsilon, *delta)?;
                    let c = TimeVaryingStabilizer::new(TimeVaryingStabilizerParams::new(
                        *c1, *c2, sat, form,
                    )?);
                    run_on::<_, 12, 0>(&c, reference, plant, &q0, t_span, &options)?
                }
                ControllerSpec::Backstepping { .. } => {
                    return Err("backstepping is not a chapter-4 scenario".into());
                }
            };
            println!(
                "| {name} | {label} | {:.3e} | {:.3e} | {:.1} | {:.3} | {:.3} | {:.1e} | {:.1} | {:.1} |",
                m.final_error,
                m.max_error_second_half,
                m.max_sideslip_deg,
                m.max_v,
                m.max_w,
                m.max_velocity_error,
                m.max_x,
                m.max_moment
            );
            if let Some(e) = m.failure {
                println!(
                    "|  | (stopped at t = {:.2}: {e}) | | | | | | | | |",
                    m.t_end
                );
            }
        }
    }
    Ok(())
}
