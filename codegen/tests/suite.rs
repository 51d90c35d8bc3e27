//! The compiler's tests (parser, checks, symbolic engine, emitted code),
//! one module a topic, in one test binary: one link instead of one per
//! file (docs/performance.md, Build).
//!
//! One topic: `cargo test --release -p codegen --test suite TOPIC::`.

mod derivatives;
mod dsl_errors;
mod dsl_fuzz;
mod dsl_parse;
mod dsl_repetition_and_files;
mod dsl_wagon;
mod emitted_code;
mod joint_trees;
mod simplification;
