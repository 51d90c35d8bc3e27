//! The workspace's tests (generated code against the interpreter and
//! differences, validation physics, snapshots), one module a topic, in one
//! test binary: one link instead of one per file (docs/performance.md,
//! Build).
//!
//! One topic: `cargo test --release -p tests --test suite TOPIC::`.

mod codegen_compiled;
mod contact_slip;
mod dsl_mirror;
mod dsl_presets;
mod jit;
mod language_doc;
mod model_snapshots;
mod track_field;
mod validation;
mod wagon;
