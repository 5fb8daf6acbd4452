//! The stated properties of the LOS laws, on a vehicle with a first-order heading autopilot
//! following a path in a constant current: plain LOS keeps the steady cross-track offset
//! `Δ tan β_c`, integral and adaptive LOS drive it to zero (ILOS's integral to `Δ tan β_c / σ`,
//! ALOS's estimate to the crab angle `β_c`).

use auv_core::geometry::so2::wrap_angle;
use auv_core::guidance::{LineOfSight, LosLaw, Path, PathLimits};
use auv_core::integrate::{SolveOptions, solve_ivp};
use nalgebra::{Vector3, Vector4};

const U: f64 = 1.5; // speed through the water (m/s)
const LOOKAHEAD: f64 = 10.0;
const HEADING_GAIN: f64 = 1.0; // ψ̇ = k (ψ_d − ψ)

/// Follows `path` with `los` in the current `(v_north, v_east)` from the start of the path
/// offset `y0` to starboard; returns the final `[x, y, ψ, law state]` and the last cross-track
/// error (closest point).
fn follow(
    path: &Path,
    los: LineOfSight,
    current: (f64, f64),
    y0: f64,
    t_end: f64,
) -> (Vector4<f64>, f64) {
    let chi0 = path.course(0.0);
    let start = path.point(0.0) + Vector3::new(-chi0.sin(), chi0.cos(), 0.0) * y0;
    let rhs = |_t: f64, s: &Vector4<f64>| {
        let p = Vector3::new(s[0], s[1], 0.0);
        let along = path.closest(&p);
        let e = path.errors(along, &p);
        let (psi_d, rate) = los.command(path.course(along), e.cross, s[3]);
        Ok(Vector4::new(
            U * s[2].cos() + current.0,
            U * s[2].sin() + current.1,
            HEADING_GAIN * wrap_angle(psi_d - s[2]),
            rate,
        ))
    };
    let y0 = Vector4::new(start.x, start.y, chi0, 0.0);
    let options = SolveOptions::default().rtol(1e-9).atol(1e-9);
    let sol = solve_ivp(rhs, (0.0, t_end), y0, &options, &mut []).unwrap();
    let last = *sol.y.last().unwrap();
    let p = Vector3::new(last[0], last[1], 0.0);
    let e = path.errors(path.closest(&p), &p).cross;
    (last, e)
}

fn north_line() -> Path {
    let w = [Vector3::zeros(), Vector3::new(5000.0, 0.0, 0.0)];
    Path::from_waypoints(&w, &PathLimits::new(0.0, 1.0).unwrap()).unwrap()
}

const CROSS: (f64, f64) = (0.0, 0.3); // 0.3 m/s to the east, across the northbound path

fn crab() -> f64 {
    (CROSS.1 / U).asin()
}

#[test]
fn plain_los_converges_without_current() {
    let los = LineOfSight::new(LOOKAHEAD, LosLaw::Plain).unwrap();
    let (_, e) = follow(&north_line(), los, (0.0, 0.0), 20.0, 400.0);
    assert!(e.abs() < 1e-6, "{e}");
}

#[test]
fn plain_los_keeps_the_steady_offset_in_a_cross_current() {
    let los = LineOfSight::new(LOOKAHEAD, LosLaw::Plain).unwrap();
    let (s, e) = follow(&north_line(), los, CROSS, 20.0, 600.0);
    let expected = LOOKAHEAD * crab().tan();
    assert!((e - expected).abs() < 1e-6, "{e} vs {expected}");
    assert!(
        (s[2] + crab()).abs() < 1e-6,
        "the heading crabs into the current"
    );
    // The same with a head current component: the offset depends on the cross component.
    let (_, e) = follow(&north_line(), los, (-0.4, 0.3), -15.0, 800.0);
    assert!((e - expected).abs() < 1e-6, "{e} vs {expected}");
}

#[test]
fn integral_los_removes_the_offset() {
    let sigma = 0.4;
    let los = LineOfSight::new(LOOKAHEAD, LosLaw::Integral { sigma }).unwrap();
    let (s, e) = follow(&north_line(), los, CROSS, 20.0, 1500.0);
    assert!(e.abs() < 1e-4, "{e}");
    assert!(
        (sigma * s[3] - LOOKAHEAD * crab().tan()).abs() < 1e-3,
        "{}",
        sigma * s[3]
    );
}

#[test]
fn adaptive_los_removes_the_offset_and_estimates_the_crab_angle() {
    let los = LineOfSight::new(LOOKAHEAD, LosLaw::Adaptive { gamma: 0.01 }).unwrap();
    let (s, e) = follow(&north_line(), los, CROSS, 20.0, 1500.0);
    assert!(e.abs() < 1e-4, "{e}");
    assert!((s[3] - crab()).abs() < 1e-4, "{} vs {}", s[3], crab());
}

#[test]
fn integral_los_follows_a_turning_path_in_a_current() {
    // An L-shaped path with a 40 m fillet: after the turn, the offset is removed on the new leg
    // too (the current now pushes along and across it).
    let w = [
        Vector3::zeros(),
        Vector3::new(400.0, 0.0, 0.0),
        Vector3::new(400.0, 3000.0, 0.0),
    ];
    let path = Path::from_waypoints(&w, &PathLimits::new(40.0, 1.0).unwrap()).unwrap();
    let los = LineOfSight::new(LOOKAHEAD, LosLaw::Integral { sigma: 0.4 }).unwrap();
    let (s, e) = follow(&path, los, (0.25, 0.15), 10.0, 1600.0);
    assert!(
        s[1] > 1500.0,
        "made progress along the second leg: {}",
        s[1]
    );
    assert!(e.abs() < 1e-3, "{e}");
}

#[test]
fn bad_gains_are_named() {
    use auv_core::Error;
    let name = |r: Result<LineOfSight, Error>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(name(LineOfSight::new(0.0, LosLaw::Plain)), "lookahead");
    assert_eq!(name(LineOfSight::new(f64::NAN, LosLaw::Plain)), "lookahead");
    assert_eq!(
        name(LineOfSight::new(5.0, LosLaw::Integral { sigma: -1.0 })),
        "sigma"
    );
    assert_eq!(
        name(LineOfSight::new(
            5.0,
            LosLaw::Adaptive {
                gamma: f64::INFINITY
            }
        )),
        "gamma"
    );
}
