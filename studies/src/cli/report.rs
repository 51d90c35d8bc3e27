//! `wagon report DIR`: the HTML page of any results folder with a
//! `summary.json` (hunting, sweep and stability write theirs themselves).

use super::CliError;
use crate::report;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The results folder of a run (it has a summary.json).
    pub dir: PathBuf,
    /// The page's title.
    #[arg(long, default_value = "wagon results")]
    pub title: String,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if !args.dir.is_dir() {
        return Err(CliError::BadInput(format!(
            "{}: not a folder; give the results folder of a run (its --out)",
            args.dir.display()
        )));
    }
    let path = report::write(&args.dir, &args.title).map_err(|e| match e {
        report::ReportError::NoSummary { .. } | report::ReportError::BadSummary { .. } => {
            CliError::BadInput(e.to_string())
        }
        report::ReportError::Io { .. } => CliError::Failed(e.to_string()),
    })?;
    println!("report in {}", path.display());
    Ok(())
}
