//! The safety and wear quantities of the acceptance standards (EN 14363,
//! UIC 518) over a run of a wagon of `models/wagon.model`, from its wheels'
//! outputs (Q, Y and T gamma per wheel): the derailment quotient Y/Q with
//! Nadal's limit, the track shift force sum Y with Prud'homme's, the wheel
//! unloading dQ/Q and the wear number T gamma (docs/curving.md).

use crate::hunting::{HuntingError, RECORD_INTERVAL};
use runtime::solver::Recorder;
use serde::{Deserialize, Serialize};

/// The names of the wheelsets' outputs, leading first.
pub const WHEELSETS: [(&str, &str); 4] = [
    ("front", "front"),
    ("front", "rear"),
    ("rear", "front"),
    ("rear", "rear"),
];

/// The output `name` of wheelset `w` (`WHEELSETS`), e.g. `front.attack_angle_front`.
pub fn wheelset_output(w: (&str, &str), name: &str) -> String {
    format!("{}.{name}_{}", w.0, w.1)
}

/// Length of the sliding mean over which EN 14363 takes Y/Q and the track
/// shift force sum Y [m].
pub const SLIDING_MEAN: f64 = 2.0;
/// The track shift force limit's factor for freight wagons (Prud'homme's
/// limit, reduced as EN 14363 and UIC 518 ask: models/ASSUMPTIONS.md).
pub const PRUDHOMME_ALPHA: f64 = 0.85;
/// The derailment quotient's limit of EN 14363 for curves of 250 m and up.
pub const Y_OVER_Q_LIMIT: f64 = 0.8;
/// Friction coefficient of Nadal's limit as EN 14363 evaluates it.
pub const NADAL_FRICTION: f64 = 0.36;

/// Nadal's limit of Y/Q for flange angle `gamma` and friction `mu`: the
/// ratio at which a flange starts to climb its rail when the friction acts
/// up the flange, as it does at a leading flange contact,
/// (tan gamma - mu) / (1 + mu tan gamma).
pub fn nadal_limit(gamma: f64, mu: f64) -> f64 {
    let t = gamma.tan();
    (t - mu) / (1.0 + mu * t)
}

/// Prud'homme's limit of the track shift force sum Y over an axle [N] for
/// the static axle load `axle_load` [N]: alpha (10 kN + P0 / 3).
pub fn prudhomme_limit(axle_load: f64) -> f64 {
    PRUDHOMME_ALPHA * (10e3 + axle_load / 3.0)
}

/// Largest value of a quantity over the run, where it occurred.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extreme {
    pub value: f64,
    /// The wheel or wheelset.
    pub at: String,
    /// Distance the vehicle had run [m].
    pub distance_m: f64,
}

/// The assessment quantities over the whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// Largest Y/Q of any wheel, as a 2 m sliding mean.
    pub y_over_q_max: Extreme,
    /// Its 99.85th percentile over the run and the wheels.
    pub y_over_q_p99_85: f64,
    pub y_over_q_limit: f64,
    /// Nadal's limit for the wheel profile's largest flange angle and
    /// [`NADAL_FRICTION`].
    pub nadal_limit: f64,
    pub flange_angle_rad: f64,
    /// Largest |sum Y| of an axle, as a 2 m sliding mean [N].
    pub track_shift_force_max: Extreme,
    /// Prud'homme's limit for the static axle load [N].
    pub prudhomme_limit_n: f64,
    /// Largest wheel unloading (Q0 - Q) / Q0 of any wheel, Q as a 2 m
    /// sliding mean.
    pub wheel_unloading_max: Extreme,
    /// Largest T gamma of any wheel [N].
    pub t_gamma_max: Extreme,
}

/// The mean over a window of `n` samples ending at each sample (shorter at the start).
pub fn sliding_mean(v: &[f64], n: usize) -> Vec<f64> {
    let n = n.max(1);
    let mut out = Vec::with_capacity(v.len());
    let mut sum = 0.0;
    for (i, x) in v.iter().enumerate() {
        sum += x;
        if i >= n {
            sum -= v[i - n];
        }
        out.push(sum / (i + 1).min(n) as f64);
    }
    out
}

/// Y/Q of a wheel as a sliding mean over `n` samples; a wheel off its rail
/// (Q = 0, so Y = 0) counts as 0 (its unloading shows it).
pub fn y_over_q(y: &[f64], q: &[f64], n: usize) -> Vec<f64> {
    let ratio: Vec<f64> = y
        .iter()
        .zip(q)
        .map(|(y, q)| if *q > 0.0 { y / q } else { 0.0 })
        .collect();
    sliding_mean(&ratio, n)
}

/// Samples in a [`SLIDING_MEAN`] at `speed`.
pub fn sliding_window(speed: f64) -> usize {
    ((SLIDING_MEAN / speed / RECORD_INTERVAL).round() as usize).max(1)
}

/// The `p`-th percentile (0-100) of `values`, by linear interpolation.
pub fn percentile(values: &[f64], p: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let r = p / 100.0 * (v.len() - 1) as f64;
    let (i, f) = (r.floor() as usize, r - r.floor());
    v[i] + f * (v[(i + 1).min(v.len() - 1)] - v[i])
}

/// The wheel profile's largest contact angle on its flange [rad]: the
/// steepest slope of the standard S1002 between its flange tip and its
/// tread (70 deg); the flange's back is not a contact.
pub fn flange_angle() -> f64 {
    let wheel = runtime::wheel_rail::s1002();
    let p = &wheel.sampled;
    let n = 4000;
    let points: Vec<(f64, f64)> = (0..=n)
        .map(|i| p.start() + (p.end() - p.start()) * i as f64 / n as f64)
        .filter_map(|s| p.eval(s).map(|q| (q.value, q.slope)))
        .collect();
    let tip = (0..points.len())
        .max_by(|&a, &b| points[a].0.total_cmp(&points[b].0))
        .unwrap_or(0);
    points[tip..]
        .iter()
        .map(|q| q.1.abs().atan())
        .fold(0.0, f64::max)
}

/// The run's output `name`, or why the model cannot be assessed.
pub(crate) fn output<'a>(record: &'a Recorder, name: &str) -> Result<&'a [f64], HuntingError> {
    record.output(name).ok_or_else(|| {
        HuntingError::BadCase(format!(
            "the model has no output {name}: the assessment needs a wagon of models/wagon.model"
        ))
    })
}

/// A new running maximum.
fn most(value: f64) -> Extreme {
    Extreme {
        value,
        at: String::new(),
        distance_m: 0.0,
    }
}

impl Extreme {
    fn raise(&mut self, values: &[f64], at: &str, distance: &dyn Fn(usize) -> f64) {
        for (k, v) in values.iter().enumerate() {
            if *v > self.value {
                *self = Extreme {
                    value: *v,
                    at: at.to_string(),
                    distance_m: distance(k),
                };
            }
        }
    }
}

/// The EN 14363 quantities over a whole run of a wagon of
/// `models/wagon.model` at `speed` (`time` from the end of settling, whose
/// first sample gives the static wheel load): Y/Q, sum Y and dQ/Q as 2 m
/// sliding means, T gamma, with their limits.
pub fn assess(
    time: &[f64],
    record: &Recorder,
    speed: f64,
) -> Result<(Assessment, f64), HuntingError> {
    let window = sliding_window(speed);
    let distance = |k: usize| time.get(k).copied().unwrap_or(0.0) * speed;
    let (mut yq, mut all_yq) = (most(f64::NEG_INFINITY), Vec::new());
    let (mut shift, mut t_gamma) = (most(0.0), most(0.0));
    let mut loads: Vec<(String, &[f64])> = Vec::new();
    for w in WHEELSETS {
        let label = format!("{}.wheelset_{}", w.0, w.1);
        let out = |name: &str| output(record, &wheelset_output(w, name));
        let shift_force: Vec<f64> = sliding_mean(out("rail_force_y")?, window)
            .iter()
            .map(|v| v.abs())
            .collect();
        shift.raise(&shift_force, &label, &distance);
        for side in ["left", "right"] {
            let q = out(&format!("wheel_load_{side}"))?;
            let y = out(&format!("wheel_lateral_{side}"))?;
            let at = format!("{label} {side}");
            let ratio = y_over_q(y, q, window);
            yq.raise(&ratio, &at, &distance);
            all_yq.extend(ratio);
            t_gamma.raise(out(&format!("t_gamma_{side}"))?, &at, &distance);
            loads.push((at, q));
        }
    }
    let first: Vec<f64> = loads
        .iter()
        .filter_map(|(_, q)| q.first().copied())
        .collect();
    let static_wheel_load = first.iter().sum::<f64>() / first.len().max(1) as f64;
    let mut unloading = most(f64::NEG_INFINITY);
    for (at, q) in &loads {
        let dq: Vec<f64> = sliding_mean(q, window)
            .iter()
            .map(|v| (static_wheel_load - v) / static_wheel_load)
            .collect();
        unloading.raise(&dq, at, &distance);
    }
    let gamma = flange_angle();
    let assessment = Assessment {
        y_over_q_max: yq,
        y_over_q_p99_85: percentile(&all_yq, 99.85),
        y_over_q_limit: Y_OVER_Q_LIMIT,
        nadal_limit: nadal_limit(gamma, NADAL_FRICTION),
        flange_angle_rad: gamma,
        track_shift_force_max: shift,
        prudhomme_limit_n: prudhomme_limit(2.0 * static_wheel_load),
        wheel_unloading_max: unloading,
        t_gamma_max: t_gamma,
    };
    Ok((assessment, static_wheel_load))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nadal's limit from the forces at the flange resolved by hand: a
    /// normal force N at the flange angle gamma from the vertical and the
    /// friction mu N along the flange, up it: with an angle of attack the
    /// flange contact leads and the wheel slides down its rail there, so
    /// the friction lifts the wheel.
    #[test]
    fn nadal_limit_is_the_force_balance_on_a_climbing_flange() {
        for (gamma_deg, mu) in [(70.0f64, 0.36), (60.0, 0.25), (45.0, 0.0), (75.0, 0.5)] {
            let g = gamma_deg.to_radians();
            let n = [-g.sin(), g.cos()];
            let along = [g.cos(), g.sin()];
            let force = [n[0] + mu * along[0], n[1] + mu * along[1]];
            let (y, q) = (-force[0], force[1]);
            assert!(
                (nadal_limit(g, mu) - y / q).abs() < 1e-12,
                "{gamma_deg} deg, mu {mu}"
            );
        }
        // Without friction, tan gamma; 45 deg at mu = 1 holds no lateral force.
        assert!((nadal_limit(45f64.to_radians(), 0.0) - 1.0).abs() < 1e-12);
        assert!(nadal_limit(45f64.to_radians(), 1.0).abs() < 1e-12);
    }

    #[test]
    fn prudhommes_limit_for_a_100_kn_axle() {
        // 0.85 (10 + 100 / 3) kN.
        assert!((prudhomme_limit(100e3) - 36_833.333_333).abs() < 1e-3);
    }

    #[test]
    fn sliding_means_and_percentiles() {
        assert_eq!(
            sliding_mean(&[1.0, 3.0, 5.0, 7.0], 2),
            vec![1.0, 2.0, 4.0, 6.0]
        );
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert!((percentile(&v, 99.85) - 99.85).abs() < 1e-12);
        assert_eq!(percentile(&v, 0.0), 0.0);
    }
}
