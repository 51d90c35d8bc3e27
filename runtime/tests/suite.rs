//! The runtime's tests (force laws, solver, wheel/rail, track, linear
//! analysis), one module a topic, in one test binary: one link instead of
//! one per file (docs/performance.md, Build).
//!
//! One topic: `cargo test --release -p runtime --test suite TOPIC::`.

mod cone;
mod solver_systems;
mod wheel_rail_law;

mod contact_laws;
mod contact_systems;
mod laws_wheel_rail;
mod linear;
mod profile_fuzz;
mod solver_failure;
mod solver_linear;
mod solver_stiff;
mod springs;
mod track_curving;
mod track_irregularity;
mod wheel_rail_contact;
mod wheel_rail_element;
mod wheel_rail_geometry;
mod wheel_rail_profiles;
