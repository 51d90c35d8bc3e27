//! A sweep killed with SIGKILL again and again, and resumed each time,
//! ends with every case computed exactly once (a case file, once written,
//! never changes: each holds its run's wall time, so a second run would
//! show) and the same table as an uninterrupted sweep; the same for two
//! shards killed and resumed, then merged.

use crate::common::{assert_ok, sweep_case_files, wagon};

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wagon_sweep_kill_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

/// Four 0.3 s cases, one at a time (so that each run gets killed in the
/// middle of a case, whatever the machine's speed).
fn sweep_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = [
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
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// A small deterministic sequence of delays, 0..max ms.
fn delays(seed: u64, max: u64) -> impl Iterator<Item = Duration> {
    let mut x = seed;
    std::iter::repeat_with(move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        Duration::from_millis(x % max)
    })
}

/// Runs the sweep, killing it (SIGKILL) a random moment after each new
/// case file appears, until a run finishes by itself. Checks after each
/// kill that no finished case was written again. Returns the kills.
fn run_with_kills(args: &[String], dir: &Path, seed: u64) -> usize {
    let mut seen: BTreeMap<String, Vec<u8>> = BTreeMap::new();
    let mut kills = 0;
    let mut delay = delays(seed, 250);
    for _round in 0..20 {
        let before = sweep_case_files(dir).len();
        let mut child = Command::new(env!("CARGO_BIN_EXE_wagon"))
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the wagon binary runs");
        let started = Instant::now();
        let finished = loop {
            if let Some(status) = child.try_wait().unwrap() {
                break Some(status);
            }
            if sweep_case_files(dir).len() > before {
                std::thread::sleep(delay.next().unwrap());
                break None;
            }
            assert!(
                started.elapsed() < Duration::from_secs(120),
                "the sweep hangs"
            );
            std::thread::sleep(Duration::from_millis(10));
        };
        let status = match finished {
            Some(status) => Some(status),
            None => {
                child.kill().unwrap();
                child.wait().unwrap();
                kills += 1;
                None
            }
        };
        for (name, text) in sweep_case_files(dir) {
            if let Some(old) = seen.get(&name) {
                assert_eq!(old, &text, "{name} was computed again after a kill");
            }
            seen.insert(name, text);
        }
        if let Some(status) = status {
            assert!(status.success(), "the resumed sweep failed");
            return kills;
        }
    }
    panic!("the sweep did not finish in 20 runs");
}

#[test]
fn a_sweep_killed_and_resumed_computes_each_case_once_and_matches_an_uninterrupted_one() {
    let reference = scratch("reference");
    let args: Vec<String> = sweep_args(&reference, &[]);
    assert_ok(&wagon(&args.iter().map(String::as_str).collect::<Vec<_>>()));
    let table = fs::read_to_string(reference.join("bifurcation.csv")).unwrap();
    assert_eq!(table.lines().count(), 5, "{table}");

    let killed = scratch("killed");
    let kills = run_with_kills(&sweep_args(&killed, &[]), &killed, 0x9e3779b97f4a7c15);
    assert!(kills >= 2, "only {kills} kills");
    assert_eq!(sweep_case_files(&killed).len(), 4);
    assert_eq!(
        fs::read_to_string(killed.join("bifurcation.csv")).unwrap(),
        table
    );
    // No temporary file of a killed writer is left behind.
    let stray: Vec<_> = fs::read_dir(killed.join("cases"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");

    // Shards killed and resumed, then merged: the same table.
    let (s0, s1, merged) = (scratch("s0"), scratch("s1"), scratch("merged"));
    let k0 = run_with_kills(&sweep_args(&s0, &["--shard", "0/2"]), &s0, 12345);
    let k1 = run_with_kills(&sweep_args(&s1, &["--shard", "1/2"]), &s1, 67890);
    assert!(k0 + k1 >= 2, "only {} kills", k0 + k1);
    let merge = wagon(&[
        "sweep",
        "--merge",
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_ok(&merge);
    assert_eq!(
        fs::read_to_string(merged.join("bifurcation.csv")).unwrap(),
        table
    );
    for dir in [reference, killed, s0, s1, merged] {
        let _ = fs::remove_dir_all(dir);
    }
}
