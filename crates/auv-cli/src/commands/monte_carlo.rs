//! `auv monte-carlo SCENARIO`: a parallel Monte Carlo study of a scenario.

use std::fmt::Write as _;
use std::io::Write as _;
use std::sync::atomic::Ordering;

use auv_core::Error;
use auv_core::integrate::IntegrationError;
use auv_core::monte_carlo::{MonteCarlo, Perturbation, RunMetrics, Summary, summarize};
use auv_core::scenario::Scenario;
use auv_core::simulate::Interrupt;

use crate::args::MonteCarloArgs;
use crate::error::CliError;
use crate::exit::ExitStatus;
use crate::overrides::Override;
use crate::printer::Printer;
use crate::settings::{build, read_source};

/// Runs the study (and the nominal one with --compare-nominal) and prints the table.
pub fn monte_carlo(args: &MonteCarloArgs) -> Result<ExitStatus, CliError> {
    let (text, source) = read_source(&args.scenario)?;
    let sets = args
        .set
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let scenario = build(&text, &source, &sets)?;
    let (p, a) = (args.spread_position, args.spread_attitude);
    let study = MonteCarlo::new(
        args.runs,
        args.seed,
        Perturbation {
            initial_spread: [p, p, p, a, a, a],
            mass_spread: args.mass_spread,
            hydrodynamics_spread: args.hydrodynamics_spread,
            reseed_disturbances: !args.same_noise,
        },
        args.threads,
    )
    .map_err(|e| CliError::new(format!("invalid study: {e}")))?;
    let printer = Printer::new(args.quiet);
    let mut studies = vec![(scenario.name().to_owned(), scenario.clone())];
    if args.compare_nominal {
        let nominal = scenario.nominal();
        if nominal.spec().controller == scenario.spec().controller {
            return Err(CliError::new(format!(
                "--compare-nominal: `{}` has no robust terms to remove",
                scenario.name()
            )));
        }
        studies.push((nominal.name().to_owned(), nominal));
    }
    // Ctrl-C ends the runs in progress and starts no other; the table and the CSV then show
    // the runs so far (the others as failed by the interruption), and the exit code is 130.
    let stop = crate::signals::stop_flag("the results");
    let interrupt = crate::signals::interrupt(&stop);
    let mut results = Vec::new();
    for (name, s) in &studies {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        results.push((name.clone(), run_study(&study, s, &interrupt, &printer)?));
    }
    let mut table = String::new();
    let _ = writeln!(
        table,
        "{:<48} {:>5} {:>6} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "scenario", "runs", "failed", "median |e|", "p95 |e|", "worst |e|", "mean ISE", "effort"
    );
    for (name, metrics) in &results {
        let s: Summary = summarize(metrics);
        let _ = writeln!(
            table,
            "{:<48} {:>5} {:>6} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e}",
            name,
            s.runs,
            s.failures,
            s.median_final_error,
            s.p95_final_error,
            s.worst_final_error,
            s.mean_integral_squared_error,
            s.mean_control_effort
        );
    }
    if let [(_, robust), (_, nominal)] = results.as_slice() {
        let (r, n) = (summarize(robust), summarize(nominal));
        let _ = writeln!(
            table,
            "median final error, robust / nominal: {:.3}",
            r.median_final_error / n.median_final_error
        );
    }
    printer.out(&table);
    if let Some(path) = &args.csv {
        write_csv(path, &results)?;
    }
    if stop.load(Ordering::Relaxed) {
        let completed = results
            .iter()
            .flat_map(|(_, m)| m)
            .filter(|r| !is_interrupted(r))
            .count();
        eprintln!(
            "auv: interrupted; {completed} of {} runs completed (the others are failed as \
             interrupted above{})",
            study.runs * studies.len(),
            if args.csv.is_some() {
                " and in the CSV"
            } else {
                ""
            }
        );
        return Ok(ExitStatus::Interrupted);
    }
    let failed = results
        .iter()
        .any(|(_, m)| m.iter().any(|r| r.failure.is_some()));
    Ok(if failed {
        ExitStatus::Failure
    } else {
        ExitStatus::Success
    })
}

/// Whether a run was cut short or never started because of Ctrl-C.
fn is_interrupted(r: &RunMetrics) -> bool {
    matches!(
        r.failure,
        Some(Error::Integration(IntegrationError::Interrupted { .. }))
    )
}

fn run_study(
    study: &MonteCarlo,
    scenario: &Scenario,
    interrupt: &Interrupt,
    printer: &Printer,
) -> Result<Vec<RunMetrics>, CliError> {
    let bar = printer.counter(study.runs as u64, scenario.name());
    let metrics = study
        .run_interruptible(scenario, Some(interrupt), |_| {
            if let Some(b) = &bar {
                b.inc(1);
            }
        })
        .map_err(|e| CliError::new(format!("cannot run the study: {e}")))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(metrics)
}

fn write_csv(
    path: &std::path::Path,
    results: &[(String, Vec<RunMetrics>)],
) -> Result<(), CliError> {
    let cannot =
        |e: std::io::Error| CliError::with_source(format!("cannot write `{}`", path.display()), e);
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(cannot)?);
    writeln!(
        out,
        "scenario,run,x0,y0,z0,roll0,pitch0,yaw0,added_mass_scale,damping_scale,final_error,max_error,integral_squared_error,control_effort,t_end,nfev,failure"
    )
    .map_err(cannot)?;
    for (name, metrics) in results {
        for m in metrics {
            let failure = m
                .failure
                .as_ref()
                .map(|e| format!("\"{}\"", e.to_string().replace('"', "'")))
                .unwrap_or_default();
            let q = m.q0;
            let (added_mass, damping) = m
                .hydrodynamic_scales()
                .map_or((String::new(), String::new()), |(a, d)| {
                    (a.to_string(), d.to_string())
                });
            writeln!(
                out,
                "{name},{},{},{},{},{},{},{},{added_mass},{damping},{},{},{},{},{},{},{failure}",
                m.index,
                q[0],
                q[1],
                q[2],
                q[3],
                q[4],
                q[5],
                m.final_error,
                m.max_error,
                m.integral_squared_error,
                m.control_effort,
                m.t_end,
                m.nfev
            )
            .map_err(cannot)?;
        }
    }
    out.flush().map_err(cannot)
}
