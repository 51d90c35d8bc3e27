//! `wagon models`: the compiled wagon models (sizes, run-time parameters
//! with units and ranges) and the parameter-file variants (what each sets).

use super::CliError;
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
    /// The compiled model's default as it writes it (`45 deg`).
    pub default: &'static str,
    /// The interval `--set` and `--params` may give it (SI), if declared.
    pub range: Option<(f64, f64)>,
    /// The interval as the model writes it (`[30 deg, 60 deg]`).
    pub range_as_written: &'static str,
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
        let (written, ranges_written) = wagon.parameters_as_written();
        let parameters = wagon
            .parameters()
            .into_iter()
            .enumerate()
            .map(|(i, (name, unit, value))| ParameterInfo {
                name,
                unit,
                value,
                default: written[i],
                range: ranges[i],
                range_as_written: ranges_written[i],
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
    println!("\nParameter-file variants (--model NAME; they run without a rebuild):");
    for m in models.iter().filter(|m| m.parameter_file.is_some()) {
        let sets: Vec<String> = m.sets.iter().map(|(n, v)| format!("{n} = {v}")).collect();
        println!(
            "  {:<18} {} over `{}`\n  {:<18} {}: {}",
            m.name,
            m.description,
            m.compiled_model,
            "",
            m.parameter_file.as_deref().unwrap_or_default(),
            sets.join(", ")
        );
    }
    let compiled: Vec<&ModelInfo> = models
        .iter()
        .filter(|m| m.parameter_file.is_none())
        .collect();
    let same = |a: &ModelInfo, b: &ModelInfo| {
        a.parameters.len() == b.parameters.len()
            && a.parameters.iter().zip(&b.parameters).all(|(p, q)| {
                (p.name, p.default, p.range_as_written) == (q.name, q.default, q.range_as_written)
            })
    };
    for (k, m) in compiled.iter().enumerate() {
        if let Some(first) = compiled[..k].iter().find(|f| same(f, m)) {
            println!("\n{} parameters: those of {}", m.name, first.name);
            continue;
        }
        println!(
            "\n{} parameters (--set NAME=VALUE, --params FILE.toml):",
            m.name
        );
        println!(
            "  {:<28} {:>14}  {:<22} SI unit",
            "name", "default", "range"
        );
        for p in &m.parameters {
            let range = if p.range_as_written.is_empty() {
                "any"
            } else {
                p.range_as_written
            };
            println!("  {:<28} {:>14}  {range:<22} {}", p.name, p.default, p.unit);
        }
    }
    Ok(())
}
