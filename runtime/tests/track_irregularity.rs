//! Track irregularities: a file and its mistakes, the rails' offsets from
//! the four components, the ERRI spectrum's variance in a generated track,
//! and a registered table met by the wheel/rail law as the half-sine is.

use model_core::laws::LawKind;
use runtime::laws::{evaluate, lateral_irregularity};
use runtime::track::irregularity::{register, Sample, CSV_HEADER};
use runtime::track::{Irregularity, Spectrum};

use crate::wheel_rail_law;
use wheel_rail_law::call;

#[test]
fn a_file_gives_each_rail_its_offsets() {
    let text = format!("# two samples\n{CSV_HEADER}\n0,0,0,0,0\n10,0.004,0.002,0.001,0.006\n");
    let t = Irregularity::from_csv(&text).unwrap();
    let [left, right] = t.rails(5.0);
    // Half-way: alignment 2 mm, level 1 mm, cross level 0.5 mm, gauge 3 mm.
    assert!((left.lateral - (0.002 + 0.0015)).abs() < 1e-15);
    assert!((right.lateral - (0.002 - 0.0015)).abs() < 1e-15);
    assert!((left.vertical - (0.001 + 0.00025)).abs() < 1e-15);
    assert!((right.vertical - (0.001 - 0.00025)).abs() < 1e-15);
    // Off the table the track is on its design place.
    assert_eq!(t.at(11.0).alignment, 0.0);
    for (bad, says) in [
        ("distance_m,alignment_m\n0,0\n", "header"),
        (&format!("{CSV_HEADER}\n0,0,0,0,0\n"), "two samples"),
        (&format!("{CSV_HEADER}\n0,0,0,0,0\n0,0,0,0,0\n"), "increase"),
        (&format!("{CSV_HEADER}\n0,0,0,0,0\n1,4,0,0,0\n"), "50 mm"),
        (&format!("{CSV_HEADER}\n0,0,0,0,0\n1,x,0,0,0\n"), "line 3"),
    ] {
        let e = Irregularity::from_csv(bad).unwrap_err();
        assert!(e.0.contains(says), "{bad:?}: {e}");
    }
}

/// The four generated components have the variance of their spectra over
/// the band they cover, the integral of S computed here by Simpson's
/// rule on a fine grid; the same seed gives the same track.
#[test]
fn a_generated_track_has_the_spectrum_s_variance() {
    let band = [3.0, 100.0];
    for spectrum in [Spectrum::ErriLow, Spectrum::ErriHigh] {
        let t = Irregularity::from_spectrum(spectrum, 20_000.0, 0.5, band, 7).unwrap();
        let (lo, hi) = (
            std::f64::consts::TAU / band[1],
            std::f64::consts::TAU / band[0],
        );
        let n = 20_000;
        let h = (hi - lo) / n as f64;
        let mut integral = [0.0; 4];
        for i in 0..=n {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let s = spectrum.density(lo + i as f64 * h);
            for c in 0..4 {
                integral[c] += w * s[c] * h / 3.0;
            }
        }
        let samples = t.samples();
        let variance = |f: &dyn Fn(&Sample) -> f64| {
            samples.iter().map(|s| f(s) * f(s)).sum::<f64>() / samples.len() as f64
        };
        let got = [
            variance(&|s| s.alignment),
            variance(&|s| s.level),
            variance(&|s| s.cross_level),
            variance(&|s| s.gauge),
        ];
        for c in 0..4 {
            assert!(
                (got[c] / integral[c] - 1.0).abs() < 0.05,
                "{spectrum:?} component {c}: variance {:e} m2 against {:e} m2",
                got[c],
                integral[c]
            );
        }
        let again = Irregularity::from_spectrum(spectrum, 20_000.0, 0.5, band, 7).unwrap();
        assert_eq!(again, t);
    }
    assert!(Irregularity::from_spectrum(Spectrum::ErriLow, 100.0, 1.0, [1.0, 50.0], 1).is_err());
}

fn wrench(kin: [f64; 12], half_sine: f64, table: f64) -> Vec<f64> {
    let mut u = kin.to_vec();
    // 20 m/s, at t = 0.3 s 6 m run; the half-sine from 5 m, 9 m long.
    u.extend([20.0, half_sine, 9.0, 5.0, 0.0, 0.0, table, 0.3]);
    let mut w = vec![0.0; LawKind::WheelRail.outputs()];
    evaluate(&[call()], &u, &mut w, None);
    w
}

#[test]
fn the_law_meets_a_registered_table_as_it_meets_the_half_sine() {
    // The half-sine of 5 mm written as a table every centimetre.
    let samples: Vec<Sample> = (0..=1500)
        .map(|i| {
            let s = i as f64 * 0.01;
            Sample {
                distance: s,
                alignment: lateral_irregularity(s, 5e-3, 9.0, 5.0),
                ..Sample::default()
            }
        })
        .collect();
    let handle = register(Irregularity::new(samples).unwrap());
    // A wheelset 1 mm left of the track centre, pressed into the rails.
    let mut kin = [0.0; 12];
    kin[1] = 1e-3;
    kin[2] = -5e-5;
    kin[10] = 20.0 / 0.475;
    let (a, b) = (wrench(kin, 5e-3, 0.0), wrench(kin, 0.0, handle));
    assert!(a[2] > 10e3 && a[1].abs() > 100.0, "{a:?}");
    for k in 0..6 {
        assert!(
            (a[k] - b[k]).abs() < 1e-4 * a[2],
            "{k}: {} against {}",
            a[k],
            b[k]
        );
    }
    // An unknown handle is a fault of the inputs: a NaN stops the solver.
    assert!(wrench(kin, 0.0, handle + 100.0)[2].is_nan());
}
