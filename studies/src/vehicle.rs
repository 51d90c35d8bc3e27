//! The vehicles the hunting studies run on, chosen by name (`--model`).
//!
//! A hunting vehicle is a wagon of `models/wagon.model` or a variant
//! extending it (speed and irregularity parameters, settling to static
//! equilibrium, the outputs `lead_lateral` and `lead_lateral_velocity` of
//! the leading wheelset; the plots also read the bodies of [`WHEELSETS`] and
//! [`CAR_BODY`] and the outputs [`RAIL_FORCES_Y`]). The compiled models and
//! parameter-file variants are those of the registry the program installs
//! ([`install`]; the `vehicles` crate's list, `docs/authoring.md`), and
//! any model file by its path.

use crate::model_file::LoadedModel;
use crate::parameter_file::ParameterFile;
use models::registry::{CompiledWagon, Registry};
use models::wagon::StateKind;
pub use models::wagon::{HuntingVehicle, LEADING_WHEELSET_X};
use std::sync::OnceLock;

/// Output: the leading wheelset's lateral displacement [m].
pub const LEAD_LATERAL: &str = "lead_lateral";
/// Output: the leading wheelset's lateral velocity [m/s].
pub const LEAD_LATERAL_VELOCITY: &str = "lead_lateral_velocity";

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
        let mut vehicle: Box<dyn HuntingVehicle> = match (&self.loaded, self.backend) {
            (Some(loaded), backend) => Box::new(loaded.build(backend)?),
            (None, _) => (self.compiled_model()?.build)(),
        };
        if let Some(file) = &self.variant {
            file.apply(vehicle.as_mut(), &[], "")?;
        }
        Ok(vehicle)
    }

    /// This vehicle on `backend`: a compiled model on the JIT or the
    /// interpreter is compiled again from its source (`ModelInfo::SOURCE`).
    pub fn on(mut self, backend: Backend) -> Result<VehicleEntry, String> {
        match (backend, &self.loaded) {
            (Backend::Compiled, Some(_)) => {
                return Err(format!(
                    "--backend compiled: {} is a model file, which has no generated code; run it with --backend jit (the default) or interpreter, or register it as a compiled model (docs/authoring.md, section 4)",
                    self.name
                ))
            }
            (Backend::Jit | Backend::Interpreter, None) => {
                let source = self.compiled_model()?.source;
                self.loaded = Some(LoadedModel::of_source(self.compiled, source)?);
            }
            _ => {}
        }
        self.backend = backend;
        Ok(self)
    }

    /// The registry's compiled model this vehicle runs.
    fn compiled_model(&self) -> Result<&'static CompiledWagon, String> {
        registry()?
            .model(self.compiled)
            .ok_or_else(|| format!("{}: no compiled model `{}`", self.name, self.compiled))
    }
}

static REGISTRY: OnceLock<Registry> = OnceLock::new();

/// Makes `registry`'s wagons the ones `--model` names. The program calls it
/// first in `main` (with `vehicles::REGISTRY`), a test before it runs a
/// registered wagon; a second call keeps the first registry.
pub fn install(registry: Registry) {
    let _ = REGISTRY.set(registry);
}

/// The `vehicles` crate's registry, for the unit tests that run a registered wagon.
#[cfg(test)]
pub(crate) fn install_for_tests() {
    install(vehicles::REGISTRY);
}

/// The installed registry, or an error saying how to install one.
fn registry() -> Result<&'static Registry, String> {
    REGISTRY.get().ok_or_else(|| {
        "no wagon models are registered: call studies::vehicle::install(vehicles::REGISTRY) before running one".to_string()
    })
}

/// The vehicles `--model` can name: the compiled models, then the
/// parameter-file variants; the first is the default. A variant file that
/// does not parse or names no compiled model is an error here (the
/// registry's test runs every one).
pub fn vehicles() -> Result<Vec<VehicleEntry>, String> {
    let registry = registry()?;
    let mut entries: Vec<VehicleEntry> = registry
        .compiled
        .iter()
        .map(|c| VehicleEntry {
            name: c.name,
            description: c.line.to_string(),
            compiled: c.name,
            variant: None,
            loaded: None,
            backend: Backend::Compiled,
        })
        .collect();
    for v in registry.files {
        let file = ParameterFile::parse(v.path, v.text)?;
        let compiled = file.model.as_deref().unwrap_or(DEFAULT_MODEL);
        let compiled = registry
            .model(compiled)
            .ok_or_else(|| format!("{}: model `{compiled}` is not a compiled model", v.path))?
            .name;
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
        install_for_tests();
        assert_eq!(vehicle(DEFAULT_MODEL).unwrap().name, DEFAULT_MODEL);
        let e = vehicle("tank-wagon").err().unwrap();
        assert!(
            e.contains("unknown model 'tank-wagon'") && e.contains("constant-contact"),
            "{e}"
        );
    }

    #[test]
    fn the_wagon_has_the_hunting_outputs_with_their_units() {
        install_for_tests();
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
