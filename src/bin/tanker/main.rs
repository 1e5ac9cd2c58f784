//! `tanker`: the command-line face of tanker-slosh (INTERFACES.md, "Command line").

use clap::{Parser, Subcommand};

mod simulate;
mod threshold;

#[derive(Parser)]
#[command(name = "tanker", version, about = "Rollover physics of partially filled tank vehicles")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a maneuver and write the FMU outputs as CSV.
    Simulate(simulate::SimulateArgs),
    /// Quasi-static rollover thresholds of the tractor tank-semitrailer [g].
    Threshold(threshold::ThresholdArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Threshold(a) => threshold::run(a),
    };
    if let Err(msg) = result {
        eprintln!("tanker: {msg}");
        std::process::exit(2);
    }
}
