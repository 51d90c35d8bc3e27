//! The model compiler's engine: symbolic expressions, differentiation,
//! common-subexpression elimination, scheduling, Rust emission and an
//! interpreter; the model IR, multibody kinematics and equations of motion.

pub mod diff;
pub mod dsl;
pub mod emit;
pub mod eval;
pub mod expr;
pub mod hoist;
pub mod ir;
pub mod mechanics;
pub mod model_emit;
pub mod program;
pub mod repeat;
pub mod stage;

use proc_macro2::TokenStream;

/// The whole pipeline of `model!`: parse the DSL into the IR, compile the
/// mechanics into programs, emit the Rust items. Errors come back as
/// `compile_error!` tokens spanned where the DSL found them.
pub fn expand_model(tokens: TokenStream) -> TokenStream {
    let dsl::Parsed {
        vis,
        model,
        source,
        files,
    } = match dsl::parse(tokens) {
        Ok(m) => m,
        Err(e) => return e.to_compile_error(),
    };
    // Reading each model file with `include_bytes!` makes cargo rebuild the
    // model when the file changes.
    let files = files.iter().map(|f| f.display().to_string());
    let tracked = quote::quote!(#(const _: &[u8] = include_bytes!(#files);)*);
    match mechanics::compile(&model) {
        Ok(compiled) => {
            let model = model_emit::emit_model(&compiled, &source, quote::quote!(#vis));
            quote::quote!(#tracked #model)
        }
        Err(e) => syn::Error::new(proc_macro2::Span::call_site(), e).to_compile_error(),
    }
}

/// Parse and compile a model's DSL text (e.g. a generated type's `SOURCE`),
/// for the interpreter and for tests.
pub fn compile_source(source: &str) -> Result<mechanics::CompiledModel, String> {
    let tokens: TokenStream = source
        .parse()
        .map_err(|e| format!("model source does not lex: {e}"))?;
    let model = dsl::parse_model(tokens).map_err(|e| e.to_string())?;
    mechanics::compile(&model).map_err(|e| e.to_string())
}
