//! `wagon hunting`: one run of a hunting vehicle on straight track after a
//! half-sine lateral irregularity (reference-wagon.md section 6): time histories of every
//! body's coordinates and the contact forces, `summary.json`, plots.

use super::output::{Column, OutputDir, Progress};
use super::CliError;
use crate::flange;
use crate::hunting::{self, HuntingCase, HuntingError, HuntingResult, RECORD_INTERVAL};
use crate::parameter_file::ParameterFile;
use crate::plot::{self, PlotSpec, Series};
use crate::report;
use crate::units;
use crate::vehicle::{
    self, coordinate_unit, HuntingVehicle, VehicleEntry, CAR_BODY, LEAD_LATERAL,
    LEAD_LATERAL_VELOCITY, RAIL_FORCES_Y, WHEELSETS,
};
use models::wagon::spring_preloads;
use serde::Serialize;
use std::path::PathBuf;

/// The hunting case as the commands take it (reference-wagon.md section 6's defaults).
#[derive(clap::Args, Debug)]
pub struct CaseArgs {
    /// Forward speed.
    #[arg(long, value_parser = units::speed, default_value = "23m/s")]
    pub speed: f64,
    /// Amplitude of the half-sine lateral irregularity (9 m long).
    /// (A negative amplitude bends the track the other way.)
    #[arg(long, allow_hyphen_values = true, value_parser = units::length, default_value = "5mm")]
    pub disturbance: f64,
    /// Simulated time of the case.
    #[arg(long, value_parser = units::time, default_value = "15s")]
    pub duration: f64,
}

impl CaseArgs {
    pub fn case(&self) -> HuntingCase {
        HuntingCase {
            speed: self.speed,
            disturbance: self.disturbance,
            duration: self.duration,
        }
    }
}

/// Run-time parameters of the model changed for a run (no recompiling).
#[derive(clap::Args, Debug, Default)]
pub struct ParameterArgs {
    /// A parameter file (TOML: `[params]` with `name = "value unit"` lines;
    /// `models/variants/*.toml` are examples), applied before `--set`.
    #[arg(long = "params", value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Change a run-time parameter of the model, NAME=VALUE with its unit
    /// (`wagon models` lists them), e.g. `--set axle_box_friction=0.3
    /// --set pedestal_clearance_x=1mm`; repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// Parameters the case itself sets (speed, irregularity, the track's curve).
const CASE_PARAMETERS: [&str; 6] = [
    "speed",
    "irregularity_amplitude",
    "irregularity_wavelength",
    "irregularity_start",
    "alignment",
    "irregularity_table",
];

/// A run-time parameter as summary.json records it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Parameter {
    pub name: &'static str,
    pub unit: &'static str,
    pub value: f64,
}

/// Why a parameter file may not set a case parameter.
const SET_BY_THE_CASE: &str =
    "is set by the case (--speed, --disturbance; wagon curving's --radius, --cant, --transition, --alignment)";

impl ParameterArgs {
    /// The `--params` file, read and checked against the model `entry`.
    fn file(&self, entry: &VehicleEntry) -> Result<Option<ParameterFile>, CliError> {
        let Some(path) = &self.params else {
            return Ok(None);
        };
        let file =
            ParameterFile::read(path).map_err(|e| CliError::BadInput(format!("--params: {e}")))?;
        if let Some(model) = &file.model {
            if model != entry.compiled && model != entry.name {
                return Err(CliError::BadInput(format!(
                    "{}: written for model `{model}`, but the run's model is `{}`; add `--model {model}`",
                    file.origin, entry.name
                )));
            }
        }
        Ok(Some(file))
    }

    /// The file's parameters and then `--set`'s, as `NAME=VALUE` items (a
    /// sweep keeps them in its settings, so its shards need no file).
    pub fn items(&self, entry: &VehicleEntry) -> Result<Vec<String>, CliError> {
        let mut items: Vec<String> = match self.file(entry)? {
            Some(file) => file
                .params
                .iter()
                .map(|(n, v)| format!("{n}={v}"))
                .collect(),
            None => Vec::new(),
        };
        items.extend(self.set.iter().cloned());
        Ok(items)
    }

    /// Sets the `--params` file and each `--set` on `vehicle` (the model
    /// `entry`), or says which one is wrong and why.
    pub fn apply(
        &self,
        entry: &VehicleEntry,
        vehicle: &mut dyn HuntingVehicle,
    ) -> Result<(), CliError> {
        if let Some(file) = self.file(entry)? {
            file.apply(vehicle, &CASE_PARAMETERS, SET_BY_THE_CASE)
                .map_err(CliError::BadInput)?;
        }
        let known = vehicle.parameters();
        for item in &self.set {
            let (name, text) = item.split_once('=').ok_or_else(|| {
                CliError::BadInput(format!(
                    "--set {item}: expected NAME=VALUE, e.g. --set axle_box_friction=0.3"
                ))
            })?;
            let name = name.trim();
            if CASE_PARAMETERS.contains(&name) {
                return Err(CliError::BadInput(format!(
                    "--set {item}: {name} {SET_BY_THE_CASE}"
                )));
            }
            let (_, unit, _) = known.iter().find(|(n, _, _)| *n == name).ok_or_else(|| {
                let names: Vec<&str> = known
                    .iter()
                    .map(|(n, _, _)| *n)
                    .filter(|n| !CASE_PARAMETERS.contains(n))
                    .collect();
                CliError::BadInput(format!(
                    "--set {item}: the model has no parameter {name}; it has {}",
                    names.join(", ")
                ))
            })?;
            let value = units::parse_in(text, unit)
                .map_err(|e| CliError::BadInput(format!("--set {item}: {e}")))?;
            vehicle
                .set_parameter(name, value)
                .map_err(|e| CliError::BadInput(format!("--set {item}: {e}")))?;
        }
        Ok(())
    }
}

/// Refuses a speed outside the model's declared range for `speed` (the
/// case sets the speed directly, not through `--set`), before any output.
/// `flag` names where the speeds came from.
pub fn check_speeds(
    vehicle: &mut dyn HuntingVehicle,
    flag: &str,
    speeds: &[f64],
) -> Result<(), CliError> {
    for &v in speeds {
        vehicle
            .set_parameter("speed", v)
            .map_err(|e| CliError::BadInput(format!("{flag}: {e}")))?;
    }
    Ok(())
}

/// Every run-time parameter of `vehicle` with its value.
pub fn parameters(vehicle: &dyn HuntingVehicle) -> Vec<Parameter> {
    vehicle
        .parameters()
        .into_iter()
        .map(|(name, unit, value)| Parameter { name, unit, value })
        .collect()
}

/// Adds `cargo` [kg] to the car body and sets the preloads for the new
/// static deflection (`--load`).
pub fn add_cargo(vehicle: &mut dyn HuntingVehicle, cargo: f64) -> Result<(), CliError> {
    if !(cargo.is_finite() && cargo >= 0.0) {
        return Err(CliError::BadInput(format!(
            "--load must be a cargo mass of 0 t or more, got {} t",
            cargo / 1e3
        )));
    }
    if cargo == 0.0 {
        return Ok(());
    }
    let value = |name: &str| {
        vehicle
            .parameters()
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|p| p.2)
    };
    let mass = value("car_body_mass").ok_or_else(|| {
        CliError::BadInput(
            "--load: the model has no parameter car_body_mass to add the cargo to".into(),
        )
    })? + cargo;
    let (wedge, nest) = spring_preloads(mass);
    for (name, value) in [
        ("car_body_mass", mass),
        ("wedge_preload", wedge),
        ("nest_preload", nest),
    ] {
        vehicle
            .set_parameter(name, value)
            .map_err(|e| CliError::BadInput(format!("--load {} t: {e}", cargo / 1e3)))?;
    }
    Ok(())
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    #[command(flatten)]
    pub parameters: ParameterArgs,
    #[command(flatten)]
    pub track: super::track::TrackArgs,
    /// Interval of the rows of timeseries.csv, a multiple of 1 ms (the
    /// summary is computed from the 1 ms record whatever this is).
    #[arg(long, value_parser = units::time, default_value = "5ms")]
    pub sample: f64,
    /// The wagon model (`wagon models` lists them), or a model file
    /// `PATH.model` to run without a rebuild.
    #[arg(long, alias = "model-file", default_value = vehicle::DEFAULT_MODEL)]
    pub model: String,
    /// How the model's programs run; default: compiled for a built-in
    /// model, jit for a model file.
    #[arg(long, value_enum)]
    pub backend: Option<vehicle::Backend>,
    /// Results folder (created if absent).
    #[arg(long, default_value = "out/hunting")]
    pub out: PathBuf,
}

impl From<HuntingError> for CliError {
    fn from(e: HuntingError) -> Self {
        match e {
            HuntingError::BadCase(_) => CliError::BadInput(e.to_string()),
            HuntingError::Solver(_) | HuntingError::Failed(_) => CliError::Failed(e.to_string()),
        }
    }
}

#[derive(Serialize)]
struct Summary<'a> {
    /// `completed`.
    status: &'static str,
    model: &'a str,
    /// How the model's programs ran: `compiled`, `jit` or `interpreter`.
    backend: &'static str,
    case: &'a HuntingCase,
    sample_s: f64,
    /// The track's irregularities beside the case's half-sine, if any.
    irregularities: Option<String>,
    /// The model's run-time parameters as run (the case's and `--set`'s included).
    parameters: Vec<Parameter>,
    #[serde(flatten)]
    summary: &'a hunting::HuntingSummary,
}

/// Rows of the 1 ms record per row of the CSV.
fn sample_stride(sample: f64) -> Result<usize, CliError> {
    let k = (sample / RECORD_INTERVAL).round();
    if !(k >= 1.0 && (k * RECORD_INTERVAL - sample).abs() < 1e-9) {
        return Err(CliError::BadInput(format!(
            "--sample {} ms must be a positive multiple of 1 ms",
            sample * 1e3
        )));
    }
    Ok(k as usize)
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let stride = sample_stride(args.sample)?;
    let entry = vehicle::vehicle_on(&args.model, args.backend)
        .map_err(|e| CliError::BadInput(format!("--model: {e}")))?;
    let case = args.case.case();
    case.check()?;
    let onset = flange::standard_onset().map_err(CliError::Failed)?;
    let mut wagon = entry.build().map_err(CliError::Failed)?;
    args.parameters.apply(&entry, wagon.as_mut())?;
    check_speeds(wagon.as_mut(), "--speed", &[case.speed])?;
    args.track.apply(wagon.as_mut(), case.speed)?;
    let out = OutputDir::create(&args.out)?;
    crate::interrupt::install();
    let mut progress = Progress::new("hunting", case.duration);
    let result = hunting::run_hunting(wagon.as_mut(), &case, onset, |t| progress.set_time(t));
    progress.finish();
    let result = match result {
        Ok(result) => result,
        Err(HuntingError::Failed(run)) => {
            return Err(record_failure(
                &out,
                &entry,
                &case,
                args.sample,
                wagon.as_ref(),
                &run,
                stride,
            ))
        }
        Err(e) => return Err(e.into()),
    };
    write_timeseries(&out, wagon.as_ref(), &result.time, &result.record, stride)?;
    out.write_json(
        "summary.json",
        &Summary {
            status: "completed",
            model: entry.name,
            backend: entry.backend(),
            case: &case,
            sample_s: args.sample,
            irregularities: args.track.describe(),
            parameters: parameters(wagon.as_ref()),
            summary: &result.summary,
        },
    )?;
    write_plots(&out, &result)?;
    report::write(out.path(), "wagon hunting")?;
    let s = &result.summary;
    let a = &s.analysis;
    println!(
        "{:.1} m/s, {:.1} mm: leading wheelset amplitude {:.2} mm ({}), {}, peak lateral \
         velocity {:.0} mm/s, flange contact {:.0} % of the window; {} steps, {:.1} s wall \
         (real-time factor {:.3}); results and report.html in {}",
        case.speed,
        case.disturbance * 1e3,
        a.amplitude_m * 1e3,
        if a.hunting { "hunting" } else { "not hunting" },
        a.frequency_hz
            .map_or("no frequency".to_string(), |f| format!("{f:.2} Hz")),
        a.peak_lateral_velocity_m_per_s * 1e3,
        a.flange_contact_share * 100.0,
        s.solver.steps,
        s.wall_time_s,
        s.real_time_factor,
        out.path().display()
    );
    for m in &s.motions {
        let (value, unit) = match m.unit {
            "rad" => (m.amplitude * 1e3, "mrad"),
            _ => (m.amplitude * 1e3, "mm"),
        };
        println!("  {:<52} {value:7.2} {unit}", m.motion);
    }
    Ok(())
}

/// The summary of a case whose integration failed.
#[derive(Serialize)]
struct FailedSummary<'a> {
    /// `failed`, or `interrupted` (Ctrl-C).
    status: &'static str,
    model: &'a str,
    backend: &'static str,
    case: &'a HuntingCase,
    sample_s: f64,
    /// Why: the solver's report, with the step and the worst states.
    reason: String,
    /// Time of the last accepted state, from the end of settling [s].
    stopped_at_s: Option<f64>,
    /// Number of the step that failed.
    step: Option<usize>,
    /// The states that caused the failure, worst first.
    worst_states: Vec<WorstState>,
    /// Every output of the model at the last recorded sample (contact
    /// forces, stick or slip, penetrations), by name.
    last_outputs: std::collections::BTreeMap<String, f64>,
    /// Rows of timeseries.csv: everything recorded up to the failure.
    recorded_rows: usize,
    parameters: Vec<Parameter>,
}

#[derive(Serialize)]
struct WorstState {
    name: String,
    value: f64,
    attempted: Option<f64>,
    weighted_error: Option<f64>,
}

/// Writes what a failed case recorded (timeseries.csv to the last sample,
/// summary.json with `"status": "failed"` and the reason) and returns the
/// error to report; a write that fails too is added to the message.
fn record_failure(
    out: &OutputDir,
    entry: &VehicleEntry,
    case: &HuntingCase,
    sample: f64,
    wagon: &dyn HuntingVehicle,
    run: &hunting::FailedRun,
    stride: usize,
) -> CliError {
    let stopped = match &run.error {
        runtime::solver::SolveError::Stopped(s) => Some(s.as_ref()),
        runtime::solver::SolveError::InvalidInput(_) => None,
    };
    // JSON has no NaN: a non-finite value is written as null.
    let finite = |v: f64| v.is_finite().then_some(v);
    let last = run.record.len().checked_sub(1);
    let last_outputs = last
        .map(|k| {
            run.record
                .output_names()
                .iter()
                .filter_map(|n| {
                    let v = *run.record.output(n)?.get(k)?;
                    v.is_finite().then(|| (n.clone(), v))
                })
                .collect()
        })
        .unwrap_or_default();
    let interrupted = run.interrupted();
    let summary = FailedSummary {
        status: if interrupted { "interrupted" } else { "failed" },
        model: entry.name,
        backend: entry.backend(),
        case,
        sample_s: sample,
        reason: run.error.to_string(),
        stopped_at_s: run.stopped_at(),
        step: stopped.map(|s| s.step),
        worst_states: stopped
            .map(|s| {
                s.worst
                    .iter()
                    .map(|w| WorstState {
                        name: w.name.clone(),
                        value: w.value,
                        attempted: finite(w.attempted),
                        weighted_error: finite(w.weighted_error),
                    })
                    .collect()
            })
            .unwrap_or_default(),
        last_outputs,
        recorded_rows: run.time.len().div_ceil(stride),
        parameters: parameters(wagon),
    };
    let message = format!(
        "the wagon's simulation {}: {}; what was recorded up to then is in {} \
         (timeseries.csv, summary.json with \"status\": \"{}\")",
        if interrupted {
            "was interrupted"
        } else {
            "failed"
        },
        run.error,
        out.path().display(),
        summary.status
    );
    let written = write_timeseries(out, wagon, &run.time, &run.record, stride)
        .and_then(|()| {
            out.write_json("summary.json", &summary)
                .map(|_| ())
                .map_err(CliError::from)
        })
        .and_then(|()| {
            report::write(out.path(), &format!("wagon hunting ({})", summary.status))
                .map(|_| ())
                .map_err(CliError::from)
        });
    CliError::stopped(interrupted, message, written)
}

/// timeseries.csv: time, every body coordinate, every output of the model.
fn write_timeseries(
    out: &OutputDir,
    wagon: &dyn HuntingVehicle,
    time: &[f64],
    rec: &runtime::solver::Recorder,
    stride: usize,
) -> Result<(), CliError> {
    let every = |v: &[f64]| -> Vec<f64> { v.iter().step_by(stride).copied().collect() };
    let mut data: Vec<(String, &str, Vec<f64>)> = vec![("time".into(), "s", every(time))];
    for name in rec.state_names() {
        if let (Some(unit), Some(values)) = (coordinate_unit(name), rec.state_by_name(name)) {
            data.push((name.clone(), unit, every(values)));
        }
    }
    // The test stand's outputs are zero off the stand (`wagon bogie-test` reads them).
    for name in rec.output_names().iter().filter(|n| !n.contains(".stand.")) {
        let unit = wagon.output_unit(name).unwrap_or("");
        data.push((name.clone(), unit, every(rec.output(name).unwrap_or(&[]))));
    }
    let columns: Vec<Column> = data
        .iter()
        .map(|(name, unit, values)| Column { name, unit, values })
        .collect();
    out.write_csv("timeseries.csv", &columns)?;
    Ok(())
}

/// The phase plane of the leading wheelset (the source's Figure 2.7), the
/// lateral displacements and the lateral wheel/rail forces.
fn write_plots(out: &OutputDir, result: &HuntingResult) -> Result<(), CliError> {
    let scaled = |v: &[f64], k: f64| -> Vec<f64> { v.iter().map(|x| x * k).collect() };
    let y = scaled(result.output(LEAD_LATERAL), 1e3);
    let vy = scaled(result.output(LEAD_LATERAL_VELOCITY), 1e3);
    plot::lines(
        &out.file("phase_plane.png"),
        &PlotSpec {
            title: "Leading wheelset: phase plane",
            x_label: "lateral displacement [mm]",
            y_label: "lateral velocity [mm/s]",
            series: &[Series {
                name: "leading wheelset",
                x: &y,
                y: &vy,
            }],
        },
    )?;
    let labels = [
        "wheelset 1 (leading)",
        "wheelset 2",
        "wheelset 3",
        "wheelset 4",
        "car body",
    ];
    let lateral: Vec<Vec<f64>> = WHEELSETS
        .iter()
        .chain([&CAR_BODY])
        .map(|body| {
            let name = format!("{body}.y");
            scaled(result.record.state_by_name(&name).unwrap_or(&[]), 1e3)
        })
        .collect();
    let forces: Vec<Vec<f64>> = RAIL_FORCES_Y
        .iter()
        .map(|name| scaled(result.output(name), 1e-3))
        .collect();
    // Fifteen seconds of a 3 Hz cycle are a solid band: the end of the run
    // is drawn apart, where single cycles can be read.
    let end = result.time.last().copied().unwrap_or(0.0);
    let tail = result.time.partition_point(|&t| t < end - ZOOM);
    let histories = [
        (
            "lateral_displacement.png",
            "Lateral displacement of the wheelsets and the car body",
            "lateral displacement [mm]",
            &lateral,
            0,
        ),
        (
            "lateral_displacement_end.png",
            "Lateral displacement, the last 2 s",
            "lateral displacement [mm]",
            &lateral,
            tail,
        ),
        (
            "wheel_rail_lateral_force.png",
            "Lateral wheel/rail force on each wheelset, the last 2 s",
            "lateral force [kN]",
            &forces,
            tail,
        ),
    ];
    for (file, title, y_label, values, from) in histories {
        let series: Vec<Series> = labels
            .iter()
            .zip(values.iter())
            .map(|(name, v)| Series {
                name,
                x: &result.time[from..],
                y: &v[from..],
            })
            .collect();
        plot::lines(
            &out.file(file),
            &PlotSpec {
                title,
                x_label: "time [s]",
                y_label,
                series: &series,
            },
        )?;
    }
    Ok(())
}

/// Length of the end of the run drawn apart [s].
const ZOOM: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_must_be_a_whole_number_of_milliseconds() {
        assert_eq!(sample_stride(5e-3).unwrap(), 5);
        assert_eq!(sample_stride(1e-3).unwrap(), 1);
        assert!(sample_stride(2.5e-3).is_err());
        assert!(sample_stride(0.0).is_err());
    }
}
