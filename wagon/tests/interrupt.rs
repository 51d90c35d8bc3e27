//! Ctrl-C (SIGINT) stops a long run cleanly and keeps what it computed:
//! `wagon hunting` writes its record up to the last step with
//! `"status": "interrupted"` and exits 130; `wagon sweep` keeps its
//! finished cases, exits 130, and the same command goes on from there;
//! `bogie-test`, `stability`, `compare` and `curving` keep what they
//! finished.

use crate::common::{read_json, stderr, sweep_case_files};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wagon_interrupt_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_wagon"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the wagon binary runs")
}

fn interrupt(child: &Child) {
    // SAFETY: kill(2) with the pid of our own child.
    let r = unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    assert_eq!(r, 0);
}

/// Waits until `ready()` holds, or panics after a minute.
fn wait_for(ready: impl Fn() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < Duration::from_secs(60), "timed out");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Runs `wagon args`, waits until `ready()`, lets it run `delay` more, sends
/// Ctrl-C, and checks that it ended with exit 130 and a message holding
/// `says`.
fn interrupted(args: &[&str], ready: impl Fn() -> bool, delay: Duration, says: &str) {
    let child = spawn(args);
    wait_for(ready);
    std::thread::sleep(delay);
    interrupt(&child);
    let done = child.wait_with_output().unwrap();
    let e = stderr(&done);
    assert_eq!(done.status.code(), Some(130), "{e}");
    assert!(e.contains(says), "{e}");
}

#[test]
fn ctrl_c_stops_a_hunting_run_and_keeps_its_record() {
    let out = scratch("hunting");
    interrupted(
        &[
            "hunting",
            "--duration",
            "60s",
            "--out",
            out.to_str().unwrap(),
        ],
        || out.exists(),
        Duration::from_millis(1500),
        "interrupted",
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let at = summary["stopped_at_s"].as_f64().unwrap();
    assert!(at > 0.0 && at < 60.0, "{at}");
    assert!(summary["worst_states"].as_array().unwrap().is_empty());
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
    assert!(last <= at && last > at - 0.01, "{last} {at}");
    let _ = fs::remove_dir_all(&out);
}

fn case_count(dir: &Path) -> usize {
    sweep_case_files(dir).len()
}

#[test]
fn ctrl_c_stops_a_sweep_keeping_its_finished_cases_and_it_goes_on() {
    let out = scratch("sweep");
    let args = [
        "sweep",
        "--speeds",
        "22..23:1",
        "--disturbances",
        "4..5:1",
        "--duration",
        "0.3s",
        "--jobs",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    interrupted(
        &args,
        || case_count(&out) >= 1,
        Duration::from_millis(0),
        "run the same command to go on",
    );
    let kept = case_count(&out);
    assert!((1..4).contains(&kept), "{kept} cases kept");
    assert!(!out.join("bifurcation.csv").exists());
    let again = Command::new(env!("CARGO_BIN_EXE_wagon"))
        .args(args)
        .output()
        .unwrap();
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(
        stderr(&again).contains(&format!("ran {} case(s)", 4 - kept)),
        "{}",
        stderr(&again)
    );
    assert_eq!(case_count(&out), 4);
    let _ = fs::remove_dir_all(&out);
}

#[test]
fn ctrl_c_stops_a_ramp_down_keeping_the_ramp_so_far() {
    let out = scratch("critical");
    interrupted(
        &["critical-speed", "--out", out.to_str().unwrap()],
        || out.exists(),
        Duration::from_millis(1500),
        "the ramp so far",
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let ramp = fs::read_to_string(out.join("ramp.csv")).unwrap();
    assert!(ramp.lines().count() > 2, "{ramp}");
    let _ = fs::remove_dir_all(&out);
}

#[test]
fn ctrl_c_stops_a_bogie_test_keeping_the_loop_so_far() {
    let out = scratch("bogie");
    interrupted(
        &["bogie-test", "warp", "--out", out.to_str().unwrap()],
        || out.exists(),
        Duration::from_millis(3000),
        "the loop so far",
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let at = summary["stopped_at_s"].as_f64().unwrap();
    assert!((0.0..25.0).contains(&at), "{at}");
    let rows = summary["recorded_rows"].as_u64().unwrap() as usize;
    let csv = fs::read_to_string(out.join("loop.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        rows + 1,
        "a header and the recorded rows"
    );
    assert!(!out.join("loop.png").exists());
    let _ = fs::remove_dir_all(&out);
}

#[test]
fn ctrl_c_stops_a_stability_scan_keeping_the_speeds_finished() {
    let out = scratch("stability");
    interrupted(
        &[
            "stability",
            "--speeds",
            "5..40:0.25",
            "--out",
            out.to_str().unwrap(),
        ],
        || out.exists(),
        Duration::from_millis(8000),
        "speeds finished",
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let speeds = |key: &str| -> Vec<f64> {
        summary[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let (run, not_run) = (speeds("speeds_m_per_s"), speeds("speeds_not_run_m_per_s"));
    assert!(
        !run.is_empty() && !not_run.is_empty(),
        "{run:?} {not_run:?}"
    );
    assert!(run.windows(2).all(|w| w[0] < w[1]));
    let mut all: Vec<f64> = run.iter().chain(&not_run).copied().collect();
    all.sort_by(f64::total_cmp);
    let asked: Vec<f64> = (0..=140).map(|k| 5.0 + 0.25 * k as f64).collect();
    assert_eq!(
        all, asked,
        "every speed asked for is run or listed as not run"
    );
    // The eigenvalue table holds the finished speeds only.
    let table = fs::read_to_string(out.join("eigenvalues.csv")).unwrap();
    for line in table.lines().skip(1) {
        let v: f64 = line.split(',').next().unwrap().parse().unwrap();
        assert!(run.contains(&v), "{v}");
    }
    let _ = fs::remove_dir_all(&out);
}

#[test]
fn ctrl_c_in_a_comparison_keeps_the_side_by_side_runs_and_the_thresholds_go_on() {
    let out = scratch("compare");
    let args = [
        "compare",
        "--models",
        "empty,loaded",
        "--duration",
        "0.3s",
        "--threshold-speeds",
        "22",
        "--disturbances",
        "3..6:1",
        "--out",
        out.to_str().unwrap(),
    ];
    interrupted(
        &args,
        || out.join("sweep-empty").exists(),
        Duration::from_millis(300),
        "goes on with the thresholds",
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    assert_eq!(summary["runs"].as_array().unwrap().len(), 2);
    assert!(out.join("compare.csv").exists());
    let again = Command::new(env!("CARGO_BIN_EXE_wagon"))
        .args(args)
        .output()
        .unwrap();
    assert!(again.status.success(), "{}", stderr(&again));
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["thresholds"].as_array().unwrap().len(), 2);
    let _ = fs::remove_dir_all(&out);
}

#[test]
fn ctrl_c_stops_a_curving_run_and_keeps_its_record() {
    let out = scratch("curving");
    interrupted(
        &["curving", "--steady", "2km", "--out", out.to_str().unwrap()],
        || out.exists(),
        Duration::from_millis(1500),
        "interrupted",
    );
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let at = summary["stopped_at_s"].as_f64().unwrap();
    assert!(at > 0.0 && at < 100.0, "{at}");
    let csv = fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert_eq!(
        csv.lines().count() - 1,
        summary["recorded_rows"].as_u64().unwrap() as usize
    );
    let _ = fs::remove_dir_all(&out);
}
