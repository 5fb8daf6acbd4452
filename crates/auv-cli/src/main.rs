//! `auv`: the command-line front end of auv-core.

use clap::Parser;

/// Modeling, control design and simulation of autonomous underwater vehicles.
///
/// Scenario runs recorded to MCAP are added by the `run` command (issue #5); this release
/// provides the library and the Python module.
#[derive(Debug, Parser)]
#[command(name = "auv", version, about, long_about)]
struct Cli {}

fn main() {
    let _cli = Cli::parse();
    println!(
        "auv {}: no command given; see `auv --help`.",
        env!("CARGO_PKG_VERSION")
    );
}
