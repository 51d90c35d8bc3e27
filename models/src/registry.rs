//! What a registry of wagons holds: the compiled models (the structural
//! variants, each its own crate under `vehicles/`) and the numeric
//! variants, parameter files over one of them (`models/variants/*.toml`).
//! The `vehicles` crate writes the one list; the `wagon` program installs
//! it. How to add either: `docs/authoring.md`.

use crate::wagon::{FreightWagon, HuntingVehicle};

/// A compiled wagon model, as the studies reach it without its type.
#[derive(Clone, Copy, Debug)]
pub struct CompiledWagon {
    /// The `--model` name.
    pub name: &'static str,
    /// A line on it for `wagon models` and the error listing the names.
    pub line: &'static str,
    /// Its source with its files spliced in (`ModelInfo::SOURCE`), for the
    /// JIT and the interpreter.
    pub source: &'static str,
    /// A new simulator on its default parameters.
    pub build: fn() -> Box<dyn HuntingVehicle>,
}

impl CompiledWagon {
    /// The entry of the wagon model `W`.
    pub const fn of<W: FreightWagon + 'static>(name: &'static str, line: &'static str) -> Self {
        CompiledWagon {
            name,
            line,
            source: W::SOURCE,
            build: build::<W>,
        }
    }
}

fn build<W: FreightWagon + 'static>() -> Box<dyn HuntingVehicle> {
    Box::new(W::default())
}

/// A numeric variant: a parameter file setting run-time parameters of a
/// compiled model (its `model` key).
#[derive(Clone, Copy, Debug)]
pub struct ParameterVariant {
    /// The `--model` name.
    pub name: &'static str,
    /// The file, relative to the repository root.
    pub path: &'static str,
    /// Its text (TOML: `description`, `model`, `[params]` with values and units).
    pub text: &'static str,
}

/// The wagons a program can run by name: compiled models, baseline first,
/// then the parameter files by name.
#[derive(Clone, Copy, Debug)]
pub struct Registry {
    pub compiled: &'static [CompiledWagon],
    pub files: &'static [ParameterVariant],
}

impl Registry {
    /// The compiled model called `name`.
    pub fn model(&self, name: &str) -> Option<&'static CompiledWagon> {
        self.compiled.iter().find(|c| c.name == name)
    }
}
