//! `wagon rig` run as a program: units on the command line, the results
//! folder (CSV, JSON, PNG) and clear refusals of bad input.

use crate::common::{assert_ok, read_json, wagon};

#[test]
fn rig_writes_timeseries_summary_and_plots() {
    let dir = std::env::temp_dir().join(format!("wagon_rig_cli_{}", std::process::id()));
    let out = wagon(&[
        "rig",
        "--direction",
        "lateral",
        "--load",
        "empty",
        "--kc",
        "58MN/m",
        "--amplitude",
        "5mm",
        "--frequency",
        "2Hz",
        "--duration",
        "0.5s",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    assert_eq!(summary["case"]["frequency"], 2.0);
    assert_eq!(summary["case"]["direction"], "lateral");
    assert!(summary["dissipated_energy_per_cycle"].as_f64().unwrap() > 0.0);
    assert!(summary["solver"]["steps"].as_u64().unwrap() > 0);
    assert!(summary["wall_time"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for column in [
        "time [s]",
        "bolster lateral displacement [m]",
        "bolster vertical contact force [N]",
        "bolster lateral contact force [N]",
        "bolster lateral nest force [N]",
        "wedge_right_rear.wall_fy [N]",
        "wedge_left_front.column_slip [m/s]",
        "wedge_left_front.slope_slip [m/s]",
        "wedge_right_rear.wall_slip [m/s]",
    ] {
        assert!(header.contains(column), "{column} missing from {header}");
    }
    for png in ["force_displacement.png", "force_velocity.png"] {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png} is not a PNG");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn rig_refuses_bad_input_with_exit_code_2() {
    for (args, word) in [
        (vec!["--kc=-5MN/m"], "kc"),
        (vec!["--amplitude", "5 kg"], "length"),
        (vec!["--duration", "1ms"], "duration"),
    ] {
        let mut all = vec![
            "rig",
            "--direction",
            "vertical",
            "--load",
            "empty",
            "--out",
            "/tmp/unused_rig",
        ];
        all.extend(args);
        let out = wagon(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(word), "{err}");
    }
}

/// The source's identification study (reference-wagon.md sections 3-4) in one command:
/// every finding it reports holds in study.json, and the overlaid loops are
/// written. Nine short runs, about a second on two cores.
#[test]
fn rig_study_reproduces_the_source_findings() {
    let dir = std::env::temp_dir().join(format!("wagon_rig_study_{}", std::process::id()));
    let out = wagon(&["rig-study", "--out", dir.to_str().unwrap()]);
    assert_ok(&out);
    let study: serde_json::Value = read_json(&dir.join("study.json"));
    assert_eq!(study["cases"].as_array().unwrap().len(), 9);
    let checks = study["checks"].as_array().unwrap();
    let findings: std::collections::BTreeSet<&str> = checks
        .iter()
        .map(|c| c["finding"].as_str().unwrap())
        .collect();
    assert_eq!(findings.len(), 6, "{findings:?}");
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| c["passed"] != true)
        .map(|c| format!("{}: {}", c["finding"], c["detail"]))
        .collect();
    assert!(failed.is_empty(), "findings not reproduced: {failed:#?}");
    for png in [
        "force_displacement_kc_zeta_0.01.png",
        "force_velocity_kc_zeta_0.1.png",
        "force_displacement_vertical_empty_loaded.png",
        "force_displacement_lateral_empty_loaded.png",
    ] {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png} is not a PNG");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A results folder that cannot be made (here: below a file) is bad input:
/// exit code 2, and the message names the folder and the option.
#[test]
fn rig_study_refuses_an_out_folder_it_cannot_make() {
    let file = std::env::temp_dir().join(format!("wagon_rig_study_file_{}", std::process::id()));
    std::fs::write(&file, "not a folder").unwrap();
    let out = wagon(&["rig-study", "--out", file.join("results").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("results folder") && err.contains("--out"),
        "{err}"
    );
    std::fs::remove_file(&file).ok();
}
