//! Vehicles and rigs written in the DSL: the validation models, the
//! friction-wedge rig, and what every freight wagon of `models/wagon.model`
//! shares (static drops, settling, solver settings, the registry's types).
//! The compiled wagons are crates of their own under `vehicles/`.

pub mod registry;
pub mod rig;
pub mod validation;
pub mod wagon;
