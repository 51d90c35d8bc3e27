//! Profiles: the generated S1002 against the Manchester benchmark file, its
//! flange dimensions, UIC 60 against the benchmark rail, and the importers.

use std::path::Path;

use runtime::wheel_rail::import::{parse_rail, parse_wheel};
use runtime::wheel_rail::{read_rail, read_wheel, s1002, uic60, ProfileFormat};

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(name)
}

/// MBench_S1002_v3.prw (CONTACT examples, Manchester benchmark v3) holds the
/// S1002 with y mirrored; SIMPACK's mirror.y flag in its header undoes it.
#[test]
fn s1002_matches_the_benchmark_file() {
    let generated = s1002();
    let text = std::fs::read_to_string(data("profiles/MBench_S1002_v3.prw")).unwrap();
    let mut max_diff: f64 = 0.0;
    let mut count = 0;
    let mut in_points = false;
    for line in text.lines() {
        let line = line.trim();
        if line == "point.begin" {
            in_points = true;
            continue;
        }
        if line == "point.end" {
            break;
        }
        if !in_points || line.starts_with('!') || line.is_empty() {
            continue;
        }
        let mut f = line.split_whitespace().map(|v| v.parse::<f64>().unwrap());
        let (y_mm, z_mm) = (f.next().unwrap(), f.next().unwrap());
        let s = -y_mm * 1e-3;
        if let Some(p) = generated.sampled.eval(s) {
            max_diff = max_diff.max((p.value - z_mm * 1e-3).abs());
            count += 1;
        }
    }
    assert!(count > 390, "compared {count} points");
    assert!(max_diff < 1e-5, "max difference {} mm", max_diff * 1e3);
    // In fact to the size of the definition's jumps between sections
    // (up to 1.2e-4 mm, smoothed over one 0.1 mm sampling step).
    assert!(max_diff < 2e-7, "max difference {} mm", max_diff * 1e3);
}

/// EN 13715 / UIC 510-2 nominal S1002: flange height 28 mm, flange thickness
/// 32.5 mm at 10 mm above the tread datum.
#[test]
fn s1002_flange_dimensions() {
    let w = s1002();
    assert!(
        (w.flange_height() - 0.028).abs() < 1e-6,
        "{}",
        w.flange_height()
    );
    let t = w.flange_thickness(0.070).unwrap();
    assert!((t - 0.0325).abs() < 1e-6, "flange thickness {t}");
}

/// The imported benchmark wheel (SIMPACK reader, spline resampling) equals
/// the analytical profile and has the same flange dimensions. (The file's
/// data end at s = -69.6 mm on the near-vertical flange back, where the
/// natural spline end condition departs from the arc: compared from -68 mm.)
#[test]
fn imported_prw_wheel_equals_s1002() {
    let w = read_wheel(&data("profiles/MBench_S1002_v3.prw")).unwrap();
    let reference = s1002();
    let mut max_diff: f64 = 0.0;
    let mut s = -0.068;
    while s < 0.060 {
        let a = w.sampled.eval(s).unwrap().value;
        let b = reference.sampled.eval(s).unwrap().value;
        max_diff = max_diff.max((a - b).abs());
        s += 1e-4;
    }
    assert!(max_diff < 1e-6, "max difference {} mm", max_diff * 1e3);
    assert!((w.flange_height() - 0.028).abs() < 1e-5);
    assert!((w.flange_thickness(0.070).unwrap() - 0.0325).abs() < 1e-5);
}

/// The .ban and .prr files of the benchmark are the same rail: the MiniProf
/// axis convention of the reader is right.
#[test]
fn miniprof_and_simpack_rails_agree() {
    let prr = read_rail(&data("profiles/MBench_UIC60_v3.prr")).unwrap();
    let ban = read_rail(&data("profiles/MBench_UIC60_v3.ban")).unwrap();
    let (lo, hi) = (
        prr.sampled.start().max(ban.sampled.start()),
        prr.sampled.end().min(ban.sampled.end()),
    );
    assert!(hi - lo > 0.07);
    let mut u = lo;
    while u < hi {
        let d = prr.sampled.eval(u).unwrap().value - ban.sampled.eval(u).unwrap().value;
        assert!(d.abs() < 1e-6, "at u = {u}: {d}");
        u += 1e-4;
    }
}

/// The UIC 60 head built from its arcs is 72 mm wide 14 mm below the crown
/// (60E1 nominal head width, EN 13674-1).
#[test]
fn uic60_head_width() {
    let r = uic60();
    let depth_14 = |sign: f64| {
        let (mut a, mut b) = (0.0, sign * 0.0371);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if r.sampled.eval(m).unwrap().value > -0.014 {
                a = m;
            } else {
                b = m;
            }
        }
        a
    };
    let width = depth_14(1.0) - depth_14(-1.0);
    assert!((width - 0.072).abs() < 0.1e-3, "width {width}");
}

/// The value-only evaluation (the contact search's coarse scan) is the full
/// evaluation's value to the bit, and both end at the profile's ends.
#[test]
fn value_alone_equals_the_full_evaluation() {
    let r = uic60().sampled;
    let mut u = r.start() - 1e-3;
    while u < r.end() + 1e-3 {
        assert_eq!(r.value(u), r.eval(u).map(|p| p.value), "at u = {u}");
        u += 0.37e-4;
    }
    assert!(r.value(r.start() - 1e-9).is_none() && r.value(r.end() + 1e-9).is_none());
    assert!(r.value(r.end()).is_some());
}

/// EN 15302 reference wheel A (two-column text) has a flange on the negative side.
#[test]
fn two_column_import() {
    let w = read_wheel(&data("en15302/RUIC519A.dat")).unwrap();
    assert!(w.flange_height() > 0.025 && w.flange_height() < 0.036);
    assert!(w.sampled.eval(0.0).unwrap().value.abs() < 0.5e-3);
}

#[test]
fn bad_files_give_clear_errors() {
    let wheel = |t: &str| parse_wheel("t", t, ProfileFormat::TwoColumn).unwrap_err().0;
    let rail = |t: &str| parse_rail("t", t, ProfileFormat::TwoColumn).unwrap_err().0;
    let ramp = |f: &dyn Fn(f64) -> (f64, f64)| {
        (0..=130)
            .map(|i| {
                let (y, z) = f(-70.0 + i as f64);
                format!("{y} {z}\n")
            })
            .collect::<String>()
    };
    assert!(wheel("1 2\n3\n").contains("line 2"));
    assert!(wheel("1 2\n3 x\n").contains("'x' is not a number"));
    assert!(wheel("1 2\n").contains("at least 4"));
    let non_monotonic = "-70 0\n-67 0\n-68 0\n-66 0\n-64 0\n";
    assert!(wheel(non_monotonic).contains("monotonic"));
    let gap = "-70 -10\n-69 -9\n-20 0\n0 0\n60 0\n";
    assert!(wheel(gap).contains("gap"));
    let metres = ramp(&|y| (y * 1e-3, 0.0));
    assert!(rail(&metres).contains("metres"));
    let mirrored = ramp(&|y| (-y, if y < -55.0 { -28.0 } else { 0.0 }));
    assert!(wheel(&mirrored).contains("mirror"));
    let wrong_kind = std::fs::read_to_string(data("profiles/MBench_UIC60_v3.prr")).unwrap();
    let e = parse_wheel("r.prr", &wrong_kind, ProfileFormat::Simpack)
        .unwrap_err()
        .0;
    assert!(e.contains("rail profile"), "{e}");
    let e = read_wheel(Path::new("/nonexistent/w.prw")).unwrap_err().0;
    assert!(e.contains("cannot read"), "{e}");
}

/// UIC 60 from its arcs, inclined 1:40 and placed by its gauge point and
/// top, against the Manchester benchmark's pre-inclined rail
/// (MBench_UIC60_v3.prr, placed with inclination 0): the normal distance
/// between the two surfaces is below 0.01 mm across the head (found:
/// 0.007 mm). This also checks the inclination's direction and the gauge
/// point.
#[test]
fn uic60_inclined_matches_the_benchmark_rail() {
    use runtime::wheel_rail::{ContactGeometry, TrackLayout};
    let benchmark = read_rail(&data("profiles/MBench_UIC60_v3.prr")).unwrap();
    let generated = ContactGeometry::new(&s1002(), &uic60(), TrackLayout::default()).unwrap();
    let upright = TrackLayout {
        inclination: 0.0,
        ..TrackLayout::default()
    };
    let reference = ContactGeometry::new(&s1002(), &benchmark, upright).unwrap();
    let (a, b) = (generated.placed_rail(), reference.placed_rail());
    let (lo, hi) = (a.start().max(b.start()), a.end().min(b.end()));
    assert!(hi - lo > 0.07, "common width {}", hi - lo);
    let mut v = lo;
    while v < hi {
        let (p, q) = (a.eval(v).unwrap(), b.eval(v).unwrap());
        let normal = (p.value - q.value) / (1.0 + p.slope * p.slope).sqrt();
        assert!(
            normal.abs() < 1e-5,
            "v = {} mm: {} mm",
            v * 1e3,
            normal * 1e3
        );
        v += 1e-4;
    }
}
