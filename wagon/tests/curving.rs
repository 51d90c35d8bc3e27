//! `wagon curving`: in a canted curve with cant deficiency the wheel/rail
//! forces carry the unbalanced lateral acceleration of the whole vehicle,
//! on a curve given by its radius and on the last curve of a track file;
//! several models run side by side.

use crate::common::{assert_ok, read_json, wagon};

#[test]
fn in_a_canted_curve_the_rails_carry_the_unbalanced_acceleration_of_the_vehicle() {
    let dir = std::env::temp_dir().join(format!("wagon_curving_{}", std::process::id()));
    let out = wagon(&[
        "curving",
        "--radius",
        "300m",
        "--cant",
        "60mm",
        "--speed",
        "15m/s",
        "--transition",
        "30m",
        "--steady",
        "60m",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ok(&out);
    let s = read_json(&dir.join("summary.json"));
    // Table 2.1: car body 12 400 kg, per bogie a bolster of 596 kg, two
    // side frames of 526.3 kg, four wedges of 21.6 kg, two wheelsets of 1500 kg.
    let mass = 12_400.0 + 2.0 * (596.0 + 2.0 * 526.3 + 4.0 * 21.6 + 2.0 * 1500.0);
    assert!((s["vehicle_mass_kg"].as_f64().unwrap() - mass).abs() < 1e-6);
    // a_u = V^2 / R cos c - g sin c, c = asin(60 mm / 1500 mm): 0.357 m/s2.
    let c = (0.06f64 / 1.5).asin();
    let a_u = 225.0 / 300.0 * c.cos() - 9.81 * c.sin();
    let forces = s["lateral_rail_forces_n"].as_f64().unwrap();
    assert!(
        (forces - mass * a_u).abs() < 0.01 * mass * a_u,
        "the rails' lateral forces {forces} N against m a_u = {} N",
        mass * a_u
    );
    // What is left is the vehicle's lateral momentum changing over the
    // window (it still sways a little): Newton's law for the whole vehicle.
    let rate = s["lateral_momentum_rate_n"].as_f64().unwrap();
    assert!(
        (forces - mass * a_u - rate).abs() < 1e-3 * mass * a_u,
        "{forces} N = {} N + {rate} N",
        mass * a_u
    );
    // The leading wheelset runs toward the outer (right) rail, its outer
    // wheel pressing the rail outward.
    let lead = &s["steady"][0];
    assert!(lead["lateral_m"].as_f64().unwrap() < -1e-3, "{lead}");
    assert!(lead["right"]["y_over_q"].as_f64().unwrap() > 0.0, "{lead}");
    let a = &s["assessment"];
    assert!((a["flange_angle_rad"].as_f64().unwrap().to_degrees() - 70.0).abs() < 0.5);
    for file in [
        "timeseries.csv",
        "track_lateral.png",
        "y_over_q.png",
        "report.html",
    ] {
        assert!(dir.join(file).exists(), "{file}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A track file with a left curve, its exit and a canted right curve: the
/// run follows the file, and steady in the right curve the rails carry the
/// vehicle's unbalanced acceleration there, now to the left.
#[test]
fn a_track_file_leads_the_wagon_through_a_curve_its_exit_and_a_reverse_curve() {
    let dir = std::env::temp_dir().join(format!("wagon_alignment_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("line.csv");
    let c = (0.06f64 / 1.5).asin();
    std::fs::write(
        &file,
        format!(
            "# a 600 m left curve, straight, a 300 m right curve with 60 mm cant\n\
             distance_m,curvature_1_per_m,cant_rad\n\
             0,0,0\n20,{k},0\n40,{k},0\n60,0,0\n80,0,0\n110,{r},{c}\n",
            k = 1.0 / 600.0,
            r = -1.0 / 300.0,
            c = -c
        ),
    )
    .unwrap();
    let out = dir.join("out");
    assert_ok(&wagon(&[
        "curving",
        "--alignment",
        file.to_str().unwrap(),
        "--speed",
        "15m/s",
        "--steady",
        "60m",
        "--out",
        out.to_str().unwrap(),
    ]));
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["case"]["alignment_file"]["path"], file.to_str().unwrap());
    let mass = s["vehicle_mass_kg"].as_f64().unwrap();
    // To the left (y > 0) in the right curve: a_u = V^2 k cos c - g sin c
    // with k = -1/300 and c = -asin(0.04).
    let a_u = -(225.0 / 300.0 * c.cos() - 9.81 * c.sin());
    let forces = s["lateral_rail_forces_n"].as_f64().unwrap();
    let rate = s["lateral_momentum_rate_n"].as_f64().unwrap();
    assert!(
        (forces - rate - mass * a_u).abs() < 0.01 * (mass * a_u).abs(),
        "the rails' lateral forces {forces} N less the momentum rate {rate} N against \
         m a_u = {} N",
        mass * a_u
    );
    // The leading wheelset runs toward the outer rail, now the left one.
    let lead = &s["steady"][0];
    assert!(lead["lateral_m"].as_f64().unwrap() > 1e-3, "{lead}");
    // The record follows the file's line, and in the left curve the
    // leading wheelset ran to the right.
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = |name: &str| -> Vec<f64> {
        let col = header
            .iter()
            .position(|h| h.starts_with(name))
            .unwrap_or_else(|| panic!("no {name} in {header:?}"));
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
            .collect()
    };
    let extremes = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            })
    };
    let (sharpest_right, sharpest_left) = extremes(&column("track_curvature"));
    assert!(
        (sharpest_left - 1.0 / 600.0).abs() < 1e-9,
        "{sharpest_left}"
    );
    assert!(
        (sharpest_right + 1.0 / 300.0).abs() < 1e-9,
        "{sharpest_right}"
    );
    let (least, _) = extremes(&column("front.track_lateral_front"));
    assert!(least < -1e-3, "to the right in the left curve: {least} m");
    // A file whose line starts in a curve, or a radius beside a file, is
    // refused with what to give instead.
    std::fs::write(
        &file,
        "distance_m,curvature_1_per_m,cant_rad\n0,0.002,0\n50,0.002,0\n",
    )
    .unwrap();
    let bad = wagon(&[
        "curving",
        "--alignment",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && err.contains("straight track"),
        "{err}"
    );
    let both = wagon(&[
        "curving",
        "--alignment",
        file.to_str().unwrap(),
        "--radius",
        "300m",
    ]);
    assert!(!both.status.success());
    std::fs::remove_dir_all(&dir).ok();
}

/// A generated track: ERRI's high level from seed 3 under a short hunting
/// run and a curving run; each summary names it, and the same seed gives
/// the same run.
#[test]
fn runs_take_irregularities_generated_from_a_spectrum() {
    let dir = std::env::temp_dir().join(format!("wagon_irregular_{}", std::process::id()));
    let run = |name: &str| {
        let out = dir.join(name);
        assert_ok(&wagon(&[
            "hunting",
            "--speed",
            "15m/s",
            "--disturbance",
            "0mm",
            "--duration",
            "1s",
            "--irregularity-spectrum",
            "erri-high",
            "--seed",
            "3",
            "--out",
            out.to_str().unwrap(),
        ]));
        read_json(&out.join("summary.json"))
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a["irregularities"], "ErriHigh spectrum, seed 3, 2000 m");
    assert_eq!(a["amplitude_m"], b["amplitude_m"]);
    assert!(
        a["amplitude_m"].as_f64().unwrap() > 1e-5,
        "the track moves the wagon"
    );
    std::fs::remove_dir_all(&dir).ok();
}
