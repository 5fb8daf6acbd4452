//! One file per command.

mod export;
mod inspect;
mod monte_carlo;
mod run;
mod scenarios;

use crate::args::{Cli, Command};
use crate::error::CliError;
use crate::exit::ExitStatus;

/// Runs the command.
///
/// # Errors
/// A [`CliError`] for exit code 2.
pub fn run(cli: Cli) -> Result<ExitStatus, CliError> {
    match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Scenarios(args) => scenarios::scenarios(&args),
        Command::Inspect(args) => inspect::inspect(&args),
        Command::Export(args) => export::export(&args),
        Command::MonteCarlo(args) => monte_carlo::monte_carlo(&args),
    }
}
