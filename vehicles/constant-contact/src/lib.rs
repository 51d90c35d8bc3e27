//! A structural variant of the empty wagon, compiled to its own simulator:
//! `models/wagon.model` extended with constant-contact side bearings.
//! Values and their sources: `models/ASSUMPTIONS.md`.

use model_dsl::model;
use models::wagon::FreightWagon;

model! {
    /// The empty wagon with constant-contact side bearings: preloaded
    /// elastic pads with friction in place of the 4 mm clearance, and a
    /// rigid stop behind them.
    pub struct WagonConstantContact;
    extend "../../models/wagon.model" {
        replace template side_bearings(b: end) {
            // The elastic pad: 10 kN preload at 1.5 MN/m, so compressed
            // by 6.7 mm at the drawing position (a negative clearance),
            // with the side bearing's friction and damping of about 0.1 of
            // critical for a quarter of the car body (`models/ASSUMPTIONS.md`).
            contact pad[s] for s in (left, right): point_plane(car_body.pad[s][b] -> bolster.side_bearing[s]) {
                preset: side_bearing, kc: 1.5 MN/m, cc: 15 kN s/m, clearance: -(10 kN) / (1.5 MN/m),
            }
            // The rigid stop behind it: 5/16 in (7.9 mm) of travel, the
            // standard constant-contact side bearing's (`models/ASSUMPTIONS.md`).
            contact stop[s] for s in (left, right): point_plane(car_body.pad[s][b] -> bolster.side_bearing[s]) {
                preset: side_bearing, clearance: 7.9 mm,
            }
            output force[s] for s in (left, right) = pad[s].fz + stop[s].fz;
        }
    }
}

impl FreightWagon for WagonConstantContact {}
