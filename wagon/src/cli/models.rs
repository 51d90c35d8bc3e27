//! `wagon models`: the compiled wagon models (sizes, run-time parameters
//! with units and ranges) and the parameter-file variants (what each sets).

use super::CliError;
use crate::parameter_file::format_si;
use crate::vehicle::{vehicles, HuntingVehicle};
use serde::Serialize;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One run-time parameter as listed.
#[derive(Serialize)]
pub struct ParameterInfo {
    pub name: &'static str,
    /// SI unit ("1 (dimensionless)" for numbers and angles, in rad).
    pub unit: &'static str,
    /// The value this model or variant runs with (SI).
    pub value: f64,
    /// The interval `--set` and `--params` may give it (SI), if declared.
    pub range: Option<(f64, f64)>,
}

/// One model or variant as listed.
#[derive(Serialize)]
pub struct ModelInfo {
    pub name: &'static str,
    pub description: String,
    /// The compiled model it runs (itself for a compiled model).
    pub compiled_model: &'static str,
    /// A variant's parameter file (relative to the repository root).
    pub parameter_file: Option<String>,
    /// What a variant's file sets, as written.
    pub sets: Vec<(String, String)>,
    pub degrees_of_freedom: usize,
    pub states: usize,
    pub jacobian_nonzeros: usize,
    pub parameters: Vec<ParameterInfo>,
}

/// Every registered model and variant, described.
pub fn list() -> Result<Vec<ModelInfo>, CliError> {
    let mut out = Vec::new();
    for entry in vehicles().map_err(CliError::Failed)? {
        let wagon = entry.build().map_err(CliError::Failed)?;
        let wagon: &dyn HuntingVehicle = wagon.as_ref();
        let ranges = wagon.parameter_ranges();
        let parameters = wagon
            .parameters()
            .into_iter()
            .zip(ranges)
            .map(|((name, unit, value), range)| ParameterInfo {
                name,
                unit,
                value,
                range: *range,
            })
            .collect();
        let coordinates = (0..wagon.n_states())
            .filter(|&i| crate::vehicle::coordinate_unit(&wagon.state_name(i)).is_some())
            .count();
        out.push(ModelInfo {
            name: entry.name,
            description: entry.description.clone(),
            compiled_model: entry.compiled,
            parameter_file: entry.variant.as_ref().map(|f| f.origin.clone()),
            sets: entry.variant.map(|f| f.params).unwrap_or_default(),
            degrees_of_freedom: coordinates,
            states: wagon.n_states(),
            jacobian_nonzeros: wagon.jacobian_pattern().nnz(),
            parameters,
        });
    }
    Ok(out)
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let models = list()?;
    if args.json {
        let text = serde_json::to_string_pretty(&models)
            .map_err(|e| CliError::Failed(format!("cannot write JSON: {e}")))?;
        println!("{text}");
        return Ok(());
    }
    println!("Compiled models:");
    println!(
        "  {:<18} {:>4} {:>7} {:>9}  description",
        "model", "DoF", "states", "Jacobian"
    );
    for m in models.iter().filter(|m| m.parameter_file.is_none()) {
        println!(
            "  {:<18} {:>4} {:>7} {:>9}  {}",
            m.name, m.degrees_of_freedom, m.states, m.jacobian_nonzeros, m.description
        );
    }
    println!("\nParameter-file variants (run without a rebuild; --model NAME):");
    for m in models.iter().filter(|m| m.parameter_file.is_some()) {
        let sets: Vec<String> = m.sets.iter().map(|(n, v)| format!("{n} = {v}")).collect();
        println!(
            "  {:<18} {}: {} over `{}` ({})",
            m.name,
            m.parameter_file.as_deref().unwrap_or_default(),
            m.description,
            m.compiled_model,
            sets.join(", ")
        );
    }
    for m in models.iter().filter(|m| m.parameter_file.is_none()) {
        println!(
            "\n{} parameters (--set NAME=VALUE, --params FILE.toml; SI, angles in rad):",
            m.name
        );
        println!("  {:<28} {:>16}  range", "name", "default");
        for p in &m.parameters {
            let range = match p.range {
                Some((lo, hi)) => format!("[{}, {}]", format_si(lo, p.unit), format_si(hi, p.unit)),
                None => "any".to_string(),
            };
            println!(
                "  {:<28} {:>16}  {range}",
                p.name,
                format_si(p.value, p.unit)
            );
        }
    }
    Ok(())
}
