//! `wagon rig` (one run of the friction-wedge rig) and `wagon rig-study`
//! (the source's contact-parameter study, reference-wagon.md sections 3-4).

use super::output::{Column, OutputDir, Progress};
use super::CliError;
use crate::plot::{self, PlotSpec, Series};
use crate::units;
use models::rig::{self, Direction, Load, RigCase, RigError, RigResult, RigSummary};
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum DirectionArg {
    Vertical,
    Lateral,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum LoadArg {
    Empty,
    Loaded,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Drive direction of the bolster.
    #[arg(long, value_enum)]
    pub direction: DirectionArg,
    /// Spring preload: the empty car's share, or 30 mm static deflection.
    #[arg(long, value_enum)]
    pub load: LoadArg,
    /// Normal stiffness of the wedge contacts [default: 58MN/m].
    #[arg(long, value_parser = units::stiffness)]
    pub kc: Option<f64>,
    /// Damping ratio of the wedge contacts [default: 0.1].
    #[arg(long, value_parser = units::ratio)]
    pub zeta: Option<f64>,
    /// Drive amplitude [default: 5mm].
    #[arg(long, value_parser = units::length)]
    pub amplitude: Option<f64>,
    /// Drive frequency [default: 5.47Hz vertical empty, 2.41Hz loaded, 1Hz lateral].
    #[arg(long, value_parser = units::frequency)]
    pub frequency: Option<f64>,
    /// Time driven, after a 0.05 s settling phase [default: three cycles].
    #[arg(long, value_parser = units::time)]
    pub duration: Option<f64>,
    /// Results folder (created if absent).
    #[arg(long)]
    pub out: PathBuf,
}

impl Args {
    fn case(&self) -> RigCase {
        let direction = match self.direction {
            DirectionArg::Vertical => Direction::Vertical,
            DirectionArg::Lateral => Direction::Lateral,
        };
        let load = match self.load {
            LoadArg::Empty => Load::Empty,
            LoadArg::Loaded => Load::Loaded,
        };
        let mut case = RigCase::new(direction, load);
        if let Some(f) = self.frequency {
            case.frequency = f;
            case.duration = 3.0 / f;
        }
        case.kc = self.kc.unwrap_or(case.kc);
        case.zeta = self.zeta.unwrap_or(case.zeta);
        case.amplitude = self.amplitude.unwrap_or(case.amplitude);
        case.duration = self.duration.unwrap_or(case.duration);
        case
    }
}

impl From<RigError> for CliError {
    fn from(e: RigError) -> Self {
        match e {
            RigError::BadCase(_) => CliError::BadInput(e.to_string()),
            _ => CliError::Failed(e.to_string()),
        }
    }
}

/// Runs a case with a progress bar.
fn simulate(case: &RigCase, label: &str) -> Result<RigResult, CliError> {
    let mut progress = Progress::new(label, rig::DRIVE_START + case.duration);
    let result = rig::run(case, |t| progress.set_time(t));
    progress.finish();
    Ok(result?)
}

fn label(case: &RigCase) -> String {
    let direction = axis(case.direction).0;
    let load = match case.load {
        Load::Empty => "empty",
        Load::Loaded => "loaded",
    };
    format!(
        "{direction} {load}, Kc = {:.2} MN/m, zeta = {}",
        case.kc / 1e6,
        case.zeta
    )
}

/// The axis names of a case: displacement along the drive and its force.
fn axis(direction: Direction) -> (&'static str, &'static str) {
    match direction {
        Direction::Vertical => ("vertical", "z"),
        Direction::Lateral => ("lateral", "y"),
    }
}

#[derive(Serialize)]
struct Summary<'a> {
    case: &'a RigCase,
    #[serde(flatten)]
    summary: &'a RigSummary,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let case = args.case();
    // The case's fields are the flags' names: `kc = ...` is `--kc`.
    case.validate().map_err(|e| match e {
        RigError::BadCase(m) => CliError::BadInput(format!("--{m}")),
        other => other.into(),
    })?;
    let out = OutputDir::create(&args.out)?;
    let result = simulate(&case, &label(&case))?;
    write_timeseries(&out, &result)?;
    out.write_json(
        "summary.json",
        &Summary {
            case: &case,
            summary: &result.summary,
        },
    )?;
    let name = label(&case);
    plot_loops(&out, &case, &[(name.as_str(), &result)], "")?;
    let s = &result.summary;
    println!(
        "{}: contact force on the bolster {:.1} .. {:.1} kN, {:.1} J per cycle, {} steps (mean {:.3} ms), {:.2} s wall; results in {}",
        name,
        s.force_min / 1e3,
        s.force_max / 1e3,
        s.dissipated_energy_per_cycle,
        s.solver.steps,
        s.solver.h_mean * 1e3,
        s.wall_time,
        out.path().display()
    );
    Ok(())
}

fn write_timeseries(out: &OutputDir, r: &RigResult) -> Result<(), CliError> {
    let (dir, _) = axis(r.case.direction);
    let d_name = format!("bolster {dir} displacement");
    let v_name = format!("bolster {dir} velocity");
    let mut columns = vec![
        Column {
            name: "time",
            unit: "s",
            values: &r.time,
        },
        Column {
            name: &d_name,
            unit: "m",
            values: &r.displacement,
        },
        Column {
            name: &v_name,
            unit: "m/s",
            values: &r.velocity,
        },
        Column {
            name: "bolster vertical contact force",
            unit: "N",
            values: &r.vertical_force,
        },
        Column {
            name: "bolster lateral contact force",
            unit: "N",
            values: &r.lateral_force,
        },
        Column {
            name: "bolster vertical nest force",
            unit: "N",
            values: &r.vertical_nest_force,
        },
        Column {
            name: "bolster lateral nest force",
            unit: "N",
            values: &r.lateral_nest_force,
        },
    ];
    for (name, values) in &r.wedge_forces {
        columns.push(Column {
            name,
            unit: "N",
            values,
        });
    }
    for (name, values) in &r.wedge_slip {
        columns.push(Column {
            name,
            unit: "m/s",
            values,
        });
    }
    out.write_csv("timeseries.csv", &columns)?;
    Ok(())
}

/// Force against displacement and against velocity over the last cycle,
/// one curve per run; file names get `suffix`.
pub(super) fn plot_loops(
    out: &OutputDir,
    case: &RigCase,
    runs: &[(&str, &RigResult)],
    suffix: &str,
) -> Result<(), CliError> {
    let (dir, _) = axis(case.direction);
    let scaled: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = runs
        .iter()
        .map(|(_, r)| {
            let c = r.last_cycle();
            let mm = |v: &[f64]| v[c.clone()].iter().map(|x| x * 1e3).collect();
            let kn = r.force()[c.clone()].iter().map(|f| f / 1e3).collect();
            (mm(&r.displacement), mm(&r.velocity), kn)
        })
        .collect();
    let y_label = format!("{dir} contact force on the bolster [kN]");
    for (what, unit, file, pick) in [
        ("displacement", "mm", "force_displacement", 0usize),
        ("velocity", "mm/s", "force_velocity", 1),
    ] {
        let series: Vec<Series> = runs
            .iter()
            .zip(&scaled)
            .map(|((name, _), s)| Series {
                name,
                x: if pick == 0 { &s.0 } else { &s.1 },
                y: &s.2,
            })
            .collect();
        let title = format!("Friction-wedge rig: {dir} contact force against {what} (last cycle)");
        let x_label = format!("bolster {dir} {what} [{unit}]");
        plot::lines(
            &out.file(&format!("{file}{suffix}.png")),
            &PlotSpec {
                title: &title,
                x_label: &x_label,
                y_label: &y_label,
                series: &series,
            },
        )?;
    }
    Ok(())
}
