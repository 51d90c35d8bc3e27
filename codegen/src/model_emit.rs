//! Emission of a compiled model as Rust: a type implementing
//! `runtime::System`, its `Params` struct, and the straight-line programs.

use crate::emit::emit_function;
use crate::mechanics::{CompiledModel, LawKind, ARG_M, ARG_NAMES};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// Operations per emitted function before it is split (keeps LLVM fast).
pub const MAX_OPS_PER_FN: usize = 2000;

/// The Rust items of a model. `source` is the model's DSL text, kept in the
/// type (`SOURCE`) so tests can run the same model through the interpreter.
/// A range's end as code: the open ends of the ranges implied by a
/// quantity (`> 0`, `>= 0`) by name, the rest as literals.
fn bound(v: f64) -> TokenStream {
    if v == f64::MAX {
        quote!(f64::MAX)
    } else if v == f64::MIN_POSITIVE {
        quote!(f64::MIN_POSITIVE)
    } else {
        let v = Literal::f64_suffixed(v);
        quote!(#v)
    }
}

pub fn emit_model(m: &CompiledModel, source: &str, vis: TokenStream) -> TokenStream {
    let name = format_ident!("{}", m.name);
    let params_name = format_ident!("{}Params", m.name);
    let module = format_ident!("__{}_generated", m.name.to_lowercase());
    let doc = &m.doc;

    let n_states = m.state_names.len();
    let n_params = m.params.len();
    let state_names = &m.state_names;
    let output_names = &m.output_names;
    let output_units = &m.output_units;
    let dof = m.dof;
    let free_bodies = &m.free_bodies;
    let n_inertias = m.body_inertias.n_outputs();

    let field_docs: Vec<String> = m
        .params
        .iter()
        .map(|p| {
            let unit = p.dim.si_unit();
            if p.doc.is_empty() {
                format!("Default {} (SI unit: {unit}).", p.written)
            } else {
                format!("{} Default {} (SI unit: {unit}).", p.doc, p.written)
            }
        })
        .collect();
    let fields: Vec<_> = m
        .params
        .iter()
        .map(|p| format_ident!("{}", p.name))
        .collect();
    let param_names: Vec<&str> = m.params.iter().map(|p| p.name.as_str()).collect();
    let param_units: Vec<String> = m.params.iter().map(|p| p.dim.si_unit()).collect();
    let ranges: Vec<TokenStream> = m
        .params
        .iter()
        .map(|p| match p.bounds {
            Some((lo, hi)) => {
                let (lo, hi) = (bound(lo), bound(hi));
                quote!(::std::option::Option::Some((#lo, #hi)))
            }
            None => quote!(::std::option::Option::None),
        })
        .collect();
    let n_values = n_params + m.derived_params.n_outputs();
    let written: Vec<&str> = m.params.iter().map(|p| p.written.as_str()).collect();
    let ranges_written: Vec<&str> = m.params.iter().map(|p| p.bounds_written.as_str()).collect();
    let defaults: Vec<Literal> = m
        .params
        .iter()
        .map(|p| Literal::f64_suffixed(p.default))
        .collect();

    let progs = [
        ("law_inputs", &m.law_inputs),
        ("rhs", &m.rhs),
        ("initial_state", &m.initial_state),
        ("outputs", &m.outputs),
        ("derived_params", &m.derived_params),
        ("body_inertias", &m.body_inertias),
    ];
    let scratch_len = progs
        .iter()
        .map(|(_, p)| p.scratch_len())
        .chain([m.jacobian.scratch_len()])
        .max()
        .unwrap_or(0);
    let mut functions: Vec<TokenStream> = progs
        .iter()
        .map(|(n, p)| emit_function(p, n, &ARG_NAMES[..ARG_M], MAX_OPS_PER_FN))
        .collect();
    // The Jacobian's stages: `jacobian_stage0`, ..., then `jacobian`, each
    // reading the earlier stages' values as `m`.
    let offsets = m.jacobian.mid_offsets();
    let last = m.jacobian.stages.len() - 1;
    let mid_len = m.jacobian.mid_len();
    let mut stage_calls = Vec::new();
    for (k, stage) in m.jacobian.stages.iter().enumerate() {
        let name = if k == last {
            "jacobian".to_string()
        } else {
            format!("jacobian_stage{k}")
        };
        functions.push(emit_function(stage, &name, &ARG_NAMES, MAX_OPS_PER_FN));
        let f = format_ident!("{}", name);
        let (start, end) = (offsets[k], offsets.get(k + 1).copied().unwrap_or(0));
        stage_calls.push(if k == last {
            quote! {
                #module::#f(&[t], y, p, w, d, &self.jacobian_mid, values, &mut self.scratch);
                for (&dst, &src) in Self::SUM_TO.iter().zip(Self::SUM_FROM) {
                    values[dst as usize] += self.jacobian_mid[src as usize];
                }
            }
        } else {
            quote! {
                let (done, rest) = self.jacobian_mid.split_at_mut(#start);
                #module::#f(&[t], y, p, w, d, done, &mut rest[..#end - #start], &mut self.scratch);
            }
        });
    }

    let (sum_to, sum_from): (Vec<u32>, Vec<u32>) = m.jacobian.sums.iter().copied().unzip();

    // CSC pattern.
    let mut col_ptr = vec![0usize; n_states + 1];
    for &(_, c) in &m.pattern {
        col_ptr[c + 1] += 1;
    }
    for c in 0..n_states {
        col_ptr[c + 1] += col_ptr[c];
    }
    let row_idx: Vec<usize> = m.pattern.iter().map(|&(r, _)| r).collect();
    let nnz = row_idx.len();

    let laws: Vec<TokenStream> = m
        .laws
        .iter()
        .map(|l| {
            let kind = match &l.kind {
                LawKind::PointPlane => quote!(::runtime::laws::LawKind::PointPlane),
                LawKind::WheelRail => quote!(::runtime::laws::LawKind::WheelRail),
                LawKind::TrackAlignment => quote!(::runtime::laws::LawKind::TrackAlignment),
            };
            let states = match l.deformation_states {
                Some([a, b]) => quote!(::std::option::Option::Some([#a, #b])),
                None => quote!(::std::option::Option::None),
            };
            let (name, uo, nk, np, wo, no, dof_) = (
                &l.name,
                l.u_offset,
                l.n_kinematic,
                l.n_params,
                l.w_offset,
                l.n_outputs,
                l.d_offset,
            );
            quote! {
                ::runtime::laws::LawCall {
                    kind: #kind, name: #name.to_string(), u_offset: #uo, n_kinematic: #nk,
                    n_params: #np, w_offset: #wo, n_outputs: #no, d_offset: #dof_,
                    deformation_states: #states,
                }
            }
        })
        .collect();
    let (nu, nw, nd) = (m.n_law_inputs, m.n_law_outputs, m.n_law_partials);
    // Models with friction contacts settle their deformations in Newton;
    // the others keep the trait's default (none to settle).
    let settle = if m.laws.iter().any(|l| l.deformation_states.is_some()) {
        quote! {
            fn settle_local_states(&mut self, t: f64, c: f64, psi: &[f64], x: &mut [f64]) -> bool {
                self.refresh_parameter_values();
                #module::law_inputs(&[t], x, &self.parameter_values, &[], &[], &mut self.law_inputs, &mut self.scratch);
                ::runtime::laws::settle_friction(&self.laws, &self.law_inputs, c, psi, x);
                true
            }
        }
    } else {
        TokenStream::new()
    };

    quote! {
        #[doc = #doc]
        #[derive(Clone, Debug)]
        #vis struct #name {
            /// Run-time parameters: change them freely between runs.
            pub params: #params_name,
            laws: ::std::vec::Vec<::runtime::laws::LawCall>,
            pattern: ::runtime::SparsityPattern,
            law_inputs: ::std::vec::Vec<f64>,
            law_outputs: ::std::vec::Vec<f64>,
            law_partials: ::std::vec::Vec<f64>,
            /// The Jacobian's earlier stages' values.
            jacobian_mid: ::std::vec::Vec<f64>,
            scratch: ::std::vec::Vec<f64>,
            /// The programs' `p`: the parameters as last seen, then the
            /// values derived from them alone.
            parameter_values: ::std::vec::Vec<f64>,
        }

        #[doc = concat!("Run-time parameters of [`", stringify!(#name), "`], SI units.")]
        #[derive(Clone, Debug, PartialEq)]
        #vis struct #params_name {
            #( #[doc = #field_docs] pub #fields: f64, )*
        }

        impl ::std::default::Default for #params_name {
            fn default() -> Self {
                Self { #( #fields: #defaults, )* }
            }
        }

        impl #params_name {
            /// Parameter names, in declaration order.
            pub const NAMES: &'static [&'static str] = &[#(#param_names),*];
            /// SI unit of each parameter.
            pub const UNITS: &'static [&'static str] = &[#(#param_units),*];
            /// The interval each parameter may be set in (SI, ends included),
            /// where the model declares one.
            pub const RANGES: &'static [::std::option::Option<(f64, f64)>] = &[#(#ranges),*];
            /// Each default as the model writes it (`45 deg`).
            pub const WRITTEN: &'static [&'static str] = &[#(#written),*];
            /// Each range as the model writes it (`[30 deg, 60 deg]`; empty without one).
            pub const RANGES_WRITTEN: &'static [&'static str] = &[#(#ranges_written),*];

            /// Values in declaration order.
            pub fn to_array(&self) -> [f64; #n_params] {
                [#(self.#fields),*]
            }

            /// Set a parameter by name (SI value): refused when the model has
            /// no such parameter, the value is not finite or it lies outside
            /// the parameter's declared range.
            pub fn set(&mut self, name: &str, value: f64) -> ::std::result::Result<(), ::std::string::String> {
                let Some(i) = Self::NAMES.iter().position(|n| *n == name) else {
                    return Err(format!(
                        "unknown parameter `{}` of {}; known: {}",
                        name, stringify!(#name), Self::NAMES.join(", ")
                    ));
                };
                if !value.is_finite() {
                    return Err(format!("parameter `{}` must be a finite number, found {}", name, value));
                }
                if let Some((lo, hi)) = Self::RANGES[i] {
                    if !(lo..=hi).contains(&value) {
                        return Err(format!(
                            "parameter `{}` = {} ({}) lies outside its range {}",
                            name, value, Self::UNITS[i], Self::RANGES_WRITTEN[i]
                        ));
                    }
                }
                let fields: [&mut f64; #n_params] = [#(&mut self.#fields),*];
                *fields[i] = value;
                Ok(())
            }

            /// Get a parameter by name (SI value).
            pub fn get(&self, name: &str) -> ::std::option::Option<f64> {
                let values = self.to_array();
                Self::NAMES.iter().position(|n| *n == name).map(|i| values[i])
            }
        }

        #[allow(clippy::all, unused)]
        mod #module {
            #(#functions)*
        }

        impl #name {
            /// The model's DSL source, for the interpreter and for review.
            pub const SOURCE: &'static str = #source;
            pub const STATE_NAMES: &'static [&'static str] = &[#(#state_names),*];
            pub const OUTPUT_NAMES: &'static [&'static str] = &[#(#output_names),*];
            pub const OUTPUT_UNITS: &'static [&'static str] = &[#(#output_units),*];
            /// Mechanical degrees of freedom (6 per free body).
            pub const DOF: usize = #dof;
            /// The free bodies, in the order of `System::bodies`.
            pub const BODY_NAMES: &'static [&'static str] = &[#(#free_bodies),*];
            /// Structurally nonzero entries of the Jacobian.
            pub const JACOBIAN_NNZ: usize = #nnz;
            /// Names and SI units of the run-time parameters.
            pub const PARAM_NAMES: &'static [&'static str] = #params_name::NAMES;
            pub const PARAM_UNITS: &'static [&'static str] = #params_name::UNITS;
            pub const PARAM_RANGES: &'static [::std::option::Option<(f64, f64)>] = #params_name::RANGES;
            pub const PARAM_WRITTEN: &'static [&'static str] = #params_name::WRITTEN;
            pub const PARAM_RANGES_WRITTEN: &'static [&'static str] = #params_name::RANGES_WRITTEN;
            const COL_PTR: &'static [usize] = &[#(#col_ptr),*];
            const ROW_IDX: &'static [usize] = &[#(#row_idx),*];
            /// The Jacobian's sums after its last stage: `values[SUM_TO[k]]
            /// += jacobian_mid[SUM_FROM[k]]`.
            const SUM_TO: &'static [u32] = &[#(#sum_to),*];
            const SUM_FROM: &'static [u32] = &[#(#sum_from),*];

            pub fn new() -> Self {
                Self::with_params(#params_name::default())
            }

            pub fn with_params(params: #params_name) -> Self {
                Self {
                    params,
                    laws: vec![#(#laws),*],
                    pattern: ::runtime::SparsityPattern {
                        n: #n_states,
                        col_ptr: Self::COL_PTR.to_vec(),
                        row_idx: Self::ROW_IDX.to_vec(),
                    },
                    law_inputs: vec![0.0; #nu],
                    law_outputs: vec![0.0; #nw],
                    law_partials: vec![0.0; #nd],
                    jacobian_mid: vec![0.0; #mid_len],
                    scratch: vec![0.0; #scratch_len],
                    // NaN never equals a parameter: the first call derives.
                    parameter_values: vec![f64::NAN; #n_values],
                }
            }

            /// Derives the parameter-only values again if a parameter changed
            /// since the last call.
            fn refresh_parameter_values(&mut self) {
                let p = self.params.to_array();
                if self.parameter_values[..#n_params] != p[..] {
                    let (given, derived) = self.parameter_values.split_at_mut(#n_params);
                    given.copy_from_slice(&p);
                    #module::derived_params(&[0.0], &[], given, &[], &[], derived, &mut self.scratch);
                }
            }

            /// The runtime law calls, in evaluation order.
            pub fn laws(&self) -> &[::runtime::laws::LawCall] {
                &self.laws
            }
        }

        impl ::std::default::Default for #name {
            fn default() -> Self {
                Self::new()
            }
        }

        impl ::runtime::ModelInfo for #name {
            const SOURCE: &'static str = #name::SOURCE;
            const STATE_NAMES: &'static [&'static str] = #name::STATE_NAMES;
            const OUTPUT_UNITS: &'static [&'static str] = #name::OUTPUT_UNITS;
            const DOF: usize = #name::DOF;
            const PARAM_NAMES: &'static [&'static str] = #params_name::NAMES;
            const PARAM_UNITS: &'static [&'static str] = #params_name::UNITS;
            const PARAM_RANGES: &'static [::std::option::Option<(f64, f64)>] = #params_name::RANGES;
            const PARAM_WRITTEN: &'static [&'static str] = #params_name::WRITTEN;
            const PARAM_RANGES_WRITTEN: &'static [&'static str] = #params_name::RANGES_WRITTEN;

            fn parameter(&self, name: &str) -> ::std::option::Option<f64> {
                self.params.get(name)
            }

            fn set_parameter(&mut self, name: &str, value: f64) -> ::std::result::Result<(), ::std::string::String> {
                self.params.set(name, value)
            }

            fn parameter_values(&self) -> ::std::vec::Vec<f64> {
                self.params.to_array().to_vec()
            }
        }

        impl ::runtime::System for #name {
            fn n_states(&self) -> usize {
                #n_states
            }

            fn state_name(&self, i: usize) -> ::std::string::String {
                Self::STATE_NAMES[i].to_string()
            }

            fn initial_state(&self, y0: &mut [f64]) {
                let mut p = vec![0.0; #n_values];
                let mut scratch = vec![0.0; #scratch_len];
                let (given, derived) = p.split_at_mut(#n_params);
                given.copy_from_slice(&self.params.to_array());
                #module::derived_params(&[0.0], &[], given, &[], &[], derived, &mut scratch);
                #module::initial_state(&[0.0], &[], &p, &[], &[], y0, &mut scratch);
            }

            fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
                self.refresh_parameter_values();
                let p = &self.parameter_values;
                #module::law_inputs(&[t], y, p, &[], &[], &mut self.law_inputs, &mut self.scratch);
                ::runtime::laws::evaluate(&self.laws, &self.law_inputs, &mut self.law_outputs, None);
                #module::rhs(&[t], y, p, &self.law_outputs, &[], dy, &mut self.scratch);
            }

            fn jacobian_pattern(&self) -> &::runtime::SparsityPattern {
                &self.pattern
            }

            fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
                self.refresh_parameter_values();
                let p = &self.parameter_values;
                #module::law_inputs(&[t], y, p, &[], &[], &mut self.law_inputs, &mut self.scratch);
                ::runtime::laws::evaluate(
                    &self.laws, &self.law_inputs, &mut self.law_outputs, Some(&mut self.law_partials),
                );
                let (w, d) = (&self.law_outputs, &self.law_partials);
                #(#stage_calls)*
            }

            #settle

            fn bodies(&self) -> ::std::vec::Vec<::runtime::RigidBody> {
                let mut p = vec![0.0; #n_values];
                let mut scratch = vec![0.0; #scratch_len];
                let (given, derived) = p.split_at_mut(#n_params);
                given.copy_from_slice(&self.params.to_array());
                #module::derived_params(&[0.0], &[], given, &[], &[], derived, &mut scratch);
                let mut v = [0.0; #n_inertias];
                #module::body_inertias(&[0.0], &[], &p, &[], &[], &mut v, &mut scratch);
                ::runtime::system::rigid_bodies(Self::BODY_NAMES, &v)
            }

            fn output_names(&self) -> ::std::vec::Vec<::std::string::String> {
                Self::OUTPUT_NAMES.iter().map(|s| s.to_string()).collect()
            }

            fn outputs(&mut self, t: f64, y: &[f64], out: &mut [f64]) {
                self.refresh_parameter_values();
                let p = &self.parameter_values;
                #module::law_inputs(&[t], y, p, &[], &[], &mut self.law_inputs, &mut self.scratch);
                ::runtime::laws::evaluate(&self.laws, &self.law_inputs, &mut self.law_outputs, None);
                #module::outputs(&[t], y, p, &self.law_outputs, &[], out, &mut self.scratch);
            }
        }
    }
}
