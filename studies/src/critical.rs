//! The nonlinear critical speed by the ramp-down method: start on the
//! limit cycle at a high speed, lower the speed slowly on smooth track, and
//! take the speed at which the leading wheelset's oscillation dies out
//! (the lowest speed at which a limit cycle exists; Polach, "On non-linear
//! methods of bogie stability assessment using computer simulations",
//! Proc. IMechE F 220, 2006, sect. 3: the ramp method).
//!
//! The speed is lowered in small steps between integration segments (the
//! model's `speed` parameter; the wheelsets' nominal spin V / r0 follows
//! it). A step of dV changes the creepages only through the rolling-radius
//! difference, by dV (r - r0) / (r0 V): 3e-5 for 0.05 m/s, 5 mm and 20 m/s,
//! far below a hunting cycle's creepages of 1e-3. The deceleration's
//! inertia forces are left out (a quasi-static ramp).

use crate::hunting::{
    amplitude, settle_before_irregularity, HuntingError, HUNTING_AMPLITUDE, RECORD_INTERVAL,
    SETTLING_TIME,
};
use crate::vehicle::{HuntingVehicle, LEAD_LATERAL};
use runtime::solver::{Park, Recorder, SolveError, StopReason};
use serde::Serialize;

/// The method's settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RampSettings {
    /// Speed of the limit cycle the ramp starts from [m/s].
    pub start_speed_m_per_s: f64,
    /// Irregularity that starts the limit cycle [m].
    pub disturbance_m: f64,
    /// Time at the start speed after the irregularity, for the cycle to form [s].
    pub cycle_time_s: f64,
    /// Deceleration of the ramp [m/s per s].
    pub rate_m_per_s2: f64,
    /// Speed step between integration segments [m/s].
    pub speed_step_m_per_s: f64,
    /// Window the amplitude is measured over [s].
    pub window_s: f64,
    /// The oscillation has died out when the window's amplitude falls below this [m].
    pub threshold_m: f64,
    /// The ramp stops here if the oscillation has not died out [m/s].
    pub end_speed_m_per_s: f64,
}

impl Default for RampSettings {
    fn default() -> Self {
        RampSettings {
            start_speed_m_per_s: 25.0,
            disturbance_m: 6e-3,
            cycle_time_s: 3.0,
            rate_m_per_s2: 0.5,
            speed_step_m_per_s: 0.05,
            window_s: 1.0,
            threshold_m: HUNTING_AMPLITUDE,
            end_speed_m_per_s: 10.0,
        }
    }
}

impl RampSettings {
    pub fn check(&self) -> Result<(), String> {
        let positive = [
            ("--start-speed: the start speed", self.start_speed_m_per_s),
            ("--cycle-time: the cycle time", self.cycle_time_s),
            ("--rate: the rate", self.rate_m_per_s2),
            ("--speed-step: the speed step", self.speed_step_m_per_s),
            ("--window: the window", self.window_s),
            ("--threshold: the threshold", self.threshold_m),
            ("--end-speed: the end speed", self.end_speed_m_per_s),
        ];
        if let Some((name, v)) = positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            return Err(format!("{name} must be positive, got {v}"));
        }
        if self.end_speed_m_per_s >= self.start_speed_m_per_s {
            return Err(format!(
                "--end-speed: the end speed {} m/s must be below the start speed {} m/s",
                self.end_speed_m_per_s, self.start_speed_m_per_s
            ));
        }
        if self.window_s > self.cycle_time_s {
            return Err(format!(
                "--window: the window ({} s) must fit in the cycle time ({} s)",
                self.window_s, self.cycle_time_s
            ));
        }
        Ok(())
    }
}

/// One amplitude measurement of the ramp: the window's mean speed and amplitude.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RampPoint {
    pub time_s: f64,
    pub speed_m_per_s: f64,
    pub amplitude_m: f64,
}

/// Where the oscillation dies out: the first window below `threshold`
/// after one at or above it, interpolated linearly in speed between the two.
pub fn die_out_speed(points: &[RampPoint], threshold: f64) -> Option<f64> {
    points.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        (a.amplitude_m >= threshold && b.amplitude_m < threshold).then(|| {
            let s = (a.amplitude_m - threshold) / (a.amplitude_m - b.amplitude_m);
            a.speed_m_per_s + s * (b.speed_m_per_s - a.speed_m_per_s)
        })
    })
}

/// The ramp's histories and result.
pub struct Ramp {
    pub time: Vec<f64>,
    pub speed: Vec<f64>,
    pub lateral: Vec<f64>,
    pub points: Vec<RampPoint>,
    pub critical_speed_m_per_s: Option<f64>,
    pub steps: usize,
    pub wall_time_s: f64,
    /// Ctrl-C stopped the ramp (`crate::interrupt`): it holds what was run.
    pub interrupted: bool,
}

/// Runs the ramp; `progress(speed)` after every segment.
pub fn ramp_down(
    vehicle: &mut dyn HuntingVehicle,
    settings: &RampSettings,
    mut progress: impl FnMut(f64),
) -> Result<Ramp, HuntingError> {
    settings.check().map_err(HuntingError::BadCase)?;
    let started = std::time::Instant::now();
    let (mut y, _) = settle_before_irregularity(
        vehicle,
        settings.start_speed_m_per_s,
        settings.disturbance_m,
    )?;
    let mut ramp = Ramp {
        time: Vec::new(),
        speed: Vec::new(),
        lateral: Vec::new(),
        points: Vec::new(),
        critical_speed_m_per_s: None,
        steps: 0,
        wall_time_s: 0.0,
        interrupted: false,
    };
    let park = Park::new(vehicle.solver_options());
    let segment = |vehicle: &mut dyn HuntingVehicle,
                   ramp: &mut Ramp,
                   y: &mut Vec<f64>,
                   t0: f64,
                   t1: f64,
                   speed: f64|
     -> Result<(), HuntingError> {
        let mut rec = Recorder::every(RECORD_INTERVAL);
        let stats = match park.integrate_until(vehicle, t0, t1, y, &mut rec, |_, _| {
            !crate::interrupt::requested()
        }) {
            Ok(stats) => stats,
            Err(SolveError::Stopped(s)) if s.reason == StopReason::Interrupted => {
                ramp.interrupted = true;
                s.stats
            }
            Err(e) => return Err(HuntingError::Solver(e)),
        };
        ramp.steps += stats.steps;
        let lateral = rec.output(LEAD_LATERAL).ok_or_else(|| {
            HuntingError::BadCase(format!("the model has no output {LEAD_LATERAL}"))
        })?;
        // Each segment records its start again: skip it after the first.
        let skip = usize::from(!ramp.time.is_empty());
        for (t, v) in rec.times().iter().zip(lateral).skip(skip) {
            ramp.time.push(t - SETTLING_TIME);
            ramp.speed.push(speed);
            ramp.lateral.push(*v);
        }
        Ok(())
    };
    let t_cycle = SETTLING_TIME + settings.cycle_time_s;
    segment(
        vehicle,
        &mut ramp,
        &mut y,
        SETTLING_TIME,
        t_cycle,
        settings.start_speed_m_per_s,
    )?;
    if ramp.interrupted {
        ramp.wall_time_s = started.elapsed().as_secs_f64();
        return Ok(ramp);
    }
    let window = |ramp: &Ramp| {
        let end = ramp.time.last().copied().unwrap_or(0.0);
        let from = ramp.time.partition_point(|&s| s < end - settings.window_s);
        let speeds = &ramp.speed[from..];
        RampPoint {
            time_s: end,
            speed_m_per_s: speeds.iter().sum::<f64>() / speeds.len().max(1) as f64,
            amplitude_m: amplitude(&ramp.lateral[from..]),
        }
    };
    let first = window(&ramp);
    if first.amplitude_m < settings.threshold_m {
        return Err(HuntingError::BadCase(format!(
            "no limit cycle to start from: amplitude {:.2} mm at {} m/s after {} mm, below the \
             threshold {} mm; raise the start speed or the disturbance",
            first.amplitude_m * 1e3,
            settings.start_speed_m_per_s,
            settings.disturbance_m * 1e3,
            settings.threshold_m * 1e3
        )));
    }
    ramp.points.push(first);
    // Smooth track from now on: the irregularity is not met again.
    vehicle.set_irregularity(0.0, crate::hunting::IRREGULARITY_WAVELENGTH, 0.0);
    let dt = settings.speed_step_m_per_s / settings.rate_m_per_s2;
    let mut next_window = t_cycle + settings.window_s;
    // Times and speeds from the segment count, so that they do not drift.
    for k in 1.. {
        let speed = (settings.start_speed_m_per_s - k as f64 * settings.speed_step_m_per_s)
            .max(settings.end_speed_m_per_s);
        vehicle.set_speed(speed);
        let (t0, t1) = (t_cycle + (k - 1) as f64 * dt, t_cycle + k as f64 * dt);
        segment(vehicle, &mut ramp, &mut y, t0, t1, speed)?;
        progress(speed);
        if ramp.interrupted {
            break;
        }
        if t1 >= next_window - 1e-9 {
            next_window += settings.window_s;
            ramp.points.push(window(&ramp));
            ramp.critical_speed_m_per_s = die_out_speed(&ramp.points, settings.threshold_m);
            if ramp.critical_speed_m_per_s.is_some() {
                break;
            }
        }
        if speed <= settings.end_speed_m_per_s {
            break;
        }
    }
    ramp.wall_time_s = started.elapsed().as_secs_f64();
    Ok(ramp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_die_out_speed_interpolates_between_the_windows_around_the_threshold() {
        // A limit cycle of 7 mm down to 18.5 m/s, then collapsing linearly
        // (6 mm per m/s): it crosses 3 mm at 18.5 - 4 / 6 m/s.
        let points: Vec<RampPoint> = (0..20)
            .map(|i| {
                let speed = 24.0 - 0.5 * i as f64;
                let a = 7e-3 - 6e-3 * (18.5 - speed).max(0.0);
                RampPoint {
                    time_s: i as f64,
                    speed_m_per_s: speed,
                    amplitude_m: a.max(1e-4),
                }
            })
            .collect();
        let v = die_out_speed(&points, 3e-3).unwrap();
        assert!((v - (18.5 - 4.0 / 6.0)).abs() < 1e-9, "{v}");
        assert!(die_out_speed(&points[..5], 3e-3).is_none());
    }

    #[test]
    fn settings_are_checked() {
        assert!(RampSettings::default().check().is_ok());
        let bad = RampSettings {
            end_speed_m_per_s: 30.0,
            ..RampSettings::default()
        };
        assert!(bad.check().unwrap_err().contains("below the start speed"));
        let bad = RampSettings {
            rate_m_per_s2: 0.0,
            ..RampSettings::default()
        };
        assert!(bad.check().unwrap_err().contains("rate must be positive"));
    }
}
