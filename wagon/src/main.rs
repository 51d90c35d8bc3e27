//! `wagon`: a freight wagon with three-piece bogies, its parts and rigs.

use clap::{Parser, Subcommand};
use std::process::ExitCode;
use studies::cli::{self, CliError};

/// Multibody dynamics of a freight wagon with three-piece bogies.
///
/// With no command, runs the main job: `wagon hunting` on its defaults
/// (empty wagon, 23 m/s, 5 mm disturbance, 15 s, results in out/hunting).
#[derive(Parser)]
#[command(name = "wagon", version)]
struct Wagon {
    #[command(subcommand)]
    command: Option<Command>,
}

/// The hunting command's arguments on their defaults (the main job).
#[derive(Parser)]
struct HuntingDefaults {
    #[command(flatten)]
    args: cli::hunting::Args,
}

#[derive(Subcommand)]
enum Command {
    /// Stiffness of the wedge spring set and the bolster spring nest (Table 2.2).
    Springs(cli::springs::Args),
    /// The friction-wedge test rig: one run, results in a folder.
    Rig(cli::rig::Args),
    /// The source's contact-parameter study on the rig, with overlaid loops.
    RigStudy(cli::rig_study::StudyArgs),
    /// Wheel/rail contact geometry: Delta r, contact angles, conicity (EN 15302).
    Profiles(cli::profiles::Args),
    /// A wagon on straight track after a lateral irregularity: hunting or not.
    Hunting(cli::hunting::Args),
    /// Hunting cases over speeds and disturbances in parallel: resumable, shardable, mergeable.
    Sweep(cli::sweep::Args),
    /// Through the entry of a curve and steady in it: angle of attack, Y/Q,
    /// track shift force, T gamma; several --model side by side.
    Curving(cli::curving::Args),
    /// The nonlinear critical speed by the ramp-down method.
    CriticalSpeed(cli::critical::Args),
    /// The same hunting case on several models, side by side (and their thresholds).
    Compare(cli::compare::Args),
    /// The compiled wagon models: degrees of freedom, states, Jacobian size, parameters.
    Models(cli::models::Args),
    /// A bogie on the test stand: warp or rotation cycle, its moment-angle loop.
    BogieTest(cli::bogie_test::Args),
    /// Natural frequencies, damping and mode shapes of the wagon at rest (linearised).
    Modes(cli::modes::Args),
    /// Root locus over speeds and the linear critical speed with its mode.
    Stability(cli::stability::Args),
    /// One HTML page of a results folder: summary tables and plots (hunting,
    /// sweep and stability write theirs).
    Report(cli::report::Args),
    /// The documented figures (docs/validation.md, docs/performance.md,
    /// the benchmark tables of docs/results.md), written from the runs,
    /// benchmarks and builds that produce them, or checked with --check.
    Figures(cli::figures::Args),
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so printing into a closed pipe (`wagon models |
    // head`) would panic; a command-line program ends quietly instead.
    #[cfg(unix)]
    // SAFETY: called first in main, before any thread exists; SIG_DFL is a
    // valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    studies::vehicle::install(vehicles::REGISTRY);
    let wagon = Wagon::parse();
    let command = wagon
        .command
        .unwrap_or_else(|| Command::Hunting(HuntingDefaults::parse_from(["wagon"]).args));
    let result: Result<(), CliError> = match &command {
        Command::Springs(args) => cli::springs::run(args),
        Command::Rig(args) => cli::rig::run(args),
        Command::RigStudy(args) => cli::rig_study::run_study(args),
        Command::Profiles(args) => cli::profiles::run(args),
        Command::Hunting(args) => cli::hunting::run(args),
        Command::Sweep(args) => cli::sweep::run(args),
        Command::CriticalSpeed(args) => cli::critical::run(args),
        Command::Curving(args) => cli::curving::run(args),
        Command::Compare(args) => cli::compare::run(args),
        Command::Models(args) => cli::models::run(args),
        Command::BogieTest(args) => cli::bogie_test::run(args),
        Command::Modes(args) => cli::modes::run(args),
        Command::Stability(args) => cli::stability::run(args),
        Command::Report(args) => cli::report::run(args),
        Command::Figures(args) => cli::figures::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("wagon: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
