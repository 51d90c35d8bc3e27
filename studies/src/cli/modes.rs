//! `wagon modes`: the wagon's natural frequencies, damping ratios and mode
//! shapes about its settled state (crate::linear), as `modes.csv`,
//! `shapes.csv`, `summary.json` and the mode chart `modes.png`.

use super::hunting::{add_cargo, check_speeds, parameters, Parameter, ParameterArgs};
use super::output::OutputDir;
use super::CliError;
use crate::linear::{
    equilibrium_residual, friction_description, modes_about, settled_state, LinearStudyError,
};
use crate::plot::{self, ScatterSpec, Series};
use crate::units;
use crate::vehicle::{self, HuntingVehicle};
use runtime::laws::FrictionLinearisation;
use runtime::linear::{kinetic_weights, Mode, Modes};
use serde::Serialize;
use std::path::PathBuf;

/// How the friction points are linearised (`--friction`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Friction {
    /// Stuck, on their elastic stick law (small motions).
    Stuck,
    /// Their forces held at the static values (sliding: springs and contacts alone).
    Held,
}

impl Friction {
    pub fn linearisation(self) -> FrictionLinearisation {
        match self {
            Friction::Stuck => FrictionLinearisation::Stuck,
            Friction::Held => FrictionLinearisation::Held,
        }
    }
}

/// The wagon set-up shared by `modes` and `stability`.
#[derive(clap::Args, Debug)]
pub struct WagonArgs {
    /// The wagon model (`wagon models` lists them), or a model file
    /// `PATH.model` to run without a rebuild.
    #[arg(long, alias = "model-file", default_value = vehicle::DEFAULT_MODEL)]
    pub model: String,
    /// How the model's programs run; default: compiled for a built-in
    /// model, jit for a model file.
    #[arg(long, value_enum)]
    pub backend: Option<vehicle::Backend>,
    /// Cargo in the car body, added to the model's car body mass; the wedge
    /// and nest preloads follow the static deflection (e.g. `58t`).
    #[arg(long, allow_hyphen_values = true, value_parser = units::mass, default_value = "0t")]
    pub load: f64,
    /// The friction points: stuck on their stick law, or their forces held.
    #[arg(long, value_enum, default_value = "stuck")]
    pub friction: Friction,
    #[command(flatten)]
    pub parameters: ParameterArgs,
}

impl WagonArgs {
    /// The model with its parameters, cargo and the speeds checked.
    pub fn build(
        &self,
        flag: &str,
        speeds: &[f64],
    ) -> Result<(vehicle::VehicleEntry, Box<dyn HuntingVehicle>), CliError> {
        let slowest = runtime::wheel_rail::element::MIN_SPEED;
        if let Some(v) = speeds.iter().find(|v| !(**v >= slowest)) {
            return Err(CliError::BadInput(format!(
                "{flag}: {v} m/s: the creep forces need rolling wheels, at least {slowest} m/s"
            )));
        }
        let entry = vehicle::vehicle_on(&self.model, self.backend)
            .map_err(|e| CliError::BadInput(format!("--model: {e}")))?;
        let mut wagon = entry.build().map_err(CliError::Failed)?;
        self.parameters.apply(&entry, wagon.as_mut())?;
        add_cargo(wagon.as_mut(), self.load)?;
        check_speeds(wagon.as_mut(), flag, speeds)?;
        Ok((entry, wagon))
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Forward speed. The creep forces need a rolling wheel: at walking
    /// pace they hold the wheelsets to the rails as at rest.
    #[arg(long, value_parser = units::speed, default_value = "1m/s")]
    pub speed: f64,
    /// Modes up to this frequency go into the chart and the printed table
    /// (all go into modes.csv).
    #[arg(long, value_parser = units::frequency, default_value = "30Hz")]
    pub max_frequency: f64,
    #[command(flatten)]
    pub wagon: WagonArgs,
    /// Results folder (created if absent).
    #[arg(long, default_value = "out/modes")]
    pub out: PathBuf,
}

impl From<LinearStudyError> for CliError {
    fn from(e: LinearStudyError) -> Self {
        CliError::Failed(e.to_string())
    }
}

/// A mode as summary.json lists it.
#[derive(Serialize)]
pub struct ModeRecord {
    pub name: String,
    pub frequency_hz: f64,
    pub natural_frequency_hz: f64,
    pub damping_ratio: f64,
    pub real_per_s: f64,
    pub imaginary_rad_per_s: f64,
    /// The largest shares of the kinetic energy: `body coordinate`, fraction.
    pub energy: Vec<(String, f64)>,
}

impl ModeRecord {
    pub fn of(mode: &Mode) -> Self {
        Self {
            name: mode.name.clone(),
            frequency_hz: mode.frequency_hz,
            natural_frequency_hz: mode.natural_frequency_hz,
            damping_ratio: mode.damping_ratio,
            real_per_s: mode.eigenvalue.re,
            imaginary_rad_per_s: mode.eigenvalue.im,
            energy: top_shares(mode, 5),
        }
    }
}

/// The `n` largest energy shares as (`body motion`, share).
pub fn top_shares(mode: &Mode, n: usize) -> Vec<(String, f64)> {
    mode.energy
        .iter()
        .take(n)
        .map(|e| (format!("{} {}", e.body, e.coordinate.motion()), e.share))
        .collect()
}

#[derive(Serialize)]
struct Summary<'a> {
    model: &'a str,
    /// How the model's programs ran: `compiled`, `jit` or `interpreter`.
    backend: &'static str,
    speed_m_per_s: f64,
    cargo_kg: f64,
    friction: &'static str,
    parameters: Vec<Parameter>,
    /// The largest acceleration the settled state leaves [m/s2, rad/s2],
    /// and its state.
    equilibrium_residual: (f64, String),
    /// Eigenvalues of the friction deformations and rigid-body motions
    /// (modulus below 1e-3 1/s), left out of the modes.
    static_eigenvalues: usize,
    /// The eigendecomposition's relative residual.
    eigen_residual: f64,
    /// Every mode with a positive real part (none at rest).
    unstable: Vec<ModeRecord>,
    /// The modes up to --max-frequency, by natural frequency.
    modes: Vec<ModeRecord>,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if !(args.max_frequency > 0.0 && args.max_frequency.is_finite()) {
        return Err(CliError::BadInput(format!(
            "--max-frequency must be positive, got {} Hz",
            args.max_frequency
        )));
    }
    let (entry, mut wagon) = args.wagon.build("--speed", &[args.speed])?;
    let out = OutputDir::create(&args.out)?;
    let y = settled_state(wagon.as_mut(), args.speed)?;
    let residual = equilibrium_residual(wagon.as_mut(), &y);
    let weights = kinetic_weights(wagon.as_ref());
    let friction = args.wagon.friction.linearisation();
    let modes = modes_about(wagon.as_mut(), &y, friction, &weights)?;
    let names: Vec<String> = (0..wagon.n_states()).map(|i| wagon.state_name(i)).collect();
    write_modes(&out, &modes)?;
    let all: Vec<&Mode> = modes.mechanical.iter().collect();
    write_shapes(&out, "shapes.csv", &all, &names)?;
    let shown: Vec<&Mode> = modes
        .mechanical
        .iter()
        .filter(|m| m.natural_frequency_hz <= args.max_frequency)
        .collect();
    let f: Vec<f64> = shown.iter().map(|m| m.natural_frequency_hz).collect();
    let zeta: Vec<f64> = shown.iter().map(|m| m.damping_ratio).collect();
    let car_body: Vec<f64> = shown
        .iter()
        .map(|m| m.share_of_bodies("car_body"))
        .collect();
    if !shown.is_empty() {
        plot::scatter(
            &out.file("modes.png"),
            &ScatterSpec {
                title: &format!(
                    "Modes of {} at {} m/s ({})",
                    entry.name,
                    args.speed,
                    friction_name(args.wagon.friction)
                ),
                x_label: "natural frequency [Hz]",
                y_label: "damping ratio [-]",
                x: &f,
                y: &zeta,
                value: &car_body,
                value_label: "car body's energy share",
                lines: &[Series {
                    name: "zero damping",
                    x: &[0.0, args.max_frequency],
                    y: &[0.0, 0.0],
                }],
            },
        )?;
    }
    out.write_json(
        "summary.json",
        &Summary {
            model: entry.name,
            backend: entry.backend(),
            speed_m_per_s: args.speed,
            cargo_kg: args.wagon.load,
            friction: friction_description(friction),
            parameters: parameters(wagon.as_ref()),
            equilibrium_residual: residual,
            static_eigenvalues: modes.static_count,
            eigen_residual: modes.residual,
            unstable: modes
                .mechanical
                .iter()
                .filter(|m| m.eigenvalue.re > 0.0)
                .map(ModeRecord::of)
                .collect(),
            modes: shown.iter().map(|m| ModeRecord::of(m)).collect(),
        },
    )?;
    println!(
        "{} modes ({} static eigenvalues apart), {} up to {} Hz:",
        modes.mechanical.len(),
        modes.static_count,
        shown.len(),
        args.max_frequency
    );
    println!(
        "  {:>8} {:>8}  mode (largest shares of kinetic energy)",
        "f [Hz]", "zeta"
    );
    for m in &shown {
        let shares: Vec<String> = top_shares(m, 3)
            .iter()
            .map(|(n, s)| format!("{n} {:.0} %", s * 100.0))
            .collect();
        println!(
            "  {:>8.3} {:>8.4}  {} ({})",
            m.natural_frequency_hz,
            m.damping_ratio,
            m.name,
            shares.join(", ")
        );
    }
    println!("results in {}", out.path().display());
    Ok(())
}

pub fn friction_name(f: Friction) -> &'static str {
    match f {
        Friction::Stuck => "friction stuck",
        Friction::Held => "friction held",
    }
}

/// modes.csv: one row per mode, by natural frequency.
fn write_modes(out: &OutputDir, modes: &Modes) -> Result<(), CliError> {
    let rows: Vec<Vec<String>> = modes
        .mechanical
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let shares = top_shares(m, 3);
            let mut row = vec![
                k.to_string(),
                m.name.clone(),
                format!("{:.6}", m.natural_frequency_hz),
                format!("{:.6}", m.frequency_hz),
                format!("{:.6}", m.damping_ratio),
                format!("{:.6e}", m.eigenvalue.re),
                format!("{:.6e}", m.eigenvalue.im),
            ];
            for i in 0..3 {
                match shares.get(i) {
                    Some((n, s)) => row.extend([n.clone(), format!("{s:.4}")]),
                    None => row.extend([String::new(), String::new()]),
                }
            }
            row
        })
        .collect();
    out.write_table(
        "modes.csv",
        &[
            "mode",
            "name",
            "natural_frequency [Hz]",
            "damped_frequency [Hz]",
            "damping_ratio [-]",
            "real [1/s]",
            "imaginary [rad/s]",
            "first",
            "first_share [-]",
            "second",
            "second_share [-]",
            "third",
            "third_share [-]",
        ],
        &rows,
    )?;
    Ok(())
}

/// Each mode's position coordinates (bodies' `x .. rz`), as amplitude
/// relative to the largest and phase, down to 1 % of it (`shapes.csv`).
pub fn write_shapes(
    out: &OutputDir,
    file: &str,
    modes: &[&Mode],
    names: &[String],
) -> Result<(), CliError> {
    use models::wagon::StateKind;
    let positions: Vec<usize> = (0..names.len())
        .filter(|&i| StateKind::of(&names[i]) == StateKind::Position)
        .collect();
    let mut rows = Vec::new();
    for (k, m) in modes.iter().enumerate() {
        let largest = positions
            .iter()
            .map(|&i| m.shape[i].norm())
            .fold(0.0, f64::max);
        if largest == 0.0 {
            continue;
        }
        for &i in &positions {
            let a = m.shape[i].norm() / largest;
            if a >= 0.01 {
                let phase = m.shape[i].im.atan2(m.shape[i].re).to_degrees();
                rows.push(vec![
                    k.to_string(),
                    names[i].clone(),
                    format!("{a:.4}"),
                    format!("{phase:.1}"),
                ]);
            }
        }
    }
    out.write_table(
        file,
        &["mode", "coordinate", "amplitude [-]", "phase [deg]"],
        &rows,
    )?;
    Ok(())
}
