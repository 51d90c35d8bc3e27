//! `wagon compare`: the same hunting case on several wagon models, side by
//! side: overlaid time histories and phase planes, a table of the summary
//! figures with their differences from the first model, and optionally
//! each model's hunting threshold per speed (a sweep per model, resumable).

use super::hunting::{check_speeds, CaseArgs, ParameterArgs};
use super::output::OutputDir;
use super::sweep;
use super::CliError;
use crate::flange;
use crate::hunting::{self, Analysis, HuntingCase};
use crate::plot::{self, PlotSpec, Series};
use crate::sweep::{thresholds, SweepDir, Threshold};
use crate::vehicle::{self, LEAD_LATERAL, LEAD_LATERAL_VELOCITY};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Models to compare, comma-separated; the first is the reference
    /// (`wagon models` lists them).
    #[arg(long, value_delimiter = ',', required = true)]
    pub models: Vec<String>,
    /// The study: `hunting`, or `curving` (`wagon curving` on each model,
    /// with `--speed` and the curve's flags; `docs/curving.md`).
    #[arg(long, default_value = "hunting")]
    pub case: String,
    /// The side-by-side case (its duration is also the thresholds' cases').
    #[command(flatten)]
    pub hunting: CaseArgs,
    /// The curve of `--case curving`.
    #[command(flatten)]
    pub curve: super::curving::CurveArgs,
    /// Parameters changed on every model alike.
    #[command(flatten)]
    pub parameters: ParameterArgs,
    /// Also find each model's hunting threshold at these speeds (m/s,
    /// from..to:step or one value), over `--disturbances`.
    #[arg(long)]
    pub threshold_speeds: Option<String>,
    /// Disturbances in mm for the thresholds: from..to:step.
    #[arg(long, default_value = "1..6:1")]
    pub disturbances: String,
    /// Results folder.
    #[arg(long, default_value = "out/compare")]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct ModelRun {
    model: String,
    #[serde(flatten)]
    analysis: Analysis,
    steps: usize,
    wall_time_s: f64,
    real_time_factor: f64,
}

#[derive(Serialize)]
struct ModelThresholds {
    model: String,
    thresholds: Vec<Threshold>,
}

#[derive(Serialize)]
struct Summary<'a> {
    /// `completed`, or `interrupted` (Ctrl-C during the thresholds: the
    /// side-by-side runs and the thresholds finished by then).
    status: &'static str,
    case: &'a HuntingCase,
    reference: &'a str,
    runs: &'a [ModelRun],
    thresholds: &'a [ModelThresholds],
}

/// The figures of the table: name, unit, value of a run.
fn figures(run: &ModelRun) -> Vec<(&'static str, &'static str, f64)> {
    let a = &run.analysis;
    vec![
        ("amplitude", "mm", a.amplitude_m * 1e3),
        (
            "amplitude over the last second",
            "mm",
            a.last_second_amplitude_m * 1e3,
        ),
        ("hunting", "1 = yes", if a.hunting { 1.0 } else { 0.0 }),
        ("frequency", "Hz", a.frequency_hz.unwrap_or(f64::NAN)),
        (
            "peak lateral velocity",
            "mm/s",
            a.peak_lateral_velocity_m_per_s * 1e3,
        ),
        ("flange contact share", "%", a.flange_contact_share * 100.0),
        ("solver steps", "", run.steps as f64),
        ("wall time", "s", run.wall_time_s),
    ]
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let bad = CliError::BadInput;
    if args.models.len() < 2 {
        return Err(bad(
            "--models needs at least two models, e.g. --models empty,loaded".into(),
        ));
    }
    match args.case.as_str() {
        "hunting" => {}
        "curving" => {
            let case = args.curve.case(args.hunting.speed)?;
            return super::curving::run_models(
                &case,
                &args.models,
                None,
                &args.parameters,
                &Default::default(),
                &args.out,
            );
        }
        other => {
            return Err(bad(format!(
                "--case {other}: the cases are: hunting, curving"
            )))
        }
    }
    let mut entries = Vec::new();
    for (k, m) in args.models.iter().enumerate() {
        if args.models[..k].contains(m) {
            return Err(bad(format!("--models names {m} twice")));
        }
        let entry = vehicle::vehicle(m).map_err(|e| bad(format!("--models: {e}")))?;
        let mut wagon = entry.build().map_err(CliError::Failed)?;
        args.parameters.apply(&entry, wagon.as_mut())?;
        check_speeds(wagon.as_mut(), "--speed", &[args.hunting.case().speed])?;
        entries.push(entry);
    }
    let case = args.hunting.case();
    case.check()?;
    if let Some(s) = &args.threshold_speeds {
        crate::sweep::parse_range(s, 1.0).map_err(|e| bad(format!("--threshold-speeds {e}")))?;
    }
    let out = OutputDir::create(&args.out)?;
    let onset = flange::standard_onset().map_err(CliError::Failed)?;
    eprintln!(
        "compare: {} on {} models at once",
        args.models.join(", "),
        rayon::current_num_threads().min(entries.len())
    );
    crate::interrupt::install();
    let results: Vec<Result<hunting::HuntingResult, CliError>> = entries
        .par_iter()
        .map(|entry| {
            let mut wagon = entry.build().map_err(CliError::Failed)?;
            args.parameters.apply(entry, wagon.as_mut())?;
            hunting::run_hunting(wagon.as_mut(), &case, onset, |_| {}).map_err(|e| match e {
                hunting::HuntingError::Failed(run) if run.interrupted() => {
                    CliError::Interrupted(format!(
                        "interrupted: model {} stopped at t = {:.2} s; nothing compared, \
                         nothing written",
                        entry.name,
                        run.stopped_at().unwrap_or_default()
                    ))
                }
                e => CliError::Failed(format!("model {}: {e}", entry.name)),
            })
        })
        .collect();
    let results: Vec<hunting::HuntingResult> = results.into_iter().collect::<Result<_, _>>()?;
    let runs: Vec<ModelRun> = args
        .models
        .iter()
        .zip(&results)
        .map(|(m, r)| ModelRun {
            model: m.clone(),
            analysis: r.summary.analysis.clone(),
            steps: r.summary.solver.steps,
            wall_time_s: r.summary.wall_time_s,
            real_time_factor: r.summary.real_time_factor,
        })
        .collect();
    write_table(&out, &runs)?;
    plot_overlays(&out, &args.models, &results)?;
    let summary = |status, thresholds: &[ModelThresholds]| {
        out.write_json(
            "summary.json",
            &Summary {
                status,
                case: &case,
                reference: &args.models[0],
                runs: &runs,
                thresholds,
            },
        )
    };
    let mut model_thresholds = Vec::new();
    if let Some(speeds) = &args.threshold_speeds {
        for m in &args.models {
            let dir = args.out.join(format!("sweep-{m}"));
            let swept = sweep::run(&sweep::Args {
                speeds: speeds.clone(),
                disturbances: args.disturbances.clone(),
                duration: args.hunting.duration,
                jobs: None,
                shard: "0/1".into(),
                merge: Vec::new(),
                model: m.clone(),
                backend: None,
                parameters: ParameterArgs {
                    params: args.parameters.params.clone(),
                    set: args.parameters.set.clone(),
                },
                out: dir.clone(),
            });
            if let Err(CliError::Interrupted(why)) = swept {
                summary("interrupted", &model_thresholds)?;
                return Err(CliError::Interrupted(format!(
                    "{why}\nthe side-by-side runs are in {}; the same command goes on with the thresholds",
                    out.path().display()
                )));
            }
            swept?;
            let settings = SweepDir::read_settings(&dir).map_err(CliError::Failed)?;
            let opened = SweepDir::open(&dir, &settings).map_err(CliError::Failed)?;
            let records = opened.collect().map_err(CliError::Failed)?.finished;
            model_thresholds.push(ModelThresholds {
                model: m.clone(),
                thresholds: thresholds(&settings, &records),
            });
        }
        write_thresholds(&out, &model_thresholds)?;
    }
    summary("completed", &model_thresholds)?;
    print_table(&runs);
    for t in &model_thresholds {
        for th in &t.thresholds {
            println!(
                "{}: threshold at {} m/s {}",
                t.model,
                th.speed_m_per_s,
                th.threshold_m
                    .map(|v| format!("{:.2} mm", v * 1e3))
                    .unwrap_or_else(|| "not bracketed".into())
            );
        }
    }
    println!("results in {}", out.path().display());
    Ok(())
}

/// `compare.csv`: one row per figure, a value column per model and the
/// differences of each from the reference (first) model.
fn write_table(out: &OutputDir, runs: &[ModelRun]) -> Result<(), CliError> {
    let mut text = String::from("figure,unit");
    for r in runs {
        text += &format!(",{}", r.model);
    }
    for r in &runs[1..] {
        text += &format!(",{} - {}", r.model, runs[0].model);
    }
    text += "\n";
    let table: Vec<_> = runs.iter().map(figures).collect();
    for (i, (name, unit, _)) in table[0].iter().enumerate() {
        text += &format!("{name},{unit}");
        for row in &table {
            text += &format!(",{}", row[i].2);
        }
        for row in &table[1..] {
            text += &format!(",{}", row[i].2 - table[0][i].2);
        }
        text += "\n";
    }
    std::fs::write(out.file("compare.csv"), text)
        .map_err(|e| CliError::Failed(format!("cannot write compare.csv: {e}")))
}

fn print_table(runs: &[ModelRun]) {
    let table: Vec<_> = runs.iter().map(figures).collect();
    print!("{:<40}", "");
    for r in runs {
        print!(" {:>16}", r.model);
    }
    println!();
    for (i, (name, unit, _)) in table[0].iter().enumerate() {
        let label = if unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} [{unit}]")
        };
        print!("{label:<40}");
        for row in &table {
            print!(" {:>16.3}", row[i].2);
        }
        println!();
    }
}

/// `thresholds.csv`: per speed and model the threshold, the largest
/// decaying and the smallest hunting disturbance [mm]; an empty cell where
/// the grid does not bracket the threshold (every case decays, or hunts).
fn write_thresholds(out: &OutputDir, models: &[ModelThresholds]) -> Result<(), CliError> {
    let mm = |v: Option<f64>| v.map(|v| format!("{:.3}", v * 1e3)).unwrap_or_default();
    let mut text = String::from("speed [m/s]");
    for m in models {
        for what in ["threshold", "largest decaying", "smallest hunting"] {
            text += &format!(",{} {what} [mm]", m.model);
        }
    }
    text += "\n";
    for (k, t) in models[0].thresholds.iter().enumerate() {
        text += &format!("{}", t.speed_m_per_s);
        for m in models {
            let t = &m.thresholds[k];
            text += &format!(
                ",{},{},{}",
                mm(t.threshold_m),
                mm(t.largest_decaying_m),
                mm(t.smallest_hunting_m)
            );
        }
        text += "\n";
    }
    std::fs::write(out.file("thresholds.csv"), text)
        .map_err(|e| CliError::Failed(format!("cannot write thresholds.csv: {e}")))
}

/// Overlaid lateral displacement of the leading wheelset and its phase plane.
fn plot_overlays(
    out: &OutputDir,
    models: &[String],
    results: &[hunting::HuntingResult],
) -> Result<(), CliError> {
    let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<f64>>();
    let lateral: Vec<Vec<f64>> = results.iter().map(|r| mm(r.output(LEAD_LATERAL))).collect();
    let velocity: Vec<Vec<f64>> = results
        .iter()
        .map(|r| mm(r.output(LEAD_LATERAL_VELOCITY)))
        .collect();
    let series: Vec<Series> = models
        .iter()
        .zip(results)
        .zip(&lateral)
        .map(|((m, r), y)| Series {
            name: m,
            x: &r.time,
            y,
        })
        .collect();
    plot::lines(
        &out.file("lateral.png"),
        &PlotSpec {
            title: "Leading wheelset lateral displacement",
            x_label: "time after settling [s]",
            y_label: "lateral displacement [mm]",
            series: &series,
        },
    )?;
    let phase: Vec<Series> = models
        .iter()
        .zip(&lateral)
        .zip(&velocity)
        .map(|((m, x), y)| Series { name: m, x, y })
        .collect();
    plot::lines(
        &out.file("phase_plane.png"),
        &PlotSpec {
            title: "Leading wheelset phase plane",
            x_label: "lateral displacement [mm]",
            y_label: "lateral velocity [mm/s]",
            series: &phase,
        },
    )?;
    Ok(())
}
