//! Where flange contact begins: the smallest lateral displacement of a
//! wheelset, on each side, at which the contact table shows a flange patch
//! (reference-wagon.md section 5: single-point tread contact up to about 6.7 mm with
//! S1002 / UIC 60 at 1/40).

use runtime::wheel_rail::conicity::{contact_table, static_penetration, TableRow};
use runtime::wheel_rail::WheelRailElement;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// Lateral displacements of flange-contact onset [m], both positive: the
/// left wheel's flange at y = +left, the right wheel's at y = -right.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlangeOnset {
    pub left_m: f64,
    pub right_m: f64,
}

impl FlangeOnset {
    /// Whether lateral displacement `y` [m] is in flange contact.
    pub fn in_contact(&self, y: f64) -> bool {
        y >= self.left_m || y <= -self.right_m
    }
}

/// The first flange contact moving away from the centre on each side of a
/// table symmetric about its middle row (`contact_table`'s layout), if any.
pub fn first_flange_contact(table: &[TableRow]) -> (Option<f64>, Option<f64>) {
    let centre = table.len() / 2;
    let left = table[centre..]
        .iter()
        .find(|r| r.left.flange)
        .map(|r| r.lateral);
    let right = table[..=centre.min(table.len().saturating_sub(1))]
        .iter()
        .rev()
        .find(|r| r.right.flange)
        .map(|r| -r.lateral);
    (left, right)
}

/// Table range and step: the onset lies well inside 12 mm; 0.05 mm steps.
const TABLE_HALF_WIDTH: f64 = 12e-3;
const TABLE_STEPS: usize = 480;

/// Onset for the standard profiles (S1002 / UIC 60 at 1/40, standard gauge)
/// under the empty wagon's static wheel load, computed once per process.
pub fn standard_onset() -> Result<FlangeOnset, String> {
    static ONSET: OnceLock<Result<FlangeOnset, String>> = OnceLock::new();
    ONSET
        .get_or_init(|| {
            let element = WheelRailElement::standard().map_err(|e| e.to_string())?;
            let load = models::wagon::mass::WAGON_EMPTY * models::wagon::GRAVITY / 8.0;
            let penetration = static_penetration(&element, load).map_err(|e| e.to_string())?;
            let table = contact_table(&element, TABLE_HALF_WIDTH, TABLE_STEPS, penetration)
                .map_err(|e| e.to_string())?;
            match first_flange_contact(&table) {
                (Some(left_m), Some(right_m)) => Ok(FlangeOnset { left_m, right_m }),
                _ => Err(format!(
                    "no flange contact within +-{} mm in the contact table",
                    TABLE_HALF_WIDTH * 1e3
                )),
            }
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_profiles_reach_the_flange_near_6_7_mm() {
        // reference-wagon.md section 5: two-point contact beyond about 6.7 mm.
        let onset = standard_onset().unwrap();
        for side in [onset.left_m, onset.right_m] {
            assert!((side - 6.7e-3).abs() < 0.5e-3, "onset {side} m");
        }
        assert!(onset.in_contact(7.5e-3) && onset.in_contact(-7.5e-3));
        assert!(!onset.in_contact(3e-3));
    }
}
