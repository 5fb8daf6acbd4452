//! A lawnmower survey flown by line-of-sight guidance on the actuated REMUS 100, in still water
//! and in a 0.3 m/s current, with plain, integral and adaptive LOS (docs/guidance.md).
//!
//! Run with `cargo run --release --example remus100_survey`. The survey: four 200 m lines
//! spaced 40 m at 8 m depth, U-turns of 15 m radius, flown at 1.2 m/s; the current
//! `[0.15, 0.25, 0]` m/s (0.29 m/s from the south-south-west). For each law the table gives the
//! largest cross-track error on the second half of the survey lines (the steady state), through
//! the turns (after the first line), the largest depth error after the first line, the time to
//! the end of the survey and the time the actuators spend at a limit.

use auv_core::controllers::{AllocationWeights, Allocator, RollControl, VelocityLoopGains};
use auv_core::guidance::{
    FollowerGains, LineOfSight, LosLaw, Path, PathFollower, PathLimits, Survey,
};
use auv_core::integrate::OutputTimes;
use auv_core::models::{
    ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated, remus100_actuator_limits,
};
use auv_core::simulate_dynamic::{
    DynamicSimulationOptions, GuidedClosedLoop, GuidedRun, SaturationTime,
};
use nalgebra::{Vector2, Vector3, Vector6};

const SPEED: f64 = 1.2;

fn survey() -> Result<Path, auv_core::Error> {
    Survey {
        origin: Vector2::zeros(),
        course: 0.0,
        length: 200.0,
        width: 120.0,
        spacing: 40.0,
        depth: 8.0,
        starboard: true,
    }
    .path(&PathLimits::new(15.0, 0.5)?)
}

fn fly(law: LosLaw, current: [f64; 3]) -> Result<GuidedRun, auv_core::Error> {
    let path = survey()?;
    let end = path.length() / SPEED + 60.0;
    let follower = PathFollower::new(
        path,
        LineOfSight::new(12.0, law)?,
        LineOfSight::new(8.0, LosLaw::Integral { sigma: 0.1 })?,
        SPEED,
        25f64.to_radians(),
        FollowerGains {
            heading: 0.5,
            pitch: 0.5,
            progress: 0.5,
        },
    )?;
    let (mut hull, propeller, fins) = remus100_actuated(Remus100Set::FieldAdjusted)?;
    hull.buoyancy = hull.weight;
    let hull = MarineCraft::new(hull)?.with_current(Vector3::from(current))?;
    let plant = ActuatedCraft::new(hull, propeller, fins, remus100_actuator_limits()?)?;
    let allocator = Allocator::new(plant, AllocationWeights::default(), RollControl::Passive)?;
    let gains = VelocityLoopGains::new([1.0, 2.0, 2.0, 2.0])?;
    let cl = GuidedClosedLoop::new(&follower, &plant, gains, &allocator);
    let mut options = DynamicSimulationOptions::default();
    options.simulation.solve = options
        .simulation
        .solve
        .rtol(1e-6)
        .atol(1e-9)
        .output_times(OutputTimes::uniform(0.0, end, 0.1));
    let q0 = Vector6::new(-5.0, -5.0, 5.0, 0.0, 0.0, 0.0);
    cl.run((0.0, end), &q0, None, &options).map_err(|f| f.error)
}

fn main() -> Result<(), auv_core::Error> {
    let segments = survey()?.segments().len();
    let length = survey()?.length();
    println!(
        "| current | law | lines, 2nd half: max \\|e_y\\| (m) | turns: max \\|e_y\\| (m) \
         | max \\|e_z\\| (m) | time (s) | saturated (s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (label, current) in [("—", [0.0; 3]), ("0.29 m/s", [0.15, 0.25, 0.0])] {
        for (name, law) in [
            ("LOS", LosLaw::Plain),
            ("ILOS σ = 0.5", LosLaw::Integral { sigma: 0.5 }),
            ("ALOS γ = 0.02", LosLaw::Adaptive { gamma: 0.02 }),
        ] {
            let run = fly(law, current)?;
            let first_turn = run
                .samples
                .iter()
                .find(|s| s.segment == 1)
                .map_or(0.0, |s| s.t);
            let mut lines = 0.0f64;
            for line in (4..segments).step_by(4) {
                let on: Vec<_> = run.samples.iter().filter(|s| s.segment == line).collect();
                for s in &on[on.len() / 2..] {
                    lines = lines.max(s.errors.cross.abs());
                }
            }
            let later: Vec<_> = run.samples.iter().filter(|s| s.t >= first_turn).collect();
            let turns = later
                .iter()
                .map(|s| s.errors.cross.abs())
                .fold(0.0, f64::max);
            let depth = later
                .iter()
                .map(|s| s.errors.vertical.abs())
                .fold(0.0, f64::max);
            let done = run
                .samples
                .iter()
                .find(|s| s.follower[0] >= length)
                .map_or(f64::NAN, |s| s.t);
            let mut saturated = SaturationTime::default();
            for s in &run.samples {
                saturated.push(s.t, s.actuators.saturation.any());
            }
            println!(
                "| {label} | {name} | {lines:.2} | {turns:.2} | {depth:.3} | {done:.0} | {:.1} |",
                saturated.total()
            );
        }
    }
    Ok(())
}
