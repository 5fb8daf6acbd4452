//! Line-of-sight guidance on the actuated REMUS 100 ([`GuidedClosedLoop`]): a straight leg in a
//! cross current, where plain LOS keeps an offset and integral LOS removes it, and a lawnmower
//! survey in a current flown leg after leg within bounds on the track errors.

use auv_core::controllers::{AllocationWeights, Allocator, RollControl, VelocityLoopGains};
use auv_core::guidance::{
    FollowerGains, LineOfSight, LosLaw, Path, PathFollower, PathLimits, Survey,
};
use auv_core::integrate::OutputTimes;
use auv_core::models::{
    ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated, remus100_actuator_limits,
};
use auv_core::simulate_dynamic::{DynamicSimulationOptions, GuidedClosedLoop, GuidedRun};
use nalgebra::{Vector2, Vector3, Vector6};

const SPEED: f64 = 1.2;
const GAINS: FollowerGains = FollowerGains {
    heading: 0.5,
    pitch: 0.5,
    progress: 0.5,
};

/// The neutrally buoyant REMUS 100 in the current `[north, east, down]` (m/s), and its allocator.
fn craft(current: [f64; 3]) -> (ActuatedCraft, Allocator) {
    let (mut hull, propeller, fins) = remus100_actuated(Remus100Set::FieldAdjusted).unwrap();
    hull.buoyancy = hull.weight; // trimmed: neutrally buoyant, as the scenarios' `trim = true`
    let hull = MarineCraft::new(hull)
        .unwrap()
        .with_current(Vector3::from(current))
        .unwrap();
    let craft =
        ActuatedCraft::new(hull, propeller, fins, remus100_actuator_limits().unwrap()).unwrap();
    let allocator =
        Allocator::new(craft, AllocationWeights::default(), RollControl::Passive).unwrap();
    (craft, allocator)
}

fn fly(path: Path, law: LosLaw, current: [f64; 3], q0: Vector6<f64>, end: f64) -> GuidedRun {
    let horizontal = LineOfSight::new(12.0, law).unwrap();
    let vertical = LineOfSight::new(8.0, LosLaw::Integral { sigma: 0.1 }).unwrap();
    let follower =
        PathFollower::new(path, horizontal, vertical, SPEED, 25f64.to_radians(), GAINS).unwrap();
    let (plant, allocator) = craft(current);
    let gains = VelocityLoopGains::new([1.0, 2.0, 2.0, 2.0]).unwrap();
    let cl = GuidedClosedLoop::new(&follower, &plant, gains, &allocator);
    let mut options = DynamicSimulationOptions::default();
    options.simulation.solve = options
        .simulation
        .solve
        .rtol(1e-6)
        .atol(1e-9)
        .output_times(OutputTimes::uniform(0.0, end, 0.5));
    cl.run((0.0, end), &q0, None, &options).unwrap()
}

fn north_leg() -> Path {
    let w = [Vector3::new(0.0, 0.0, 5.0), Vector3::new(2000.0, 0.0, 5.0)];
    Path::from_waypoints(&w, &PathLimits::new(0.0, 0.5).unwrap()).unwrap()
}

const CROSS: [f64; 3] = [0.0, 0.3, 0.0];

fn late_cross_track(run: &GuidedRun, after: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.t >= after)
        .map(|s| s.errors.cross.abs())
        .fold(0.0, f64::max)
}

#[test]
fn plain_los_keeps_an_offset_in_a_cross_current_and_ilos_removes_it() {
    let q0 = Vector6::new(0.0, -10.0, 6.0, 0.0, 0.0, 0.0);
    let plain = fly(north_leg(), LosLaw::Plain, CROSS, q0, 600.0);
    let ilos = fly(
        north_leg(),
        LosLaw::Integral { sigma: 0.5 },
        CROSS,
        q0,
        600.0,
    );
    let offset = plain.samples.last().unwrap().errors.cross;
    // The crab angle through the water: sin β = 0.3 / speed through the water.
    let crab = (0.3_f64 / SPEED).asin();
    let expected = 12.0 * crab.tan();
    assert!(
        (offset - expected).abs() < 0.25 * expected,
        "{offset} vs {expected}"
    );
    let late = late_cross_track(&ilos, 400.0);
    assert!(late < 0.05, "ILOS cross-track error {late}");
    // The heading crabs into the current; the course is the path's.
    let last = ilos.samples.last().unwrap();
    assert!(last.q[5] < -0.5 * crab, "heading {}", last.q[5]);
    assert!(
        last.errors.vertical.abs() < 0.05,
        "{}",
        last.errors.vertical
    );
}

#[test]
fn a_survey_in_a_current_is_flown_leg_after_leg() {
    let survey = Survey {
        origin: Vector2::new(0.0, 0.0),
        course: 0.0,
        length: 200.0,
        width: 120.0,
        spacing: 40.0,
        depth: 8.0,
        starboard: true,
    };
    let path = survey.path(&PathLimits::new(15.0, 0.5).unwrap()).unwrap();
    let length = path.length();
    let segments = path.segments().len();
    let q0 = Vector6::new(-5.0, -5.0, 5.0, 0.0, 0.0, 0.0);
    // 0.29 m/s from the south-south-west.
    let run = fly(
        path,
        LosLaw::Integral { sigma: 0.5 },
        [0.15, 0.25, 0.0],
        q0,
        length / SPEED + 60.0,
    );
    // Every leg is reached in turn, and the end of the survey passed.
    let mut legs: Vec<usize> = run.samples.iter().map(|s| s.segment).collect();
    legs.dedup();
    assert_eq!(legs, (0..segments).collect::<Vec<_>>(), "{legs:?}");
    assert!(run.samples.last().unwrap().follower[0] > length);
    // After the first leg: within 4 m across the path through the U-turns (the integral
    // state, adapted to the crab on one leg, unwinds on the next, where the current's cross
    // component has turned over), within 0.15 m on the second half of each survey line, and
    // within 0.1 m of depth.
    let first_turn = run.samples.iter().find(|s| s.segment == 1).unwrap().t;
    let later = run.samples.iter().filter(|s| s.t >= first_turn);
    let worst = later
        .clone()
        .map(|s| s.errors.cross.abs())
        .fold(0.0, f64::max);
    let worst_depth = later.map(|s| s.errors.vertical.abs()).fold(0.0, f64::max);
    assert!(worst < 4.0, "{worst}");
    assert!(worst_depth < 0.1, "{worst_depth}");
    // Segments: line, quarter turn, crossing, quarter turn, line, ...: the lines are 0, 4, 8, 12.
    for line in (4..segments).step_by(4) {
        let on: Vec<_> = run.samples.iter().filter(|s| s.segment == line).collect();
        let late = on[on.len() / 2..]
            .iter()
            .map(|s| s.errors.cross.abs())
            .fold(0.0, f64::max);
        assert!(late < 0.15, "survey line {}: {late}", line / 4);
    }
    // Within the actuators' limits all along.
    let limit = 13.6_f64.to_radians() + 1e-9;
    assert!(
        run.samples
            .iter()
            .all(|s| s.actuators.fins.iter().all(|d| d.abs() <= limit))
    );
}
