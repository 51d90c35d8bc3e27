//! `wagon bogie-test` run as a program: its results folder, and clear
//! refusals of bad input.

use crate::common::{assert_ok, assert_refused, read_json, wagon};

use std::fs;

#[test]
fn a_rotation_test_writes_its_summary_loop_and_plot() {
    let dir = std::env::temp_dir().join(format!("wagon_bogie_test_cli_{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    let out = wagon(&[
        "bogie-test",
        "rotation",
        "--period",
        "2s",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    assert_eq!(summary["test"], "rotation");
    for key in [
        "breakout_moment_n_m",
        "stiffness_after_breakout_n_m_per_rad",
        "x_factor",
    ] {
        assert!(
            summary[key].as_f64().is_some_and(f64::is_finite),
            "{key}: {summary}"
        );
    }
    let groups = summary["contact_groups"].as_array().unwrap();
    assert_eq!(groups.len(), 6);
    let csv = fs::read_to_string(dir.join("loop.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("time [s],angle [rad],moment [N m],slip_wedge_columns [m/s]"),
        "{header}"
    );
    // 2.5 s at 1 ms.
    assert_eq!(csv.lines().count(), 1 + 2501);
    assert_eq!(&fs::read(dir.join("loop.png")).unwrap()[1..4], b"PNG");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_refused_with_what_to_do() {
    assert_refused(
        &wagon(&["bogie-test", "warp", "--set", "stand_lift=10mm"]),
        "set by the test; change the cycle with --amplitude and --period",
    );
    assert_refused(
        &wagon(&["bogie-test", "warp", "--period", "0.5s"]),
        "between 1 s and 1000 s",
    );
    assert_refused(
        &wagon(&["bogie-test", "warp", "--amplitude", "5mm"]),
        "expected an angle",
    );
    assert_refused(
        &wagon(&["bogie-test", "twist"]),
        "possible values: warp, rotation",
    );
    assert_refused(
        &wagon(&["bogie-test", "warp", "--model", "tank"]),
        "unknown model 'tank'",
    );
}
