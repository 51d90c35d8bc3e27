//! The `wagon` program's commands. Each command has an `Args` struct (clap
//! derive) and a `run(&Args) -> Result<(), CliError>`; `src/main.rs`
//! lists them.

mod bench_output;
pub mod bogie_test;
mod build_cost;
pub mod compare;
pub mod critical;
pub mod curving;
pub mod figures;
pub mod hunting;
pub mod models;
pub mod modes;
pub mod output;
pub mod profiles;
pub mod report;
pub mod rig;
pub mod rig_study;
pub mod springs;
pub mod stability;
pub mod sweep;
pub mod track;

use std::fmt;

/// Why a command failed. Bad input exits with code 2 (as clap's own usage
/// errors do), a failure while running with code 1.
#[derive(Debug)]
pub enum CliError {
    /// The user asked for something invalid; the message says how to fix it.
    BadInput(String),
    /// The run itself failed (I/O, solver).
    Failed(String),
    /// Ctrl-C stopped the run; what it had computed is kept.
    Interrupted(String),
}

impl CliError {
    /// The error of a run that stopped before its end after writing what it
    /// recorded: `message`, with the write's own failure added if `written`
    /// failed too; `interrupted` for Ctrl-C, a failure otherwise.
    pub fn stopped(interrupted: bool, mut message: String, written: Result<(), CliError>) -> Self {
        if let Err(e) = written {
            message += &format!("; writing them failed too: {e}");
        }
        if interrupted {
            CliError::Interrupted(message)
        } else {
            CliError::Failed(message)
        }
    }

    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::BadInput(_) => 2,
            CliError::Failed(_) => 1,
            CliError::Interrupted(_) => crate::interrupt::EXIT_STATUS,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::BadInput(m) | CliError::Failed(m) | CliError::Interrupted(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for CliError {}

impl From<output::OutputError> for CliError {
    fn from(e: output::OutputError) -> Self {
        match e {
            // A results folder that cannot be made is a bad --out.
            output::OutputError::CreateFolder { .. } => CliError::BadInput(e.to_string()),
            _ => CliError::Failed(e.to_string()),
        }
    }
}

impl From<crate::report::ReportError> for CliError {
    fn from(e: crate::report::ReportError) -> Self {
        CliError::Failed(e.to_string())
    }
}

impl From<crate::plot::PlotError> for CliError {
    fn from(e: crate::plot::PlotError) -> Self {
        CliError::Failed(e.to_string())
    }
}
