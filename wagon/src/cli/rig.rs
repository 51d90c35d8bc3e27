//! `wagon rig` (one run of the friction-wedge rig) and `wagon rig-study`
//! (the source's contact-parameter study, SPEC sections 3-4).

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
    case.validate()?;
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
fn plot_loops(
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

#[derive(clap::Args, Debug)]
pub struct StudyArgs {
    /// Results folder (created if absent).
    #[arg(long)]
    pub out: PathBuf,
}

/// Contact stiffnesses of the source's study: the 100 Hz estimate, 7x and
/// 20x it (SPEC section 3), N/m; damping ratios.
const STUDY_KC: [f64; 3] = [8.29e6, 58e6, 165.8e6];
const STUDY_ZETA: [f64; 2] = [0.01, 0.1];
/// Centred window of the moving average a response is compared with to
/// measure its ringing: 5 ms, half a period of the 100 Hz contact mode of
/// the softest contact, so ringing at or above it is what remains.
const RINGING_WINDOW: f64 = 5e-3;
/// Bound of the lateral contact force: the source's "about +-30 kN", the
/// range of its Figure 2.6 axis, on which its loaded and empty loops lie.
const LATERAL_FORCE_BOUND: f64 = 30e3;

/// One case of the study as written to study.json.
#[derive(Serialize)]
struct StudyCase {
    name: String,
    case: RigCase,
    /// RMS difference of the force from the 165.8 MN/m run of the same
    /// zeta over the last cycle, as a fraction of that run's force range
    /// (Kc cases only).
    difference_from_stiffest: Option<f64>,
    /// RMS of the force less its 5 ms moving average over the last cycle,
    /// as a fraction of the force range.
    ringing: f64,
    dissipated_energy_per_cycle: f64,
    force_min: f64,
    force_max: f64,
    lateral_force_min: f64,
    lateral_force_max: f64,
    mean_step: f64,
    steps: usize,
    wall_time: f64,
}

#[derive(Serialize)]
struct Check {
    finding: &'static str,
    passed: bool,
    detail: String,
}

#[derive(Serialize)]
struct Study {
    cases: Vec<StudyCase>,
    checks: Vec<Check>,
}

fn last_cycle_force(r: &RigResult) -> &[f64] {
    &r.force()[r.last_cycle()]
}

/// RMS difference of two runs' forces over their last cycles (same sampling).
fn difference(a: &RigResult, reference: &RigResult) -> f64 {
    let (fa, fr) = (last_cycle_force(a), last_cycle_force(reference));
    let n = fa.len().min(fr.len());
    let rms = (fa[..n]
        .iter()
        .zip(&fr[..n])
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt();
    rms / reference.summary.force_range
}

fn ringing(r: &RigResult) -> f64 {
    let f = last_cycle_force(r);
    let dt = r.time[1] - r.time[0];
    let half = ((0.5 * RINGING_WINDOW / dt).round() as usize).max(1);
    let n = f.len();
    let sum_sq: f64 = (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(half), (k + half + 1).min(n));
            let mean = f[a..b].iter().sum::<f64>() / (b - a) as f64;
            (f[k] - mean).powi(2)
        })
        .sum();
    (sum_sq / n as f64).sqrt() / r.summary.force_range
}

pub fn run_study(args: &StudyArgs) -> Result<(), CliError> {
    use rayon::prelude::*;
    let out = OutputDir::create(&args.out)?;
    let vertical = RigCase::new(Direction::Vertical, Load::Empty);
    let mut cases: Vec<(String, RigCase)> = Vec::new();
    for zeta in STUDY_ZETA {
        for kc in STUDY_KC {
            cases.push((
                format!("Kc = {:.2} MN/m, zeta = {zeta}", kc / 1e6),
                RigCase {
                    kc,
                    zeta,
                    ..vertical.clone()
                },
            ));
        }
    }
    cases.push((
        "vertical loaded".into(),
        RigCase::new(Direction::Vertical, Load::Loaded),
    ));
    cases.push((
        "lateral empty".into(),
        RigCase::new(Direction::Lateral, Load::Empty),
    ));
    cases.push((
        "lateral loaded".into(),
        RigCase::new(Direction::Lateral, Load::Loaded),
    ));
    eprintln!("rig-study: {} runs", cases.len());
    let results: Vec<RigResult> = cases
        .par_iter()
        .map(|(name, case)| {
            let r = rig::run(case, |_| {})?;
            eprintln!(
                "  {name}: {} steps, {:.2} s",
                r.summary.solver.steps, r.summary.wall_time
            );
            Ok(r)
        })
        .collect::<Result<_, RigError>>()?;
    let find = |kc: f64, zeta: f64| {
        results
            .iter()
            .find(|r| {
                r.case
                    == RigCase {
                        kc,
                        zeta,
                        ..vertical.clone()
                    }
            })
            .expect("every study case was run")
    };
    let by_name = |name: &str| {
        &results[cases
            .iter()
            .position(|(n, _)| n == name)
            .expect("named case")]
    };
    let study_cases: Vec<StudyCase> = cases
        .iter()
        .zip(&results)
        .map(|((name, case), r)| StudyCase {
            name: name.clone(),
            case: case.clone(),
            difference_from_stiffest: (case.direction == Direction::Vertical
                && case.load == Load::Empty)
                .then(|| difference(r, find(STUDY_KC[2], case.zeta))),
            ringing: ringing(r),
            dissipated_energy_per_cycle: r.summary.dissipated_energy_per_cycle,
            force_min: r.summary.force_min,
            force_max: r.summary.force_max,
            lateral_force_min: r.summary.lateral_force_min,
            lateral_force_max: r.summary.lateral_force_max,
            mean_step: r.summary.solver.h_mean,
            steps: r.summary.solver.steps,
            wall_time: r.summary.wall_time,
        })
        .collect();
    let mut checks = Vec::new();
    for zeta in STUDY_ZETA {
        let (soft, mid) = (
            ringing(find(STUDY_KC[0], zeta)),
            ringing(find(STUDY_KC[1], zeta)),
        );
        checks.push(Check {
            finding: "ringing at 8.29 MN/m larger than at 58 MN/m",
            passed: soft > mid,
            detail: format!("zeta = {zeta}: {soft:.4} vs {mid:.4} of the force range"),
        });
        let d = difference(find(STUDY_KC[1], zeta), find(STUDY_KC[2], zeta));
        checks.push(Check {
            finding: "loops at 58 and 165.8 MN/m differ by less than 5 % of the force range",
            passed: d < 0.05,
            detail: format!("zeta = {zeta}: RMS difference {:.2} %", 100.0 * d),
        });
    }
    for kc in STUDY_KC {
        let (low, high) = (ringing(find(kc, 0.01)), ringing(find(kc, 0.1)));
        checks.push(Check {
            finding: "zeta = 0.1 rings less than zeta = 0.01",
            passed: high < low,
            detail: format!("Kc = {:.2} MN/m: {high:.4} vs {low:.4}", kc / 1e6),
        });
    }
    let energy = |name: &str| by_name(name).summary.dissipated_energy_per_cycle;
    let e_vertical_empty = find(58e6, 0.1).summary.dissipated_energy_per_cycle;
    checks.push(Check {
        finding: "loaded dissipates more energy per cycle than empty, vertically",
        passed: energy("vertical loaded") > e_vertical_empty,
        detail: format!(
            "{:.1} J vs {:.1} J",
            energy("vertical loaded"),
            e_vertical_empty
        ),
    });
    checks.push(Check {
        finding: "loaded dissipates more energy per cycle than empty, laterally",
        passed: energy("lateral loaded") > energy("lateral empty"),
        detail: format!(
            "{:.1} J vs {:.1} J",
            energy("lateral loaded"),
            energy("lateral empty")
        ),
    });
    for name in ["lateral empty", "lateral loaded"] {
        let s = &by_name(name).summary;
        let peak = s.force_min.abs().max(s.force_max.abs());
        checks.push(Check {
            finding: "lateral contact force on the bolster within about +-30 kN at 5 mm / 1 Hz",
            passed: peak <= LATERAL_FORCE_BOUND,
            detail: format!(
                "{name}: {:.1} .. {:.1} kN (bound {:.0} kN)",
                s.force_min / 1e3,
                s.force_max / 1e3,
                LATERAL_FORCE_BOUND / 1e3
            ),
        });
    }
    for zeta in STUDY_ZETA {
        let runs: Vec<(String, &RigResult)> = STUDY_KC
            .iter()
            .map(|&kc| (format!("Kc = {:.2} MN/m", kc / 1e6), find(kc, zeta)))
            .collect();
        let named: Vec<(&str, &RigResult)> = runs.iter().map(|(n, r)| (n.as_str(), *r)).collect();
        plot_loops(&out, &vertical, &named, &format!("_kc_zeta_{zeta}"))?;
    }
    plot_loops(
        &out,
        &vertical,
        &[
            ("empty", find(58e6, 0.1)),
            ("loaded", by_name("vertical loaded")),
        ],
        "_vertical_empty_loaded",
    )?;
    let lateral = RigCase::new(Direction::Lateral, Load::Empty);
    plot_loops(
        &out,
        &lateral,
        &[
            ("empty", by_name("lateral empty")),
            ("loaded", by_name("lateral loaded")),
        ],
        "_lateral_empty_loaded",
    )?;
    let study = Study {
        cases: study_cases,
        checks,
    };
    out.write_json("study.json", &study)?;
    for c in &study.checks {
        println!(
            "[{}] {}: {}",
            if c.passed { "pass" } else { "FAIL" },
            c.finding,
            c.detail
        );
    }
    println!("results in {}", out.path().display());
    Ok(())
}
