//! `wagon curving`: the wagon through the entry of a curve and steady in
//! it (`crate::curving`), for one model or side by side for several:
//! each wheelset's place and angle of attack, the forces per wheel, Y/Q,
//! the track shift force and T gamma against their limits.

use super::hunting::{check_speeds, parameters, Parameter, ParameterArgs};
use super::output::{Column, OutputDir, Progress};
use super::CliError;
use crate::assessment::{self, wheelset_output, WHEELSETS};
use crate::curving::{self, CurvingCase, CurvingLine, CurvingResult, CurvingSummary, TrackFile};
use crate::hunting::HuntingError;
use crate::plot::{self, PlotSpec, Series};
use crate::report;
use crate::units;
use crate::vehicle;
use runtime::track::{alignment, Alignment};
use serde::Serialize;
use std::path::PathBuf;

/// The curve of a curving case (the speed comes with the command's case).
#[derive(clap::Args, Debug)]
pub struct CurveArgs {
    /// Curve radius; negative for a curve to the right.
    #[arg(long, allow_hyphen_values = true, value_parser = units::length, default_value = "600m")]
    pub radius: f64,
    /// Cant: the outer rail's height over the inner one (on 1500 mm).
    #[arg(long, value_parser = units::length, default_value = "0mm")]
    pub cant: f64,
    /// Length of the clothoid from straight track into the curve.
    #[arg(long, value_parser = units::length, default_value = "60m")]
    pub transition: f64,
    /// Distance run in the circular curve once the whole wagon is in it;
    /// the steady values are the mean of its last 40 m.
    #[arg(long, value_parser = units::length, default_value = "100m")]
    pub steady: f64,
    /// A track file in place of the curve: the columns
    /// distance_m,curvature_1_per_m,cant_rad, linear between points (a
    /// linear curvature is a clothoid), its first point on straight track.
    /// The run follows it from its first point and runs `--steady` past its
    /// last.
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["radius", "cant", "transition"])]
    pub alignment: Option<PathBuf>,
}

impl CurveArgs {
    pub fn case(&self, speed: f64) -> Result<CurvingCase, CliError> {
        let line = match &self.alignment {
            None => CurvingLine::EntryCurve {
                radius: self.radius,
                cant: self.cant,
                transition: self.transition,
            },
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| {
                    CliError::BadInput(format!("--alignment {}: {e}", path.display()))
                })?;
                let line = Alignment::from_csv(&text).map_err(|e| {
                    CliError::BadInput(format!(
                        "--alignment {}: {e} (the columns are {})",
                        path.display(),
                        alignment::CSV_HEADER
                    ))
                })?;
                let points = line.points();
                let first = points[0][0];
                CurvingLine::File {
                    alignment_file: TrackFile {
                        path: path.display().to_string(),
                        points: points.iter().map(|p| [p[0] - first, p[1], p[2]]).collect(),
                    },
                }
            }
        };
        Ok(CurvingCase {
            speed,
            line,
            steady: self.steady,
        })
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Forward speed.
    #[arg(long, value_parser = units::speed, default_value = "20m/s")]
    pub speed: f64,
    #[command(flatten)]
    pub curve: CurveArgs,
    #[command(flatten)]
    pub parameters: ParameterArgs,
    #[command(flatten)]
    pub track: super::track::TrackArgs,
    /// The wagon model (`wagon models` lists them) or a model file; give it
    /// more than once to run the models side by side.
    #[arg(long, alias = "model-file", default_value = vehicle::DEFAULT_MODEL)]
    pub model: Vec<String>,
    /// How the model's programs run; default: compiled for a built-in
    /// model, jit for a model file.
    #[arg(long, value_enum)]
    pub backend: Option<vehicle::Backend>,
    /// Results folder (created if absent); one subfolder per model when
    /// there are several.
    #[arg(long, default_value = "out/curving")]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct Summary<'a> {
    /// `completed`.
    status: &'static str,
    model: &'a str,
    backend: &'static str,
    case: &'a CurvingCase,
    /// The track's irregularities, if any.
    irregularities: Option<String>,
    parameters: Vec<Parameter>,
    #[serde(flatten)]
    summary: &'a CurvingSummary,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    run_models(
        &args.curve.case(args.speed)?,
        &args.model,
        args.backend,
        &args.parameters,
        &args.track,
        &args.out,
    )
}

/// Runs `case` on each of `models` (side by side when there are several,
/// for `wagon compare --case curving` too).
pub fn run_models(
    case: &CurvingCase,
    models: &[String],
    backend: Option<vehicle::Backend>,
    settings: &ParameterArgs,
    track: &super::track::TrackArgs,
    out: &std::path::Path,
) -> Result<(), CliError> {
    let case = case.clone();
    case.check()
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    let mut runs = Vec::new();
    for name in models {
        let entry = vehicle::vehicle_on(name, backend)
            .map_err(|e| CliError::BadInput(format!("--model: {e}")))?;
        let mut wagon = entry.build().map_err(CliError::Failed)?;
        settings.apply(&entry, wagon.as_mut())?;
        check_speeds(wagon.as_mut(), "--speed", &[case.speed])?;
        track.apply(wagon.as_mut(), case.speed)?;
        runs.push((entry, wagon));
    }
    let root = OutputDir::create(out)?;
    crate::interrupt::install();
    let mut results = Vec::new();
    for (entry, wagon) in &mut runs {
        let out = if models.len() > 1 {
            OutputDir::create(&root.file(entry.name))?
        } else {
            root.clone()
        };
        let mut progress = Progress::new(&format!("curving {}", entry.name), case.duration());
        let result = curving::run_curving(wagon.as_mut(), &case, |t| progress.set_time(t));
        progress.finish();
        let result = match result {
            Ok(result) => result,
            Err(HuntingError::Failed(run)) => {
                return Err(record_stop(&out, entry.name, &case, &run));
            }
            Err(e @ HuntingError::BadCase(_)) => return Err(CliError::BadInput(e.to_string())),
            Err(e) => return Err(CliError::Failed(format!("{}: {e}", entry.name))),
        };
        write_timeseries(&out, &case, &result.time, &result.record)?;
        out.write_json(
            "summary.json",
            &Summary {
                status: "completed",
                model: entry.name,
                backend: entry.backend(),
                case: &case,
                irregularities: track.describe(),
                parameters: parameters(wagon.as_ref()),
                summary: &result.summary,
            },
        )?;
        write_plots(&out, &case, &result)?;
        report::write(out.path(), &format!("wagon curving: {}", entry.name))?;
        results.push((entry.name, result.summary));
    }
    print_table(&case, &results);
    if results.len() > 1 {
        write_comparison(&root, &results)?;
    }
    println!("results and report.html in {}", root.path().display());
    Ok(())
}

/// The summary of a run that stopped before its end.
#[derive(Serialize)]
struct StoppedSummary<'a> {
    /// `interrupted` (Ctrl-C) or `failed`.
    status: &'static str,
    model: &'a str,
    case: &'a CurvingCase,
    reason: String,
    /// Time of the last accepted state, from the end of settling [s].
    stopped_at_s: Option<f64>,
    recorded_rows: usize,
}

/// Writes what a stopped run recorded (timeseries.csv to its last sample,
/// summary.json with its status and reason) and returns the error to report.
fn record_stop(
    out: &OutputDir,
    model: &str,
    case: &CurvingCase,
    run: &crate::hunting::FailedRun,
) -> CliError {
    let interrupted = run.interrupted();
    let summary = StoppedSummary {
        status: if interrupted { "interrupted" } else { "failed" },
        model,
        case,
        reason: run.error.to_string(),
        stopped_at_s: run.stopped_at(),
        recorded_rows: run.time.len(),
    };
    let message = format!(
        "the curving run of {model} {}: {}; what it recorded is in {} (timeseries.csv, \
         summary.json with \"status\": \"{}\")",
        if interrupted {
            "was interrupted"
        } else {
            "failed"
        },
        run.error,
        out.path().display(),
        summary.status
    );
    let written = write_timeseries(out, case, &run.time, &run.record).and_then(|()| {
        out.write_json("summary.json", &summary)
            .map(|_| ())
            .map_err(CliError::from)
    });
    CliError::stopped(interrupted, message, written)
}

/// The steady values and the assessment, one column per model.
fn print_table(case: &CurvingCase, results: &[(&str, CurvingSummary)]) {
    let track = match &case.line {
        CurvingLine::File { alignment_file } => format!("{}, then steady", alignment_file.path),
        CurvingLine::EntryCurve { radius, cant, .. } => {
            format!("R {radius:.0} m, cant {:.0} mm", cant * 1e3)
        }
    };
    println!(
        "{track}, {:.1} m/s: unbalanced lateral acceleration {:.2} m/s2",
        case.speed,
        case.unbalanced_acceleration()
    );
    let mut header = format!("  {:<44}", "");
    for (name, _) in results {
        header += &format!(" {name:>18}");
    }
    println!("{header}");
    for (label, value) in comparison_rows() {
        let mut line = format!("  {label:<44}");
        for (_, s) in results {
            line += &format!(" {:>18.3}", value(s));
        }
        println!("{line}");
    }
}

type Row = (String, Box<dyn Fn(&CurvingSummary) -> f64>);

/// The rows shown side by side: per wheelset the place and angle of
/// attack, the outer-rail wheel's Y/Q and T gamma; then the assessment.
fn comparison_rows() -> Vec<Row> {
    let mut rows: Vec<Row> = Vec::new();
    for (i, w) in WHEELSETS.iter().enumerate() {
        let name = format!("{}.wheelset_{}", w.0, w.1);
        rows.push((
            format!("{name} lateral [mm]"),
            Box::new(move |s| s.steady[i].lateral_m * 1e3),
        ));
        rows.push((
            format!("{name} angle of attack [mrad]"),
            Box::new(move |s| s.steady[i].attack_angle_rad * 1e3),
        ));
        for side in ["left", "right"] {
            let pick = move |s: &CurvingSummary| {
                let w = &s.steady[i];
                if side == "left" {
                    w.left.clone()
                } else {
                    w.right.clone()
                }
            };
            rows.push((
                format!("{name} {side} Y/Q"),
                Box::new(move |s| pick(s).y_over_q),
            ));
            rows.push((
                format!("{name} {side} T gamma [N]"),
                Box::new(move |s| pick(s).t_gamma_n),
            ));
        }
    }
    rows.push((
        "bogie rotation front [mrad]".into(),
        Box::new(|s| s.bogie_rotation_rad[0] * 1e3),
    ));
    rows.push((
        "bogie rotation rear [mrad]".into(),
        Box::new(|s| s.bogie_rotation_rad[1] * 1e3),
    ));
    rows.push((
        "max Y/Q (2 m mean)".into(),
        Box::new(|s| s.assessment.y_over_q_max.value),
    ));
    rows.push(("Nadal limit".into(), Box::new(|s| s.assessment.nadal_limit)));
    rows.push((
        "max sum Y (2 m mean) [kN]".into(),
        Box::new(|s| s.assessment.track_shift_force_max.value * 1e-3),
    ));
    rows.push((
        "Prud'homme limit [kN]".into(),
        Box::new(|s| s.assessment.prudhomme_limit_n * 1e-3),
    ));
    rows.push((
        "max wheel unloading dQ/Q".into(),
        Box::new(|s| s.assessment.wheel_unloading_max.value),
    ));
    rows.push((
        "max T gamma [N]".into(),
        Box::new(|s| s.assessment.t_gamma_max.value),
    ));
    rows
}

/// comparison.csv: one row per quantity, one column per model.
fn write_comparison(root: &OutputDir, results: &[(&str, CurvingSummary)]) -> Result<(), CliError> {
    let mut header = vec!["quantity"];
    header.extend(results.iter().map(|(n, _)| *n));
    let rows: Vec<Vec<String>> = comparison_rows()
        .into_iter()
        .map(|(label, value)| {
            std::iter::once(label)
                .chain(results.iter().map(|(_, s)| format!("{}", value(s))))
                .collect()
        })
        .collect();
    root.write_table("comparison.csv", &header, &rows)?;
    Ok(())
}

/// timeseries.csv: time, distance and every wheelset's curving outputs.
fn write_timeseries(
    out: &OutputDir,
    case: &CurvingCase,
    time: &[f64],
    record: &runtime::solver::Recorder,
) -> Result<(), CliError> {
    let distance: Vec<f64> = time.iter().map(|t| t * case.speed).collect();
    let mut data: Vec<(String, &'static str, Vec<f64>)> = vec![
        ("time".into(), "s", time.to_vec()),
        ("distance".into(), "m", distance),
    ];
    for (name, unit) in [("track_curvature", "1/m"), ("track_cant", "rad")] {
        data.push((
            name.into(),
            unit,
            record.output(name).unwrap_or(&[]).to_vec(),
        ));
    }
    for w in WHEELSETS {
        for (name, unit) in [
            ("track_lateral", "m"),
            ("attack_angle", "rad"),
            ("wheel_load_left", "N"),
            ("wheel_load_right", "N"),
            ("wheel_lateral_left", "N"),
            ("wheel_lateral_right", "N"),
            ("t_gamma_left", "N"),
            ("t_gamma_right", "N"),
        ] {
            let key = wheelset_output(w, name);
            data.push((
                key.clone(),
                unit,
                record.output(&key).unwrap_or(&[]).to_vec(),
            ));
        }
    }
    for b in ["front", "rear"] {
        let key = format!("{b}.bogie_rotation");
        data.push((
            key.clone(),
            "rad",
            record.output(&key).unwrap_or(&[]).to_vec(),
        ));
    }
    let columns: Vec<Column> = data
        .iter()
        .map(|(name, unit, values)| Column { name, unit, values })
        .collect();
    out.write_csv("timeseries.csv", &columns)?;
    Ok(())
}

/// Against the distance run: each wheelset's place on the track and angle
/// of attack, every wheel's Y/Q and T gamma.
fn write_plots(out: &OutputDir, case: &CurvingCase, r: &CurvingResult) -> Result<(), CliError> {
    let distance = r.distance(case.speed);
    let scaled = |name: &str, k: f64| -> Vec<f64> {
        r.record
            .output(name)
            .unwrap_or(&[])
            .iter()
            .map(|v| v * k)
            .collect()
    };
    let labels: Vec<String> = WHEELSETS
        .iter()
        .map(|w| format!("{}.wheelset_{}", w.0, w.1))
        .collect();
    let per_wheelset = |name: &str, k: f64| -> Vec<Vec<f64>> {
        WHEELSETS
            .iter()
            .map(|w| scaled(&wheelset_output(*w, name), k))
            .collect()
    };
    let per_wheel = |f: &dyn Fn((&str, &str), &str) -> Vec<f64>| -> (Vec<String>, Vec<Vec<f64>>) {
        let mut names = Vec::new();
        let mut values = Vec::new();
        for (w, label) in WHEELSETS.iter().zip(&labels) {
            for side in ["left", "right"] {
                names.push(format!("{label} {side}"));
                values.push(f(*w, side));
            }
        }
        (names, values)
    };
    let y_over_q = per_wheel(&|w, side| {
        let q = scaled(&wheelset_output(w, &format!("wheel_load_{side}")), 1.0);
        let y = scaled(&wheelset_output(w, &format!("wheel_lateral_{side}")), 1.0);
        assessment::y_over_q(&y, &q, assessment::sliding_window(case.speed))
    });
    let t_gamma =
        per_wheel(&|w, side| scaled(&wheelset_output(w, &format!("t_gamma_{side}")), 1.0));
    let lateral = (labels.clone(), per_wheelset("track_lateral", 1e3));
    let attack = (labels.clone(), per_wheelset("attack_angle", 1e3));
    // The line as the frame meets it: the curvature diagram, 1000 / R.
    let line = (
        vec!["curvature under the frame".to_string()],
        vec![scaled("track_curvature", 1e3)],
    );
    let plots = [
        (
            "track_curvature.png",
            "The track's curvature",
            "curvature 1000 / R [1/km]",
            &line,
        ),
        (
            "track_lateral.png",
            "Wheelsets' lateral place on the track",
            "lateral place [mm]",
            &lateral,
        ),
        (
            "attack_angle.png",
            "Wheelsets' angle of attack",
            "angle of attack [mrad]",
            &attack,
        ),
        (
            "y_over_q.png",
            "Derailment quotient Y/Q of each wheel (2 m mean)",
            "Y/Q",
            &y_over_q,
        ),
        (
            "t_gamma.png",
            "Wear number T gamma of each wheel",
            "T gamma [N]",
            &t_gamma,
        ),
    ];
    for (file, title, y_label, (names, values)) in plots {
        let series: Vec<Series> = names
            .iter()
            .zip(values.iter())
            .map(|(name, v)| Series {
                name,
                x: &distance,
                y: v,
            })
            .collect();
        plot::lines(
            &out.file(file),
            &PlotSpec {
                title,
                x_label: "distance from the end of settling [m]",
                y_label,
                series: &series,
            },
        )?;
    }
    Ok(())
}
