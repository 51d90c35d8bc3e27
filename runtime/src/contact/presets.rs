//! Contact parameters of Table 2.3 (reference-wagon.md section 3) and the derivations the
//! source uses for the wedge contacts.
//!
//! Table 2.3 gives Kc, Cc, mu0, mu_inf, delta and v_str
//! (`model_core::presets`, the one transcription the model language uses
//! too). It is silent on the tangential stick element; every preset uses
//! `z_stick` = [`model_core::presets::STICK_DEFORMATION`] and `tau_t` =
//! Cc / Kc of the same row (the stick damper has the normal element's time
//! constant).

use super::{ContactParamError, ContactParams};
use model_core::presets::{self as table, Row, STICK_DEFORMATION};

/// The contact parameters of a row of Table 2.3.
pub const fn table_2_3(row: Row) -> ContactParams {
    let [kc, cc, mu0, mu_inf, exponent, v_str] = row;
    ContactParams {
        kc,
        cc,
        mu0,
        mu_inf,
        stribeck_exponent: exponent,
        v_str,
        z_stick: STICK_DEFORMATION,
        tau_t: cc / kc,
    }
}

/// Wedge against bolster: 58 MN/m, 6.98 kN s/m, mu0 0.12, mu_inf 0.10, delta 1, v_str 1 mm/s.
pub const WEDGE_BOLSTER: ContactParams = table_2_3(table::WEDGE_BOLSTER);
/// Wedge against side frame: 58 MN/m, 6.98 kN s/m, mu0 0.30, mu_inf 0.25, delta 1, v_str 1 mm/s.
pub const WEDGE_SIDE_FRAME: ContactParams = table_2_3(table::WEDGE_SIDE_FRAME);
/// Centre plate in centre bowl: 135 MN/m, 340 kN s/m, mu0 0.20, mu_inf 0.17, delta 1, v_str 0.
pub const CENTRE_PLATE_BOWL: ContactParams = table_2_3(table::CENTRE_PLATE_BOWL);
/// Car body on side bearing: 300 MN/m, 900 kN s/m, mu0 0.30, mu_inf 0.25, delta 1, v_str 0.
pub const SIDE_BEARING: ContactParams = table_2_3(table::SIDE_BEARING);
/// Axle box against side frame: 100 MN/m, 30 kN s/m, mu0 0.36, mu_inf 0.30, delta 1, v_str 0.
pub const AXLE_BOX_SIDE_FRAME: ContactParams = table_2_3(table::AXLE_BOX_SIDE_FRAME);

fn positive(name: &str, value: f64) -> Result<(), ContactParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ContactParamError(format!(
            "{name} must be a positive finite number, got {value}"
        )))
    }
}

/// Contact stiffness that puts a mass `mass` (kg) on the contact at
/// frequency `f_hz`: `Kc = m (2 pi f)^2` (reference-wagon.md section 3: 100 Hz, 21 kg ->
/// 8.29 MN/m).
pub fn kc_from_frequency(f_hz: f64, mass: f64) -> Result<f64, ContactParamError> {
    positive("contact frequency (Hz)", f_hz)?;
    positive("mass on the contact (kg)", mass)?;
    Ok(mass * (2.0 * std::f64::consts::PI * f_hz).powi(2))
}

/// Contact damping for damping ratio `zeta` of a mass `mass` on stiffness
/// `kc`: `Cc = 2 zeta sqrt(Kc m)` (reference-wagon.md section 3: zeta 0.1 at 58 MN/m ->
/// 6.98 kN s/m with the 21 kg of the source's first estimate).
pub fn cc_from_damping_ratio(zeta: f64, kc: f64, mass: f64) -> Result<f64, ContactParamError> {
    if !(zeta.is_finite() && zeta >= 0.0) {
        return Err(ContactParamError(format!(
            "damping ratio zeta must be a finite number >= 0, got {zeta}"
        )));
    }
    positive("contact stiffness Kc (N/m)", kc)?;
    positive("mass on the contact (kg)", mass)?;
    Ok(2.0 * zeta * (kc * mass).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 2.3 of reference-wagon.md section 3, typed in again: Kc MN/m, Cc kN s/m, mu0, mu_inf, delta, v_str mm/s.
    const TABLE: [(&str, f64, f64, f64, f64, f64, f64); 5] = [
        ("wedge - bolster", 58.0, 6.98, 0.12, 0.10, 1.0, 1.0),
        ("wedge - side frame", 58.0, 6.98, 0.30, 0.25, 1.0, 1.0),
        (
            "centre plate - centre bowl",
            135.0,
            340.0,
            0.20,
            0.17,
            1.0,
            0.0,
        ),
        (
            "car body - side bearing",
            300.0,
            900.0,
            0.30,
            0.25,
            1.0,
            0.0,
        ),
        ("axle box - side frame", 100.0, 30.0, 0.36, 0.30, 1.0, 0.0),
    ];

    #[test]
    fn presets_match_table_2_3() {
        let presets = [
            WEDGE_BOLSTER,
            WEDGE_SIDE_FRAME,
            CENTRE_PLATE_BOWL,
            SIDE_BEARING,
            AXLE_BOX_SIDE_FRAME,
        ];
        for (p, (name, kc, cc, mu0, mu_inf, exponent, v_str)) in presets.iter().zip(TABLE) {
            let row = [
                p.kc / 1e6,
                p.cc / 1e3,
                p.mu0,
                p.mu_inf,
                p.stribeck_exponent,
                p.v_str * 1e3,
            ];
            let expected = [kc, cc, mu0, mu_inf, exponent, v_str];
            for (got, want) in row.iter().zip(expected) {
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs(),
                    "{name}: {row:?} vs {expected:?}"
                );
            }
            assert!(
                (p.tau_t - p.cc / p.kc).abs() < 1e-18 && p.z_stick == 10e-6,
                "{name}"
            );
            p.validate().unwrap();
        }
    }

    #[test]
    fn source_kc_from_100_hz_and_21_kg() {
        let kc = kc_from_frequency(100.0, 21.0).unwrap();
        assert!((kc / 1e6 - 8.29).abs() < 0.005, "{kc}");
        // 7x the first estimate is the chosen 58 MN/m, 20x the 165.8 MN/m of the study.
        assert!((7.0 * kc / 1e6 - 58.0).abs() < 0.05 && (20.0 * kc / 1e6 - 165.8).abs() < 0.05);
    }

    #[test]
    fn source_cc_uses_21_kg_not_the_wedge_mass() {
        // 6.98 kN s/m is reproduced by 21 kg (6.980); the wedge's 21.6 kg gives 7.079.
        let with_21 = cc_from_damping_ratio(0.1, 58e6, 21.0).unwrap();
        let with_21_6 = cc_from_damping_ratio(0.1, 58e6, 21.6).unwrap();
        assert!((with_21 / 1e3 - 6.98).abs() < 0.005, "{with_21}");
        assert!((with_21_6 / 1e3 - 6.98).abs() > 0.09, "{with_21_6}");
    }

    #[test]
    fn bad_input_is_an_error_with_the_quantity_named() {
        let e = kc_from_frequency(-100.0, 21.0).unwrap_err();
        assert!(e.to_string().contains("frequency"), "{e}");
        let e = cc_from_damping_ratio(0.1, 58e6, f64::NAN).unwrap_err();
        assert!(e.to_string().contains("mass"), "{e}");
        assert!(cc_from_damping_ratio(-0.1, 58e6, 21.0).is_err());
    }
}
