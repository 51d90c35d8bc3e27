//! Every command refuses each kind of bad value the same way: exit code 2,
//! a message that names the flag, no panic, and no results folder made.

use crate::common::{assert_refused, wagon};

use std::path::PathBuf;

fn scratch() -> PathBuf {
    std::env::temp_dir().join(format!("wagon_bad_input_{}", std::process::id()))
}

/// (command line without `--out`, the flag the message must name). Kinds:
/// no unit, wrong unit, negative, zero, NaN, infinite, huge, empty, a
/// missing file, a folder for a file, an unknown name.
const TABLE: &[(&[&str], &str)] = &[
    (&["hunting", "--speed", "23"], "--speed"),
    (&["hunting", "--speed", "23mm"], "--speed"),
    (&["hunting", "--speed", "0m/s"], "--speed"),
    (&["hunting", "--speed", "NaNm/s"], "--speed"),
    (&["hunting", "--speed", "infm/s"], "--speed"),
    (&["hunting", "--speed", "1e9m/s"], "--speed"),
    (&["hunting", "--speed", ""], "--speed"),
    (&["hunting", "--disturbance", "1m"], "--disturbance"),
    (&["hunting", "--disturbance", "-30mm"], "--disturbance"),
    (&["hunting", "--duration", "0s"], "--duration"),
    (&["hunting", "--duration", "5kg"], "--duration"),
    (&["hunting", "--sample", "0ms"], "--sample"),
    (&["hunting", "--model", "tank"], "--model"),
    (&["hunting", "--params", "no/such/file.toml"], "--params"),
    (&["hunting", "--params", "."], "--params"),
    (
        &["hunting", "--set", "car_body_mass=0kg"],
        "--set car_body_mass=0kg",
    ),
    (
        &["hunting", "--set", "axle_box_friction=-1"],
        "--set axle_box_friction=-1",
    ),
    (
        &["hunting", "--set", "wedge_angle=NaN"],
        "--set wedge_angle=NaN",
    ),
    (
        &["sweep", "--speeds", "a", "--disturbances", "1"],
        "--speeds",
    ),
    (
        &["sweep", "--speeds", "24..19:1", "--disturbances", "1"],
        "--speeds",
    ),
    (
        &["sweep", "--speeds", "19", "--disturbances", ""],
        "--disturbances",
    ),
    (
        &[
            "sweep",
            "--speeds",
            "19",
            "--disturbances",
            "1",
            "--model",
            "tank",
        ],
        "--model",
    ),
    (
        &["sweep", "--speeds", "59..61:1", "--disturbances", "1"],
        "--speeds",
    ),
    (
        &["hunting", "--irregularities", "no/such/track.csv"],
        "--irregularities",
    ),
    (&["hunting", "--irregularities", "."], "--irregularities"),
    (
        &[
            "hunting",
            "--irregularity-spectrum",
            "erri-high",
            "--irregularity-length",
            "10m",
        ],
        "--irregularity-length",
    ),
    (
        &["curving", "--irregularity-spectrum", "smooth"],
        "--irregularity-spectrum",
    ),
    (&["profiles", "--yaw", "1rad"], "--yaw"),
    (&["profiles", "--yaw-per-mm", "20mrad"], "--yaw-per-mm"),
    (&["curving", "--radius", "50m"], "--radius"),
    (&["curving", "--radius", "600"], "--radius"),
    (&["curving", "--cant", "1m"], "--cant"),
    (&["curving", "--transition", "0m"], "--transition"),
    (&["curving", "--steady", "10m"], "--steady"),
    (&["curving", "--speed", "0m/s"], "--speed"),
    (
        &["curving", "--set", "curvature=1mrad/m"],
        "--set curvature",
    ),
    (&["critical-speed", "--rate", "0m/s2"], "--rate"),
    (&["critical-speed", "--rate", "NaNm/s2"], "--rate"),
    (&["critical-speed", "--end-speed", "30m/s"], "--end-speed"),
    (&["critical-speed", "--window", "5s"], "--window"),
    (
        &["critical-speed", "--start-speed", "80m/s"],
        "--start-speed",
    ),
    (&["compare", "--models", "empty,tank"], "--models"),
    (
        &[
            "rig",
            "--direction",
            "vertical",
            "--load",
            "empty",
            "--kc",
            "58mm",
        ],
        "--kc",
    ),
    (
        &[
            "rig",
            "--direction",
            "vertical",
            "--load",
            "empty",
            "--kc",
            "NaNMN/m",
        ],
        "--kc",
    ),
    (
        &["rig", "--direction", "sideways", "--load", "empty"],
        "--direction",
    ),
    (
        &[
            "rig",
            "--direction",
            "vertical",
            "--load",
            "empty",
            "--duration",
            "0.01s",
        ],
        "--duration",
    ),
    (
        &[
            "rig",
            "--direction",
            "lateral",
            "--load",
            "empty",
            "--amplitude",
            "1m",
        ],
        "--amplitude",
    ),
    (&["profiles", "--wheel", "no/such/profile.txt"], "--wheel"),
    (&["profiles", "--rail", "."], "--rail"),
    (&["profiles", "--gauge", "1435"], "--gauge"),
    (&["bogie-test", "warp", "--amplitude", "5mm"], "--amplitude"),
    (
        &["bogie-test", "warp", "--amplitude", "0mrad"],
        "--amplitude",
    ),
    (&["bogie-test", "rotation", "--period", "0.5s"], "--period"),
    (&["bogie-test", "rotation", "--load", "1e9t"], "--load"),
    (
        &["bogie-test", "warp", "--set", "stand_lift=1mm"],
        "stand_lift",
    ),
    (&["bogie-test", "warp", "--model", "tank"], "--model"),
    (&["bogie-test", "twist"], "<TEST>"),
    (&["modes", "--speed", "5"], "--speed"),
    (&["modes", "--speed", "NaNm/s"], "--speed"),
    (&["modes", "--max-frequency", "0Hz"], "--max-frequency"),
    (&["modes", "--load", "-5t"], "--load"),
    (&["modes", "--model", "tank"], "--model"),
    (&["modes", "--params", "no/such/file.toml"], "--params"),
    (
        &["modes", "--set", "car_body_mass=-1kg"],
        "--set car_body_mass=-1kg",
    ),
    (&["stability", "--speeds", "5..1:1"], "--speeds"),
    (&["stability", "--speeds", ""], "--speeds"),
    (&["stability", "--branches", "0"], "--branches"),
    (&["stability", "--neutral-band", "-1"], "--neutral-band"),
    (&["stability", "--neutral-band", "NaN"], "--neutral-band"),
    (
        &["stability", "--max-frequency", "infHz"],
        "--max-frequency",
    ),
    (&["stability", "--model", "."], "--model"),
    (&["critical-speed", "--threshold", "-1mm"], "--threshold"),
    (&["critical-speed", "--cycle-time", "0s"], "--cycle-time"),
    (&["critical-speed", "--disturbance", "5"], "--disturbance"),
    (&["compare", "--models", ""], "--models"),
    (
        &["compare", "--models", "empty,loaded", "--speed", "1e9m/s"],
        "--speed",
    ),
    (&["hunting", "--backend", "quantum"], "--backend"),
    (&["hunting", "--model", "no/such/file.model"], "--model"),
    (&["figures", "--quick", "--docs", "no/such/docs"], "--docs"),
    (
        &["figures", "--bench", "--only", "bench-nope"],
        "--only bench-nope",
    ),
    (
        &[
            "figures",
            "--build-cost",
            "--old",
            "no-such-commit",
            "--docs",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../docs"),
        ],
        "--old no-such-commit",
    ),
];

/// Runs `args` with `--out out` and checks that it is refused naming `flag`.
fn assert_refused_with_out(args: &[&str], out: &str, flag: &str) {
    let mut line = args.to_vec();
    line.extend(["--out", out]);
    assert_refused(&wagon(&line), flag);
}

#[test]
fn each_kind_of_bad_value_is_refused_naming_its_flag() {
    let out = scratch();
    let _ = std::fs::remove_dir_all(&out);
    for (args, flag) in TABLE {
        assert_refused_with_out(args, out.to_str().unwrap(), flag);
        assert!(!out.exists(), "{args:?} made its results folder");
    }
}

#[test]
fn an_unwritable_results_folder_is_refused_naming_out() {
    let blocker = scratch().with_extension("file");
    std::fs::write(&blocker, "a file where a folder should go").unwrap();
    let out = blocker.join("out");
    for args in [
        &["hunting", "--duration", "0.01s"][..],
        &["bogie-test", "rotation", "--period", "1s"][..],
        &[
            "rig",
            "--direction",
            "vertical",
            "--load",
            "empty",
            "--duration",
            "0.2s",
        ][..],
        &["rig-study"][..],
        &["profiles"][..],
        &["modes"][..],
        &[
            "figures",
            "--quick",
            "--docs",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../docs"),
            "--check",
        ][..],
    ] {
        assert_refused_with_out(args, out.to_str().unwrap(), "--out");
    }
    let _ = std::fs::remove_file(&blocker);
}

#[test]
fn a_report_of_a_folder_that_is_no_run_is_refused_saying_what_to_give() {
    let dir = scratch().with_extension("report");
    let _ = std::fs::remove_dir_all(&dir);
    let path = dir.to_str().unwrap();
    assert_refused(&wagon(&["report", path]), "not a folder");
    std::fs::create_dir_all(&dir).unwrap();
    assert_refused(
        &wagon(&["report", path]),
        "give the results folder of a run",
    );
    std::fs::write(dir.join("summary.json"), "{ not json").unwrap();
    assert_refused(&wagon(&["report", path]), "not a run summary");
    assert!(!dir.join("report.html").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
