//! What the model compiler (`codegen`) and the runtime (`runtime`) agree
//! on, in a crate of its own so that neither depends on the other: the
//! runtime laws a compiled model calls and the layout of their inputs and
//! outputs ([`laws`]), the contact presets of Table 2.3
//! ([`presets`], `docs/reference-wagon.md` section 3), the physical
//! dimensions quantities are checked against ([`Dim`]), the unit symbols
//! both the model language and the command line read ([`units`]), and the
//! [`System`](system::System) trait every simulator implements.
//!
//! It has no dependencies: the proc-macro, which cargo builds for the host,
//! and every simulator both link it.

mod dim;
pub mod laws;
pub mod presets;
pub mod system;
pub mod units;

pub use dim::Dim;
