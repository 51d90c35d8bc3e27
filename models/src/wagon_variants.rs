//! The wagon models and variants, in one registry.
//!
//! Compiled models are the structural variants: each is one invocation of
//! the family macro [`crate::wagon::freight_wagon!`] and compiles to its own
//! simulator ([`WAGON_MODELS`], [`visit_wagon`]). Numeric variants are
//! parameter files over a compiled model (`models/variants/*.toml`,
//! [`WAGON_VARIANTS`]): they run without a rebuild. Values and their
//! sources: `models/ASSUMPTIONS.md`; how to add either: `docs/authoring.md`.

use crate::wagon::{freight_wagon, FreightWagon, Wagon};

freight_wagon! {
    /// The empty wagon with constant-contact side bearings: preloaded
    /// elastic pads with friction in place of the 4 mm clearance, and a
    /// rigid stop behind them.
    pub struct WagonConstantContact;
    side_bearings: constant_contact_side_bearings,
}

/// The compiled wagon models by name, with a line on each, baseline first.
pub const WAGON_MODELS: &[(&str, &str)] = &[
    (
        "empty",
        "the empty wagon (reference vehicle): 45 deg wedges, side bearings with 4 mm clearance",
    ),
    (
        "constant-contact",
        "the empty wagon with preloaded constant-contact side bearings",
    ),
];

/// A numeric variant: a parameter file setting run-time parameters of a
/// compiled model (its `model` key).
#[derive(Clone, Copy, Debug)]
pub struct ParameterVariant {
    /// The `--model` name.
    pub name: &'static str,
    /// The file, relative to the repository root.
    pub path: &'static str,
    /// Its text (TOML: `description`, `model`, `[params]` with values and units).
    pub text: &'static str,
}

macro_rules! variant_files {
    ($($name:literal),* $(,)?) => {
        &[$(ParameterVariant {
            name: $name,
            path: concat!("models/variants/", $name, ".toml"),
            text: include_str!(concat!("../variants/", $name, ".toml")),
        }),*]
    };
}

/// The parameter-file variants, by file name.
pub const WAGON_VARIANTS: &[ParameterVariant] =
    variant_files!["wedge-37.5", "loaded", "wedge-preload-6"];

/// Something to do with one wagon model, whichever type it is.
pub trait WagonVisitor {
    type Output;
    fn visit<W: FreightWagon + 'static>(self, name: &'static str) -> Self::Output;
}

/// Run `visitor` on the compiled model called `name` (one of
/// [`WAGON_MODELS`]); `None` for an unknown name.
pub fn visit_wagon<V: WagonVisitor>(name: &str, visitor: V) -> Option<V::Output> {
    Some(match name {
        "empty" => visitor.visit::<Wagon>("empty"),
        "constant-contact" => visitor.visit::<WagonConstantContact>("constant-contact"),
        _ => return None,
    })
}
