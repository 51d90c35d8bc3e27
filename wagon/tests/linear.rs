//! The wagon's linear analysis (studies::linear, `wagon modes`, `wagon
//! stability`) against independent values: the bounce of the car body on
//! its spring sets (reference-wagon.md section 4's resonance formula), a damped wagon at
//! rest, and the commands' files.

use crate::common::{assert_ok, assert_refused, read_json, stderr, wagon};
use models::wagon::{mass, BOGIE_VERTICAL_STIFFNESS};
use runtime::laws::FrictionLinearisation;
use runtime::linear::{kinetic_weights, Modes};
use std::f64::consts::PI;
use studies::linear::{equilibrium_residual, modes_about, settled_state};

fn wagon_modes(friction: FrictionLinearisation) -> (Modes, f64) {
    let entry = studies::vehicle::vehicle("empty").unwrap();
    let mut w = entry.build().unwrap();
    let y = settled_state(w.as_mut(), 1.0).unwrap();
    let (residual, _) = equilibrium_residual(w.as_mut(), &y);
    let weights = kinetic_weights(w.as_ref());
    (
        modes_about(w.as_mut(), &y, friction, &weights).unwrap(),
        residual,
    )
}

#[test]
fn car_body_bounces_on_the_spring_sets_at_the_resonance_formula() {
    studies::vehicle::install(vehicles::REGISTRY);
    // Friction held: the wedges ride with the bolsters and only the springs
    // carry the bounce, as in reference-wagon.md section 4's formula (5.47 Hz empty).
    let (modes, residual) = wagon_modes(FrictionLinearisation::Held);
    assert!(residual < 1e-2, "settled to {residual} m/s2");
    let bounce: Vec<_> = modes
        .mechanical
        .iter()
        .filter(|m| m.name == "car_body bounce" && m.frequency_hz > 1.0)
        .collect();
    assert_eq!(bounce.len(), 1, "one car body bounce: {:?}", names(&modes));
    let f = bounce[0].natural_frequency_hz;
    // Both bogies' spring sets under the car body, bolsters and wedges.
    let moving = mass::CAR_BODY_EMPTY + 2.0 * (mass::BOLSTER + 4.0 * mass::WEDGE);
    let formula = (2.0 * BOGIE_VERTICAL_STIFFNESS / moving).sqrt() / (2.0 * PI);
    assert!(
        (f / formula - 1.0).abs() < 0.02,
        "{f} Hz against {formula} Hz"
    );
    assert!(
        (f / 5.47 - 1.0).abs() < 0.03,
        "{f} Hz against the source's 5.47 Hz"
    );
}

#[test]
fn every_mode_of_the_wagon_at_rest_is_damped() {
    studies::vehicle::install(vehicles::REGISTRY);
    let (modes, _) = wagon_modes(FrictionLinearisation::Stuck);
    assert!(modes.residual < 1e-10, "eigen residual {}", modes.residual);
    assert!(
        modes.mechanical.len() > 100,
        "{} modes",
        modes.mechanical.len()
    );
    for m in &modes.mechanical {
        assert!(
            m.eigenvalue.re <= 1e-9 * m.eigenvalue.norm(),
            "{} at {:.3} Hz: real part {}",
            m.name,
            m.frequency_hz,
            m.eigenvalue.re
        );
    }
}

fn names(modes: &Modes) -> Vec<String> {
    modes
        .mechanical
        .iter()
        .filter(|m| m.natural_frequency_hz < 20.0)
        .map(|m| format!("{} {:.2} Hz", m.name, m.natural_frequency_hz))
        .collect()
}

#[test]
fn modes_command_writes_its_table_chart_and_summary() {
    studies::vehicle::install(vehicles::REGISTRY);
    let dir = std::env::temp_dir().join(format!("wagon-modes-{}", std::process::id()));
    let out = wagon(&["modes", "--out", dir.to_str().unwrap()]);
    assert_ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("car_body bounce"), "{text}");
    for file in ["modes.csv", "shapes.csv", "modes.png", "summary.json"] {
        assert!(dir.join(file).is_file(), "{file} missing");
    }
    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    assert_eq!(
        summary["unstable"].as_array().map(Vec::len),
        Some(0),
        "{summary}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn stability_command_reports_the_crossing_or_its_absence() {
    studies::vehicle::install(vehicles::REGISTRY);
    let dir = std::env::temp_dir().join(format!("wagon-stability-{}", std::process::id()));
    let out = wagon(&[
        "stability",
        "--speeds",
        "10..14:2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    for file in [
        "eigenvalues.csv",
        "root_locus.png",
        "damping_against_speed.png",
        "summary.json",
    ] {
        assert!(dir.join(file).is_file(), "{file} missing: {}", stderr(&out));
    }
    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    assert_eq!(summary["speeds_m_per_s"].as_array().map(Vec::len), Some(3));
    assert!(summary["least_damped"]
        .as_array()
        .is_some_and(|b| !b.is_empty()));
    assert!(
        summary["linear_critical_speed"].is_null(),
        "stuck, stable: {summary}"
    );
    std::fs::remove_dir_all(&dir).ok();

    // Friction held, the leading wheelsets cross between 12 and 14 m/s
    // (docs/linear-analysis.md: 12.77 m/s at 1.23 Hz on the 0.5 m/s scan).
    let out = wagon(&[
        "stability",
        "--friction",
        "held",
        "--speeds",
        "12..14:1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    let critical = &summary["linear_critical_speed"];
    let v = critical["speed_m_per_s"].as_f64().expect("a crossing");
    assert!((12.5..13.0).contains(&v), "{critical}");
    assert!(
        critical["mode"]["name"]
            .as_str()
            .unwrap()
            .contains("wheelset"),
        "{critical}"
    );
    assert!(dir.join("critical_mode_shape.csv").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn linear_commands_refuse_bad_settings() {
    studies::vehicle::install(vehicles::REGISTRY);
    let dir = std::env::temp_dir().join(format!("wagon-linear-bad-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    assert_refused(
        &wagon(&["stability", "--speeds", "40..5:1", "--out", d]),
        "--speeds",
    );
    assert_refused(
        &wagon(&["stability", "--speeds", "5..99:1", "--out", d]),
        "--speeds",
    );
    assert_refused(&wagon(&["modes", "--speed", "0m/s", "--out", d]), "--speed");
    assert_refused(&wagon(&["modes", "--model", "nope", "--out", d]), "--model");
    assert_refused(
        &wagon(&["modes", "--max-frequency", "0Hz", "--out", d]),
        "--max-frequency",
    );
    assert!(!dir.exists(), "no results folder for a refused run");
}
