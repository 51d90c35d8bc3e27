//! The vehicles the hunting studies run on, chosen by name (`--model`).
//!
//! A hunting vehicle is a wagon of `models/wagon.model` or a variant
//! extending it (speed and irregularity parameters, settling to static
//! equilibrium, the outputs `lead_lateral` and `lead_lateral_velocity` of
//! the leading wheelset; the plots also read the bodies of [`WHEELSETS`] and
//! [`CAR_BODY`] and the outputs [`RAIL_FORCES_Y`]). Every compiled model
//! and parameter-file variant listed in `models::wagon_variants` is one here
//! too (`docs/authoring.md`).

use crate::model_file::LoadedModel;
use crate::parameter_file::ParameterFile;
use models::wagon::{FreightWagon, StateKind};
use models::wagon_variants::{visit_wagon, WagonVisitor, WAGON_MODELS, WAGON_VARIANTS};
use runtime::solver::{ParkOptions, Recorder, SolveError, SolveStats};
use runtime::system::System;

/// Output: the leading wheelset's lateral displacement [m].
pub const LEAD_LATERAL: &str = "lead_lateral";
/// Output: the leading wheelset's lateral velocity [m/s].
pub const LEAD_LATERAL_VELOCITY: &str = "lead_lateral_velocity";

/// What the hunting, sweep and critical-speed studies need of a vehicle.
pub trait HuntingVehicle: System {
    /// Sets the forward speed; the wheelsets' nominal spin (speed / r0)
    /// follows it, as it is written in terms of the parameter.
    fn set_speed(&mut self, speed: f64);
    /// The half-sine lateral irregularity: amplitude [m], wavelength [m],
    /// start (track distance) [m]; amplitude 0 for smooth track.
    fn set_irregularity(&mut self, amplitude: f64, wavelength: f64, start: f64);
    /// Settles from its near-equilibrium start at the current speed for
    /// `duration` seconds on smooth track; returns the settled state.
    fn settle(&mut self, duration: f64) -> Result<(Vec<f64>, SolveStats), SolveError>;
    /// The vehicle's solver settings (tolerances per kind of state).
    fn solver_options(&self) -> ParkOptions;
    /// Nominal longitudinal position of the leading wheelset [m].
    fn leading_wheelset_x(&self) -> f64;
    /// Unit of an output, as the DSL inferred it ("N", "m", ...).
    fn output_unit(&self, name: &str) -> Option<&'static str>;
    /// Run-time parameters: name, SI unit, value.
    fn parameters(&self) -> Vec<(&'static str, &'static str, f64)>;
    /// The declared range of each parameter (SI), in the order of `parameters`.
    fn parameter_ranges(&self) -> &'static [Option<(f64, f64)>];
    /// Each parameter's default and range as the model writes them.
    fn parameters_as_written(&self) -> (&'static [&'static str], &'static [&'static str]);
    /// Sets a run-time parameter by name (SI value).
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String>;
}

/// Every wagon of `models/wagon.model` (baseline or variant) is a hunting vehicle.
impl<W: FreightWagon> HuntingVehicle for W {
    fn set_speed(&mut self, speed: f64) {
        FreightWagon::set_speed(self, speed);
    }
    fn set_irregularity(&mut self, amplitude: f64, wavelength: f64, start: f64) {
        FreightWagon::set_irregularity(self, amplitude, wavelength, start);
    }
    fn settle(&mut self, duration: f64) -> Result<(Vec<f64>, SolveStats), SolveError> {
        FreightWagon::settle(self, duration, &mut Recorder::none())
    }
    fn solver_options(&self) -> ParkOptions {
        W::solver_options()
    }
    fn leading_wheelset_x(&self) -> f64 {
        LEADING_WHEELSET_X
    }
    fn output_unit(&self, name: &str) -> Option<&'static str> {
        let names = self.output_names();
        let i = names.iter().position(|n| n == name)?;
        W::output_units().get(i).copied()
    }
    fn parameters(&self) -> Vec<(&'static str, &'static str, f64)> {
        FreightWagon::parameters(self)
    }
    fn parameter_ranges(&self) -> &'static [Option<(f64, f64)>] {
        W::parameter_ranges()
    }
    fn parameters_as_written(&self) -> (&'static [&'static str], &'static [&'static str]) {
        W::parameters_as_written()
    }
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String> {
        runtime::ModelInfo::set_parameter(self, name, value)
    }
}

/// The wagons' leading wheelset: front bogie centre at 4.325 m, its front
/// axle 0.925 m ahead [m].
pub const LEADING_WHEELSET_X: f64 = 4.325 + 0.925;

/// How a vehicle's programs run (`--backend`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// The code `model!` generated, built into the program (registered models only).
    Compiled,
    /// The model's programs lowered to machine code at run time (Cranelift).
    Jit,
    /// The model's programs interpreted step by step.
    Interpreter,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Compiled => "compiled",
            Backend::Jit => "jit",
            Backend::Interpreter => "interpreter",
        }
    }

    /// The default for `--model name`: the fastest there is, compiled for a
    /// registered model, the JIT for a model file.
    pub fn default_for(name: &str) -> Backend {
        if is_model_file(name) {
            Backend::Jit
        } else {
            Backend::Compiled
        }
    }
}

/// A registered vehicle (a compiled model, or a parameter file over one)
/// or a model file, with the backend it runs on.
#[derive(Clone, Debug)]
pub struct VehicleEntry {
    /// Its `--model` name (a model file's path).
    pub name: &'static str,
    pub description: String,
    /// The compiled model it runs (its own name for a compiled model).
    pub compiled: &'static str,
    /// The parameter file of a numeric variant.
    pub variant: Option<ParameterFile>,
    /// The model compiled at run time, for the JIT or the interpreter: a
    /// model file's, or a compiled model's from its own source.
    pub loaded: Option<LoadedModel>,
    pub backend: Backend,
}

impl VehicleEntry {
    /// How its programs run: `compiled`, `jit` or `interpreter`.
    pub fn backend(&self) -> &'static str {
        self.backend.name()
    }

    /// A new simulator of this model on its parameters (a variant's file
    /// applied to its model's defaults).
    pub fn build(&self) -> Result<Box<dyn HuntingVehicle>, String> {
        struct Build;
        impl WagonVisitor for Build {
            type Output = Box<dyn HuntingVehicle>;
            fn visit<W: FreightWagon + 'static>(self, _: &'static str) -> Self::Output {
                Box::new(W::default())
            }
        }
        let mut vehicle: Box<dyn HuntingVehicle> = match (&self.loaded, self.backend) {
            (Some(loaded), backend) => Box::new(loaded.build(backend)?),
            (None, _) => visit_wagon(self.compiled, Build)
                .ok_or_else(|| format!("{}: no compiled model `{}`", self.name, self.compiled))?,
        };
        if let Some(file) = &self.variant {
            file.apply(vehicle.as_mut(), &[], "")?;
        }
        Ok(vehicle)
    }

    /// This vehicle on `backend`: a compiled model on the JIT or the
    /// interpreter is compiled again from its source (`ModelInfo::SOURCE`).
    pub fn on(mut self, backend: Backend) -> Result<VehicleEntry, String> {
        struct Source;
        impl WagonVisitor for Source {
            type Output = &'static str;
            fn visit<W: FreightWagon + 'static>(self, _: &'static str) -> Self::Output {
                W::SOURCE
            }
        }
        match (backend, &self.loaded) {
            (Backend::Compiled, Some(_)) => {
                return Err(format!(
                    "--backend compiled: {} is a model file, which has no generated code; run it with --backend jit (the default) or interpreter, or register it as a compiled model (docs/authoring.md, section 4)",
                    self.name
                ))
            }
            (Backend::Jit | Backend::Interpreter, None) => {
                let source = visit_wagon(self.compiled, Source)
                    .ok_or_else(|| format!("{}: no compiled model `{}`", self.name, self.compiled))?;
                self.loaded = Some(LoadedModel::of_source(self.compiled, source)?);
            }
            _ => {}
        }
        self.backend = backend;
        Ok(self)
    }
}

/// The vehicles `--model` can name: the compiled models, then the
/// parameter-file variants; the first is the default. A variant file that
/// does not parse or names no compiled model is an error here (the
/// registry's test runs every one).
pub fn vehicles() -> Result<Vec<VehicleEntry>, String> {
    let mut entries: Vec<VehicleEntry> = WAGON_MODELS
        .iter()
        .map(|(name, description)| VehicleEntry {
            name,
            description: description.to_string(),
            compiled: name,
            variant: None,
            loaded: None,
            backend: Backend::Compiled,
        })
        .collect();
    for v in WAGON_VARIANTS {
        let file = ParameterFile::parse(v.path, v.text)?;
        let compiled = file.model.as_deref().unwrap_or(DEFAULT_MODEL);
        let compiled = WAGON_MODELS
            .iter()
            .map(|(n, _)| *n)
            .find(|n| *n == compiled)
            .ok_or_else(|| format!("{}: model `{compiled}` is not a compiled model", v.path))?;
        entries.push(VehicleEntry {
            name: v.name,
            description: file.description.clone().unwrap_or_default(),
            compiled,
            variant: Some(file),
            loaded: None,
            backend: Backend::Compiled,
        });
    }
    Ok(entries)
}

/// The default `--model`.
pub const DEFAULT_MODEL: &str = "empty";

/// The registered vehicle called `name`, or the model file `name` if it
/// ends in `.model`, on `backend` ([`Backend::default_for`] if None); else
/// an error listing the names.
pub fn vehicle_on(name: &str, backend: Option<Backend>) -> Result<VehicleEntry, String> {
    let entry = vehicle(name)?;
    entry.on(backend.unwrap_or(Backend::default_for(name)))
}

/// The registered vehicle called `name`, or the model file `name` if it
/// ends in `.model`, on its default backend; else an error listing the names.
pub fn vehicle(name: &str) -> Result<VehicleEntry, String> {
    if is_model_file(name) {
        let loaded = LoadedModel::read(name)?;
        return Ok(VehicleEntry {
            name: loaded.path,
            description: format!("the model file {name}, compiled at run time"),
            compiled: loaded.path,
            variant: None,
            loaded: Some(loaded),
            backend: Backend::default_for(name),
        });
    }
    let all = vehicles()?;
    if let Some(v) = all.iter().find(|v| v.name == name) {
        return Ok(v.clone());
    }
    let known: Vec<String> = all
        .iter()
        .map(|v| format!("{} ({})", v.name, v.description))
        .collect();
    Err(format!(
        "unknown model '{name}': the hunting vehicles are {} (`wagon models` describes them; `--params FILE.toml` sets parameters from a file; a model file `NAME.model` runs without a rebuild)",
        known.join(", ")
    ))
}

/// Whether `--model` names a model file (a path ending in `.model`).
pub fn is_model_file(name: &str) -> bool {
    name.ends_with(".model")
}

/// The wheelsets, leading first, and the car body (the names the time
/// histories plot; a hunting vehicle has bodies and outputs of these names).
pub const WHEELSETS: [&str; 4] = [
    "front.wheelset_front",
    "front.wheelset_rear",
    "rear.wheelset_front",
    "rear.wheelset_rear",
];
pub const CAR_BODY: &str = "car_body";
/// Lateral wheel/rail force outputs, in the order of [`WHEELSETS`].
pub const RAIL_FORCES_Y: [&str; 4] = [
    "front.rail_force_y_front",
    "front.rail_force_y_rear",
    "rear.rail_force_y_front",
    "rear.rail_force_y_rear",
];

/// The unit of a state that is a body coordinate (`x y z` in m, `rx ry rz`
/// and a wheelset's spin perturbation `ry_pert` in rad); None for velocities
/// and friction deformations.
pub fn coordinate_unit(name: &str) -> Option<&'static str> {
    let angle = name
        .rsplit('.')
        .next()
        .is_some_and(|last| last.starts_with('r'));
    match StateKind::of(name) {
        StateKind::Position if angle => Some("rad"),
        StateKind::Position => Some("m"),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_model_is_registered_and_unknown_names_list_the_known_ones() {
        assert_eq!(vehicle(DEFAULT_MODEL).unwrap().name, DEFAULT_MODEL);
        let e = vehicle("tank-wagon").err().unwrap();
        assert!(
            e.contains("unknown model 'tank-wagon'") && e.contains("constant-contact"),
            "{e}"
        );
    }

    #[test]
    fn the_wagon_has_the_hunting_outputs_with_their_units() {
        let wagon = vehicle(DEFAULT_MODEL).unwrap().build().unwrap();
        assert_eq!(wagon.output_unit(LEAD_LATERAL), Some("m"));
        assert_eq!(wagon.output_unit(LEAD_LATERAL_VELOCITY), Some("m/s"));
        assert_eq!(wagon.output_unit("front.rail_force_y_front"), Some("N"));
        for name in RAIL_FORCES_Y {
            assert_eq!(wagon.output_unit(name), Some("N"), "{name}");
        }
        assert_eq!(coordinate_unit("front.wheelset_front.ry_pert"), Some("rad"));
        assert_eq!(coordinate_unit("car_body.y"), Some("m"));
        assert_eq!(coordinate_unit("car_body.vy"), None);
        let names: Vec<String> = (0..wagon.n_states()).map(|i| wagon.state_name(i)).collect();
        let coordinates = names
            .iter()
            .filter(|n| coordinate_unit(n).is_some())
            .count();
        // 19 bodies x 6 coordinates (reference-wagon.md section 1).
        assert_eq!(coordinates, 114);
        for body in WHEELSETS.iter().chain([&CAR_BODY]) {
            assert!(names.contains(&format!("{body}.y")), "{body}");
        }
    }
}
