//! Open-loop checks of the actuated REMUS 100 (Prestero's field-adjusted hull with the propeller
//! and fins of `remus100_actuated`, neutrally buoyant): the straight-run speed at 1500 rpm, the
//! stability of straight flight with the fins fixed, and steady turns and pitch responses on fin
//! steps. Prints the tables of `docs/remus100.md`, "Open loop".
//!
//! `cargo run --release -p auv-core --example remus100_open_loop`

use auv_core::integrate::{OutputTimes, SolveOptions, solve_ivp};
use auv_core::models::{
    ACTUATED_STATE, ActuatedCraft, ActuatorCommand, MarineCraft, Remus100Set, SHAFT,
    remus100_actuated, remus100_actuator_limits,
};
use nalgebra::{DMatrix, SVector};

type State = SVector<f64, ACTUATED_STATE>;
type BoxError = Box<dyn std::error::Error>;

/// 1500 rpm in rev/s.
const CRUISE_RPS: f64 = 25.0;

fn craft() -> Result<ActuatedCraft, BoxError> {
    let (mut hull, propeller, fins) = remus100_actuated(Remus100Set::FieldAdjusted)?;
    hull.buoyancy = hull.weight;
    Ok(ActuatedCraft::new(
        MarineCraft::new(hull)?,
        propeller,
        fins,
        remus100_actuator_limits()?,
    )?)
}

/// Straight and level at surge speed `u`, shaft at 1500 rpm, fins centred.
fn cruise(u: f64) -> State {
    let mut s = State::zeros();
    s[6] = u;
    s[SHAFT] = CRUISE_RPS;
    s
}

/// The surge speed at which 1500 rpm balances the drag in straight, level flight (bisection on
/// `u̇ = 0`).
fn straight_run_speed(craft: &ActuatedCraft) -> Result<f64, BoxError> {
    let command = ActuatorCommand {
        shaft_speed: CRUISE_RPS,
        fins: [0.0; 4],
    };
    let (mut lo, mut hi) = (0.5, 3.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if craft.derivative(&cruise(mid), &command)?.0[6] > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The eigenvalues of `∂(ẋ)/∂x` for the states `rows` of straight flight at `u`, fins fixed
/// (central differences).
fn eigenvalues(craft: &ActuatedCraft, u: f64, rows: &[usize]) -> Result<Vec<String>, BoxError> {
    let command = ActuatorCommand {
        shaft_speed: CRUISE_RPS,
        fins: [0.0; 4],
    };
    let h = 1e-6;
    let mut a = DMatrix::zeros(rows.len(), rows.len());
    for (j, &col) in rows.iter().enumerate() {
        let (mut plus, mut minus) = (cruise(u), cruise(u));
        plus[col] += h;
        minus[col] -= h;
        let (dp, dm) = (
            craft.derivative(&plus, &command)?.0,
            craft.derivative(&minus, &command)?.0,
        );
        for (i, &row) in rows.iter().enumerate() {
            a[(i, j)] = (dp[row] - dm[row]) / (2.0 * h);
        }
    }
    let mut eig: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
    eig.sort_by(|x, y| y.re.total_cmp(&x.re));
    Ok(eig
        .iter()
        .map(|z| {
            if z.im.abs() < 1e-9 {
                format!("{:.3}", z.re)
            } else {
                format!("{:.3} ± {:.3}i", z.re, z.im.abs())
            }
        })
        .filter({
            let mut seen = Vec::new();
            move |s: &String| {
                let new = !seen.contains(s);
                seen.push(s.clone());
                new
            }
        })
        .collect())
}

/// A run from cruise at `u0` under `command(t, s)`, sampled each second for `duration` s.
fn run(
    craft: &ActuatedCraft,
    u0: f64,
    command: impl Fn(&State) -> ActuatorCommand,
    duration: f64,
) -> Result<Vec<(f64, State)>, BoxError> {
    let options = SolveOptions {
        rtol: 1e-8.into(),
        atol: 1e-10.into(),
        t_eval: Some(OutputTimes::uniform(0.0, duration, 1.0)),
        ..SolveOptions::default()
    };
    let sol = solve_ivp(
        |_t, s: &State| craft.derivative(s, &command(s)).map(|(ds, _)| ds),
        (0.0, duration),
        cruise(u0),
        &options,
        &mut [],
    )
    .map_err(|f| f.error)?;
    Ok(sol.t.into_iter().zip(sol.y).collect())
}

/// Heading and depth held by a PD autopilot on the rudders and stern planes (Prestero's signs:
/// `+δ_r` gives `−N`, `+δ_s` gives `−M`), at 1500 rpm.
fn autopilot(s: &State) -> ActuatorCommand {
    let (z, theta, psi, q, r) = (s[2], s[4], s[5], s[10], s[11]);
    let rudder = 1.0 * psi + 1.0 * r;
    let stern = -0.2 * z + 1.0 * theta + 1.0 * q;
    ActuatorCommand {
        shaft_speed: CRUISE_RPS,
        fins: [rudder, rudder, stern, stern],
    }
}

fn main() -> Result<(), BoxError> {
    let craft = craft()?;
    let u_star = straight_run_speed(&craft)?;
    let held = run(&craft, 1.0, autopilot, 300.0)?;
    let (_, end) = held.last().ok_or("no samples")?;
    println!("Straight run at 1500 rpm (fins centred): u = {u_star:.3} m/s");
    println!(
        "Straight run at 1500 rpm, heading and depth held: u = {:.3} m/s, heel φ = {:.2}°",
        end[6],
        end[3].to_degrees()
    );
    println!();
    println!("| subsystem (fins fixed, straight at {u_star:.2} m/s) | eigenvalues (1/s) |");
    println!("|---|---|");
    for (name, rows) in [
        ("sway v, yaw rate r", &[7, 11][..]),
        ("heave w, pitch rate q, pitch θ", &[8, 10, 4][..]),
        ("roll rate p, roll φ", &[9, 3][..]),
    ] {
        println!(
            "| {name} | {} |",
            eigenvalues(&craft, u_star, rows)?.join(", ")
        );
    }
    println!();
    println!(
        "| fins (steady, after 120 s) | u (m/s) | r (°/s) | turn radius (m) | θ (°) | φ (°) | ż (m/s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (name, rudder, stern) in [
        ("centred", 0.0_f64, 0.0_f64),
        ("rudders 5°", 5.0, 0.0),
        ("rudders −5°", -5.0, 0.0),
        ("rudders 13.6°", 13.6, 0.0),
        ("stern planes 5°", 0.0, 5.0),
        ("stern planes −5°", 0.0, -5.0),
    ] {
        let command = ActuatorCommand {
            shaft_speed: CRUISE_RPS,
            fins: [rudder, rudder, stern, stern].map(f64::to_radians),
        };
        let samples = run(&craft, u_star, |_| command, 120.0)?;
        // Steady: the yaw rate and depth rate over the last 10 s.
        let tail = &samples[samples.len() - 11..];
        let (t0, s0) = &tail[0];
        let (t1, s1) = &tail[10];
        let r = tail.iter().map(|(_, s)| s[11]).sum::<f64>() / 11.0;
        let dz = (s1[2] - s0[2]) / (t1 - t0);
        let speed = s1[6].hypot(s1[7]);
        let radius = if r.abs() > 1e-4 {
            format!("{:.1}", speed / r.abs())
        } else {
            "—".into()
        };
        println!(
            "| {name} | {:.3} | {:.2} | {radius} | {:.2} | {:.2} | {:.3} |",
            s1[6],
            r.to_degrees(),
            s1[4].to_degrees(),
            s1[3].to_degrees(),
            dz,
        );
    }
    Ok(())
}
