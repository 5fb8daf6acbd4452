//! `auv run SCENARIO`: run a scenario and record it.
//!
//! The samples stream from the core to the recorder: memory stays flat however long the run.
//! SIGINT/SIGTERM set a flag, which the run reads every thousand steps (its `interrupt`), so
//! it ends with `Interrupted` even when its step size has collapsed and no sample is due;
//! then the recording is finalized (its summary section is written, so the file is valid),
//! the summary printed, and the process exits with 130.

use std::path::Path;
use std::time::Instant;

use auv_core::Error;
use auv_core::controllers::VelocityLoop;
use auv_core::integrate::IntegrationError;
use auv_core::scenario::{RunOverrides, ScenarioSample};
use auv_record::{Outcome, RecordSettings, RecordSummary, Recorder};

use crate::args::RunArgs;
use crate::error::{CliError, report};
use crate::exit::ExitStatus;
use crate::printer::Printer;
use crate::settings::{RunSettings, Source};

/// Samples between two progress-bar updates.
const PROGRESS_EVERY: u64 = 64;

/// Runs the scenario and records it.
pub fn run(args: &RunArgs) -> Result<ExitStatus, CliError> {
    let settings = RunSettings::resolve(args)?;
    let printer = Printer::new(settings.quiet);
    let scenario = &settings.scenario;
    // The simulation runs on this thread and encodes the messages straight into chunks; the
    // writer thread compresses and writes them, and this thread compresses a chunk itself
    // when the writer is still busy (the library's defaults; benches/record_throughput.rs).
    let mut record = RecordSettings::default();
    record.metadata.insert(
        "source".to_owned(),
        match &settings.source {
            Source::File(p) => p.display().to_string(),
            Source::Builtin(n) => format!("built-in {n}"),
        },
    );
    record
        .metadata
        .insert("overrides".to_owned(), settings.overrides.join(" "));
    let mut recorder = Recorder::create(&settings.output, scenario, record)?;
    let stop = crate::signals::stop_flag("finalizing the recording");

    let time = scenario.spec().time;
    let millis = |t: f64| ((t - time.start).max(0.0) * 1e3) as u64;
    let bar = printer.progress(millis(time.end));
    let wall = Instant::now();
    let mut write_error = None;
    let mut count = 0u64;
    let interrupt = crate::signals::interrupt(&stop);
    let overrides = RunOverrides {
        interrupt: Some(&interrupt),
        ..RunOverrides::default()
    };
    let result = scenario.run_streaming_with(&overrides, |s| {
        if write_error.is_some() {
            return;
        }
        if let Err(e) = recorder.sample(s) {
            write_error = Some(e);
            return;
        }
        count += 1;
        if let Some(bar) = &bar
            && count.is_multiple_of(PROGRESS_EVERY)
        {
            bar.set_position(millis(s.t));
            let speed = (s.t - time.start) / wall.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(format!("{:.2} s, {speed:.0}x real time", s.t));
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    if let Err(f) = &result
        && matches!(
            f.error,
            Error::Integration(IntegrationError::Interrupted { .. })
        )
    {
        interrupted(recorder, &settings, printer, wall);
    }
    if let Some(e) = write_error {
        // Dropping the writer finalizes what it can.
        drop(recorder);
        return Err(e.into());
    }
    let summary = recorder.finish(&Outcome::of_streaming(&result))?;
    match result {
        Ok(run) => {
            printer.summary(&summary_line(
                &settings,
                &summary,
                &format!("completed at t = {}", fmt_t(run.t)),
                Some(run.stats.nfev),
                wall,
            ));
            Ok(ExitStatus::Success)
        }
        Err(failed) => {
            let t = auv_record::failure_time(&failed.error)
                .or(summary.last.as_ref().map(|s| s.t))
                .unwrap_or(time.start);
            printer.summary(&summary_line(
                &settings,
                &summary,
                &format!("ended early at t = {}", fmt_t(t)),
                Some(failed.partial.stats.nfev),
                wall,
            ));
            match failed.error {
                Error::Scenario(_) | Error::InvalidParameter { .. } => {
                    Err(CliError::new(failed.error.to_string()))
                }
                error => {
                    eprintln!(
                        "auv: run ended early: {} (the recording `{}` holds the run up to it)",
                        describe(&error),
                        settings.output.display(),
                    );
                    Ok(ExitStatus::Failure)
                }
            }
        }
    }
}

/// The run's error, naming a singularity by its stable name.
fn describe(error: &Error) -> String {
    match error {
        Error::Singularity(e) => format!("singularity `{}`: {e}", e.kind.name()),
        Error::Integration(e) => format!("integration failure: {e}"),
        other => other.to_string(),
    }
}

/// Finalizes the recording after SIGINT/SIGTERM and exits with 130.
fn interrupted(recorder: Recorder, settings: &RunSettings, printer: Printer, wall: Instant) -> ! {
    match recorder.finish(&Outcome::Interrupted) {
        Ok(summary) => {
            let t = summary.last.as_ref().map_or(f64::NAN, |s| s.t);
            printer.summary(&summary_line(
                settings,
                &summary,
                &format!("interrupted at t = {}", fmt_t(t)),
                None,
                wall,
            ));
            eprintln!(
                "auv: interrupted; the recording `{}` is complete up to t = {}",
                settings.output.display(),
                fmt_t(t)
            );
            std::process::exit(ExitStatus::Interrupted as i32);
        }
        Err(e) => {
            report(&e.into());
            std::process::exit(ExitStatus::Error as i32);
        }
    }
}

fn fmt_t(t: f64) -> String {
    format!("{t:.6}")
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_owned()
        + " s"
}

fn final_errors(last: Option<&ScenarioSample>) -> String {
    let Some(s) = last else {
        return "no samples".to_owned();
    };
    let errors = match (s.guidance, s.q_error(), s.x_error()) {
        (Some(g), _, _) => format!(
            "cross-track {:+.3} m, vertical-track {:+.3} m, leg {}, s = {:.1} m",
            g.errors.cross, g.errors.vertical, g.segment, g.s
        ),
        (None, Some(eq), Some(ex)) => format!(
            "|p - p_d| = {:.3e} m, |q - q_d| = {:.3e}, |x - x_d| = {:.3e}",
            eq.fixed_rows::<3>(0).norm(),
            eq.norm(),
            ex.norm()
        ),
        (None, ..) => format!(
            "|p| = {:.3e} m, |q| = {:.3e}, |x| = {:.3e} (target: the origin)",
            s.q.fixed_rows::<3>(0).norm(),
            s.q.norm(),
            s.x.norm()
        ),
    };
    // On the 6-DOF model: the sway/heave the kinematic controller does not model, and how well
    // the inner loop follows the command v_c (= the sample's v).
    match &s.dynamics {
        None => errors,
        Some(d) => format!(
            "{errors}, sideslip {:.1} deg, |(v, w)| = {:.3} m/s, |[u, p, q, r] - v_c| = {:.1e}",
            d.sideslip.to_degrees(),
            d.nu.fixed_rows::<2>(1).norm(),
            (VelocityLoop::actuated(&d.nu) - s.v).amax()
        ),
    }
}

fn summary_line(
    settings: &RunSettings,
    summary: &RecordSummary,
    how: &str,
    nfev: Option<usize>,
    wall: Instant,
) -> String {
    let nfev = nfev.map_or_else(|| "nfev n/a".to_owned(), |n| format!("nfev {n}"));
    let saturated = summary
        .time_saturated
        .map_or_else(String::new, |t| format!("; actuators saturated {t:.1} s"));
    format!(
        "{}: {how}; final {}{saturated}; {nfev}; {} samples, {} messages; {:.2} s wall -> {}\n",
        settings.scenario.name(),
        final_errors(summary.last.as_ref()),
        summary.samples,
        summary.messages,
        wall.elapsed().as_secs_f64(),
        display(&settings.output)
    )
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
