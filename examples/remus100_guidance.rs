//! Line-of-sight guidance on the actuated REMUS 100, and the book's trackers on the same path
//! (docs/guidance.md).
//!
//! Run with `cargo run --release --example remus100_guidance`. Two tables:
//!
//! 1. a lawnmower survey (four 200 m lines spaced 40 m at 8 m depth, U-turns of 15 m radius)
//!    flown by plain, integral and adaptive LOS, in still water and in the current
//!    `[0.15, 0.25, 0]` m/s (0.29 m/s from the south-south-west): the largest cross-track error
//!    on the second half of the lines and through the turns, the largest depth error after the
//!    first line, the time to the end of the survey, the time at an actuator limit;
//! 2. a transit (five waypoints, turns of 39° on 20 m fillets, 5 m to 10 m depth, course within
//!    ±40° of north, so the chained trackers can fly it) flown by the three LOS laws and by
//!    approximate linearization (§4.3) and dynamic feedback linearization (§4.4) tracking the
//!    same path flown in time (`[reference] kind = "waypoints"`), in the same two waters: the
//!    largest cross-track and depth errors from the first minute to the end of the path, the
//!    time to the end, the RMS fin angle and the time at an actuator limit.
//!
//! All at 1.2 m/s, starting 5 m off the path.

use auv_core::controllers::{AllocationWeights, Allocator, RollControl, VelocityLoopGains};
use auv_core::guidance::{
    FollowerGains, Level, LineOfSight, LosLaw, Path, PathFollower, PathLimits, Survey,
};
use auv_core::integrate::OutputTimes;
use auv_core::models::{
    ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated, remus100_actuator_limits,
};
use auv_core::scenario::Scenario;
use auv_core::simulate_dynamic::{
    ActuatorSample, DynamicSimulationOptions, GuidedClosedLoop, SaturationTime,
};
use nalgebra::{Vector2, Vector3, Vector6};

type Result<T> = std::result::Result<T, auv_core::Error>;

const SPEED: f64 = 1.2;
const CURRENTS: [(&str, [f64; 3]); 2] = [("—", [0.0; 3]), ("0.29 m/s", [0.15, 0.25, 0.0])];
const LAWS: [(&str, LosLaw); 3] = [
    ("LOS", LosLaw::Plain),
    ("ILOS σ = 0.5", LosLaw::Integral { sigma: 0.5 }),
    ("ALOS γ = 0.02", LosLaw::Adaptive { gamma: 0.02 }),
];

/// One output time of a flight, whoever flies it.
struct Point {
    t: f64,
    q: Vector6<f64>,
    actuators: ActuatorSample,
    /// The active segment (LOS: the target's; trackers: the closest point's).
    segment: usize,
    /// The arc length of the target (LOS) or of the closest point (trackers).
    s: f64,
}

fn survey() -> Result<Path> {
    Survey {
        origin: Vector2::zeros(),
        course: 0.0,
        length: 200.0,
        width: 120.0,
        spacing: 40.0,
        level: Level::Depth(8.0),
        starboard: true,
    }
    .path(&PathLimits::new(15.0, 0.5)?)
}

const TRANSIT: [[f64; 3]; 5] = [
    [0.0, 0.0, 5.0],
    [150.0, 0.0, 5.0],
    [250.0, 80.0, 10.0],
    [400.0, 80.0, 10.0],
    [500.0, 0.0, 8.0],
];

fn transit() -> Result<Path> {
    let w: Vec<_> = TRANSIT.iter().map(|&p| Vector3::from(p)).collect();
    Path::from_waypoints(&w, &PathLimits::new(20.0, 15f64.to_radians())?)
}

fn los(path: Path, law: LosLaw, current: [f64; 3], q0: Vector6<f64>) -> Result<Vec<Point>> {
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
    let run = cl
        .run((0.0, end), &q0, None, &options)
        .map_err(|f| f.error)?;
    Ok(run
        .samples
        .iter()
        .map(|s| Point {
            t: s.t,
            q: s.q,
            actuators: s.actuators,
            segment: s.segment,
            s: s.follower[0],
        })
        .collect())
}

/// The transit tracked by the chained `controller` (a TOML `[controller]` table).
fn tracker(controller: &str, current: [f64; 3], path: &Path) -> Result<Vec<Point>> {
    let waypoints: Vec<String> = TRANSIT.iter().map(|p| format!("{p:?}")).collect();
    let end = path.length() / SPEED + 60.0;
    let text = format!(
        "name = \"transit\"\n\
         [model]\nkind = \"remus100\"\nset = \"field-adjusted\"\ntrim = true\n\
         current = {current:?}\ninner_gains = [1.0, 2.0, 2.0, 2.0]\n\
         [model.actuators]\nroll = \"passive\"\n\
         [reference]\nkind = \"waypoints\"\nwaypoints = [{}]\nspeed = {SPEED}\n\
         turn_radius = 20.0\nmax_dive_angle_deg = 15.0\n\
         {controller}\n\
         [initial]\nq = [0.0, -5.0, 5.0, 0.0, 0.0, 0.0]\n\
         [time]\nstart = 0.0\nend = {end}\nstep = 0.1\n",
        waypoints.join(", ")
    );
    let scenario = Scenario::from_toml_str(&text).map_err(auv_core::Error::Scenario)?;
    let run = scenario.run().map_err(|f| f.error)?;
    Ok(run
        .samples
        .iter()
        .map(|s| {
            let d = s.dynamics.expect("a remus100 scenario");
            let at = path.closest(&s.q.xyz());
            Point {
                t: s.t,
                q: s.q,
                actuators: d.actuators.expect("with actuators"),
                segment: path.segment_at(at),
                s: at,
            }
        })
        .collect())
}

/// `(max |e_y|, max |e_z|)` relative to the closest point of `path` over `points`.
fn track_errors<'a>(path: &Path, points: impl Iterator<Item = &'a Point>) -> (f64, f64) {
    points.fold((0.0f64, 0.0f64), |(c, v), p| {
        let e = path.errors(path.closest(&p.q.xyz()), &p.q.xyz());
        (c.max(e.cross.abs()), v.max(e.vertical.abs()))
    })
}

fn saturated(points: &[Point]) -> f64 {
    let mut time = SaturationTime::default();
    for p in points {
        time.push(p.t, p.actuators.saturation.any());
    }
    time.total()
}

fn done(points: &[Point], length: f64) -> f64 {
    points
        .iter()
        .find(|p| p.s >= length - 0.5)
        .map_or(f64::NAN, |p| p.t)
}

fn survey_table() -> Result<()> {
    let path = survey()?;
    let (segments, length) = (path.segments().len(), path.length());
    println!("Survey: four 200 m lines 40 m apart at 8 m, U-turns of 15 m\n");
    println!(
        "| current | law | lines, 2nd half: max \\|e_y\\| (m) | turns: max \\|e_y\\| (m) \
         | max \\|e_z\\| (m) | time (s) | saturated (s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (label, current) in CURRENTS {
        for (name, law) in LAWS {
            let q0 = Vector6::new(-5.0, -5.0, 5.0, 0.0, 0.0, 0.0);
            let points = los(path.clone(), law, current, q0)?;
            let first_turn = points.iter().find(|p| p.segment == 1).map_or(0.0, |p| p.t);
            let mut lines = 0.0f64;
            for line in (4..segments).step_by(4) {
                let on: Vec<_> = points.iter().filter(|p| p.segment == line).collect();
                lines = lines.max(track_errors(&path, on[on.len() / 2..].iter().copied()).0);
            }
            let later = points
                .iter()
                .filter(|p| p.t >= first_turn && p.s < length - 0.5);
            let (turns, depth) = track_errors(&path, later);
            println!(
                "| {label} | {name} | {lines:.2} | {turns:.2} | {depth:.3} | {:.0} | {:.1} |",
                done(&points, length),
                saturated(&points)
            );
        }
    }
    Ok(())
}

fn transit_table() -> Result<()> {
    let path = transit()?;
    let length = path.length();
    println!("\nTransit: five waypoints, 39° turns on 20 m fillets, 5 m to 10 m deep\n");
    println!(
        "| current | law | max \\|e_y\\|, 60 s to the end (m) | max \\|e_z\\|, 60 s to the end (m) \
         | time (s) | RMS fin angle (°) | saturated (s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    let trackers = [
        (
            "4.3 approximate linearization",
            "[controller]\nkind = \"approximate-linearization\"\n\
             poles = [-0.3, -0.6, -0.6, -0.6, -0.6, -0.3]",
        ),
        (
            "4.4 dynamic feedback linearization",
            "[controller]\nkind = \"dynamic-feedback-linearization\"\nkv = 0.9\nkp = 0.2",
        ),
    ];
    for (label, current) in CURRENTS {
        let mut flights: Vec<(&str, Vec<Point>)> = Vec::new();
        for (name, law) in LAWS {
            let q0 = Vector6::new(0.0, -5.0, 5.0, 0.0, 0.0, 0.0);
            flights.push((name, los(path.clone(), law, current, q0)?));
        }
        for (name, controller) in trackers {
            flights.push((name, tracker(controller, current, &path)?));
        }
        for (name, points) in &flights {
            // Up to the end of the path (beyond it the flights go on along the end tangent).
            let on_path = points.iter().filter(|p| p.t >= 60.0 && p.s < length - 0.5);
            let (cross, depth) = track_errors(&path, on_path);
            let fins: f64 = points
                .iter()
                .map(|p| p.actuators.fins.iter().map(|d| d * d).sum::<f64>() / 4.0)
                .sum::<f64>()
                / points.len() as f64;
            println!(
                "| {label} | {name} | {cross:.2} | {depth:.3} | {:.0} | {:.2} | {:.1} |",
                done(points, length),
                fins.sqrt().to_degrees(),
                saturated(points)
            );
        }
    }
    Ok(())
}

fn main() -> Result<()> {
    survey_table()?;
    transit_table()
}
