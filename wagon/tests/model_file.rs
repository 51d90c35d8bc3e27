//! A wagon from a model file, run without a rebuild on the JIT or the
//! interpreter: the shipped baseline's file responds as the compiled
//! baseline does on either, the command line runs it on each backend, and
//! a mistake in a copied file is reported as rustc reports one (file, line,
//! column, the line, a caret) with exit 2, and a sweep of the file runs in
//! shards that merge into the whole sweep.

use crate::common::{assert_ok, assert_refused, read_json, wagon};
use runtime::solver::{Park, Recorder};
use runtime::System;
use studies::vehicle::{vehicle, vehicle_on, Backend, HuntingVehicle};

/// The baseline's file, from the test's working directory (the crate's).
const BASELINE: &str = "../models/wagon.model";

fn state_index(sys: &dyn System, name: &str) -> usize {
    (0..sys.n_states())
        .find(|&i| sys.state_name(i) == name)
        .unwrap_or_else(|| panic!("no state {name}"))
}

/// Settled at 23 m/s for 0.05 s, the leading wheelset pushed 5 mm aside,
/// run to 0.15 s: the state at the end.
fn pushed(w: &mut dyn HuntingVehicle) -> Vec<f64> {
    w.set_speed(23.0);
    let (mut y, _) = w.settle(0.05).expect("settles");
    y[state_index(w, "front.wheelset_front.y")] += 5e-3;
    Park::new(w.solver_options())
        .integrate(w, 0.05, 0.15, &mut y, &mut Recorder::none())
        .expect("runs");
    y
}

#[test]
fn the_baseline_file_on_either_backend_responds_as_the_compiled_baseline() {
    studies::vehicle::install(vehicles::REGISTRY);
    let mut compiled = vehicle("empty").unwrap().build().unwrap();
    let b = pushed(compiled.as_mut());
    let i = state_index(compiled.as_ref(), "front.wheelset_front.y");
    assert!((b[i] - 5e-3).abs() > 1e-4, "the wheelset moved: {} m", b[i]);
    for backend in [Backend::Jit, Backend::Interpreter] {
        let file = vehicle_on(BASELINE, Some(backend)).expect("the baseline file reads");
        assert_eq!(file.backend(), backend.name());
        let mut run_time = file.build().expect("builds");
        assert_eq!(run_time.n_states(), compiled.n_states());
        assert_eq!(run_time.parameters(), compiled.parameters());
        let a = pushed(run_time.as_mut());
        // The programs are the same; the generated code's rustc may reorder
        // nothing but fuses no operations either, so the runs agree to
        // round-off, which 0.1 s of stick-slip leaves far below the
        // solver's 1 um.
        assert!(
            (a[i] - b[i]).abs() < 1e-6,
            "{backend:?}: {} vs {} m",
            a[i],
            b[i]
        );
    }
}

#[test]
fn the_command_line_runs_a_model_file_on_each_backend() {
    studies::vehicle::install(vehicles::REGISTRY);
    let base = std::env::temp_dir().join(format!("model-file-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let mut amplitudes = Vec::new();
    for (model, backend) in [
        (BASELINE, "jit"),
        (BASELINE, "interpreter"),
        ("empty", "compiled"),
        ("empty", "jit"),
    ] {
        let out = base.join(format!("{}-{backend}", model.len()));
        let run = wagon(&[
            "hunting",
            "--model-file",
            model,
            "--backend",
            backend,
            "--duration",
            "0.3s",
            "--set",
            "side_bearing_clearance=3mm",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_ok(&run);
        let summary = read_json(&out.join("summary.json"));
        assert_eq!(summary["model"], model, "{summary}");
        assert_eq!(summary["backend"], backend, "{summary}");
        let amplitude = summary["amplitude_m"].as_f64().expect("an amplitude");
        amplitudes.push((backend, amplitude));
    }
    let (_, reference) = amplitudes[0];
    for (backend, a) in &amplitudes {
        assert!(
            (a - reference).abs() < 1e-6,
            "{backend}: {a} m against {reference} m"
        );
    }
    // A model file has no generated code.
    let out = base.join("refused");
    let run = wagon(&[
        "hunting",
        "--model",
        BASELINE,
        "--backend",
        "compiled",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(&run, "has no generated code");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_mistake_in_a_model_file_is_shown_where_it_is() {
    studies::vehicle::install(vehicles::REGISTRY);
    let dir = std::env::temp_dir().join(format!("model-file-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("library")).unwrap();
    std::fs::copy(
        "../models/library/friction_wedge.model",
        dir.join("library/friction_wedge.model"),
    )
    .unwrap();
    let text = std::fs::read_to_string(BASELINE).unwrap();
    // A contact stiffness written as a length, on its own line.
    let bad = text.replacen(
        "preset: side_bearing, clearance: side_bearing_clearance,",
        "preset: side_bearing, kc: 1.5 mm, clearance: side_bearing_clearance,",
        1,
    );
    assert_ne!(bad, text);
    let line = bad.lines().position(|l| l.contains("kc: 1.5 mm")).unwrap() + 1;
    let path = dir.join("bad.model");
    std::fs::write(&path, bad).unwrap();
    let out = dir.join("out");
    let run = wagon(&[
        "hunting",
        "--model",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(&run, "expected a stiffness");
    let e = crate::common::stderr(&run);
    assert!(e.contains(&format!("bad.model:{line}:")), "{e}");
    assert!(e.contains("kc: 1.5 mm") && e.contains('^'), "{e}");
    assert!(!out.exists(), "nothing is written");
    let shown = e.replace(dir.to_str().unwrap(), "DIR");
    let shown = shown.replace(&format!("{line}"), "LINE");
    insta::assert_snapshot!("kc_written_as_a_length", shown);

    // A file that is not a wagon says what it lacks.
    let tiny = dir.join("tiny.model");
    std::fs::write(&tiny, "body b { mass: 1 kg, inertia: (1, 1, 1) kg m2 }").unwrap();
    let run = wagon(&[
        "hunting",
        "--model",
        tiny.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(&run, "has no parameter `speed`");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A cluster sweep ships the model file, not a binary: the file's sweep cut
/// into two shards and merged gives the table of the same sweep run whole.
#[test]
fn a_model_file_sweep_in_shards_merges_into_the_whole_sweep() {
    studies::vehicle::install(vehicles::REGISTRY);
    let base = std::env::temp_dir().join(format!("model-file-shards-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let dir = |name: &str| base.join(name).to_str().unwrap().to_string();
    let sweep = |out: &str, shard: &str| {
        let run = wagon(&[
            "sweep",
            "--model",
            BASELINE,
            "--speeds",
            "22",
            "--disturbances",
            "4..5:1",
            "--duration",
            "0.3s",
            "--shard",
            shard,
            "--out",
            out,
        ]);
        assert_ok(&run);
    };
    sweep(&dir("whole"), "0/1");
    sweep(&dir("s0"), "0/2");
    sweep(&dir("s1"), "1/2");
    let merge = wagon(&[
        "sweep",
        "--merge",
        &dir("s0"),
        &dir("s1"),
        "--out",
        &dir("merged"),
    ]);
    assert_ok(&merge);
    let table =
        |name: &str| std::fs::read_to_string(base.join(name).join("bifurcation.csv")).unwrap();
    assert_eq!(table("merged"), table("whole"));
    assert_eq!(table("whole").lines().count(), 3, "a header and two cases");
    let summary = read_json(&base.join("merged").join("summary.json"));
    assert!(summary.to_string().contains("wagon.model"), "{summary}");
    let _ = std::fs::remove_dir_all(&base);
}
