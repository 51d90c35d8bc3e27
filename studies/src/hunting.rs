//! A hunting run (reference-wagon.md section 6): settle at speed, meet one half-sine
//! lateral irregularity, and measure the leading wheelset's lateral motion:
//! its amplitude, whether it hunts, its frequency and flange contact.

use crate::flange::FlangeOnset;
use crate::motions::{motion_amplitudes, MotionAmplitude};
use crate::vehicle::{HuntingVehicle, LEAD_LATERAL, LEAD_LATERAL_VELOCITY};
use runtime::solver::{Park, ParkOptions, Recorder, SolveError, SolveStats, StopReason};
use serde::{Deserialize, Serialize};

/// One hunting run (reference-wagon.md section 6): straight track at `speed`, one
/// half-sine lateral irregularity of amplitude `disturbance` (9 m long) met
/// by the leading wheelset shortly after the start, `duration` simulated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HuntingCase {
    #[serde(rename = "speed_m_per_s")]
    pub speed: f64,
    #[serde(rename = "disturbance_m")]
    pub disturbance: f64,
    #[serde(rename = "duration_s")]
    pub duration: f64,
}

/// Settling time at speed before the run (the start's bounce dies out) [s].
pub const SETTLING_TIME: f64 = 0.2;
/// Distance the leading wheelset runs before it meets the irregularity [m].
pub const RUN_IN: f64 = 5.0;
/// Length of the end window the amplitude is taken over (reference-wagon.md section 6) [s].
pub const AMPLITUDE_WINDOW: f64 = 5.0;
/// Wavelength of the irregularity (reference-wagon.md section 6) [m].
pub const IRREGULARITY_WAVELENGTH: f64 = 9.0;
/// Interval of the recorded histories [s]: a hunting cycle (about 2 Hz)
/// has hundreds of samples, so peaks are caught to well under 0.1 %.
pub const RECORD_INTERVAL: f64 = 1e-3;

/// Smallest amplitude counted as hunting [m]: above the 1.5-2.5 mm peaks the
/// source attributes to car-body hunting (reference-wagon.md section 6), below the ~7 mm of
/// the wheelsets' limit cycle held by the flange.
pub const HUNTING_AMPLITUDE: f64 = 3e-3;
/// Hunting also needs the motion not to decay: the window's amplitude at
/// least this share of the amplitude over the window before it (the run's
/// 5 to 10 s of 15 s). A limit cycle keeps its amplitude (ratio 1, growth
/// above 1), also when it beats with a period under the window's 5 s; a
/// decaying response loses more than 20 % from one window to the next once
/// its damping ratio exceeds ln(1.25) / (2 pi f 5 s), 0.0036 at 2 Hz:
/// near-neutral motions pass, damped ones do not. Runs too short for two
/// windows compare the window's last second with the whole window instead.
pub const SUSTAINED_RATIO: f64 = 0.8;
/// The criterion in words, for summary.json.
pub const HUNTING_CRITERION: &str = "amplitude over the window (the last 5 s) >= 3 mm and \
     >= 0.8 x the amplitude over the 5 s before it (a sustained, beating or growing \
     oscillation); runs under 10 s compare the last 1 s with the window instead, and runs \
     shorter than 2 s cannot show a decay";

/// Below this amplitude the zero crossings are those of integration noise:
/// ten times the solver's 1 um tolerance on positions
/// (`models::wagon::FreightWagon::solver_options`) [m]; no frequency is reported.
pub const NOISE_AMPLITUDE: f64 = 10e-6;

/// The leading wheelset's motion over the end window.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Analysis {
    /// (max + |min|) / 2 of the lateral displacement over the window [m].
    pub amplitude_m: f64,
    /// The same over the window's last second [m].
    pub last_second_amplitude_m: f64,
    /// The same over the window before the window, when the run is long
    /// enough for it [m].
    #[serde(default)]
    pub previous_window_amplitude_m: Option<f64>,
    /// [`HUNTING_CRITERION`].
    pub hunting: bool,
    /// From the zero crossings of the displacement about its window mean;
    /// none with fewer than three crossings or below [`NOISE_AMPLITUDE`].
    pub frequency_hz: Option<f64>,
    /// Largest |lateral velocity| in the window [m/s].
    pub peak_lateral_velocity_m_per_s: f64,
    /// Share of the window's samples beyond the flange-contact onset.
    pub flange_contact_share: f64,
    /// Length of the window analysed [s].
    pub window_s: f64,
}

/// (max + |min|) / 2 (reference-wagon.md section 6: the response is slightly asymmetric).
pub fn amplitude(values: &[f64]) -> f64 {
    let (max, min) = values
        .iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &v| {
            (a.max(v), b.min(v))
        });
    0.5 * (max + min.abs())
}

/// Frequency from the zero crossings of `values - mean` (linearly
/// interpolated crossing times): (crossings - 1) half periods between the
/// first and last crossing. None with fewer than three crossings.
pub fn zero_crossing_frequency(time: &[f64], values: &[f64]) -> Option<f64> {
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    let crossings: Vec<f64> = time
        .windows(2)
        .zip(values.windows(2))
        .filter_map(|(t, v)| {
            let (a, b) = (v[0] - mean, v[1] - mean);
            (a < 0.0 && b >= 0.0 || a >= 0.0 && b < 0.0).then(|| t[0] + (t[1] - t[0]) * a / (a - b))
        })
        .collect();
    match crossings.as_slice() {
        [first, .., last] if crossings.len() >= 3 && last > first => {
            Some((crossings.len() - 1) as f64 / (2.0 * (last - first)))
        }
        _ => None,
    }
}

/// Analyses the histories of the leading wheelset over the last
/// [`AMPLITUDE_WINDOW`] seconds (or all of them if shorter).
pub fn analyse(time: &[f64], lateral: &[f64], velocity: &[f64], flange: FlangeOnset) -> Analysis {
    let end = time.last().copied().unwrap_or(0.0);
    let from = time.partition_point(|&t| t < end - AMPLITUDE_WINDOW);
    let last = time.partition_point(|&t| t < end - 1.0);
    let window = &lateral[from..];
    let amplitude_m = amplitude(window);
    let last_second_amplitude_m = amplitude(&lateral[last..]);
    let start = time.first().copied().unwrap_or(end);
    let previous_window_amplitude_m = (start <= end - 2.0 * AMPLITUDE_WINDOW).then(|| {
        let before = time.partition_point(|&t| t < end - 2.0 * AMPLITUDE_WINDOW);
        amplitude(&lateral[before..from])
    });
    let sustained = match previous_window_amplitude_m {
        Some(previous) => amplitude_m >= SUSTAINED_RATIO * previous,
        None => last_second_amplitude_m >= SUSTAINED_RATIO * amplitude_m,
    };
    let in_flange = window.iter().filter(|&&y| flange.in_contact(y)).count();
    Analysis {
        amplitude_m,
        last_second_amplitude_m,
        previous_window_amplitude_m,
        hunting: amplitude_m >= HUNTING_AMPLITUDE && sustained,
        frequency_hz: (amplitude_m >= NOISE_AMPLITUDE)
            .then(|| zero_crossing_frequency(&time[from..], window))
            .flatten(),
        peak_lateral_velocity_m_per_s: velocity[from..].iter().fold(0.0, |m, v| v.abs().max(m)),
        flange_contact_share: in_flange as f64 / window.len().max(1) as f64,
        window_s: end - time.get(from).copied().unwrap_or(end),
    }
}

/// Time histories and summary of a hunting run.
pub struct HuntingResult {
    /// Times from the end of settling [s].
    pub time: Vec<f64>,
    /// Every state and output every [`RECORD_INTERVAL`].
    pub record: Recorder,
    pub summary: HuntingSummary,
}

impl HuntingResult {
    /// A recorded output (the hunting outputs are checked to exist).
    pub fn output(&self, name: &str) -> &[f64] {
        self.record.output(name).unwrap_or(&[])
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct HuntingSummary {
    #[serde(flatten)]
    pub analysis: Analysis,
    pub hunting_criterion: &'static str,
    pub flange_contact_onset: FlangeOnset,
    /// The motions that show why it hunts, over the same window
    /// (`crate::motions`).
    pub motions: Vec<MotionAmplitude>,
    /// Y/Q, sum Y, dQ/Q and T gamma over the run (`crate::assessment::assess`;
    /// none for a model without the wheels' outputs).
    pub assessment: Option<crate::assessment::Assessment>,
    /// Settling run, then the case.
    pub settling: SolveStats,
    pub solver: SolveStats,
    /// Wall time of the case's run (without settling) [s].
    pub wall_time_s: f64,
    /// Simulated time per wall time.
    pub real_time_factor: f64,
}

/// Why a hunting case could not be run.
#[derive(Debug)]
pub enum HuntingError {
    BadCase(String),
    /// The settling run before the case failed (nothing recorded yet).
    Solver(SolveError),
    /// The case's run failed: what it recorded up to the failure.
    Failed(Box<FailedRun>),
}

/// A case whose integration stopped: the solver's report (time, step, the
/// worst states) and the record up to the last accepted step.
#[derive(Debug)]
pub struct FailedRun {
    pub error: SolveError,
    /// Times from the end of settling [s].
    pub time: Vec<f64>,
    pub record: Recorder,
}

impl FailedRun {
    /// Whether the run was stopped by Ctrl-C rather than by a failure.
    pub fn interrupted(&self) -> bool {
        matches!(&self.error, SolveError::Stopped(s) if s.reason == StopReason::Interrupted)
    }

    /// Time of the last accepted state, from the end of settling [s].
    pub fn stopped_at(&self) -> Option<f64> {
        match &self.error {
            SolveError::Stopped(s) => Some(s.t - SETTLING_TIME),
            SolveError::InvalidInput(_) => None,
        }
    }
}

impl std::fmt::Display for HuntingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HuntingError::BadCase(m) => f.write_str(m),
            HuntingError::Solver(e) => write!(f, "the wagon's settling run failed: {e}"),
            HuntingError::Failed(run) if run.interrupted() => {
                write!(f, "the wagon's simulation was interrupted: {}", run.error)
            }
            HuntingError::Failed(run) => write!(f, "the wagon's simulation failed: {}", run.error),
        }
    }
}

impl std::error::Error for HuntingError {}

/// Checks a forward speed [m/s].
pub fn check_speed(speed: f64) -> Result<(), HuntingError> {
    if speed.is_finite() && speed >= 1.0 {
        Ok(())
    } else {
        Err(HuntingError::BadCase(format!(
            "--speed: the speed must be at least 1 m/s (the wheel/rail law needs rolling), got {speed} m/s"
        )))
    }
}

impl HuntingCase {
    pub fn check(&self) -> Result<(), HuntingError> {
        check_speed(self.speed)?;
        if !(self.disturbance.is_finite() && self.disturbance.abs() <= 0.02) {
            return Err(HuntingError::BadCase(format!(
                "--disturbance: the disturbance must be within +-20 mm (the profiles' range), got {} mm",
                self.disturbance * 1e3
            )));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(HuntingError::BadCase(format!(
                "--duration: the duration must be positive, got {} s",
                self.duration
            )));
        }
        Ok(())
    }
}

/// Settles `vehicle` at `speed` and places the irregularity so that the
/// leading wheelset meets it [`RUN_IN`] metres after the settling (the
/// law's distance is s = V t + x_nominal + x). Returns the settled state.
pub fn settle_before_irregularity(
    vehicle: &mut dyn HuntingVehicle,
    speed: f64,
    disturbance: f64,
) -> Result<(Vec<f64>, SolveStats), HuntingError> {
    vehicle.set_speed(speed);
    vehicle.set_irregularity(0.0, IRREGULARITY_WAVELENGTH, 0.0);
    let settled = vehicle
        .settle(SETTLING_TIME)
        .map_err(HuntingError::Solver)?;
    let start = speed * SETTLING_TIME + vehicle.leading_wheelset_x() + RUN_IN;
    vehicle.set_irregularity(disturbance, IRREGULARITY_WAVELENGTH, start);
    Ok(settled)
}

/// A run from the settled state, its record and statistics.
pub struct SettledRun {
    /// Times from the end of settling [s].
    pub time: Vec<f64>,
    /// Every state and output every [`RECORD_INTERVAL`].
    pub record: Recorder,
    pub solver: SolveStats,
    /// Wall time of the run [s].
    pub wall_time_s: f64,
}

/// Runs `vehicle` from its settled state `y` at [`SETTLING_TIME`] for
/// `duration` seconds with the solver's `options`; `progress(t)` after
/// every step with the time from the end of settling. Ctrl-C stops the run
/// after the current step (`crate::interrupt`); a stopped or failed run
/// returns what it recorded.
pub fn run_from_settled(
    vehicle: &mut dyn HuntingVehicle,
    y: &mut [f64],
    duration: f64,
    options: ParkOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<SettledRun, HuntingError> {
    let mut record = Recorder::every(RECORD_INTERVAL);
    let started = std::time::Instant::now();
    let solver = Park::new(options).integrate_until(
        vehicle,
        SETTLING_TIME,
        SETTLING_TIME + duration,
        y,
        &mut record,
        |t, _| {
            progress(t - SETTLING_TIME);
            !crate::interrupt::requested()
        },
    );
    let time: Vec<f64> = record.times().iter().map(|t| t - SETTLING_TIME).collect();
    match solver {
        Ok(solver) => Ok(SettledRun {
            time,
            record,
            solver,
            wall_time_s: started.elapsed().as_secs_f64(),
        }),
        Err(error) => Err(HuntingError::Failed(Box::new(FailedRun {
            error,
            time,
            record,
        }))),
    }
}

/// Runs a hunting case: settle at speed, then meet the irregularity.
/// `progress(t)` is called after every step with the case's time.
pub fn run_hunting(
    vehicle: &mut dyn HuntingVehicle,
    case: &HuntingCase,
    flange: FlangeOnset,
    progress: impl FnMut(f64),
) -> Result<HuntingResult, HuntingError> {
    let options = vehicle.solver_options();
    run_hunting_with(vehicle, case, flange, options, progress)
}

/// [`run_hunting`] with other solver settings than the vehicle's own
/// after the settling (the benchmark of the settings, `benches/settings.rs`).
pub fn run_hunting_with(
    vehicle: &mut dyn HuntingVehicle,
    case: &HuntingCase,
    flange: FlangeOnset,
    options: ParkOptions,
    mut progress: impl FnMut(f64),
) -> Result<HuntingResult, HuntingError> {
    case.check()?;
    // The model's declared range of the speed (the case sets it directly).
    vehicle
        .set_parameter("speed", case.speed)
        .map_err(|e| HuntingError::BadCase(format!("the speed: {e}")))?;
    let (mut y, settling) = settle_before_irregularity(vehicle, case.speed, case.disturbance)?;
    let SettledRun {
        time,
        record,
        solver,
        wall_time_s,
    } = run_from_settled(vehicle, &mut y, case.duration, options, &mut progress)?;
    let series = |name: &str| {
        record.output(name).ok_or_else(|| {
            HuntingError::BadCase(format!("the model has no output {name} (see vehicle.rs)"))
        })
    };
    let analysis = analyse(
        &time,
        series(LEAD_LATERAL)?,
        series(LEAD_LATERAL_VELOCITY)?,
        flange,
    );
    let end = time.last().copied().unwrap_or(0.0);
    let from = time.partition_point(|&t| t < end - AMPLITUDE_WINDOW);
    let motions = motion_amplitudes(from, |name| record.state_by_name(name));
    let assessment = crate::assessment::assess(&time, &record, case.speed)
        .ok()
        .map(|(a, _)| a);
    Ok(HuntingResult {
        time,
        record,
        summary: HuntingSummary {
            analysis,
            hunting_criterion: HUNTING_CRITERION,
            flange_contact_onset: flange,
            motions,
            assessment,
            settling,
            solver,
            wall_time_s,
            real_time_factor: case.duration / wall_time_s,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const ONSET: FlangeOnset = FlangeOnset {
        left_m: 6.7e-3,
        right_m: 6.7e-3,
    };

    /// A sine of `a0` metres at `f` Hz, growing or decaying at rate `sigma`
    /// [1/s], over 15 s at 1 ms, with its velocity.
    fn sine(a0: f64, f: f64, sigma: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=15_000).map(|i| i as f64 * 1e-3).collect();
        let w = 2.0 * PI * f;
        let y = t
            .iter()
            .map(|t| a0 * (sigma * t).exp() * (w * t + 0.3).sin());
        let v = t.iter().map(|t| {
            a0 * (sigma * t).exp() * (sigma * (w * t + 0.3).sin() + w * (w * t + 0.3).cos())
        });
        (t.clone(), y.collect(), v.collect())
    }

    #[test]
    fn a_decaying_sine_is_not_hunting_and_its_frequency_is_found() {
        // 5 mm at 2.3 Hz, damping ratio 0.02: sigma = -2 pi f 0.02.
        let (t, y, v) = sine(5e-3, 2.3, -2.0 * PI * 2.3 * 0.02);
        let a = analyse(&t, &y, &v, ONSET);
        assert!(!a.hunting, "{a:?}");
        assert!((a.frequency_hz.unwrap() - 2.3).abs() < 0.01, "{a:?}");
        // Window amplitude: the envelope within the first cycle after the
        // window's start at 10 s (max and min are half a period apart).
        let envelope = |t: f64| 5e-3 * (-2.0 * PI * 2.3 * 0.02 * t).exp();
        assert!(a.amplitude_m <= envelope(10.0), "{a:?}");
        assert!(a.amplitude_m >= envelope(10.0 + 1.0 / 2.3), "{a:?}");
        assert_eq!(a.flange_contact_share, 0.0);
    }

    #[test]
    fn a_beating_limit_cycle_hunts_even_when_the_last_second_is_in_a_trough() {
        // Two sines of 2 mm at 2.2 and 2.5 Hz (the second 0.9 rad ahead): a
        // 3.33 s beat between 0 and 4 mm, sustained. At 14-15 s it is near a
        // trough (1.6 mm against the window's 4 mm): the last second alone
        // would call it decaying.
        let t: Vec<f64> = (0..=15_000).map(|i| i as f64 * 1e-3).collect();
        let w = |f: f64| 2.0 * PI * f;
        let y: Vec<f64> = t
            .iter()
            .map(|t| 2e-3 * ((w(2.2) * t).sin() + (w(2.5) * t + 0.9).sin()))
            .collect();
        let v: Vec<f64> = t
            .iter()
            .map(|t| 2e-3 * (w(2.2) * (w(2.2) * t).cos() + w(2.5) * (w(2.5) * t + 0.9).cos()))
            .collect();
        let a = analyse(&t, &y, &v, ONSET);
        assert!(
            a.last_second_amplitude_m < SUSTAINED_RATIO * a.amplitude_m,
            "{a:?}"
        );
        assert!(a.hunting, "{a:?}");
        let previous = a.previous_window_amplitude_m.unwrap();
        assert!((a.amplitude_m / previous - 1.0).abs() < 0.05, "{a:?}");
    }

    #[test]
    fn a_growing_sine_hunts_and_a_steady_one_in_the_flange_shows_its_share() {
        let (t, y, v) = sine(2e-3, 1.8, 0.05);
        let a = analyse(&t, &y, &v, ONSET);
        assert!(a.hunting, "{a:?}");
        assert!((a.frequency_hz.unwrap() - 1.8).abs() < 0.01, "{a:?}");

        // Steady 8 mm sine: |sin| > 6.7/8 for 1 - 2 asin(6.7/8) / pi of the time.
        let (t, y, v) = sine(8e-3, 2.0, 0.0);
        let a = analyse(&t, &y, &v, ONSET);
        assert!(a.hunting);
        // 1 ms samples catch the peaks to 8 mm (1 - cos(2 pi 2 Hz 0.5 ms)) = 0.2 um.
        assert!((a.amplitude_m - 8e-3).abs() < 1e-6, "{a:?}");
        assert!((a.peak_lateral_velocity_m_per_s - 8e-3 * 2.0 * PI * 2.0).abs() < 1e-5);
        let share = 1.0 - 2.0 * (6.7f64 / 8.0).asin() / PI;
        assert!(
            (a.flange_contact_share - share).abs() < 0.005,
            "{a:?} vs {share}"
        );
        assert!((a.window_s - 5.0).abs() < 1e-9);
    }

    #[test]
    fn a_small_steady_oscillation_is_not_hunting_and_silence_has_no_frequency() {
        let (t, y, v) = sine(2e-3, 2.0, 0.0);
        assert!(!analyse(&t, &y, &v, ONSET).hunting);
        assert_eq!(zero_crossing_frequency(&[0.0, 1.0], &[1.0, 1.0]), None);
        let (t, y, v) = sine(1e-6, 2.0, 0.0);
        assert_eq!(analyse(&t, &y, &v, ONSET).frequency_hz, None);
    }

    #[test]
    fn the_amplitude_is_half_of_max_plus_absolute_min() {
        assert_eq!(amplitude(&[1.0, -3.0, 2.0]), 2.5);
    }
}
