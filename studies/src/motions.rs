//! Why a wagon hunts: the amplitudes, over a run's end window, of the
//! motions a rail engineer reads a three-piece bogie's hunting from (the
//! leading bogie's warp, its wheelsets turning in the pedestals, the bolster
//! turning under the car body, the car body's sway), computed from the
//! recorded body coordinates of a wagon of `models/wagon.model`.

use serde::Serialize;

/// Lateral distance of the side frames from the bogie centre (Table 2.1) [m].
const SIDE_FRAME_Y: f64 = 0.978;
/// Longitudinal distance of the axles from the bogie centre (wheel base 1.85 m) [m].
const HALF_WHEEL_BASE: f64 = 0.925;

/// One motion's amplitude over the window.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotionAmplitude {
    pub motion: &'static str,
    /// SI unit of `amplitude`: "m" or "rad".
    pub unit: &'static str,
    /// Half the motion's range over the window, (max - min) / 2.
    pub amplitude: f64,
}

/// A motion as a combination of recorded body coordinates.
struct Motion {
    name: &'static str,
    unit: &'static str,
    /// (coordinate, weight) pairs summed.
    terms: &'static [(&'static str, f64)],
}

const WARP: f64 = 1.0 / (2.0 * SIDE_FRAME_Y);

/// The motions, on the leading (front) bogie and the car body.
const MOTIONS: &[Motion] = &[
    Motion {
        name: "leading wheelset yaw",
        unit: "rad",
        terms: &[("front.wheelset_front.rz", 1.0)],
    },
    Motion {
        // The bogie's parallelogram (lozenge) mode: the axles turned against
        // the side frames, from the frames' shift along the track per their
        // lateral distance, less their own yaw (a rigid bogie's turning
        // shifts them too).
        name: "leading bogie warp",
        unit: "rad",
        terms: &[
            ("front.side_frame_left.x", -WARP),
            ("front.side_frame_right.x", WARP),
            ("front.side_frame_left.rz", -0.5),
            ("front.side_frame_right.rz", -0.5),
        ],
    },
    Motion {
        name: "leading bogie side-frame yaw",
        unit: "rad",
        terms: &[
            ("front.side_frame_left.rz", 0.5),
            ("front.side_frame_right.rz", 0.5),
        ],
    },
    Motion {
        // The axle boxes turning in the pedestals.
        name: "leading wheelset yaw relative to its side frames",
        unit: "rad",
        terms: &[
            ("front.wheelset_front.rz", 1.0),
            ("front.side_frame_left.rz", -0.5),
            ("front.side_frame_right.rz", -0.5),
        ],
    },
    Motion {
        // The axle boxes sliding sideways in the pedestals.
        name: "leading wheelset lateral relative to its side frames",
        unit: "m",
        terms: &[
            ("front.wheelset_front.y", 1.0),
            ("front.side_frame_left.y", -0.5),
            ("front.side_frame_right.y", -0.5),
            ("front.side_frame_left.rz", -0.5 * HALF_WHEEL_BASE),
            ("front.side_frame_right.rz", -0.5 * HALF_WHEEL_BASE),
        ],
    },
    Motion {
        name: "leading bolster yaw relative to the car body",
        unit: "rad",
        terms: &[("front.bolster.rz", 1.0), ("car_body.rz", -1.0)],
    },
    Motion {
        name: "car body lateral",
        unit: "m",
        terms: &[("car_body.y", 1.0)],
    },
    Motion {
        name: "car body yaw",
        unit: "rad",
        terms: &[("car_body.rz", 1.0)],
    },
    Motion {
        name: "car body roll",
        unit: "rad",
        terms: &[("car_body.rx", 1.0)],
    },
];

/// The amplitudes of [`MOTIONS`] over the samples from `from` on, the
/// coordinates read by `coordinate(name)`; a motion whose coordinates the
/// model lacks is left out.
pub fn motion_amplitudes<'a>(
    from: usize,
    coordinate: impl Fn(&str) -> Option<&'a [f64]>,
) -> Vec<MotionAmplitude> {
    MOTIONS
        .iter()
        .filter_map(|m| {
            let series: Vec<(&[f64], f64)> = m
                .terms
                .iter()
                .map(|(name, w)| coordinate(name).map(|s| (s, *w)))
                .collect::<Option<_>>()?;
            let n = series.iter().map(|(s, _)| s.len()).min()?;
            let (lo, hi) = (from..n)
                .map(|k| series.iter().map(|(s, w)| w * s[k]).sum::<f64>())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            (hi >= lo).then(|| MotionAmplitude {
                motion: m.name,
                unit: m.unit,
                amplitude: 0.5 * (hi - lo),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// A bogie in pure warp: the side frames shifted by +-d along the track,
    /// not turning; the wheelsets turned by d / 0.978 with them.
    #[test]
    fn warp_is_told_from_the_bogie_turning_rigidly() {
        let d = 2e-3;
        let phase: Vec<f64> = (0..200)
            .map(|k| (std::f64::consts::TAU * k as f64 / 40.0).sin())
            .collect();
        let scaled = |a: f64, b: f64| -> Vec<f64> { phase.iter().map(|p| a + b * p).collect() };
        let mut c: HashMap<&str, Vec<f64>> = HashMap::new();
        c.insert("front.side_frame_left.x", scaled(4.325, d));
        c.insert("front.side_frame_right.x", scaled(4.325, -d));
        c.insert("front.wheelset_front.rz", scaled(0.0, d / SIDE_FRAME_Y));
        for zero in [
            "front.side_frame_left.rz",
            "front.side_frame_right.rz",
            "front.wheelset_front.y",
        ] {
            c.insert(zero, vec![0.0; 200]);
        }
        c.insert("front.side_frame_left.y", vec![0.978; 200]);
        c.insert("front.side_frame_right.y", vec![-0.978; 200]);
        let a = motion_amplitudes(0, |n| c.get(n).map(|v| v.as_slice()));
        let of = |name: &str| a.iter().find(|m| m.motion == name).unwrap().amplitude;
        // Five periods of 40 samples: the peaks +-1 are sampled.
        let warp = d / SIDE_FRAME_Y;
        assert!((of("leading bogie warp") - warp).abs() < 1e-4 * warp);
        assert!(
            (of("leading wheelset yaw relative to its side frames") - warp).abs() < 1e-4 * warp
        );
        assert_eq!(of("leading bogie side-frame yaw"), 0.0);
        assert_eq!(
            of("leading wheelset lateral relative to its side frames"),
            0.0
        );
        // The bolster's and car body's coordinates are missing: their
        // motions are left out.
        assert!(a.iter().all(|m| !m.motion.contains("car body")));

        // The same bogie turning rigidly by psi: the frames shift by
        // -+0.978 psi and turn by psi, the wheelset turns with them; no warp.
        let psi = 2e-3;
        c.insert(
            "front.side_frame_left.x",
            scaled(4.325, -SIDE_FRAME_Y * psi),
        );
        c.insert(
            "front.side_frame_right.x",
            scaled(4.325, SIDE_FRAME_Y * psi),
        );
        for turning in [
            "front.side_frame_left.rz",
            "front.side_frame_right.rz",
            "front.wheelset_front.rz",
        ] {
            c.insert(turning, scaled(0.0, psi));
        }
        let a = motion_amplitudes(0, |n| c.get(n).map(|v| v.as_slice()));
        let of = |name: &str| a.iter().find(|m| m.motion == name).unwrap().amplitude;
        assert!(of("leading bogie warp") < 1e-15);
        assert!(of("leading wheelset yaw relative to its side frames") < 1e-15);
        assert!((of("leading bogie side-frame yaw") - psi).abs() < 1e-4 * psi);
    }
}
