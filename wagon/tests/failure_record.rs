//! A run whose integration fails keeps what it computed: `wagon hunting`
//! exits 1 naming the time and step, and its folder holds timeseries.csv to
//! the last sample before the failure and summary.json with
//! `"status": "failed"`; a sweep records the failed case as failed, goes on
//! with the others, reports it in its summary and does not run it again
//! when resumed.
//!
//! The failure is made on purpose: the baseline model file with a brace
//! stiffness of `sqrt` of a quantity that turns negative at t = 0.3 s
//! (0.1 s into the case) for speeds above 22.5 m/s, so the rhs has no real
//! value past it.

use crate::common::{read_json, stderr, wagon};
use std::fs;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wagon_failure_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

/// The failing model file (with its library) in `dir`.
fn failing_model(dir: &Path) -> PathBuf {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    fs::create_dir_all(dir.join("library")).unwrap();
    for entry in fs::read_dir(models.join("library")).unwrap().flatten() {
        fs::copy(entry.path(), dir.join("library").join(entry.file_name())).unwrap();
    }
    let brace = "        k: (side_frame_brace_stiffness, 0, 0, 0, 0, 0),";
    let text = fs::read_to_string(models.join("wagon.model")).unwrap();
    assert!(text.contains(brace));
    let failing = text.replace(
        brace,
        "        k: (side_frame_brace_stiffness + 1 N/m * sqrt(max((22.5 m/s - speed) / 1 m/s, (0.3 s - t) / 1 s)), 0, 0, 0, 0, 0),",
    );
    let path = dir.join("failing.model");
    fs::write(&path, failing).unwrap();
    path
}

#[test]
fn a_failed_run_keeps_its_record_and_says_where_it_stopped() {
    let dir = scratch("hunting");
    let model = failing_model(&dir);
    let out = dir.join("out");
    let run = wagon(&[
        "hunting",
        "--model",
        model.to_str().unwrap(),
        "--backend",
        "interpreter",
        "--duration",
        "0.5s",
        "--sample",
        "1ms",
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&run);
    assert_eq!(run.status.code(), Some(1), "{e}");
    assert!(
        e.contains("integration stopped at t = ") && e.contains("step"),
        "{e}"
    );
    assert!(e.contains("what was recorded up to then is in"), "{e}");
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    let at = summary["stopped_at_s"].as_f64().unwrap();
    assert!((0.095..=0.1).contains(&at), "failed at {at} s");
    assert!(summary["step"].as_u64().unwrap() > 0);
    assert!(summary["reason"]
        .as_str()
        .unwrap()
        .contains("integration stopped"));
    assert!(summary["last_outputs"].as_object().unwrap().len() > 10);
    // The record up to the last sample before the failure, every row finite.
    let csv = fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        last <= at && last > at - 2e-3,
        "last row at {last} s, failure at {at} s"
    );
    assert_eq!(
        csv.lines().count() - 1,
        summary["recorded_rows"].as_u64().unwrap() as usize
    );
    assert!(fs::read_to_string(out.join("report.html"))
        .unwrap()
        .contains("failed"));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_records_a_failed_case_goes_on_and_does_not_run_it_again() {
    let dir = scratch("sweep");
    let model = failing_model(&dir);
    let out = dir.join("out");
    let sweep = || {
        wagon(&[
            "sweep",
            "--model",
            model.to_str().unwrap(),
            "--backend",
            "interpreter",
            "--speeds",
            "22..23:1",
            "--disturbances",
            "5",
            "--duration",
            "0.4s",
            "--jobs",
            "2",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let first = sweep();
    let e = stderr(&first);
    assert_eq!(first.status.code(), Some(1), "{e}");
    assert!(
        e.contains("1 case(s) failed") && e.contains("23 m/s 5 mm"),
        "{e}"
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["cases"], 1);
    let failed = summary["failed_cases"].as_array().unwrap();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["case"]["speed_m_per_s"], 23.0);
    assert!(failed[0]["reason"]
        .as_str()
        .unwrap()
        .contains("integration stopped"));
    let table = fs::read_to_string(out.join("bifurcation.csv")).unwrap();
    assert_eq!(table.lines().count(), 2, "{table}");
    assert!(table.lines().nth(1).unwrap().starts_with("22,"), "{table}");
    let record = fs::read(out.join("cases/v23.000_d5.0000mm.failed.json")).unwrap();

    // Resumed: nothing runs again, the failure stays recorded and reported.
    let again = sweep();
    assert_eq!(again.status.code(), Some(1), "{}", stderr(&again));
    assert!(
        stderr(&again).contains("ran 0 case(s)"),
        "{}",
        stderr(&again)
    );
    assert_eq!(
        fs::read(out.join("cases/v23.000_d5.0000mm.failed.json")).unwrap(),
        record
    );
    let _ = fs::remove_dir_all(&dir);
}
