//! Wagons compiled at run time, without a rebuild: `--model my_bogie.model`
//! reads the file with the same parser, checks and mechanics as `model!`
//! and runs its programs with the JIT or the interpreter (crate `interp`,
//! `--backend`); a compiled model runs the same way from its own source
//! (`--model empty --backend jit`). A copy of `models/wagon.model` with a
//! change is a new vehicle in seconds (`docs/performance.md` has the
//! backends' times side by side).
//!
//! A mistake in the file is reported as rustc reports one: the file, line
//! and column, the line quoted with the tokens at fault underlined
//! (`codespan-reporting`), and what would fix it.

use crate::vehicle::Backend;
use crate::vehicle::{HuntingVehicle, LEADING_WHEELSET_X, LEAD_LATERAL, LEAD_LATERAL_VELOCITY};
use codegen::mechanics::CompiledModel;
use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, termcolor::NoColor};
use interp::RunTimeModel;
use models::wagon::{settle, solver_options, WagonSetup};
use runtime::solver::{ParkOptions, Recorder, SolveError, SolveStats};
use runtime::{RigidBody, SparsityPattern, System};
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// What a model file must have to run as a wagon: the parameters the
/// studies and the set-up set, and the outputs they read.
const WAGON_PARAMETERS: [&str; 7] = [
    "speed",
    "irregularity_amplitude",
    "irregularity_wavelength",
    "irregularity_start",
    "car_body_mass",
    "settling_damping",
    "stand_stiffness",
];

/// A model compiled at run time (from a model file, or from a compiled
/// model's source): its programs and the names, units and ranges the
/// vehicle traits hand out as `&'static` (as a compiled model's are: a
/// model is loaded once per command, so they are leaked once).
#[derive(Clone)]
pub struct LoadedModel {
    /// The model file's path, or the compiled model's name.
    pub path: &'static str,
    compiled: CompiledModel,
    param_names: &'static [&'static str],
    param_units: &'static [&'static str],
    ranges: &'static [Option<(f64, f64)>],
    written: &'static [&'static str],
    ranges_written: &'static [&'static str],
    output_units: &'static [&'static str],
    /// The model on the JIT, compiled by the first build on it: a sweep's
    /// cases and a comparison's runs share its machine code.
    jit: Arc<OnceLock<Result<RunTimeModel, String>>>,
}

impl std::fmt::Debug for LoadedModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LoadedModel({})", self.path)
    }
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

fn leak_all<T>(v: Vec<T>) -> &'static [T] {
    Box::leak(v.into_boxed_slice())
}

impl LoadedModel {
    /// Reads, checks and compiles the model file `path`. The error is the
    /// report to print: rustc's layout for a mistake in the file.
    pub fn read(path: &str) -> Result<LoadedModel, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read model file {path}: {e}"))?;
        let dir = Path::new(path).parent().unwrap_or(Path::new("."));
        let parsed = codegen::dsl::parse_text(&text, "ModelFile", dir).map_err(|e| {
            format!(
                "the model file {path} has a mistake:\n{}",
                report(path, &text, &e)
            )
        })?;
        let compiled = codegen::mechanics::compile(&parsed.model)
            .map_err(|e| format!("{path}: the model does not compile: {e}"))?;
        Self::of(path, compiled)
    }

    /// The compiled model `name` compiled again from its own source
    /// (`ModelInfo::SOURCE`), to run on a run-time backend.
    pub fn of_source(name: &str, source: &str) -> Result<LoadedModel, String> {
        let compiled = codegen::compile_source(source)
            .map_err(|e| format!("{name}: its source does not compile at run time: {e}"))?;
        Self::of(name, compiled)
    }

    fn of(path: &str, compiled: CompiledModel) -> Result<LoadedModel, String> {
        for name in WAGON_PARAMETERS {
            if !compiled.params.iter().any(|p| p.name == name) {
                return Err(format!(
                    "{path}: the model has no parameter `{name}`, so it cannot run as a wagon: start from a copy of models/wagon.model"
                ));
            }
        }
        for name in [LEAD_LATERAL, LEAD_LATERAL_VELOCITY] {
            if !compiled.output_names.iter().any(|o| o == name) {
                return Err(format!(
                    "{path}: the model has no output `{name}`, which the studies read: start from a copy of models/wagon.model"
                ));
            }
        }
        let params = &compiled.params;
        Ok(LoadedModel {
            jit: Arc::default(),
            path: leak(path.to_string()),
            param_names: leak_all(params.iter().map(|p| leak(p.name.clone())).collect()),
            param_units: leak_all(params.iter().map(|p| leak(p.dim.si_unit())).collect()),
            ranges: leak_all(params.iter().map(|p| p.bounds).collect()),
            written: leak_all(params.iter().map(|p| leak(p.written.clone())).collect()),
            ranges_written: leak_all(
                params
                    .iter()
                    .map(|p| leak(p.bounds_written.clone()))
                    .collect(),
            ),
            output_units: leak_all(
                compiled
                    .output_units
                    .iter()
                    .map(|u| leak(u.clone()))
                    .collect(),
            ),
            compiled,
        })
    }

    /// Degrees of freedom, states and Jacobian nonzeros.
    pub fn size(&self) -> (usize, usize, usize) {
        let c = &self.compiled;
        (c.dof, c.state_names.len(), c.pattern.len())
    }

    /// A new simulator of the model on its defaults, on `backend`
    /// (`Interpreter` or `Jit`).
    pub fn build(&self, backend: Backend) -> Result<RunTimeWagon, String> {
        let model = match backend {
            Backend::Jit => self
                .jit
                .get_or_init(|| {
                    RunTimeModel::jit(self.compiled.clone()).map_err(|e| format!("{}: {e}", self.path))
                })
                .clone()?,
            Backend::Interpreter => RunTimeModel::interpreted(self.compiled.clone()),
            Backend::Compiled => {
                return Err(format!(
                    "{}: a model compiled at run time has no generated code; run it with --backend jit or interpreter",
                    self.path
                ))
            }
        };
        Ok(RunTimeWagon {
            model,
            file: self.clone(),
        })
    }
}

/// rustc's layout for each of `error`'s messages: where in `text` (the
/// file `path`) it points, the line, and a caret under the tokens.
fn report(path: &str, text: &str, error: &syn::Error) -> String {
    let file = SimpleFile::new(path, text);
    let config = term::Config::default();
    let mut out = NoColor::new(Vec::new());
    for e in error.clone() {
        let range = e.span().byte_range();
        // The expander follows an error in a template with the instances
        // it was expanded in (`codegen::dsl::expand`): notes, as rustc's.
        let message = e.to_string();
        let mut diagnostic = if message.starts_with("in instance `") {
            Diagnostic::note()
        } else {
            Diagnostic::error()
        }
        .with_message(message);
        // A span outside the text (the header, a file it includes) has no place to show.
        if range.end <= text.len() && range.start < range.end {
            diagnostic = diagnostic.with_labels(vec![Label::primary((), range)]);
        } else {
            diagnostic = diagnostic.with_notes(vec![format!("in {path}")]);
        }
        if term::emit(&mut out, &config, &file, &diagnostic).is_err() {
            return format!("{path}: {error}");
        }
    }
    String::from_utf8_lossy(&out.into_inner())
        .trim_end()
        .to_string()
}

/// A wagon compiled at run time, on the JIT or the interpreter.
pub struct RunTimeWagon {
    model: RunTimeModel,
    file: LoadedModel,
}

impl RunTimeWagon {
    fn index(&self, name: &str) -> Option<usize> {
        self.file.param_names.iter().position(|n| *n == name)
    }
}

impl System for RunTimeWagon {
    fn n_states(&self) -> usize {
        self.model.n_states()
    }
    fn state_name(&self, i: usize) -> String {
        self.model.state_name(i)
    }
    fn initial_state(&self, y0: &mut [f64]) {
        self.model.initial_state(y0)
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.model.rhs(t, y, dy)
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        self.model.jacobian_pattern()
    }
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        self.model.jacobian(t, y, values)
    }
    fn settle_local_states(&mut self, t: f64, c: f64, psi: &[f64], x: &mut [f64]) -> bool {
        self.model.settle_local_states(t, c, psi, x)
    }
    fn bodies(&self) -> Vec<RigidBody> {
        self.model.bodies()
    }
    fn output_names(&self) -> Vec<String> {
        self.model.output_names()
    }
    fn outputs(&mut self, t: f64, y: &[f64], out: &mut [f64]) {
        self.model.outputs(t, y, out)
    }
}

impl WagonSetup for RunTimeWagon {
    fn parameter_value(&self, name: &str) -> Option<f64> {
        self.index(name).map(|i| self.model.params[i])
    }
    fn set_parameter_value(&mut self, name: &str, value: f64) -> Result<(), String> {
        HuntingVehicle::set_parameter(self, name, value)
    }
}

impl HuntingVehicle for RunTimeWagon {
    fn set_speed(&mut self, speed: f64) {
        // The file was checked for the parameter when it was read.
        let _ = self.model.set_param("speed", speed);
    }
    fn set_irregularity(&mut self, amplitude: f64, wavelength: f64, start: f64) {
        for (name, value) in [
            ("irregularity_amplitude", amplitude),
            ("irregularity_wavelength", wavelength),
            ("irregularity_start", start),
        ] {
            let _ = self.model.set_param(name, value);
        }
    }
    fn settle(&mut self, duration: f64) -> Result<(Vec<f64>, SolveStats), SolveError> {
        settle(self, duration, &mut Recorder::none())
    }
    fn solver_options(&self) -> ParkOptions {
        let names: Vec<String> = (0..self.n_states()).map(|i| self.state_name(i)).collect();
        solver_options(names.iter().map(String::as_str))
    }
    fn leading_wheelset_x(&self) -> f64 {
        LEADING_WHEELSET_X
    }
    fn output_unit(&self, name: &str) -> Option<&'static str> {
        let i = self
            .model
            .model
            .output_names
            .iter()
            .position(|n| n == name)?;
        self.file.output_units.get(i).copied()
    }
    fn parameters(&self) -> Vec<(&'static str, &'static str, f64)> {
        (0..self.file.param_names.len())
            .map(|i| {
                (
                    self.file.param_names[i],
                    self.file.param_units[i],
                    self.model.params[i],
                )
            })
            .collect()
    }
    fn parameter_ranges(&self) -> &'static [Option<(f64, f64)>] {
        self.file.ranges
    }
    fn parameters_as_written(&self) -> (&'static [&'static str], &'static [&'static str]) {
        (self.file.written, self.file.ranges_written)
    }
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String> {
        let i = self.index(name).ok_or_else(|| {
            format!(
                "unknown parameter `{name}` of {}; known: {}",
                self.file.path,
                self.file.param_names.join(", ")
            )
        })?;
        if !value.is_finite() {
            return Err(format!(
                "parameter `{name}` must be a finite number, found {value}"
            ));
        }
        if let Some((lo, hi)) = self.file.ranges[i] {
            if !(lo..=hi).contains(&value) {
                return Err(format!(
                    "parameter `{name}` = {value} ({}) lies outside its range {}",
                    self.file.param_units[i], self.file.ranges_written[i]
                ));
            }
        }
        self.model.params[i] = value;
        Ok(())
    }
}
