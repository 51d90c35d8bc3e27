//! `wagon sweep`: hunting cases over speeds and disturbances in parallel,
//! resumable, shardable across machines and mergeable (crate::sweep); the
//! bifurcation table, its plot (the source's Figure 2.8) and the threshold
//! disturbance per speed.

use super::hunting::ParameterArgs;
use super::output::OutputDir;
use super::CliError;
use crate::flange::{self, FlangeOnset};
use crate::hunting::{self, HuntingCase};
use crate::plot::{self, PlotSpec, Series};
use crate::report;
use crate::sweep::{
    bifurcation_csv, parse_range, thresholds, CaseRecord, FailedCase, Shard, SweepDir,
    SweepSettings, Threshold,
};
use crate::units;
use crate::vehicle::{self, VehicleEntry};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Speeds in m/s: from..to:step (inclusive) or one value.
    #[arg(long, default_value = "19..24:1")]
    pub speeds: String,
    /// Disturbances in mm: from..to:step (inclusive) or one value.
    #[arg(long, default_value = "1..6:0.5")]
    pub disturbances: String,
    /// Simulated time of each case.
    #[arg(long, value_parser = units::time, default_value = "15s")]
    pub duration: f64,
    /// Cases run at once (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only share i of N of the cases (0 <= i < N), e.g. a Slurm array
    /// task's `$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, default_value = "0/1")]
    pub shard: String,
    /// Join the sweep folders of finished shards into --out instead of running.
    #[arg(long, num_args = 1.., value_name = "DIR")]
    pub merge: Vec<PathBuf>,
    /// The wagon model (`wagon models` lists them), or a model file
    /// `PATH.model` to run without a rebuild.
    #[arg(long, alias = "model-file", default_value = vehicle::DEFAULT_MODEL)]
    pub model: String,
    /// How the model's programs run; default: compiled for a built-in
    /// model, jit for a model file.
    #[arg(long, value_enum)]
    pub backend: Option<vehicle::Backend>,
    #[command(flatten)]
    pub parameters: ParameterArgs,
    /// Results folder: the sweep's case files, then its tables and plots.
    #[arg(long, default_value = "out/sweep")]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct Summary<'a> {
    #[serde(flatten)]
    settings: &'a SweepSettings,
    /// How the model's programs ran: `compiled`, `jit` or `interpreter`
    /// (not known for a merge of shards' folders).
    backend: Option<&'static str>,
    hunting_criterion: &'static str,
    thresholds: &'a [Threshold],
    cases: usize,
    hunting_cases: usize,
    /// Cases whose integration failed, with the reason (left out of the
    /// table and the thresholds).
    failed_cases: &'a [FailedCase],
    /// Sum of the cases' wall times (not the sweep's: cases run in parallel).
    case_wall_time_s: f64,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if !args.merge.is_empty() {
        return merge(args);
    }
    let bad = CliError::BadInput;
    // Bad parameters are refused before any case runs.
    let entry =
        vehicle::vehicle_on(&args.model, args.backend).map_err(|e| bad(format!("--model: {e}")))?;
    let mut wagon = entry.build().map_err(CliError::Failed)?;
    args.parameters.apply(&entry, wagon.as_mut())?;
    let settings = SweepSettings {
        model: args.model.clone(),
        duration_s: args.duration,
        speeds_m_per_s: parse_range(&args.speeds, 1.0).map_err(|e| bad(format!("--speeds {e}")))?,
        disturbances_m: parse_range(&args.disturbances, 1e-3)
            .map_err(|e| bad(format!("--disturbances {e}")))?,
        set: args.parameters.items(&entry)?,
    };
    for case in settings.cases() {
        case.check()?;
    }
    super::hunting::check_speeds(wagon.as_mut(), "--speeds", &settings.speeds_m_per_s)?;
    let shard = Shard::parse(&args.shard).map_err(bad)?;
    let jobs = match args.jobs {
        Some(0) => return Err(bad("--jobs must be at least 1".into())),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    let dir = SweepDir::open(&args.out, &settings).map_err(bad)?;
    let mut todo = Vec::new();
    for case in settings.shard_cases(shard) {
        if !dir.has_run(&case).map_err(CliError::Failed)? {
            todo.push(case);
        }
    }
    let onset = flange::standard_onset().map_err(CliError::Failed)?;
    let started = std::time::Instant::now();
    crate::interrupt::install();
    let failures = run_cases(&dir, &entry, &todo, jobs, onset)?;
    if crate::interrupt::requested() {
        let c = dir.collect().map_err(CliError::Failed)?;
        return Err(CliError::Interrupted(format!(
            "interrupted: {} of {} cases of the sweep are finished and kept in {}; run the \
             same command to go on",
            c.finished.len() + c.failed.len(),
            c.finished.len() + c.failed.len() + c.missing.len(),
            dir.path().display()
        )));
    }
    eprintln!(
        "ran {} case(s) on {jobs} thread(s) in {:.1} s wall",
        todo.len() - failures.len(),
        started.elapsed().as_secs_f64()
    );
    if !failures.is_empty() {
        return Err(CliError::Failed(format!(
            "{} case(s) failed (rerun the same command to retry them): {}",
            failures.len(),
            failures.join("; ")
        )));
    }
    finish(&dir, shard, Some(entry.backend()))
}

/// Runs the cases on `jobs` threads, storing each as it finishes; returns
/// the failed cases' messages.
fn run_cases(
    dir: &SweepDir,
    entry: &VehicleEntry,
    todo: &[HuntingCase],
    jobs: usize,
    onset: FlangeOnset,
) -> Result<Vec<String>, CliError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start {jobs} threads: {e}")))?;
    let bar = ProgressBar::new(todo.len() as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "sweep [{bar:40}] {pos}/{len} cases (elapsed {elapsed}, left {eta}) {msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    let parameters = ParameterArgs {
        params: None,
        set: dir.settings.set.clone(),
    };
    let outcomes: Vec<Result<(), String>> = pool.install(|| {
        todo.par_iter()
            .map(|case| {
                if crate::interrupt::requested() {
                    return Err("not started: interrupted".to_string());
                }
                let mut wagon = entry.build()?;
                parameters
                    .apply(entry, wagon.as_mut())
                    .map_err(|e| e.to_string())?;
                let what = format!("{} m/s, {} mm", case.speed, case.disturbance * 1e3);
                let result = match hunting::run_hunting(wagon.as_mut(), case, onset, |_| {}) {
                    Ok(result) => result,
                    // A failed integration is a result of the case: recorded,
                    // not run again on resumption.
                    // Interrupted: not a result, run again on resumption.
                    Err(hunting::HuntingError::Failed(run)) if run.interrupted() => {
                        return Err(format!("{what}: interrupted"));
                    }
                    Err(e @ hunting::HuntingError::Failed(_)) => {
                        dir.store_failure(&FailedCase {
                            model: dir.settings.model.clone(),
                            case: case.clone(),
                            reason: e.to_string(),
                        })
                        .map_err(|e| format!("{what}: {e}"))?;
                        bar.inc(1);
                        return Ok(());
                    }
                    Err(e) => return Err(format!("{what}: {e}")),
                };
                dir.store(&CaseRecord {
                    model: dir.settings.model.clone(),
                    case: case.clone(),
                    analysis: result.summary.analysis.clone(),
                    steps: result.summary.solver.steps,
                    wall_time_s: result.summary.wall_time_s,
                })
                .map_err(|e| format!("{what}: {e}"))?;
                bar.inc(1);
                bar.set_message(what);
                Ok(())
            })
            .collect()
    });
    bar.finish_and_clear();
    Ok(outcomes.into_iter().filter_map(Result::err).collect())
}

/// Writes the tables and plot once every case is in; else says what is left.
fn finish(dir: &SweepDir, shard: Shard, backend: Option<&'static str>) -> Result<(), CliError> {
    let collected = dir.collect().map_err(CliError::Failed)?;
    let (records, failed, missing) = (collected.finished, collected.failed, collected.missing);
    if !missing.is_empty() {
        println!(
            "shard {}/{} done; {} of {} cases of the sweep in {}; join the shards' folders \
             with `wagon sweep --merge DIR... --out DIR`",
            shard.index,
            shard.count,
            records.len() + failed.len(),
            records.len() + failed.len() + missing.len(),
            dir.path().display()
        );
        return Ok(());
    }
    let out = OutputDir::create(dir.path())?;
    let path = out.file("bifurcation.csv");
    std::fs::write(&path, bifurcation_csv(&records))
        .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    let settings = &dir.settings;
    let thresholds = thresholds(settings, &records);
    out.write_json(
        "summary.json",
        &Summary {
            settings,
            backend,
            hunting_criterion: hunting::HUNTING_CRITERION,
            thresholds: &thresholds,
            cases: records.len(),
            hunting_cases: records.iter().filter(|r| r.analysis.hunting).count(),
            failed_cases: &failed,
            case_wall_time_s: records.iter().map(|r| r.wall_time_s).sum(),
        },
    )?;
    plot_bifurcation(&out, settings, &records)?;
    report::write(out.path(), "wagon sweep")?;
    for t in &thresholds {
        let mm = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.2} mm", v * 1e3));
        println!(
            "{} m/s: threshold {} (largest decaying {}, smallest hunting {})",
            t.speed_m_per_s,
            mm(t.threshold_m),
            mm(t.largest_decaying_m),
            mm(t.smallest_hunting_m)
        );
    }
    println!("results and report.html in {}", out.path().display());
    if !failed.is_empty() {
        let list: Vec<String> = failed
            .iter()
            .map(|f| {
                format!(
                    "{} m/s {} mm ({}): {}",
                    f.case.speed,
                    f.case.disturbance * 1e3,
                    dir.failure_file(&f.case).display(),
                    f.reason
                )
            })
            .collect();
        return Err(CliError::Failed(format!(
            "{} case(s) failed, recorded in summary.json and left out of the table (delete a \
             case's .failed.json to run it again): {}",
            failed.len(),
            list.join("; ")
        )));
    }
    Ok(())
}

/// Amplitude against disturbance, one curve per speed (Figure 2.8).
fn plot_bifurcation(
    out: &OutputDir,
    settings: &SweepSettings,
    records: &[CaseRecord],
) -> Result<(), CliError> {
    let curves: Vec<(String, Vec<f64>, Vec<f64>)> = settings
        .speeds_m_per_s
        .iter()
        .map(|&v| {
            let at: Vec<&CaseRecord> = records.iter().filter(|r| r.case.speed == v).collect();
            (
                format!("{v} m/s"),
                at.iter().map(|r| r.case.disturbance * 1e3).collect(),
                at.iter().map(|r| r.analysis.amplitude_m * 1e3).collect(),
            )
        })
        .collect();
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, x, y)| Series { name, x, y })
        .collect();
    plot::lines_from_zero(
        &out.file("bifurcation.png"),
        &PlotSpec {
            title: "Leading wheelset amplitude against disturbance",
            x_label: "disturbance amplitude [mm]",
            y_label: "amplitude over the last 5 s [mm]",
            series: &series,
        },
    )?;
    Ok(())
}

/// `--merge`: joins the case files of shard folders of one sweep into --out.
fn merge(args: &Args) -> Result<(), CliError> {
    let bad = CliError::BadInput;
    let settings = SweepDir::read_settings(&args.merge[0]).map_err(bad)?;
    let mut shards = Vec::new();
    for path in &args.merge {
        let other = SweepDir::read_settings(path).map_err(bad)?;
        if other != settings {
            return Err(bad(format!(
                "{} and {} hold different sweeps: merge only shards of one sweep",
                args.merge[0].display(),
                path.display()
            )));
        }
        shards.push(SweepDir::open(path, &settings).map_err(bad)?);
    }
    let target = SweepDir::open(&args.out, &settings).map_err(bad)?;
    let mut missing = Vec::new();
    for case in settings.cases() {
        if target.has_run(&case).map_err(CliError::Failed)? {
            continue;
        }
        let mut found = false;
        for shard in &shards {
            if let Some(r) = shard.done(&case).map_err(CliError::Failed)? {
                target.store(&r).map_err(CliError::Failed)?;
            } else if let Some(f) = shard.failed(&case).map_err(CliError::Failed)? {
                target.store_failure(&f).map_err(CliError::Failed)?;
            } else {
                continue;
            }
            found = true;
            break;
        }
        if !found {
            missing.push(format!("{} m/s {} mm", case.speed, case.disturbance * 1e3));
        }
    }
    if !missing.is_empty() {
        return Err(CliError::Failed(format!(
            "the shards lack {} case(s) of the sweep (run the missing shards first): {}",
            missing.len(),
            missing.join(", ")
        )));
    }
    finish(&target, Shard::WHOLE, None)
}
