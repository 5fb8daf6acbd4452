//! Line-of-sight guidance on the actuated REMUS 100 ([`GuidedClosedLoop`]): a straight leg in a
//! cross current, where plain LOS keeps an offset and integral LOS removes it, and a lawnmower
//! survey in a current flown leg after leg within bounds on the track errors, and waypoint legs
//! switched by an acceptance radius.

use auv_core::controllers::{AllocationWeights, Allocator, RollControl, VelocityLoopGains};
use auv_core::guidance::{
    FollowerGains, Level, LineOfSight, LosLaw, Path, PathFollower, PathLimits, Seabed, Survey,
    Switching,
};
use auv_core::integrate::OutputTimes;
use auv_core::models::{
    ActuatedCraft, MarineCraft, Remus100Set, remus100_actuated, remus100_actuator_limits,
};
use auv_core::simulate_dynamic::{DynamicSimulationOptions, GuidedClosedLoop, GuidedRun};
use auv_core::{Error, Failed};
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
    fly_switching(path, law, current, q0, end, Switching::AlongTrack)
}

fn fly_switching(
    path: Path,
    law: LosLaw,
    current: [f64; 3],
    q0: Vector6<f64>,
    end: f64,
    switching: Switching,
) -> GuidedRun {
    fly_over(path, law, current, q0, end, switching, None).unwrap()
}

/// The guided run, over `seabed` if given.
#[allow(clippy::result_large_err)]
fn fly_over(
    path: Path,
    law: LosLaw,
    current: [f64; 3],
    q0: Vector6<f64>,
    end: f64,
    switching: Switching,
    seabed: Option<Seabed>,
) -> Result<GuidedRun, Failed<GuidedRun>> {
    let horizontal = LineOfSight::new(12.0, law).unwrap();
    let vertical = LineOfSight::new(8.0, LosLaw::Integral { sigma: 0.1 }).unwrap();
    let follower = PathFollower::new(path, horizontal, vertical, SPEED, 25f64.to_radians(), GAINS)
        .unwrap()
        .with_switching(switching)
        .unwrap();
    let (plant, allocator) = craft(current);
    let gains = VelocityLoopGains::new([1.0, 2.0, 2.0, 2.0]).unwrap();
    let mut cl = GuidedClosedLoop::new(&follower, &plant, gains, &allocator);
    if let Some(b) = seabed {
        cl = cl.with_seabed(b);
    }
    let mut options = DynamicSimulationOptions::default();
    options.simulation.solve = options
        .simulation
        .solve
        .rtol(1e-6)
        .atol(1e-9)
        .output_times(OutputTimes::uniform(0.0, end, 0.5));
    cl.run((0.0, end), &q0, None, &options)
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
        level: Level::Depth(8.0),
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

/// Three legs with sharp corners (no fillets), the last descending.
fn corners() -> (Path, [Vector3<f64>; 4]) {
    let w = [
        Vector3::new(0.0, 0.0, 5.0),
        Vector3::new(300.0, 0.0, 5.0),
        Vector3::new(300.0, 300.0, 5.0),
        Vector3::new(0.0, 300.0, 10.0),
    ];
    (
        Path::from_waypoints(&w, &PathLimits::new(0.0, 0.5).unwrap()).unwrap(),
        w,
    )
}

/// The time of the first sample on each leg after the first.
fn switch_times(run: &GuidedRun) -> Vec<(usize, f64)> {
    run.samples
        .windows(2)
        .filter(|w| w[1].segment != w[0].segment)
        .map(|w| (w[1].segment, w[1].t))
        .collect()
}

#[test]
fn legs_switch_on_entering_the_sphere_of_acceptance() {
    let (path, w) = corners();
    let end = path.length() / SPEED + 60.0;
    let q0 = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0);
    let radius = 10.0;
    let law = LosLaw::Integral { sigma: 0.5 };
    let accept = fly_switching(
        path.clone(),
        law,
        [0.0; 3],
        q0,
        end,
        Switching::AcceptanceRadius(radius),
    );
    let along = fly(path, law, [0.0; 3], q0, end);
    // The output grid is kept across the restarts: every time once, in order.
    let grid = OutputTimes::uniform(0.0, end, 0.5).to_vec();
    assert_eq!(accept.samples.len(), grid.len());
    for (s, t) in accept.samples.iter().zip(&grid) {
        assert!((s.t - t).abs() < 1e-9, "{} vs {t}", s.t);
    }
    let switches = switch_times(&accept);
    assert_eq!(switches.iter().map(|&(k, _)| k).collect::<Vec<_>>(), [1, 2]);
    for &(leg, t) in &switches {
        // At the first sample on the new leg, at most one output interval after the switch,
        // the vehicle is within the radius of the corner, plus what it covers in that time.
        let s = accept.samples.iter().find(|s| s.t == t).unwrap();
        let d = (s.q.xyz() - w[leg]).norm();
        assert!(d <= radius + SPEED * 0.5 + 0.1, "leg {leg}: {d} m");
    }
    // Up to the first switch the two runs are one; along-track switching then waits for the
    // target to reach the corner, R/U later (to the output grid's 0.5 s either side).
    let (_, ta) = switches[0];
    let (_, tb) = switch_times(&along)[0];
    assert!((tb - ta - radius / SPEED).abs() <= 1.0, "{ta} vs {tb}");
    // On the last leg, after its transient, on the track and at depth.
    let (_, t2) = switches[1];
    let late = accept.samples.iter().filter(|s| s.t > t2 + 150.0);
    let worst = late
        .map(|s| s.errors.cross.abs().max(s.errors.vertical.abs()))
        .fold(0.0, f64::max);
    assert!(worst < 0.2, "{worst}");
}

#[test]
fn a_missed_sphere_of_acceptance_still_switches_when_the_target_passes() {
    let (path, w) = corners();
    let legs = path.segments().len();
    let end = path.length() / SPEED + 60.0;
    // Plain LOS in a cross current keeps a metres-wide offset: a 1 cm sphere is missed.
    let q0 = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0);
    let run = fly_switching(
        path,
        LosLaw::Plain,
        CROSS,
        q0,
        end,
        Switching::AcceptanceRadius(0.01),
    );
    let mut seen: Vec<usize> = run.samples.iter().map(|s| s.segment).collect();
    seen.dedup();
    assert_eq!(seen, (0..legs).collect::<Vec<_>>());
    let (_, t) = switch_times(&run)[0];
    let s = run.samples.iter().find(|s| s.t == t).unwrap();
    assert!((s.q.xyz() - w[1]).norm() > 1.0);
}

#[test]
fn an_acceptance_radius_must_be_positive() {
    let follower = PathFollower::new(
        corners().0,
        LineOfSight::new(12.0, LosLaw::Plain).unwrap(),
        LineOfSight::new(8.0, LosLaw::Plain).unwrap(),
        SPEED,
        0.4,
        GAINS,
    )
    .unwrap();
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = follower
            .clone()
            .with_switching(Switching::AcceptanceRadius(r))
            .unwrap_err();
        assert!(e.to_string().contains("acceptance_radius"), "{e}");
    }
}

#[test]
fn a_survey_at_an_altitude_holds_it_over_a_sloping_seabed() {
    // The seabed deepens 3 m per 100 m east and 2 m per 100 m north, from 30 m.
    let seabed = Seabed::new(30.0, Vector2::new(0.02, 0.03)).unwrap();
    let survey = Survey {
        origin: Vector2::new(0.0, 0.0),
        course: 0.0,
        length: 200.0,
        width: 80.0,
        spacing: 40.0,
        level: Level::Altitude {
            altitude: 10.0,
            seabed,
        },
        starboard: true,
    };
    let path = survey.path(&PathLimits::new(15.0, 0.5).unwrap()).unwrap();
    let end = path.length() / SPEED + 30.0;
    let q0 = Vector6::new(0.0, 0.0, 20.0, 0.0, 0.0, 0.0);
    let run = fly_over(
        path,
        LosLaw::Integral { sigma: 0.5 },
        [0.0; 3],
        q0,
        end,
        Switching::AlongTrack,
        Some(seabed),
    )
    .unwrap();
    // After the first line: within the U-turns' 0.3 |g| R of the altitude, plus the vertical
    // law's 0.1 m.
    let first_turn = run.samples.iter().find(|s| s.segment == 1).unwrap().t;
    let bound = 0.3 * 0.036 * 15.0 + 0.1;
    for s in run.samples.iter().filter(|s| s.t >= first_turn) {
        let a = s.altitude.unwrap();
        assert!((a - 10.0).abs() < bound, "t = {}: altitude {a}", s.t);
        assert!((a - seabed.altitude(&s.q.xyz())).abs() < 1e-12);
    }
}

#[test]
fn a_path_into_the_seabed_stops_the_run_where_the_vehicle_meets_it() {
    // A descent to 20 m over a flat seabed at 15 m.
    let w = [Vector3::new(0.0, 0.0, 5.0), Vector3::new(400.0, 0.0, 20.0)];
    let path = Path::from_waypoints(&w, &PathLimits::new(0.0, 0.5).unwrap()).unwrap();
    let seabed = Seabed::flat(15.0).unwrap();
    let q0 = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0);
    let f = fly_over(
        path.clone(),
        LosLaw::Plain,
        [0.0; 3],
        q0,
        400.0,
        Switching::AlongTrack,
        Some(seabed),
    )
    .unwrap_err();
    match &f.error {
        Error::Domain(d) => assert_eq!(d.quantity, "altitude", "{d}"),
        e => panic!("{e}"),
    }
    // Every sample up to it is kept: above the seabed, the last within a step of it, about
    // two thirds of the way (the path meets 15 m at x = 267 m).
    let last = f.partial.samples.last().unwrap();
    assert!(f.partial.samples.iter().all(|s| s.altitude.unwrap() > 0.0));
    assert!(
        last.altitude.unwrap() < 0.5 * SPEED * 0.5,
        "{:?}",
        last.altitude
    );
    assert!((last.q.x - 267.0).abs() < 20.0, "{}", last.q.x);
    // Starting below the seabed is refused.
    let below = Vector6::new(0.0, 0.0, 16.0, 0.0, 0.0, 0.0);
    let e = fly_over(
        path,
        LosLaw::Plain,
        [0.0; 3],
        below,
        10.0,
        Switching::AlongTrack,
        Some(seabed),
    )
    .unwrap_err();
    assert!(matches!(e.error, Error::Domain(_)), "{}", e.error);
    assert!(e.partial.samples.is_empty());
}
