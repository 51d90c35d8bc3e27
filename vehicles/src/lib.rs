//! The wagons the `wagon` program runs by name (`--model`), from one list:
//! the compiled models, each a crate of its own beside this one, and the
//! numeric variants, parameter files over one of them
//! (`models/variants/*.toml`), which run without a rebuild. The program
//! installs [`REGISTRY`] at start; the studies (crate `studies`) reach
//! the wagons only through it, so an edit to one model rebuilds that
//! model's crate, this one and the program's `main`, not the studies.
//! How to add either kind: `docs/authoring.md`.

use models::registry::{CompiledWagon, ParameterVariant, Registry};
use vehicle_constant_contact::WagonConstantContact;
use vehicle_empty::Wagon;

/// A parameter file of `models/variants/`, by its name.
macro_rules! variant {
    ($name:literal) => {
        ParameterVariant {
            name: $name,
            path: concat!("models/variants/", $name, ".toml"),
            text: include_str!(concat!("../../models/variants/", $name, ".toml")),
        }
    };
}

/// Every registered wagon: the compiled models, baseline first, then the
/// parameter files.
pub const REGISTRY: Registry = Registry {
    compiled: &[
        CompiledWagon::of::<Wagon>(
            "empty",
            "the empty wagon (reference vehicle): 45 deg wedges, side bearings with 4 mm clearance",
        ),
        CompiledWagon::of::<WagonConstantContact>(
            "constant-contact",
            "the empty wagon with preloaded constant-contact side bearings",
        ),
    ],
    files: &[
        variant!("wedge-37.5"),
        variant!("loaded"),
        variant!("wedge-preload-6"),
    ],
};
