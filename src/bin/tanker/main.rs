//! `tanker`: the command-line face of tanker-slosh (README.md, "Command line").

// As in the library: index loops over parallel arrays and `!(a < b)` tests that refuse NaN are
// deliberate; the report's tables are nested tuples by design.
#![allow(
    clippy::needless_range_loop,
    clippy::neg_cmp_op_on_partial_ord,
    clippy::type_complexity
)]

use clap::{Parser, Subcommand};

/// `println!` for the whole binary: a closed standard output (`tanker ... | head -1`) ends the
/// command quietly with status 0, as the reader asked for no more; other write errors exit 2.
macro_rules! println {
    () => {
        $crate::out_line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::out_line(format_args!($($arg)*))
    };
}

/// Writes one line to standard output (see `println!` above).
pub fn out_line(args: std::fmt::Arguments) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_fmt(args).and_then(|()| o.write_all(b"\n")) {
        exit_on_write_error(e);
    }
}

/// A failed write to standard output: quiet status 0 for a closed pipe, else status 2 with the error.
fn exit_on_write_error(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("tanker: write failed: {e}");
    std::process::exit(2);
}

/// The message of a failed write (exits quietly for a closed pipe).
pub fn write_error(e: std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        exit_on_write_error(e);
    }
    format!("write failed: {e}")
}

mod lift;
mod load;
mod pendulum;
mod report;
mod rollover;
mod simulate;
mod studies;
mod threshold;
mod vehicle_file;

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
    /// Dynamic rollover thresholds in steer manoeuvres (one case, or a sweep with a table and plots).
    Rollover(rollover::RolloverArgs),
    /// The load element (the liquid's force and moment on the tank, MODEL.md section 10) for a
    /// recorded motion: --input motion.csv (time and the tank's specific force, angular velocity
    /// and acceleration in the tank frame) -> CSV of force_x..moment_z and the pendulums.
    Load(load::LoadArgs),
    /// The tilt-table test (SAE J2180, ISO 16333, UN ECE R111): the angle of a slowly tilted plane
    /// at which all wheels of one side lift (single unit: unilateral contact; tractor-semitrailer:
    /// section 3's quasi-static model on the tilted plane).
    Tilt(lift::TiltArgs),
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
        Command::Rollover(a) => rollover::run(a),
        Command::Load(a) => load::run(a),
        Command::Tilt(a) => lift::tilt(a),
    };
    if let Err(msg) = result {
        eprintln!("tanker: {msg}");
        std::process::exit(2);
    }
}
