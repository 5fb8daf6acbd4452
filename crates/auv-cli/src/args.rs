//! The command line: one struct per subcommand; the doc comments are the `--help` text.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Run AUV scenarios (Wadoo & Kachroo, chapters 4–6) and record them to MCAP files that open in
/// Foxglove.
///
/// Exit codes: 0 success; 1 the run ended early (singularity or integration failure; the
/// recording is still valid); 2 bad arguments, bad scenario, I/O or internal error; 130
/// interrupted (Ctrl-C or SIGTERM; the recording is still valid).
#[derive(Debug, Parser)]
#[command(
    name = "auv",
    version,
    propagate_version = true,
    after_help = "Examples:\n  auv scenarios\n  auv run book-4.3 -o tracking.mcap\n  auv scenarios show book-4.3 > my.toml\n  auv run my.toml --set time.end=30 --set controller.poles=[-1,-1,-1,-1,-1,-1]\n  auv inspect tracking.mcap\n  auv export tracking.mcap --csv tracking-csv/\n  auv monte-carlo book-6.2-robust-backstepping-both --runs 200 --compare-nominal"
)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario and record it to an MCAP file.
    Run(RunArgs),
    /// List the built-in book scenarios, or print one as TOML.
    Scenarios(ScenariosArgs),
    /// Show what an MCAP recording holds: channels, counts, time range, scenario, result.
    Inspect(InspectArgs),
    /// Export an MCAP recording as one CSV file per channel.
    Export(ExportArgs),
    /// Run many perturbed copies of a scenario in parallel and report error statistics.
    MonteCarlo(MonteCarloArgs),
}

/// Run a Monte Carlo study of a scenario: many runs with perturbed initial states, inertia and
/// random-disturbance seeds, in parallel. Deterministic for a given --seed whatever --threads.
///
/// Prints the statistics of the final configuration error ‖q − q_d‖ (q_d = 0 for point
/// stabilization), of ∫‖e‖²dt and of the effort ∫‖v‖²dt; with --compare-nominal, the same
/// study of the nominal controller (the scenario without its robust terms) under the same
/// perturbations. A failed run (singularity, integrator failure) is counted, never fatal.
/// Exit code 1 when any run failed.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  auv monte-carlo book-6.2-robust-backstepping-both --runs 200 --compare-nominal\n  auv monte-carlo book-6.1-tracking-redesign --runs 1000 --spread-position 0.2 --csv runs.csv\n  auv monte-carlo my.toml --seed 7 --threads 2 --mass-spread 0.2"
)]
pub struct MonteCarloArgs {
    /// The scenario: a TOML file, or the name (or unique prefix) of a built-in scenario.
    pub scenario: String,

    /// Number of runs.
    #[arg(long, default_value_t = 100)]
    pub runs: usize,

    /// Seed of the study.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,

    /// Worker threads [default: one per core].
    #[arg(long)]
    pub threads: Option<usize>,

    /// Half-width of the uniform perturbation of the initial position x, y, z (m).
    #[arg(long, default_value_t = 0.1, value_name = "M")]
    pub spread_position: f64,

    /// Half-width of the uniform perturbation of the initial roll, pitch, yaw (rad).
    #[arg(long, default_value_t = 0.05, value_name = "RAD")]
    pub spread_attitude: f64,

    /// Relative half-width of the perturbation of the reduced model's inertia (0.2 = ±20 %).
    #[arg(long, default_value_t = 0.0, value_name = "F")]
    pub mass_spread: f64,

    /// Relative half-width of the perturbation of the REMUS 100 plant's added mass and damping
    /// (0.2: each scaled by an independent factor in [0.8, 1.2] per run; the inner loop keeps
    /// the nominal model). Needs a scenario with `[model] kind = "remus100"`.
    #[arg(long, default_value_t = 0.0, value_name = "F")]
    pub hydrodynamics_spread: f64,

    /// Keep the scenario's random-disturbance seeds in every run (default: a new seed per run).
    #[arg(long)]
    pub same_noise: bool,

    /// Also run the nominal controller (the scenario without redesign terms) on the same
    /// perturbations, and print both.
    #[arg(long)]
    pub compare_nominal: bool,

    /// Write the per-run metrics to a CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,

    /// Override a scenario value, as for `auv run`. Repeatable.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,

    /// Print nothing but the table and errors (no progress bar).
    #[arg(short, long)]
    pub quiet: bool,
}

/// Run a scenario and record it to an MCAP file.
///
/// The recording holds the vehicle's pose and path, the reference, the closed-loop state and
/// errors, and events (see docs/foxglove.md); log times are simulation time in nanoseconds.
/// A progress bar shows on a terminal unless --quiet. Ctrl-C stops the run and still leaves a
/// valid file.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  auv run book-4.3\n  auv run examples/scenarios/book-4.4-dynamic-feedback.toml -o dfl.mcap\n  auv run book-4.3 --set time.end=60 --rate 50 --rtol 1e-8 --atol 1e-10\n  auv run my.toml --set reference.amplitude=2 --set controller.kind=\\\"approximate-linearization\\\""
)]
pub struct RunArgs {
    /// The scenario: a TOML file, or the name (or unique prefix) of a built-in scenario.
    pub scenario: String,

    /// The output file [default: NAME.mcap in the current directory, NAME the scenario's name].
    #[arg(short, long, value_name = "OUT.mcap")]
    pub output: Option<PathBuf>,

    /// Override a scenario value: `--set time.end=30`, `--set reference.origin=[0,0,2]`.
    /// The value is read as TOML (a number, array, boolean or quoted string), or as a plain
    /// string when it is not valid TOML. Repeatable.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,

    /// Relative tolerance of the integrator (sets solver.rtol).
    #[arg(long, value_name = "R")]
    pub rtol: Option<f64>,

    /// Absolute tolerance of the integrator (sets solver.atol).
    #[arg(long, value_name = "A")]
    pub atol: Option<f64>,

    /// Output rate in samples per simulated second (sets time.step = 1/HZ).
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,

    /// Print nothing but errors: no progress bar, no summary line.
    #[arg(short, long)]
    pub quiet: bool,
}

/// List the built-in book scenarios, or print one as TOML.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  auv scenarios\n  auv scenarios show book-4.3 > my.toml")]
pub struct ScenariosArgs {
    /// What to do (default: list them).
    #[command(subcommand)]
    pub action: Option<ScenariosAction>,
}

/// What `auv scenarios` does.
#[derive(Debug, Subcommand)]
pub enum ScenariosAction {
    /// Print a built-in scenario's TOML (the way to start a new scenario file).
    Show(ShowArgs),
}

/// Print a built-in scenario's TOML.
#[derive(Debug, Args)]
#[command(after_help = "Example:\n  auv scenarios show book-4.3 > my.toml")]
pub struct ShowArgs {
    /// The scenario's name, or a prefix naming exactly one (`book-4.3`).
    pub name: String,
}

/// Show what an MCAP recording holds.
#[derive(Debug, Args)]
#[command(after_help = "Example:\n  auv inspect book-4.3-approximate-linearization.mcap")]
pub struct InspectArgs {
    /// The recording.
    #[arg(value_name = "FILE.mcap")]
    pub file: PathBuf,
}

/// Export an MCAP recording as CSV.
///
/// Writes one CSV file per channel (`auv_state.csv`, `auv_pose.csv`, `tf.csv`, …) with
/// columns `log_time_ns` then the message's fields flattened with dots (`t`, `q.x`,
/// `error.y`, `zeta.0`). Path messages (`/auv/path`) are skipped unless --paths, as each
/// holds a whole path.
#[derive(Debug, Args)]
#[command(
    after_help = "Example:\n  auv export run.mcap --csv run-csv/\n  python -c \"import pandas as pd; print(pd.read_csv('run-csv/auv_state.csv')['error.y'])\""
)]
pub struct ExportArgs {
    /// The recording.
    #[arg(value_name = "FILE.mcap")]
    pub file: PathBuf,

    /// The directory to write the CSV files to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub csv: PathBuf,

    /// Also export the path channels (one row per pose, with a `message` column).
    #[arg(long)]
    pub paths: bool,
}
