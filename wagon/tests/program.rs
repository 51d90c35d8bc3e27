//! The `wagon` program's tests, one module a topic, in one test binary:
//! one link of the studies, Cranelift and faer instead of one per file,
//! and the tests of every topic share the two cores (docs/performance.md,
//! Build). `no_registry.rs` stays a binary of its own: it checks a process
//! that has installed no registry.
//!
//! One topic: `cargo test --release -p wagon --test program variants::`.

mod common;

mod bad_input;
mod bogie_test;
mod bogie_test_cli;
mod closed_pipe;
mod compare_cli;
mod curving;
mod doc_figures;
mod failure_record;
mod hunting_cli;
mod interrupt;
mod linear;
mod model_file;
mod plot_png;
mod profiles_cli;
mod rig_cli;
mod sweep_kill;
mod variants;
mod wagon_springs;
