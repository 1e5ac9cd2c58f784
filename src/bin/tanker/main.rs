//! `tanker`: the command-line face of tanker-slosh (INTERFACES.md, "Command line").

use clap::{Parser, Subcommand};

mod pendulum;
mod report;
mod simulate;
mod studies;
mod threshold;

#[derive(Parser)]
#[command(
    name = "tanker",
    version,
    about = "Rollover physics of partially filled tank vehicles"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a maneuver and write the FMU outputs as CSV.
    Simulate(simulate::SimulateArgs),
    /// Trammel-pendulum parameters of a tank at one fill (paper eq 39 or modal FE).
    Pendulum(pendulum::PendulumArgs),
    /// Quasi-static rollover thresholds of the tractor tank-semitrailer [g].
    Threshold(threshold::ThresholdArgs),
    /// The paper's studies as SVG plots and one HTML page comparing them with the paper's claims.
    Report(report::ReportArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Threshold(a) => threshold::run(a),
        Command::Pendulum(a) => pendulum::run(a),
        Command::Report(a) => report::run(a),
    };
    if let Err(msg) = result {
        eprintln!("tanker: {msg}");
        std::process::exit(2);
    }
}
