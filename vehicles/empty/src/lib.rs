//! The empty freight wagon of `models/wagon.model`, compiled to its
//! simulator: the reference vehicle and the baseline of every variant.

use model_dsl::model;
use models::wagon::FreightWagon;

model! {
    /// The empty freight wagon on two three-piece bogies (reference-wagon.md section 1):
    /// 19 bodies, 114 degrees of freedom, on straight S1002 / UIC 60 track at
    /// forward speed `speed` with an optional half-sine lateral irregularity
    /// (reference-wagon.md section 6). Written in `models/wagon.model`, the wedge in
    /// `models/library/friction_wedge.model` (shared with `models::rig`); the
    /// set-up in `models::wagon`. Every number that does not change the
    /// structure is a run-time parameter with a declared range, so numeric
    /// variants are parameter files (`models/variants/`); structural ones
    /// extend the file (`vehicles/constant-contact`).
    pub struct Wagon;
    include "../../models/wagon.model";
}

impl FreightWagon for Wagon {}
