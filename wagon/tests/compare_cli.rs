//! `wagon compare` and `wagon models` run as a program: the side-by-side
//! table holds each model's figures and their differences from the first,
//! the overlays are written, and bad input is refused with a message.

use crate::common::{assert_ok, stderr, wagon};

use std::fs;

#[test]
fn compare_writes_both_models_figures_and_their_differences() {
    let dir = std::env::temp_dir().join(format!("wagon_compare_cli_{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    let out = wagon(&[
        "compare",
        "--models",
        "empty,constant-contact",
        "--duration",
        "0.3s",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    for f in [
        "compare.csv",
        "summary.json",
        "lateral.png",
        "phase_plane.png",
    ] {
        assert!(dir.join(f).is_file(), "no {f}");
    }
    let table = fs::read_to_string(dir.join("compare.csv")).unwrap();
    let mut rows = table.lines();
    assert_eq!(
        rows.next().unwrap(),
        "figure,unit,empty,constant-contact,constant-contact - empty"
    );
    let amplitude: Vec<f64> = rows
        .find(|r| r.starts_with("amplitude,"))
        .unwrap()
        .split(',')
        .skip(2)
        .map(|v| v.parse().unwrap())
        .collect();
    // The difference column is the second model's figure less the first's.
    assert!((amplitude[2] - (amplitude[1] - amplitude[0])).abs() < 1e-12);
    // 0.3 s after settling: the leading wheelset has just met the 5 mm
    // irregularity (after 5 m at 23 m/s, 0.22 s): both models moved.
    assert!(amplitude[0] > 0.05 && amplitude[1] > 0.05, "{amplitude:?}");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn compare_and_models_refuse_bad_input() {
    for (args, expected) in [
        (vec!["compare", "--models", "empty"], "at least two models"),
        (
            vec!["compare", "--models", "empty,tank-wagon"],
            "unknown model 'tank-wagon'",
        ),
        (vec!["compare", "--models", "empty,empty"], "twice"),
        (
            vec!["compare", "--models", "empty,loaded", "--case", "tunnel"],
            "the cases are: hunting, curving",
        ),
        (
            vec![
                "compare",
                "--models",
                "empty,loaded",
                "--case",
                "curving",
                "--radius",
                "50m",
            ],
            "--radius",
        ),
        (
            vec![
                "compare",
                "--models",
                "empty,loaded",
                "--threshold-speeds",
                "24..19:1",
            ],
            "--threshold-speeds",
        ),
    ] {
        let out = wagon(&args);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(expected), "{args:?}: '{expected}' not in {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    let out = wagon(&["models"]);
    assert_ok(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "empty",
        "wedge-37.5",
        "constant-contact",
        "loaded",
        "wedge-preload-6",
    ] {
        assert!(text.contains(name), "{name} not listed: {text}");
    }
}
