//! `wagon bogie-test warp|rotation`: the bogie on the test stand
//! (crate::bogie_test), its moment-angle loop as `loop.csv` and
//! `loop.png`, the figures in `summary.json`.

use super::hunting::{add_cargo, parameters, Parameter, ParameterArgs};
use super::output::{Column, OutputDir, Progress};
use super::CliError;
use crate::bogie_test::{
    run_bogie_test, BogieTest, BogieTestError, GroupSlip, LoopFigures, StandSettings,
    CONTACT_GROUPS, WHEELBASE,
};
use crate::plot::{self, PlotSpec, Series};
use crate::units;
use crate::vehicle;
use runtime::solver::SolveStats;
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The test: `warp` (side frames turned against bolster and wheelsets)
    /// or `rotation` (bolster turned under the car body).
    #[arg(value_enum)]
    pub test: BogieTest,
    /// Cargo in the car body, added to the model's car body mass; the wedge
    /// and nest preloads follow the static deflection (e.g. `58t`).
    #[arg(long, value_parser = units::mass, default_value = "0t")]
    pub load: f64,
    /// Amplitude of the driven angle.
    #[arg(long, value_parser = units::angle, default_value = "10mrad")]
    pub amplitude: f64,
    /// Period of the quasi-static cycle.
    #[arg(long, value_parser = units::time, default_value = "20s")]
    pub period: f64,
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
    /// Results folder (created if absent) [default: out/bogie-test-TEST].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// summary.json of a test stopped by Ctrl-C: loop.csv holds the loop so far.
#[derive(Serialize)]
struct InterruptedSummary<'a> {
    status: &'static str,
    model: &'a str,
    backend: &'static str,
    test: BogieTest,
    stand: &'a StandSettings,
    stopped_at_s: f64,
    recorded_rows: usize,
}

#[derive(Serialize)]
struct Summary<'a> {
    /// `completed` (an interrupted test writes [`InterruptedSummary`]).
    status: &'static str,
    model: &'a str,
    /// How the model's programs ran: `compiled`, `jit` or `interpreter`.
    backend: &'static str,
    test: BogieTest,
    method: &'static str,
    stand: &'a StandSettings,
    cargo_kg: f64,
    /// The moment-angle loop of the leading bogie.
    #[serde(flatten)]
    figures: &'a LoopFigures,
    /// Mean vertical force on one wheelset support, 2 Q0 [N].
    axle_load_n: f64,
    wheelbase_m: f64,
    /// Rotation: the moment while turning / (wheelbase x axle load).
    x_factor: Option<f64>,
    contact_groups: &'a [GroupSlip],
    parameters: Vec<Parameter>,
    settling: &'a SolveStats,
    solver: &'a SolveStats,
    wall_time_s: f64,
}

impl From<BogieTestError> for CliError {
    fn from(e: BogieTestError) -> Self {
        match e {
            BogieTestError::BadInput(_) => CliError::BadInput(e.to_string()),
            BogieTestError::Solver(_) | BogieTestError::Failed(_) => {
                CliError::Failed(e.to_string())
            }
            BogieTestError::Interrupted(_) => CliError::Interrupted(e.to_string()),
        }
    }
}

const WARP_METHOD: &str = "warp: wheelsets held square on supports free laterally, bolster and \
car body held in plan, the side frames turned by actuators through amplitude sin(2 pi t / period); \
angle = mean side-frame yaw - bolster yaw of the leading bogie, moment = the actuators' on its frames";
const ROTATION_METHOD: &str = "rotation: car body held in plan, wheelsets on supports free in yaw and \
laterally, the bolster turned by an actuator through amplitude sin(2 pi t / period); angle = bolster \
yaw - car body yaw of the leading bogie, moment = the actuator's; X = friction moment (the moment while turning, half the loop's height at zero angle) / (wheelbase x axle load)";

/// loop.csv's leading columns: time, the driven angle and its moment.
fn loop_columns<'a>(time: &'a [f64], angle: &'a [f64], moment: &'a [f64]) -> Vec<Column<'a>> {
    vec![
        Column {
            name: "time",
            unit: "s",
            values: time,
        },
        Column {
            name: "angle",
            unit: "rad",
            values: angle,
        },
        Column {
            name: "moment",
            unit: "N m",
            values: moment,
        },
    ]
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let entry = vehicle::vehicle_on(&args.model, args.backend)
        .map_err(|e| CliError::BadInput(format!("--model: {e}")))?;
    let settings = StandSettings {
        amplitude_rad: args.amplitude,
        period_s: args.period,
        ..StandSettings::default()
    };
    settings.check().map_err(CliError::BadInput)?;
    // The stand's parameters are the test's own.
    if let Some(item) = args
        .parameters
        .items(&entry)?
        .into_iter()
        .find(|item| item.trim_start().starts_with("stand_"))
    {
        return Err(CliError::BadInput(format!(
            "{item}: the stand's parameters are set by the test; change the cycle with --amplitude and --period"
        )));
    }
    let mut wagon = entry.build().map_err(CliError::Failed)?;
    args.parameters.apply(&entry, wagon.as_mut())?;
    add_cargo(wagon.as_mut(), args.load)?;
    let name = match args.test {
        BogieTest::Warp => "warp",
        BogieTest::Rotation => "rotation",
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/bogie-test-{name}")));
    let out = OutputDir::create(&out)?;
    let mut progress = Progress::new(&format!("bogie-test {name}"), 1.25 * settings.period_s);
    crate::interrupt::install();
    let result = run_bogie_test(wagon.as_mut(), args.test, &settings, |t| {
        progress.set_time(t);
        !crate::interrupt::requested()
    });
    progress.finish();
    let result = match result {
        Err(BogieTestError::Interrupted(partial)) => {
            let columns = loop_columns(&partial.time, &partial.angle, &partial.moment);
            out.write_csv("loop.csv", &columns)?;
            out.write_json(
                "summary.json",
                &InterruptedSummary {
                    status: "interrupted",
                    model: entry.name,
                    backend: entry.backend(),
                    test: args.test,
                    stand: &settings,
                    stopped_at_s: partial.stopped_at_s,
                    recorded_rows: partial.time.len(),
                },
            )?;
            return Err(CliError::Interrupted(format!(
                "interrupted at t = {:.2} s of {:.2} s: the loop so far is in {}",
                partial.stopped_at_s,
                1.25 * settings.period_s,
                out.path().join("loop.csv").display()
            )));
        }
        other => other?,
    };
    let mrad: Vec<f64> = result.angle.iter().map(|a| a * 1e3).collect();
    let knm: Vec<f64> = result.moment.iter().map(|m| m * 1e-3).collect();
    let mut columns = loop_columns(&result.time, &result.angle, &result.moment);
    let slip_names: Vec<String> = CONTACT_GROUPS
        .iter()
        .map(|(group, _)| format!("slip_{}", group.replace(' ', "_")))
        .collect();
    for (name, values) in slip_names.iter().zip(&result.slips) {
        columns.push(Column {
            name,
            unit: "m/s",
            values,
        });
    }
    out.write_csv("loop.csv", &columns)?;
    let (title, x_label) = match args.test {
        BogieTest::Warp => (
            "Warp: moment on the side frames against the warp angle",
            "warp angle, side frames against bolster [mrad]",
        ),
        BogieTest::Rotation => (
            "Rotation: moment on the bolster against its angle under the car body",
            "bolster angle under the car body [mrad]",
        ),
    };
    plot::lines(
        &out.file("loop.png"),
        &PlotSpec {
            title,
            x_label,
            y_label: "moment [kN m]",
            series: &[Series {
                name: "leading bogie",
                x: &mrad,
                y: &knm,
            }],
        },
    )?;
    out.write_json(
        "summary.json",
        &Summary {
            status: "completed",
            model: entry.name,
            backend: entry.backend(),
            test: args.test,
            method: match args.test {
                BogieTest::Warp => WARP_METHOD,
                BogieTest::Rotation => ROTATION_METHOD,
            },
            stand: &settings,
            cargo_kg: args.load,
            figures: &result.figures,
            axle_load_n: result.axle_load_n,
            wheelbase_m: WHEELBASE,
            x_factor: result.x_factor,
            contact_groups: &result.groups,
            parameters: parameters(wagon.as_ref()),
            settling: &result.settling,
            solver: &result.solver,
            wall_time_s: result.wall_time_s,
        },
    )?;
    let f = &result.figures;
    println!(
        "{name}: breakout {:.2} kN m at {:.2} mrad, stiffness {:.3} MN m/rad before, {:.3} after; \
         friction moment {:.2} kN m, peak {:.2} kN m{}",
        f.breakout_moment_n_m * 1e-3,
        f.breakout_angle_rad * 1e3,
        f.stiffness_before_breakout_n_m_per_rad * 1e-6,
        f.stiffness_after_breakout_n_m_per_rad * 1e-6,
        f.friction_moment_n_m * 1e-3,
        f.peak_moment_n_m * 1e-3,
        result
            .x_factor
            .map(|x| format!(", X = {x:.4}"))
            .unwrap_or_default()
    );
    for g in &result.groups {
        println!(
            "  {:<15} slips {:>5.1} % of the cycle ({:.1} % of the first loading)",
            g.group,
            g.slip_share_of_cycle * 100.0,
            g.slip_share_of_first_loading * 100.0
        );
    }
    println!(
        "{:.1} s wall; results in {}",
        result.wall_time_s,
        out.path().display()
    );
    Ok(())
}
