//! `wagon hunting`, `wagon sweep` and `wagon critical-speed` run as a
//! program on short cases: the results folders, a sweep's resumption,
//! shards and their merge, and clear refusals of bad input.

use crate::common::{assert_ok, assert_refused, read_json, stderr, wagon};

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wagon_hunting_cli_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn case_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(dir.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files
}

/// A two-case sweep of 0.3 s cases into `out`, with extra arguments.
fn tiny_sweep(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        "--speeds",
        "22..23:1",
        "--disturbances",
        "5",
        "--duration",
        "0.3s",
        "--jobs",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    wagon(&args)
}

#[test]
fn a_sweep_resumes_refuses_other_settings_and_its_shards_merge_to_the_same_table() {
    let full = scratch("full");
    assert_ok(&tiny_sweep(&full, &[]));
    let files = case_files(&full);
    assert_eq!(files.len(), 2);
    let table = fs::read_to_string(full.join("bifurcation.csv")).unwrap();
    assert_eq!(table.lines().count(), 3, "{table}");
    let summary: serde_json::Value = read_json(&full.join("summary.json"));
    assert_eq!(summary["cases"], 2);
    assert_eq!(summary["thresholds"].as_array().unwrap().len(), 2);
    assert_eq!(
        &fs::read(full.join("bifurcation.png")).unwrap()[1..4],
        b"PNG"
    );

    // Resume: only the deleted case runs again; the other file is untouched
    // (it holds its run's wall time, so a rerun would change it).
    let kept = fs::read(&files[1]).unwrap();
    fs::remove_file(&files[0]).unwrap();
    let again = tiny_sweep(&full, &[]);
    assert_ok(&again);
    assert!(
        stderr(&again).contains("ran 1 case(s)"),
        "{}",
        stderr(&again)
    );
    assert_eq!(fs::read(&files[1]).unwrap(), kept);
    assert_eq!(case_files(&full), files);

    // Another duration in the same folder is refused, nothing is run.
    let other = wagon(&[
        "sweep",
        "--speeds",
        "22..23:1",
        "--disturbances",
        "5",
        "--duration",
        "0.4s",
        "--out",
        full.to_str().unwrap(),
    ]);
    assert_refused(
        &other,
        "holds a sweep with other settings (duration 0.3 s there, 0.4 s asked)",
    );
    assert_eq!(case_files(&full), files);

    // Two shards, one case each, merged: the same table as the full sweep.
    let (shard0, shard1, merged) = (scratch("shard0"), scratch("shard1"), scratch("merged"));
    assert_ok(&tiny_sweep(&shard0, &["--shard", "0/2"]));
    assert_ok(&tiny_sweep(&shard1, &["--shard", "1/2"]));
    assert_eq!(case_files(&shard0).len(), 1);
    assert_eq!(case_files(&shard1).len(), 1);
    assert!(!shard0.join("bifurcation.csv").exists());
    let partial = wagon(&[
        "sweep",
        "--merge",
        shard0.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert!(
        stderr(&partial).contains("the shards lack 1 case(s)"),
        "{}",
        stderr(&partial)
    );
    let merge = wagon(&[
        "sweep",
        "--merge",
        shard0.to_str().unwrap(),
        shard1.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_ok(&merge);
    assert_eq!(
        fs::read_to_string(merged.join("bifurcation.csv")).unwrap(),
        table
    );

    // Shards of another sweep do not merge with these (shard 1/2 of a
    // one-case sweep has no case to run).
    let foreign = scratch("foreign");
    assert_ok(&wagon(&[
        "sweep",
        "--speeds",
        "20",
        "--disturbances",
        "5",
        "--duration",
        "0.3s",
        "--shard",
        "1/2",
        "--out",
        foreign.to_str().unwrap(),
    ]));
    let mixed = wagon(&[
        "sweep",
        "--merge",
        shard0.to_str().unwrap(),
        foreign.to_str().unwrap(),
        "--out",
        scratch("mixed").to_str().unwrap(),
    ]);
    assert_refused(&mixed, "hold different sweeps");
    for dir in [full, shard0, shard1, merged, foreign, scratch("mixed")] {
        fs::remove_dir_all(dir).ok();
    }
}

#[test]
fn bad_inputs_are_refused_with_a_message() {
    let out = scratch("bad");
    let out_s = out.to_str().unwrap();
    // Each command line (without --out) and a part of the message it must give.
    let refused: &[(&[&str], &str)] = &[
        (
            &["sweep", "--speeds", "24..19:1"],
            "write the smaller first (19..24:1)",
        ),
        (&["sweep", "--shard", "3/2"], "write i/N with 0 <= i < N"),
        (&["sweep", "--disturbances", "1..30:1"], "within +-20 mm"),
        (
            &["sweep", "--merge", "/nonexistent/shard"],
            "is not a sweep folder",
        ),
        (&["sweep", "--jobs", "0"], "--jobs"),
        (
            &["hunting", "--model", "tank-wagon"],
            "unknown model 'tank-wagon'",
        ),
        (&["hunting", "--sample", "2.5ms"], "multiple of 1 ms"),
        (&["hunting", "--speed", "0.5m/s"], "at least 1 m/s"),
        // A negative disturbance is a value, not an option.
        (&["hunting", "--disturbance", "-25mm"], "within +-20 mm"),
        (
            &["hunting", "--speed", "1e9m/s"],
            "--speed: parameter `speed` = 1000000000 (m/s) lies outside its range [0 m/s, 60 m/s]",
        ),
        (
            &["critical-speed", "--start-speed", "80m/s"],
            "lies outside its range [0 m/s, 60 m/s]",
        ),
        (
            &["compare", "--models", "empty,loaded", "--speed", "70m/s"],
            "lies outside its range [0 m/s, 60 m/s]",
        ),
        (
            &["critical-speed", "--end-speed", "30m/s"],
            "below the start speed",
        ),
        (
            &["hunting", "--set", "bowl_friction=0.3"],
            "the model has no parameter bowl_friction; it has car_body_mass",
        ),
        (
            &["hunting", "--set", "pedestal_clearance_x=2"],
            "2 has no unit; give it in m",
        ),
        (
            &["hunting", "--set", "speed=3m/s"],
            "speed is set by the case",
        ),
        (
            &["hunting", "--set", "axle_box_friction"],
            "expected NAME=VALUE",
        ),
        (
            &["sweep", "--set", "pedestal_clearance_y=5"],
            "5 has no unit; give it in m",
        ),
        (
            &["critical-speed", "--set", "bowl_friction=0.3"],
            "the model has no parameter bowl_friction",
        ),
        (
            &["compare", "--models", "empty,loaded", "--set", "speed=3m/s"],
            "speed is set by the case",
        ),
    ];
    for (args, expected) in refused {
        let mut line = args.to_vec();
        line.extend(["--out", out_s]);
        assert_refused(&wagon(&line), expected);
    }
    // Nothing was started: no folder for the refused runs (the bad-input
    // checks come before any output).
    assert!(!out.exists());
    fs::remove_dir_all(&out).ok();
}

#[test]
fn a_short_hunting_case_writes_every_body_the_forces_and_plots() {
    let dir = scratch("hunting");
    let out = wagon(&[
        "hunting",
        "--duration",
        "0.3s",
        "--sample",
        "10ms",
        "--set",
        "pedestal_clearance_y=4mm",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let csv = fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // 0 .. 0.3 s every 10 ms.
    assert_eq!(rows.len(), 31);
    let coordinates = header
        .iter()
        .filter(|h| h.ends_with("[m]") || h.ends_with("[rad]"))
        .filter(|h| !h.starts_with("lead_lateral") && !h.contains("warp_angle"))
        .filter(|h| !h.contains("track_lateral") && !h.contains("bogie_rotation"))
        .filter(|h| !h.contains("attack_angle"))
        .count();
    // 19 bodies x 6 coordinates (reference-wagon.md section 1).
    assert_eq!(coordinates, 114, "{header:?}");
    // The test stand's outputs (zero on the rails) are left out.
    assert!(!header.iter().any(|h| h.contains(".stand.")), "{header:?}");
    let column = |name: &str| {
        let i = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        rows.iter().map(move |r| r[i])
    };
    for wedge in ["left_front", "right_rear"] {
        for force in ["column_fx", "column_fz", "slope_fz"] {
            column(&format!("rear.wedge_{wedge}.{force} [N]")).count();
        }
    }
    // At the start (settled, before the irregularity) the four wheelsets
    // carry the wagon's weight: 12.4 t + 2 bogies of 4738.6 kg (Table 2.1).
    let mass = 12_400.0 + 2.0 * (2.0 * 1500.0 + 2.0 * 526.3 + 596.0 + 4.0 * 21.6);
    let weight = mass * 9.81;
    let load: f64 = ["front", "rear"]
        .iter()
        .flat_map(|b| ["front", "rear"].map(|w| format!("{b}.axle_load_{w} [N]")))
        .map(|name| column(&name).next().unwrap())
        .sum();
    assert!(
        (load - weight).abs() < 1e-3 * weight,
        "{load} N vs {weight} N"
    );
    assert!(column("front.rail_force_y_front [N]").any(|f| f.abs() > 100.0));
    // The leading wheelset's output is its body's state.
    assert!(column("lead_lateral [m]")
        .zip(column("front.wheelset_front.y [m]"))
        .all(|(a, b)| a == b));

    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    assert_eq!(summary["case"]["speed_m_per_s"], 23.0);
    for key in [
        "amplitude_m",
        "peak_lateral_velocity_m_per_s",
        "flange_contact_share",
        "wall_time_s",
        "real_time_factor",
    ] {
        assert!(summary[key].as_f64().unwrap().is_finite(), "{key}");
    }
    assert!(summary["hunting"].is_boolean());
    // The run's parameters, `--set` included, and the motions that explain it.
    let parameter = |name: &str| {
        summary["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("no parameter {name}"))["value"]
            .as_f64()
            .unwrap()
    };
    assert_eq!(parameter("pedestal_clearance_y"), 4e-3);
    assert_eq!(parameter("speed"), 23.0);
    let motions = summary["motions"].as_array().unwrap();
    assert!(motions.iter().any(|m| m["motion"] == "leading bogie warp"));
    assert!(motions
        .iter()
        .all(|m| m["amplitude"].as_f64().unwrap() >= 0.0));
    assert!(summary["solver"]["steps"].as_u64().unwrap() > 0);
    for png in [
        "phase_plane.png",
        "lateral_displacement.png",
        "lateral_displacement_end.png",
        "wheel_rail_lateral_force.png",
    ] {
        assert_eq!(&fs::read(dir.join(png)).unwrap()[1..4], b"PNG", "{png}");
        let svg = fs::read_to_string(dir.join(png).with_extension("svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("<polyline"), "{png}");
    }
    // The report: every plot inline, the summary's figures in its tables.
    let report = fs::read_to_string(dir.join("report.html")).unwrap();
    assert_eq!(report.matches("<figure class=\"plot\"><svg").count(), 4);
    assert!(report.contains("<td>pedestal_clearance_y</td><td>m</td><td class=\"n\">0.004</td>"));
    assert!(report.contains("<h2 id=\"solver\">solver</h2>"));
    fs::remove_dir_all(&dir).ok();
}

/// The value of parameter `name` in a run's summary.json.
fn summary_parameter(dir: &Path, name: &str) -> f64 {
    let summary: serde_json::Value = read_json(&dir.join("summary.json"));
    summary["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("no parameter {name} in {summary}"))["value"]
        .as_f64()
        .unwrap()
}

#[test]
fn variants_and_parameter_files_run_and_bad_files_are_refused_before_the_run() {
    // A variant by name and the same file by path: the file's values run.
    let by_name = scratch("variant_by_name");
    let short = ["--duration", "0.05s"];
    let mut args = vec![
        "hunting",
        "--model",
        "wedge-37.5",
        "--out",
        by_name.to_str().unwrap(),
    ];
    args.extend_from_slice(&short);
    assert_ok(&wagon(&args));
    assert!((summary_parameter(&by_name, "wedge_angle") - 37.5f64.to_radians()).abs() < 1e-12);
    let by_file = scratch("variant_by_file");
    let loaded = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/variants/loaded.toml"
    );
    let mut args = vec![
        "hunting",
        "--params",
        loaded,
        "--out",
        by_file.to_str().unwrap(),
    ];
    args.extend_from_slice(&short);
    assert_ok(&wagon(&args));
    assert_eq!(summary_parameter(&by_file, "car_body_mass"), 70_400.0);

    // Bad files: refused with the file, the key and what is allowed; no
    // results folder is made.
    let dir = scratch("bad_params");
    fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("[params]\nwedge_angle = \"70 deg\"\n", "[params] wedge_angle = \"70 deg\" lies outside the range the model allows, [30 deg, 60 deg]"),
        ("[params]\nwedge_angel = \"40 deg\"\n", "[params] wedge_angel: the model has no such parameter; it has"),
        ("[params]\nside_bearing_clearance = \"4 kN\"\n", "[params] side_bearing_clearance = \"4 kN\": 4 kN is not in units of m"),
        ("[params]\nspeed = \"20 m/s\"\n", "[params] speed: is set by the case (--speed, --disturbance"),
        ("model = \"constant-contact\"\n[params]\n", "written for model `constant-contact`, but the run's model is `empty`; add `--model constant-contact`"),
        ("[params\n", "not a valid TOML file"),
    ];
    for (k, (text, expected)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad{k}.toml"));
        fs::write(&file, text).unwrap();
        let out_dir = dir.join(format!("out{k}"));
        let out = wagon(&[
            "hunting",
            "--params",
            file.to_str().unwrap(),
            "--duration",
            "0.05s",
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_refused(&out, expected);
        assert!(
            stderr(&out).contains(&format!("bad{k}.toml")),
            "{}",
            stderr(&out)
        );
        assert!(
            !out_dir.exists(),
            "a refused run wrote {}",
            out_dir.display()
        );
    }
    let missing = wagon(&[
        "hunting",
        "--params",
        "no/such/file.toml",
        "--duration",
        "0.05s",
    ]);
    assert_refused(&missing, "cannot read the parameter file no/such/file.toml");
    // --set is checked against the declared ranges too.
    let out = wagon(&[
        "hunting",
        "--set",
        "wedge_angle=70deg",
        "--duration",
        "0.05s",
        "--out",
        dir.join("set").to_str().unwrap(),
    ]);
    assert_refused(&out, "--set wedge_angle=70deg: parameter `wedge_angle`");
    assert_refused(&out, "lies outside its range [30 deg, 60 deg]");
    for d in [by_name, by_file, dir] {
        fs::remove_dir_all(d).ok();
    }
}
