//! `wagon profiles` on EN 15302's reference pairs: the four reference
//! wheels on the reference rail complete with the default settings, the
//! table ends where contact does (with a note in summary.json), and a
//! wheel whose Delta r is flat near the centre has a conicity of 0 there.

use crate::common::{assert_ok, read_json, stderr, wagon};
use std::fs;
use std::path::{Path, PathBuf};

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../runtime/data/en15302")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wagon_profiles_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

#[test]
fn the_four_reference_wheels_on_the_reference_rail_complete_with_a_conicity_table() {
    for wheel in ["RUIC519A", "RUIC519B", "RUIC519H", "RUIC519I"] {
        let out = scratch(wheel);
        let run = wagon(&[
            "profiles",
            "--wheel",
            &data(&format!("{wheel}.dat")),
            "--rail",
            &data("SUIC519A.dat"),
            "--inclination",
            "0",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_ok(&run);
        let note = stderr(&run);
        assert!(
            note.contains("the table ends where contact does"),
            "{wheel}: {note}"
        );
        let summary = read_json(&out.join("summary.json"));
        let (from, to) = (
            summary["table_from_m"].as_f64().unwrap(),
            summary["table_to_m"].as_f64().unwrap(),
        );
        // Mirror profiles: the table ends at the same |y| on both sides,
        // short of the default 9 mm and past the flange contact.
        assert!(
            (from + to).abs() < 1e-9 && to > 5e-3 && to < 9e-3,
            "{wheel}: {from} {to}"
        );
        assert!(summary["table_end_note"]
            .as_str()
            .unwrap()
            .contains("left the rail"));
        let conicity = summary["conicity_3mm_klingel"].as_f64().unwrap();
        assert!(
            conicity.is_finite() && conicity >= 0.0,
            "{wheel}: {conicity}"
        );
        let table = fs::read_to_string(out.join("conicity.csv")).unwrap();
        let rows: Vec<Vec<f64>> = table
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        // Amplitudes in 0.25 mm steps up to where the table reaches.
        assert!(rows.len() >= 20, "{wheel}: {} rows", rows.len());
        assert!(rows.last().unwrap()[0] <= to * 1e3 + 1e-9);
        if wheel == "RUIC519I" {
            // Delta r is zero to round-off near the centre (a cylindrical
            // tread band on the rail crown): no kinematic oscillation.
            let delta_r = fs::read_to_string(out.join("contact_table.csv")).unwrap();
            let header: Vec<&str> = delta_r.lines().next().unwrap().split(',').collect();
            let (y, dr) = (
                header
                    .iter()
                    .position(|h| h.starts_with("lateral"))
                    .unwrap(),
                header
                    .iter()
                    .position(|h| h.starts_with("rolling_radius_difference"))
                    .unwrap(),
            );
            for line in delta_r.lines().skip(1) {
                let v: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
                if v[y].abs() <= 0.5 {
                    assert!(v[dr].abs() < 1e-9, "y {} mm: Delta r {} mm", v[y], v[dr]);
                }
            }
            assert_eq!(rows[0][1], 0.0, "Klingel conicity at 0.25 mm");
            assert!(rows[0][2].abs() < 1e-9, "harmonic at 0.25 mm");
        }
        let _ = fs::remove_dir_all(&out);
    }
}
