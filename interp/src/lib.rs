//! A compiled model run at run time instead of by generated code: on the
//! interpreter (the reference the generated code is tested against), or
//! lowered to machine code by the JIT ([`jit`]); either way a model file
//! runs without a rebuild (`wagon --model PATH.model --backend ...`).
//!
//! It sits above the compiler (`codegen`, whose programs it runs) and the
//! runtime (whose laws and `System` trait it uses), so that neither of
//! those depends on the other.

pub mod jit;

use codegen::mechanics::CompiledModel;
use codegen::program::Program;
use jit::{JitError, JitProgram};
use runtime::laws;
use runtime::system::{rigid_bodies, RigidBody, SparsityPattern, System};

/// The programs run on every rhs, Jacobian and output evaluation, which
/// the JIT compiles; the others (initial state, derived parameters, body
/// inertias) run once per parameter change and stay on the interpreter.
/// The Jacobian's stages follow, from [`JACOBIAN`] on.
#[derive(Clone, Copy)]
enum Kernel {
    LawInputs,
    Rhs,
    Outputs,
}

/// The kernel number of the Jacobian's first stage, after the [`Kernel`]s.
const JACOBIAN: usize = Kernel::Outputs as usize + 1;

/// Kernel number `k`: a [`Kernel`], or a stage of the Jacobian.
fn program(model: &CompiledModel, k: usize) -> &Program {
    const LAW_INPUTS: usize = Kernel::LawInputs as usize;
    const RHS: usize = Kernel::Rhs as usize;
    const OUTPUTS: usize = Kernel::Outputs as usize;
    match k {
        LAW_INPUTS => &model.law_inputs,
        RHS => &model.rhs,
        OUTPUTS => &model.outputs,
        _ => &model.jacobian.stages[k - JACOBIAN],
    }
}

/// The kernels in their numbering.
fn programs(model: &CompiledModel) -> Vec<&Program> {
    (0..JACOBIAN + model.jacobian.stages.len())
        .map(|k| program(model, k))
        .collect()
}

/// How the kernels run.
#[derive(Clone)]
enum Kernels {
    Interpreter,
    /// Machine code, in [`KERNELS`] order.
    Jit(Vec<JitProgram>),
}

/// A compiled model with its parameters, run by the interpreter or the JIT.
#[derive(Clone)]
pub struct RunTimeModel {
    pub model: CompiledModel,
    /// Parameter values in declaration order (SI).
    pub params: Vec<f64>,
    /// The programs' `p`: `params` as last seen, then the values derived
    /// from them (`CompiledModel::parameter_values`).
    values: Vec<f64>,
    pattern: SparsityPattern,
    kernels: Kernels,
    scratch: Vec<f64>,
    /// The Jacobian's earlier stages' values.
    mid: Vec<f64>,
    u: Vec<f64>,
    w: Vec<f64>,
    d: Vec<f64>,
}

impl RunTimeModel {
    /// The model on the interpreter.
    pub fn interpreted(model: CompiledModel) -> Self {
        Self::with_kernels(model, Kernels::Interpreter)
    }

    /// The model with its kernels compiled to machine code (Cranelift).
    pub fn jit(model: CompiledModel) -> Result<Self, JitError> {
        let compiled = jit::compile(&programs(&model))?;
        Ok(Self::with_kernels(model, Kernels::Jit(compiled)))
    }

    fn with_kernels(model: CompiledModel, kernels: Kernels) -> Self {
        let n = model.state_names.len();
        let pattern = SparsityPattern::from_entries(n, model.pattern.iter().copied());
        let params: Vec<f64> = model.params.iter().map(|p| p.default).collect();
        let scratch_len = programs(&model)
            .iter()
            .map(|p| p.scratch_len())
            .max()
            .unwrap_or(0);
        Self {
            values: model.parameter_values(&params),
            scratch: vec![0.0; scratch_len],
            mid: vec![0.0; model.jacobian.mid_len()],
            u: vec![0.0; model.n_law_inputs],
            w: vec![0.0; model.n_law_outputs],
            d: vec![0.0; model.n_law_partials],
            kernels,
            model,
            params,
            pattern,
        }
    }

    /// `interpreter` or `jit`.
    pub fn backend(&self) -> &'static str {
        match self.kernels {
            Kernels::Interpreter => "interpreter",
            Kernels::Jit(_) => "jit",
        }
    }

    /// Set a parameter by name (SI value).
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), String> {
        let i = self
            .model
            .params
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = self.model.params.iter().map(|p| p.name.as_str()).collect();
                format!("unknown parameter `{name}`; known: {}", known.join(", "))
            })?;
        self.params[i] = value;
        Ok(())
    }

    /// Derives the parameter-only values again if a parameter changed.
    fn refresh(&mut self) {
        if self.values[..self.params.len()] != self.params[..] {
            self.values = self.model.parameter_values(&self.params);
        }
    }

    /// Runs kernel number `kernel` on `args` into `out`.
    fn run(
        kernels: &Kernels,
        model: &CompiledModel,
        scratch: &mut [f64],
        kernel: usize,
        args: &[&[f64]],
        out: &mut [f64],
    ) {
        match kernels {
            Kernels::Interpreter => program(model, kernel).eval_with_scratch(args, out, scratch),
            Kernels::Jit(programs) => programs[kernel].eval_with_scratch(args, out, scratch),
        }
    }

    /// The law inputs `u` at `(t, y)`.
    fn law_inputs(&mut self, t: f64, y: &[f64]) {
        self.refresh();
        let args = [&[t][..], y, &self.values, &[], &[]];
        Self::run(
            &self.kernels,
            &self.model,
            &mut self.scratch,
            Kernel::LawInputs as usize,
            &args,
            &mut self.u,
        );
    }

    fn laws(&mut self, t: f64, y: &[f64], partials: bool) {
        self.law_inputs(t, y);
        let d = if partials {
            Some(self.d.as_mut_slice())
        } else {
            None
        };
        laws::evaluate(&self.model.laws, &self.u, &mut self.w, d);
    }

    /// Runs a kernel after the laws: `(t, y, p, w, d)` into `out`.
    fn after_laws(&mut self, kernel: Kernel, t: f64, y: &[f64], out: &mut [f64]) {
        let args = [&[t][..], y, &self.values, &self.w, &self.d];
        Self::run(
            &self.kernels,
            &self.model,
            &mut self.scratch,
            kernel as usize,
            &args,
            out,
        );
    }
}

/// A program run once on the interpreter (initial state, body inertias).
fn run_once(p: &Program, params: &[f64], out: &mut [f64]) {
    p.eval(&[&[0.0], &[], params, &[], &[]], out);
}

impl System for RunTimeModel {
    fn n_states(&self) -> usize {
        self.model.state_names.len()
    }

    fn state_name(&self, i: usize) -> String {
        self.model.state_names[i].clone()
    }

    fn initial_state(&self, y0: &mut [f64]) {
        let p = self.model.parameter_values(&self.params);
        run_once(&self.model.initial_state, &p, y0);
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.laws(t, y, false);
        self.after_laws(Kernel::Rhs, t, y, dy);
    }

    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        self.laws(t, y, true);
        let args = [&[t][..], y, &self.values, &self.w, &self.d];
        let (kernels, model, scratch) = (&self.kernels, &self.model, &mut self.scratch);
        model
            .jacobian
            .run_stages(&args, &mut self.mid, values, |k, args, out| {
                Self::run(kernels, model, scratch, JACOBIAN + k, args, out)
            });
    }

    fn settle_local_states(&mut self, t: f64, c: f64, psi: &[f64], x: &mut [f64]) -> bool {
        if !self
            .model
            .laws
            .iter()
            .any(|l| l.deformation_states.is_some())
        {
            return false;
        }
        self.law_inputs(t, x);
        laws::settle_friction(&self.model.laws, &self.u, c, psi, x);
        true
    }

    fn output_names(&self) -> Vec<String> {
        self.model.output_names.clone()
    }

    fn outputs(&mut self, t: f64, y: &[f64], out: &mut [f64]) {
        self.laws(t, y, false);
        self.after_laws(Kernel::Outputs, t, y, out);
    }

    fn bodies(&self) -> Vec<RigidBody> {
        let mut v = vec![0.0; self.model.body_inertias.n_outputs()];
        let p = self.model.parameter_values(&self.params);
        run_once(&self.model.body_inertias, &p, &mut v);
        let names: Vec<&str> = self.model.free_bodies.iter().map(String::as_str).collect();
        rigid_bodies(&names, &v)
    }
}
