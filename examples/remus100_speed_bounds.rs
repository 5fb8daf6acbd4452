//! The compensator of dynamic feedback linearization on the actuated REMUS 100 held within the
//! vehicle's speed bounds (docs/remus100.md, "Allocation"; `controllers::SpeedBounds`).
//!
//! Run with `cargo run --release --example remus100_speed_bounds`. Two tables:
//!
//! 1. the built-in chapter-4/6 flights: the range of `ζ₁` (the commanded speed along x) against
//!    its default bounds, the largest surge command `ζ₁/(cos ψ cos θ)` and the largest surge
//!    speed the vehicle makes;
//! 2. the still-water turn flights started 30 m behind and 30 m ahead of their reference, with
//!    the default bounds and with the book's unbounded law (`speed_bounds = [0, 1000]`): the
//!    range of `ζ₁`, the largest lateral error `(x₃, x₅)` from 40 s on, the largest position
//!    error from `30 m/ζ_min + 3k_v/k_p` on (ahead only), or where the run stops.

use auv_core::scenario::schema::{ControllerSpec, Gains4};
use auv_core::scenario::{Scenario, ScenarioRun};

type BoxError = Box<dyn std::error::Error>;

/// The built-in flights of dynamic feedback linearization on the actuated REMUS 100.
pub const FLIGHTS: [&str; 5] = [
    "remus100-actuated-4.4-turn",
    "remus100-actuated-4.4-turn-current",
    "remus100-actuated-4.4-waypoints",
    "remus100-actuated-6.1-turn",
    "remus100-actuated-6.1-turn-current",
];

/// The still-water turn flights that table 2 moves along x.
pub const MOVED: [&str; 2] = ["remus100-actuated-4.4-turn", "remus100-actuated-6.1-turn"];

/// The built-in `name` started `ahead` metres along x from its own start; `unbounded` gives
/// the book's law (no floor, a ceiling far out of reach).
///
/// # Errors
/// An unknown name or an invalid scenario.
pub fn flight(name: &str, ahead: f64, unbounded: bool) -> Result<Scenario, BoxError> {
    let mut spec = Scenario::builtin(name)?.spec().clone();
    spec.initial.q.as_mut().ok_or("no initial q")?[0] += ahead;
    if unbounded {
        match &mut spec.controller {
            ControllerSpec::DynamicFeedbackLinearization { speed_bounds, .. } => {
                *speed_bounds = Some([0.0, 1000.0]);
            }
            _ => return Err(format!("{name} is not dynamic feedback linearization").into()),
        }
    }
    Ok(Scenario::from_spec(spec)?)
}

/// The range `(lowest, highest)` of `ζ₁` over the samples.
#[must_use]
pub fn zeta1_range(samples: &[auv_core::scenario::ScenarioSample]) -> (f64, f64) {
    samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.zeta[0]), hi.max(s.zeta[0]))
        })
}

/// The largest error of the lateral chains `(x₃, x₅)` from `t0` s on.
#[must_use]
pub fn lateral_error(run: &ScenarioRun, t0: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.t >= t0)
        .filter_map(|s| s.x_error())
        .map(|e| e[2].abs().max(e[4].abs()))
        .fold(0.0, f64::max)
}

/// The largest position error from `t0` s on.
#[must_use]
pub fn late_error(run: &ScenarioRun, t0: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.t >= t0)
        .map(|s| s.position_error())
        .fold(0.0, f64::max)
}

/// The largest surge command `ζ₁/(cos ψ cos θ)` and the largest surge speed made.
fn surge(run: &ScenarioRun) -> (f64, f64) {
    run.samples.iter().fold((0.0, 0.0), |(cmd, made), s| {
        let made_now = s.dynamics.as_ref().map_or(0.0, |d| d.nu[0]);
        (cmd.max(s.v[0]), made.max(made_now))
    })
}

fn main() -> Result<(), BoxError> {
    println!("## The built-in flights inside their bounds\n");
    println!("| scenario | ζ₁ bounds | ζ₁ range | largest surge command | largest surge made |");
    println!("|---|---|---|---|---|");
    for name in FLIGHTS {
        let scenario = Scenario::builtin(name)?;
        let run = scenario.run()?;
        let bounds = scenario.speed_bounds()?.ok_or("no speed bounds")?;
        let (lo, hi) = zeta1_range(&run.samples);
        let (cmd, made) = surge(&run);
        println!(
            "| {name} | [{:.2}, {:.2}] m/s | {lo:.2}–{hi:.2} m/s | {cmd:.2} m/s | {made:.2} m/s |",
            bounds.min(),
            bounds.max()
        );
    }

    println!("\n## Moved 30 m along x, still water\n");
    println!("| scenario | start | law | ζ₁ range | lateral error from 40 s | after it closes |");
    println!("|---|---|---|---|---|---|");
    for name in MOVED {
        for (start, ahead) in [("30 m behind", -30.0), ("30 m ahead", 30.0)] {
            for (law, unbounded) in [("bounded", false), ("book's, unbounded", true)] {
                let scenario = flight(name, ahead, unbounded)?;
                let (samples, outcome) = match scenario.run() {
                    Ok(run) => {
                        let lateral = format!("{:.2} m", lateral_error(&run, 40.0));
                        let closed = if ahead > 0.0 {
                            let back = closing_time(&scenario, 30.0)?;
                            format!("{:.2} m from {back:.0} s", late_error(&run, back))
                        } else {
                            "—".to_owned()
                        };
                        (run.samples, format!("{lateral} | {closed}"))
                    }
                    Err(failed) => {
                        let why = match &failed.error {
                            auv_core::Error::Singularity(e) => {
                                format!("stops at {:.2} s: {}", e.t.unwrap_or(f64::NAN), e.quantity)
                            }
                            other => format!("fails: {other}"),
                        };
                        (failed.partial.samples, format!("{why} = 0 | —"))
                    }
                };
                let (lo, hi) = zeta1_range(&samples);
                println!("| {name} | {start} | {law} | {lo:.2}–{hi:.2} m/s | {outcome} |");
            }
        }
    }
    Ok(())
}

/// The along-track gains `(k_v1, k_p1)` of a DFL scenario.
///
/// # Errors
/// Another controller.
pub fn gains(scenario: &Scenario) -> Result<(f64, f64), BoxError> {
    match &scenario.spec().controller {
        ControllerSpec::DynamicFeedbackLinearization { kv, kp, .. } => {
            Ok((Gains4::expand(*kv)[0], Gains4::expand(*kp)[0]))
        }
        _ => Err("not dynamic feedback linearization".into()),
    }
}

/// When a vehicle started `ahead` metres ahead of its reference is back on it: the reference
/// closes at the floor `ζ_min` or faster, then the law's memory `3k_v/k_p` of the along-track
/// chain.
///
/// # Errors
/// Another controller, or a scenario without speed bounds.
pub fn closing_time(scenario: &Scenario, ahead: f64) -> Result<f64, BoxError> {
    let (kv, kp) = gains(scenario)?;
    let bounds = scenario.speed_bounds()?.ok_or("no speed bounds")?;
    Ok(ahead / bounds.min() + 3.0 * kv / kp)
}
