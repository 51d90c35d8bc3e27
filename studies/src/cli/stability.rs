//! `wagon stability`: the root locus of the running wagon over speeds
//! (crate::linear::stability_scan), the damping ratio of each mode against
//! speed, and the linear critical speed with its mode.

use super::hunting::{parameters, Parameter};
use super::modes::{friction_name, top_shares, write_shapes, ModeRecord, WagonArgs};
use super::output::OutputDir;
use super::CliError;
use crate::linear::{friction_description, stability_scan};
use crate::plot::{self, PlotSpec, ScatterSpec, Series};
use crate::report;
use crate::sweep::parse_range;
use crate::units;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Speeds in m/s, from..to:step or one value.
    #[arg(long, default_value = "5..40:0.5")]
    pub speeds: String,
    /// Modes up to this frequency are drawn and listed (the table has all).
    #[arg(long, value_parser = units::frequency, default_value = "20Hz")]
    pub max_frequency: f64,
    /// The plots show this many least damped modes against speed.
    #[arg(long, default_value_t = 8)]
    pub branches: usize,
    /// Modes whose damping ratio stays above minus this over the scan are
    /// neutral (a rolling or floating coordinate that rounding tips either
    /// way), not the critical mode; they are listed in summary.json.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1e-3)]
    pub neutral_band: f64,
    #[command(flatten)]
    pub wagon: WagonArgs,
    /// Results folder (created if absent).
    #[arg(long, default_value = "out/stability")]
    pub out: PathBuf,
}

#[derive(Serialize)]
struct CriticalRecord {
    speed_m_per_s: f64,
    speed_km_per_h: f64,
    /// Unstable already at the lowest speed of the scan.
    at_lowest_speed: bool,
    frequency_hz: f64,
    /// The branch's smallest damping ratio over the scan.
    least_damping_ratio: f64,
    /// The mode at the first speed where it is unstable.
    mode: ModeRecord,
}

#[derive(Serialize)]
struct BranchRecord {
    branch: usize,
    /// The name at the speed of least damping.
    name: String,
    least_damping_ratio: f64,
    at_speed_m_per_s: f64,
    frequency_hz: f64,
}

#[derive(Serialize)]
struct Summary<'a> {
    /// `completed`, or `interrupted` (Ctrl-C: the speeds finished by then).
    status: &'static str,
    model: &'a str,
    cargo_kg: f64,
    friction: &'static str,
    linearised_about: &'static str,
    speeds_m_per_s: &'a [f64],
    /// Speeds asked for that an interruption left out.
    speeds_not_run_m_per_s: &'a [f64],
    parameters: Vec<Parameter>,
    /// The lowest speed where a mode's real part turns positive (linear
    /// between the scan's speeds) and its damping ratio falls below
    /// -neutral_band; None if no mode does.
    linear_critical_speed: Option<CriticalRecord>,
    neutral_band: f64,
    /// Every branch's first crossing, lowest first (neutral ones included).
    crossings: Vec<CriticalRecord>,
    /// The least damped modes up to --max-frequency.
    least_damped: Vec<BranchRecord>,
    /// Aperiodic modes with a positive real part (divergences; with
    /// --friction held, the coordinates only friction restrains), at the
    /// first and the last speed.
    divergent_at_first_speed: Vec<ModeRecord>,
    divergent_at_last_speed: Vec<ModeRecord>,
    /// The largest acceleration the settled state leaves, over the speeds,
    /// and its state.
    equilibrium_residual: (f64, String),
    static_eigenvalues: usize,
    wall_time_s: f64,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if args.branches == 0 {
        return Err(CliError::BadInput(
            "--branches must be at least 1 (the least damped branches to follow)".into(),
        ));
    }
    if !(args.neutral_band >= 0.0 && args.neutral_band < 1.0) {
        return Err(CliError::BadInput(format!(
            "--neutral-band must be a damping ratio from 0 to 1, got {}",
            args.neutral_band
        )));
    }
    let speeds =
        parse_range(&args.speeds, 1.0).map_err(|e| CliError::BadInput(format!("--speeds {e}")))?;
    if !(args.max_frequency > 0.0 && args.max_frequency.is_finite()) {
        return Err(CliError::BadInput(format!(
            "--max-frequency must be positive, got {} Hz",
            args.max_frequency
        )));
    }
    let (entry, wagon) = args.wagon.build("--speeds", &speeds)?;
    let params = parameters(wagon.as_ref());
    drop(wagon);
    let out = OutputDir::create(&args.out)?;
    let build = || {
        args.wagon
            .build("--speeds", &speeds)
            .map(|(_, w)| w)
            .map_err(|e| e.to_string())
    };
    let friction = args.wagon.friction.linearisation();
    let bar = ProgressBar::new(speeds.len() as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "speeds [{bar:40}] {pos}/{len} (elapsed {elapsed}, left {eta})",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    let started = Instant::now();
    crate::interrupt::install();
    let scan = stability_scan(
        &build,
        &speeds,
        friction,
        &|done| bar.set_position(done as u64),
        &|| !crate::interrupt::requested(),
    );
    bar.finish_and_clear();
    let scan = scan?;
    if scan.locus.parameter.is_empty() {
        return Err(CliError::Interrupted(
            "interrupted before the first speed was finished; nothing written".into(),
        ));
    }
    let interrupted = !scan.not_run.is_empty();
    let speeds = &scan.locus.parameter;
    // An interrupted scan's plots say so: their lines join speeds with
    // unrun ones between them.
    let partial = if interrupted {
        format!(
            ", interrupted: {} of {} speeds",
            speeds.len(),
            speeds.len() + scan.not_run.len()
        )
    } else {
        String::new()
    };
    let wall_time_s = started.elapsed().as_secs_f64();
    let locus = &scan.locus;

    // eigenvalues.csv: every mode at every speed, with its branch.
    let mut rows = Vec::new();
    for (k, modes) in locus.modes.iter().enumerate() {
        for (m, mode) in modes.iter().enumerate() {
            rows.push(vec![
                format!("{}", locus.parameter[k]),
                locus.branch[k][m].to_string(),
                mode.name.clone(),
                format!("{:.6e}", mode.eigenvalue.re),
                format!("{:.6e}", mode.eigenvalue.im),
                format!("{:.6}", mode.frequency_hz),
                format!("{:.6}", mode.damping_ratio),
            ]);
        }
    }
    out.write_table(
        "eigenvalues.csv",
        &[
            "speed [m/s]",
            "branch",
            "name",
            "real [1/s]",
            "imaginary [rad/s]",
            "frequency [Hz]",
            "damping_ratio [-]",
        ],
        &rows,
    )?;

    // The least damped branches within the frequency range.
    let mut branches: Vec<BranchRecord> = (0..locus.n_branches)
        .filter_map(|b| {
            let points = locus.branch_modes(b);
            let (k, m) = points
                .iter()
                .enumerate()
                .filter_map(|(k, m)| m.map(|m| (k, m)))
                .filter(|(_, m)| {
                    m.frequency_hz > 0.0 && m.natural_frequency_hz <= args.max_frequency
                })
                .min_by(|a, b| a.1.damping_ratio.total_cmp(&b.1.damping_ratio))?;
            Some(BranchRecord {
                branch: b,
                name: m.name.clone(),
                least_damping_ratio: m.damping_ratio,
                at_speed_m_per_s: locus.parameter[k],
                frequency_hz: m.frequency_hz,
            })
        })
        .collect();
    branches.sort_by(|a, b| a.least_damping_ratio.total_cmp(&b.least_damping_ratio));
    branches.truncate(args.branches);

    // Root locus: every oscillatory mode in range, coloured by speed.
    let (mut re, mut im, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for (k, modes) in locus.modes.iter().enumerate() {
        for mode in modes
            .iter()
            .filter(|m| m.frequency_hz > 0.0 && m.natural_frequency_hz <= args.max_frequency)
        {
            re.push(mode.eigenvalue.re);
            im.push(mode.frequency_hz);
            v.push(locus.parameter[k]);
        }
    }
    let top = im.iter().copied().fold(1.0, f64::max);
    if !re.is_empty() {
        plot::scatter(
            &out.file("root_locus.png"),
            &ScatterSpec {
                title: &format!(
                    "Root locus of {} ({}){partial}",
                    entry.name,
                    friction_name(args.wagon.friction)
                ),
                x_label: "real part [1/s]",
                y_label: "damped frequency [Hz]",
                x: &re,
                y: &im,
                value: &v,
                value_label: "speed [m/s]",
                lines: &[Series {
                    name: "stability boundary",
                    x: &[0.0, 0.0],
                    y: &[0.0, top],
                }],
            },
        )?;
    }

    // Damping ratio against speed for the least damped branches.
    let curves: Vec<(String, Vec<f64>, Vec<f64>)> = branches
        .iter()
        .map(|b| {
            let (x, y) = locus
                .branch_modes(b.branch)
                .iter()
                .enumerate()
                .filter_map(|(k, m)| m.map(|m| (locus.parameter[k], m.damping_ratio)))
                .unzip();
            (format!("{} ({:.2} Hz)", b.name, b.frequency_hz), x, y)
        })
        .collect();
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, x, y)| Series { name, x, y })
        .collect();
    if !series.is_empty() {
        plot::lines(
            &out.file("damping_against_speed.png"),
            &PlotSpec {
                title: &format!(
                    "Least damped modes of {} ({}){partial}",
                    entry.name,
                    friction_name(args.wagon.friction)
                ),
                x_label: "speed [m/s]",
                y_label: "damping ratio [-]",
                series: &series,
            },
        )?;
    }

    let crossings = locus.crossings();
    let record = |c: &runtime::linear::Crossing| CriticalRecord {
        speed_m_per_s: c.parameter,
        speed_km_per_h: c.parameter * 3.6,
        at_lowest_speed: c.at_start,
        frequency_hz: c.frequency_hz,
        least_damping_ratio: c.least_damping_ratio,
        mode: ModeRecord::of(&locus.modes[c.index][c.mode]),
    };
    let crossing = crossings
        .iter()
        .find(|c| c.least_damping_ratio < -args.neutral_band)
        .cloned();
    let neutral = crossings
        .iter()
        .filter(|c| c.least_damping_ratio >= -args.neutral_band)
        .count();
    let critical = crossing.as_ref().map(record);
    if let Some(c) = &crossing {
        let mode = &locus.modes[c.index][c.mode];
        write_shapes(&out, "critical_mode_shape.csv", &[mode], &scan.state_names)?;
    }
    let residual = scan
        .at_speed
        .iter()
        .map(|s| s.residual.clone())
        .fold((0.0, String::new()), |a, b| if b.0 > a.0 { b } else { a });
    let static_count = scan.at_speed.first().map_or(0, |s| s.static_count);
    out.write_json(
        "summary.json",
        &Summary {
            status: if interrupted {
                "interrupted"
            } else {
                "completed"
            },
            model: entry.name,
            cargo_kg: args.wagon.load,
            friction: friction_description(friction),
            linearised_about: "the wagon settled on straight smooth track at the first speed \
                               (the static equilibrium, the steady state at every speed)",
            speeds_m_per_s: speeds,
            speeds_not_run_m_per_s: &scan.not_run,
            parameters: params,
            linear_critical_speed: critical,
            neutral_band: args.neutral_band,
            crossings: crossings.iter().map(record).collect(),
            least_damped: branches,
            divergent_at_first_speed: scan.at_speed[0]
                .divergent
                .iter()
                .map(ModeRecord::of)
                .collect(),
            divergent_at_last_speed: scan.at_speed[scan.at_speed.len() - 1]
                .divergent
                .iter()
                .map(ModeRecord::of)
                .collect(),
            equilibrium_residual: residual,
            static_eigenvalues: static_count,
            wall_time_s,
        },
    )?;
    if interrupted {
        println!(
            "interrupted scan: the figures below are over the {} speeds finished, with gaps where speeds were not run",
            speeds.len()
        );
    }
    match &crossing {
        Some(c) => {
            let mode = &locus.modes[c.index][c.mode];
            let shares: Vec<String> = top_shares(mode, 3)
                .iter()
                .map(|(n, s)| format!("{n} {:.0} %", s * 100.0))
                .collect();
            if c.at_start {
                println!(
                    "unstable already at {} m/s: {} at {:.2} Hz ({}); lower the first speed",
                    c.parameter,
                    mode.name,
                    c.frequency_hz,
                    shares.join(", ")
                );
            } else {
                println!(
                    "linear critical speed {:.2} m/s ({:.0} km/h): {} oscillating at {:.2} Hz ({})",
                    c.parameter,
                    c.parameter * 3.6,
                    mode.name,
                    c.frequency_hz,
                    shares.join(", ")
                );
            }
        }
        None if interrupted => println!(
            "every mode damped at the {} speeds finished, between {} and {} m/s",
            speeds.len(),
            speeds[0],
            speeds[speeds.len() - 1]
        ),
        None => println!(
            "every mode damped from {} to {} m/s",
            speeds[0],
            speeds[speeds.len() - 1]
        ),
    }
    if neutral > 0 {
        println!(
            "{neutral} neutral modes cross zero with a damping ratio within -{} (listed in summary.json)",
            args.neutral_band
        );
    }
    let divergent = scan
        .at_speed
        .iter()
        .map(|s| s.divergent.len())
        .max()
        .unwrap_or(0);
    if divergent > 0 {
        println!(
            "{divergent} aperiodic modes diverge (real eigenvalues > 0, listed in summary.json){}",
            if args.wagon.friction == super::modes::Friction::Held {
                ": coordinates only the held friction restrained"
            } else {
                ""
            }
        );
    }
    report::write(out.path(), "wagon stability")?;
    if interrupted {
        return Err(CliError::Interrupted(format!(
            "interrupted: {} of {} speeds finished; their results are in {}",
            speeds.len(),
            speeds.len() + scan.not_run.len(),
            out.path().display()
        )));
    }
    println!(
        "{} speeds in {:.1} s; results and report.html in {}",
        speeds.len(),
        wall_time_s,
        out.path().display()
    );
    Ok(())
}
