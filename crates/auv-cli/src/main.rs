//! `auv`: run AUV scenarios and record them to MCAP files that open in Foxglove.
//!
//! `main` only parses the arguments, runs the command and turns its result into the exit
//! code; see [`ExitStatus`].

mod args;
mod commands;
mod error;
mod exit;
mod overrides;
mod printer;
mod reader;
mod settings;
mod signals;

use std::process::ExitCode;

use clap::Parser;

use crate::args::Cli;
use crate::exit::ExitStatus;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version print and succeed; usage errors exit 2 (clap's own code).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() {
                ExitStatus::Error as u8
            } else {
                ExitStatus::Success as u8
            });
        }
    };
    match commands::run(cli) {
        Ok(status) => status.into(),
        Err(e) => {
            error::report(&e);
            ExitStatus::Error.into()
        }
    }
}
