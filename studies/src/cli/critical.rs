//! `wagon critical-speed`: the nonlinear critical speed by the ramp-down
//! method (crate::critical), with the method's settings in summary.json.

use super::hunting::{check_speeds, parameters, Parameter, ParameterArgs};
use super::output::{Column, OutputDir};
use super::CliError;
use crate::critical::{ramp_down, RampPoint, RampSettings};
use crate::plot::{self, PlotSpec, Series};
use crate::units;
use crate::vehicle;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Speed of the limit cycle the ramp starts from.
    #[arg(long, value_parser = units::speed, default_value = "25m/s")]
    pub start_speed: f64,
    /// Irregularity that starts the limit cycle.
    /// (A negative amplitude bends the track the other way.)
    #[arg(long, allow_hyphen_values = true, value_parser = units::length, default_value = "6mm")]
    pub disturbance: f64,
    /// Time at the start speed for the limit cycle to form.
    #[arg(long, value_parser = units::time, default_value = "3s")]
    pub cycle_time: f64,
    /// Deceleration of the ramp.
    #[arg(long, value_parser = units::acceleration, default_value = "0.5m/s2")]
    pub rate: f64,
    /// Speed step between integration segments.
    #[arg(long, value_parser = units::speed, default_value = "0.05m/s")]
    pub speed_step: f64,
    /// Window of each amplitude measurement.
    #[arg(long, value_parser = units::time, default_value = "1s")]
    pub window: f64,
    /// Amplitude below which the oscillation has died out.
    #[arg(long, allow_hyphen_values = true, value_parser = units::length, default_value = "3mm")]
    pub threshold: f64,
    /// Lowest speed of the ramp.
    #[arg(long, value_parser = units::speed, default_value = "10m/s")]
    pub end_speed: f64,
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
    /// Results folder (created if absent).
    #[arg(long, default_value = "out/critical-speed")]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct Summary<'a> {
    /// `completed`, or `interrupted` (Ctrl-C: the ramp so far).
    status: &'static str,
    model: &'a str,
    /// How the model's programs ran: `compiled`, `jit` or `interpreter`.
    backend: &'static str,
    method: &'static str,
    settings: &'a RampSettings,
    /// The model's run-time parameters (`--set` included; the speed as at the end).
    parameters: Vec<Parameter>,
    /// None when the oscillation lasted down to the end speed.
    critical_speed_m_per_s: Option<f64>,
    windows: &'a [RampPoint],
    steps: usize,
    wall_time_s: f64,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let entry = vehicle::vehicle_on(&args.model, args.backend)
        .map_err(|e| CliError::BadInput(format!("--model: {e}")))?;
    let settings = RampSettings {
        start_speed_m_per_s: args.start_speed,
        disturbance_m: args.disturbance,
        cycle_time_s: args.cycle_time,
        rate_m_per_s2: args.rate,
        speed_step_m_per_s: args.speed_step,
        window_s: args.window,
        threshold_m: args.threshold,
        end_speed_m_per_s: args.end_speed,
    };
    settings.check().map_err(CliError::BadInput)?;
    let mut wagon = entry.build().map_err(CliError::Failed)?;
    args.parameters.apply(&entry, wagon.as_mut())?;
    check_speeds(
        wagon.as_mut(),
        "--start-speed",
        &[settings.start_speed_m_per_s],
    )?;
    check_speeds(wagon.as_mut(), "--end-speed", &[settings.end_speed_m_per_s])?;
    let out = OutputDir::create(&args.out)?;
    crate::interrupt::install();
    let span = settings.start_speed_m_per_s - settings.end_speed_m_per_s;
    let bar = ProgressBar::new(1000);
    if let Ok(style) = ProgressStyle::with_template("ramp [{bar:40}] {msg} (elapsed {elapsed})") {
        bar.set_style(style.progress_chars("=> "));
    }
    let ramp = ramp_down(wagon.as_mut(), &settings, |v| {
        bar.set_position(((settings.start_speed_m_per_s - v) / span * 1000.0) as u64);
        bar.set_message(format!("{v:.2} m/s"));
    });
    bar.finish_and_clear();
    let ramp = ramp?;
    out.write_csv(
        "ramp.csv",
        &[
            Column {
                name: "time",
                unit: "s",
                values: &ramp.time,
            },
            Column {
                name: "speed",
                unit: "m/s",
                values: &ramp.speed,
            },
            Column {
                name: "leading_wheelset_lateral",
                unit: "m",
                values: &ramp.lateral,
            },
        ],
    )?;
    let speed: Vec<f64> = ramp.points.iter().map(|p| p.speed_m_per_s).collect();
    let amplitude: Vec<f64> = ramp.points.iter().map(|p| p.amplitude_m * 1e3).collect();
    let time: Vec<f64> = ramp.points.iter().map(|p| p.time_s).collect();
    out.write_csv(
        "amplitude.csv",
        &[
            Column {
                name: "window_end_time",
                unit: "s",
                values: &time,
            },
            Column {
                name: "speed",
                unit: "m/s",
                values: &speed,
            },
            Column {
                name: "amplitude",
                unit: "mm",
                values: &amplitude,
            },
        ],
    )?;
    let threshold = [settings.threshold_m * 1e3; 2];
    let ends = [settings.end_speed_m_per_s, settings.start_speed_m_per_s];
    // An interrupted ramp may not have reached its first window.
    if !speed.is_empty() {
        plot::lines(
            &out.file("amplitude_against_speed.png"),
            &PlotSpec {
                title: "Ramp-down: leading wheelset amplitude against speed",
                x_label: "speed [m/s]",
                y_label: "amplitude over the window [mm]",
                series: &[
                    Series {
                        name: "amplitude",
                        x: &speed,
                        y: &amplitude,
                    },
                    Series {
                        name: "threshold",
                        x: &ends,
                        y: &threshold,
                    },
                ],
            },
        )?;
    }
    out.write_json(
        "summary.json",
        &Summary {
            status: if ramp.interrupted {
                "interrupted"
            } else {
                "completed"
            },
            model: entry.name,
            backend: entry.backend(),
            method: "ramp-down: from the limit cycle at the start speed on smooth track, \
                     speed lowered in steps; critical speed where the window's amplitude \
                     first falls below the threshold (linear between windows)",
            settings: &settings,
            parameters: parameters(wagon.as_ref()),
            critical_speed_m_per_s: ramp.critical_speed_m_per_s,
            windows: &ramp.points,
            steps: ramp.steps,
            wall_time_s: ramp.wall_time_s,
        },
    )?;
    if ramp.interrupted {
        return Err(CliError::Interrupted(format!(
            "interrupted at {:.2} m/s: the ramp so far ({} windows) is in {}",
            ramp.speed
                .last()
                .copied()
                .unwrap_or(settings.start_speed_m_per_s),
            ramp.points.len(),
            out.path().display()
        )));
    }
    match ramp.critical_speed_m_per_s {
        Some(v) => println!(
            "nonlinear critical speed {v:.2} m/s ({:.0} km/h); {:.0} s wall; results in {}",
            v * 3.6,
            ramp.wall_time_s,
            out.path().display()
        ),
        None => println!(
            "the oscillation lasted down to {} m/s: lower --end-speed; results in {}",
            settings.end_speed_m_per_s,
            out.path().display()
        ),
    }
    Ok(())
}
