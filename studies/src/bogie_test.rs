//! Virtual bogie characterisation tests on the wagon's test stand (the
//! `test_stand` template of `models::wagon`), as a rail engineer runs them:
//!
//! - warp: the wheelsets are held square (supports stiff in yaw, free
//!   laterally), the bolster held, and the side frames turned through a
//!   slow cycle. That is the bogie's parallelogram (its frames turned against
//!   its bolster and wheelsets) seen from the bolster: the box crowns turn
//!   under the pedestal roofs and the wedges in their pockets, the contacts
//!   that resist warp on track. The moment is the actuators' on the frames.
//! - rotation: the car body held, the bogie (bolster and wheelsets, the
//!   frames following) turned under it through a cycle: the moment is the
//!   centre plate's and side bearings' resistance, and the X factor is the
//!   moment while turning over the wheelbase times the axle load (EN
//!   14363's bogie rotational resistance factor).
//!
//! The command is `amplitude sin(2 pi t / period)`, its amplitude growing
//! over the first quarter period so the bogie starts from rest; the run
//! lasts that first loading and one full cycle. Both bogies are on the
//! stand; the leading (front) bogie is measured.

use crate::vehicle::HuntingVehicle;
use runtime::solver::{Park, Recorder, SolveError, SolveStats, StopReason};
use runtime::wheel_rail::element::MIN_SPEED;
use serde::Serialize;

/// Which test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum BogieTest {
    /// The side frames turned against the bolster and the wheelsets.
    Warp,
    /// The bolster turned under the car body.
    Rotation,
}

/// The stand's settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StandSettings {
    /// Amplitude of the driven angle [rad].
    pub amplitude_rad: f64,
    /// Period of the cycle [s].
    pub period_s: f64,
    /// Stiffness of the supports and holds [N/m] (rotational holds: this
    /// times 1 m2, N m/rad).
    pub support_stiffness_n_per_m: f64,
    /// Stiffness of the actuators in yaw [N m/rad].
    pub actuator_stiffness_n_m_per_rad: f64,
    /// How far the supports raise the wheelsets off the rails [m].
    pub lift_m: f64,
    /// Time at rest on the stand before the cycle, to settle [s].
    pub settling_s: f64,
}

impl Default for StandSettings {
    fn default() -> Self {
        StandSettings {
            amplitude_rad: 10e-3,
            period_s: 20.0,
            // 0.5 mm under an empty wheelset's 54 kN; the actuators 100 times
            // stiffer than the bogie's warp stiffness after breakout.
            support_stiffness_n_per_m: 1e8,
            actuator_stiffness_n_m_per_rad: 1e8,
            // Above the flanges (about 30 mm tall): the wheels clear the
            // rails whatever the wheelsets' lateral motion on the stand.
            lift_m: 40e-3,
            settling_s: 0.5,
        }
    }
}

impl StandSettings {
    pub fn check(&self) -> Result<(), String> {
        if !(self.amplitude_rad.is_finite()
            && self.amplitude_rad > 0.0
            && self.amplitude_rad <= 0.1)
        {
            return Err(format!(
                "--amplitude: the amplitude must be above 0 and at most 100 mrad, got {} mrad",
                self.amplitude_rad * 1e3
            ));
        }
        if !(self.period_s.is_finite() && self.period_s >= 1.0 && self.period_s <= 1000.0) {
            return Err(format!(
                "--period: the period must be between 1 s and 1000 s (a quasi-static cycle), got {} s",
                self.period_s
            ));
        }
        Ok(())
    }
}

/// Wheelbase of the bogie, 2a (reference-wagon.md section 1) [m].
pub const WHEELBASE: f64 = 1.85;

/// Slip below this counts as stuck [m/s] (a sticking group's slip is exactly 0).
const SLIP_SPEED: f64 = 1e-6;

/// The friction contact groups of the measured bogie: (label, output).
pub const CONTACT_GROUPS: [(&str, &str); 6] = [
    ("wedge columns", "front.slip_wedge_columns"),
    ("wedge slopes", "front.slip_wedge_slopes"),
    ("axle box roofs", "front.slip_axle_box_roofs"),
    ("pedestal jaws", "front.slip_pedestal_jaws"),
    ("centre plate", "front.slip_centre_plate"),
    ("side bearings", "front.slip_side_bearings"),
];

/// How long a contact group slipped.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroupSlip {
    pub group: &'static str,
    /// Share of the cycle (after the first quarter) in which any of its points slip.
    pub slip_share_of_cycle: f64,
    /// Share of the first loading quarter.
    pub slip_share_of_first_loading: f64,
}

/// The loop's figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoopFigures {
    /// Moment where the first loading stops being stiff (its first
    /// slip, or the peak before a stick-slip drop) [N m].
    pub breakout_moment_n_m: f64,
    /// Angle there [rad].
    pub breakout_angle_rad: f64,
    /// Secant slope of the first loading up to breakout [N m/rad].
    pub stiffness_before_breakout_n_m_per_rad: f64,
    /// Slope of the loop's centre line (the mean of its falling and rising
    /// branches) between -A/2 and +A/2 [N m/rad]: the stiffness once the
    /// contacts slide, with their friction taken out.
    pub stiffness_after_breakout_n_m_per_rad: f64,
    /// Largest |moment| over the cycle [N m].
    pub peak_moment_n_m: f64,
    /// Half the loop's height, averaged over the middle half of the swing
    /// (the friction moment the motion meets) [N m].
    pub friction_moment_n_m: f64,
    /// Energy the loop encloses over one cycle [J].
    pub dissipated_energy_j: f64,
}

/// A test's result: the record and its figures.
pub struct BogieTestResult {
    /// Time from the cycle's start [s].
    pub time: Vec<f64>,
    /// The driven angle [rad]: warp angle (frames against bolster), or the
    /// bolster against the car body.
    pub angle: Vec<f64>,
    /// The actuators' moment [N m].
    pub moment: Vec<f64>,
    /// Slip speed of each contact group, as [`CONTACT_GROUPS`] [m/s].
    pub slips: Vec<Vec<f64>>,
    pub figures: LoopFigures,
    pub groups: Vec<GroupSlip>,
    /// Mean vertical force of the measured bogie's wheelset supports: the
    /// axle load, 2 Q0 [N].
    pub axle_load_n: f64,
    /// Rotation only: the moment while turning (the friction moment) over
    /// the wheelbase times the axle load, M / (2a x 2 Q0).
    pub x_factor: Option<f64>,
    pub settling: SolveStats,
    pub solver: SolveStats,
    pub wall_time_s: f64,
}

/// Errors of a test.
#[derive(Debug)]
pub enum BogieTestError {
    BadInput(String),
    Solver(SolveError),
    /// The run finished but its record is unusable.
    Failed(String),
    /// The caller stopped the run (Ctrl-C): the loop so far.
    Interrupted(Box<PartialLoop>),
}

/// The record of a test stopped before its cycle was complete.
#[derive(Debug)]
pub struct PartialLoop {
    /// Time of the last accepted step [s].
    pub stopped_at_s: f64,
    pub time: Vec<f64>,
    /// As [`BogieTestResult::angle`] [rad].
    pub angle: Vec<f64>,
    /// As [`BogieTestResult::moment`] [N m].
    pub moment: Vec<f64>,
}

impl std::fmt::Display for BogieTestError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BogieTestError::BadInput(m) => f.write_str(m),
            BogieTestError::Solver(e) => write!(f, "the stand's simulation failed: {e}"),
            BogieTestError::Failed(m) => f.write_str(m),
            BogieTestError::Interrupted(p) => {
                write!(f, "the test was interrupted at t = {:.3} s", p.stopped_at_s)
            }
        }
    }
}

impl std::error::Error for BogieTestError {}

/// Recording interval [s].
const RECORD_INTERVAL: f64 = 1e-3;

fn recorded_output(record: &Recorder, name: &str) -> Result<Vec<f64>, BogieTestError> {
    record.output(name).map(<[f64]>::to_vec).ok_or_else(|| {
        BogieTestError::BadInput(format!(
            "the model has no output {name}: it is not a wagon of models/wagon.model, whose bogies have the test stand"
        ))
    })
}

/// The loop's angle and moment as recorded ([`BogieTestResult::angle`], [`BogieTestResult::moment`]).
fn recorded_loop(
    record: &Recorder,
    test: BogieTest,
) -> Result<(Vec<f64>, Vec<f64>), BogieTestError> {
    let state = |name: &str| {
        record
            .state_by_name(name)
            .map(<[f64]>::to_vec)
            .ok_or_else(|| BogieTestError::BadInput(format!("the model has no state {name}")))
    };
    Ok(match test {
        BogieTest::Warp => (
            recorded_output(record, "front.warp_angle")?,
            recorded_output(record, "front.stand.warp_moment")?,
        ),
        BogieTest::Rotation => {
            let bolster = state("front.bolster.rz")?;
            let car_body = state("car_body.rz")?;
            let angle = bolster.iter().zip(&car_body).map(|(b, c)| b - c).collect();
            (
                angle,
                recorded_output(record, "front.stand.rotation_moment")?,
            )
        }
    })
}

/// Puts `vehicle` on the stand for `test`, settles it, runs the cycle and
/// measures the loop. `go_on(t)` is called after each step; when it returns
/// false the test stops with [`BogieTestError::Interrupted`].
pub fn run_bogie_test(
    vehicle: &mut dyn HuntingVehicle,
    test: BogieTest,
    settings: &StandSettings,
    mut go_on: impl FnMut(f64) -> bool,
) -> Result<BogieTestResult, BogieTestError> {
    settings.check().map_err(BogieTestError::BadInput)?;
    let set = |vehicle: &mut dyn HuntingVehicle, name: &str, value: f64| {
        vehicle
            .set_parameter(name, value)
            .map_err(|e| BogieTestError::BadInput(format!("the stand's {name}: {e}")))
    };
    // The wheel/rail law needs rolling; the wheels are off the rails.
    vehicle.set_speed(MIN_SPEED);
    vehicle.set_irregularity(0.0, 9.0, 0.0);
    let k = settings.support_stiffness_n_per_m;
    let ka = settings.actuator_stiffness_n_m_per_rad;
    set(vehicle, "stand_stiffness", k)?;
    set(vehicle, "stand_lift", settings.lift_m)?;
    set(vehicle, "stand_period", settings.period_s)?;
    set(vehicle, "stand_bolster_yaw_stiffness", ka)?;
    set(vehicle, "stand_wheelset_yaw_stiffness", ka)?;
    let frame_stiffness = match test {
        BogieTest::Warp => ka,
        BogieTest::Rotation => 0.0,
    };
    set(vehicle, "stand_frame_yaw_stiffness", frame_stiffness)?;
    set(vehicle, "stand_bolster_yaw", 0.0)?;
    set(vehicle, "stand_frame_yaw", 0.0)?;
    let (mut y, settling) = vehicle
        .settle(settings.settling_s)
        .map_err(BogieTestError::Solver)?;
    match test {
        BogieTest::Warp => set(vehicle, "stand_frame_yaw", settings.amplitude_rad)?,
        BogieTest::Rotation => set(vehicle, "stand_bolster_yaw", settings.amplitude_rad)?,
    }
    let started = std::time::Instant::now();
    let end = 1.25 * settings.period_s;
    let mut record = Recorder::every(RECORD_INTERVAL);
    let solver = match Park::new(vehicle.solver_options()).integrate_until(
        vehicle,
        0.0,
        end,
        &mut y,
        &mut record,
        |t, _| go_on(t),
    ) {
        Ok(solver) => solver,
        Err(SolveError::Stopped(stop)) if stop.reason == StopReason::Interrupted => {
            let (angle, moment) = recorded_loop(&record, test)?;
            return Err(BogieTestError::Interrupted(Box::new(PartialLoop {
                stopped_at_s: stop.t,
                time: record.times().to_vec(),
                angle,
                moment,
            })));
        }
        Err(e) => return Err(BogieTestError::Solver(e)),
    };
    let wall_time_s = started.elapsed().as_secs_f64();
    let output = |name: &str| recorded_output(&record, name);
    let (angle, moment) = recorded_loop(&record, test)?;
    let time = record.times().to_vec();
    let slips = CONTACT_GROUPS
        .iter()
        .map(|(_, name)| output(name))
        .collect::<Result<Vec<_>, _>>()?;
    let quarter = time.partition_point(|&t| t < 0.25 * settings.period_s);
    let share = |s: &[f64]| {
        if s.is_empty() {
            0.0
        } else {
            s.iter().filter(|v| **v > SLIP_SPEED).count() as f64 / s.len() as f64
        }
    };
    let groups = CONTACT_GROUPS
        .iter()
        .zip(&slips)
        .map(|((group, _), s)| GroupSlip {
            group,
            slip_share_of_cycle: share(&s[quarter..]),
            slip_share_of_first_loading: share(&s[..quarter]),
        })
        .collect();
    let figures = loop_figures(&time, &angle, &moment, settings.period_s);
    let supports = [
        output("front.stand.support_force_front")?,
        output("front.stand.support_force_rear")?,
    ];
    let axle_load_n = supports
        .iter()
        .map(|s| s.iter().sum::<f64>() / s.len().max(1) as f64)
        .sum::<f64>()
        / 2.0;
    let x_factor = (test == BogieTest::Rotation)
        .then(|| figures.friction_moment_n_m / (WHEELBASE * axle_load_n));
    if !figures.peak_moment_n_m.is_finite() {
        return Err(BogieTestError::Failed(
            "the loop's moment is not finite: the stand's simulation diverged".into(),
        ));
    }
    Ok(BogieTestResult {
        time,
        angle,
        moment,
        slips,
        figures,
        groups,
        axle_load_n,
        x_factor,
        settling,
        solver,
        wall_time_s,
    })
}

/// The figures of a loop driven by `A sin(2 pi t / period)` from t = 0 for
/// 1.25 periods: the first quarter is the first loading (breakout and the
/// stiffness before it), the rest one full cycle (the stiffness after
/// breakout, the friction moment, the energy).
pub fn loop_figures(time: &[f64], angle: &[f64], moment: &[f64], period: f64) -> LoopFigures {
    let index = |t: f64| {
        time.partition_point(|&s| s < t)
            .min(time.len().saturating_sub(1))
    };
    let quarter = index(0.25 * period);
    let (breakout_angle_rad, breakout_moment_n_m) =
        breakout(&angle[..=quarter], &moment[..=quarter]);
    let stiffness_before_breakout_n_m_per_rad = if breakout_angle_rad.abs() > 0.0 {
        breakout_moment_n_m / breakout_angle_rad
    } else {
        0.0
    };
    let cycle = quarter..time.len();
    let peak_moment_n_m = moment[cycle.clone()]
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    // The middle half of each branch, the angle between +A/2 and -A/2:
    // falling over T 5/12..7/12, rising over T 11/12..13/12.
    let at = |fraction: f64| index(fraction * period);
    let (fall_up, fall_down, rise_down, rise_up) = (
        at(5.0 / 12.0),
        at(7.0 / 12.0),
        at(11.0 / 12.0),
        at(13.0 / 12.0),
    );
    // Half the loop's height, averaged over those halves: the angle runs
    // symmetrically about zero there, so the elastic part cancels, and the
    // mean takes out the stick-slip ringing one instant would catch (at a
    // 4 s period a round-off change moved the moment at the zero crossing
    // by 3 %).
    let mean = |from: usize, to: usize| {
        let window = &moment[from..=to.max(from)];
        window.iter().sum::<f64>() / window.len() as f64
    };
    let friction_moment_n_m = (mean(rise_down, rise_up) - mean(fall_up, fall_down)) / 2.0;
    // The loop's centre line (the mean of its falling and rising branches,
    // which takes out a symmetric friction) between -A/2 and +A/2.
    let centre = |i: usize, j: usize, v: &[f64]| 0.5 * (v[i] + v[j]);
    let span = centre(fall_up, rise_up, angle) - centre(fall_down, rise_down, angle);
    let stiffness_after_breakout_n_m_per_rad = if span > 0.0 {
        (centre(fall_up, rise_up, moment) - centre(fall_down, rise_down, moment)) / span
    } else {
        0.0
    };
    let dissipated_energy_j = cycle
        .clone()
        .skip(1)
        .map(|i| 0.5 * (moment[i] + moment[i - 1]) * (angle[i] - angle[i - 1]))
        .sum::<f64>()
        .abs();
    LoopFigures {
        breakout_moment_n_m,
        breakout_angle_rad,
        stiffness_before_breakout_n_m_per_rad,
        stiffness_after_breakout_n_m_per_rad,
        peak_moment_n_m,
        friction_moment_n_m,
        dissipated_energy_j,
    }
}

/// Where the first loading stops being stiff: its point farthest above
/// the chord from its start to its end (the knee of a stiff-then-soft
/// curve; the peak of a stick-slip drop); (angle, moment) there.
fn breakout(angle: &[f64], moment: &[f64]) -> (f64, f64) {
    let (Some(&a_end), Some(&m_end)) = (angle.last(), moment.last()) else {
        return (0.0, 0.0);
    };
    if a_end <= 0.0 {
        return (0.0, 0.0);
    }
    let above = |i: usize| moment[i] - m_end * angle[i] / a_end;
    let knee = (0..angle.len())
        .max_by(|&i, &j| above(i).total_cmp(&above(j)))
        .unwrap_or(0);
    (angle[knee], moment[knee])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A spring kp in parallel with a Jenkins element (a spring k in series
    /// with a slider of strength F), driven as the stand drives: the loop's
    /// figures are known exactly.
    #[test]
    fn a_spring_and_slider_loop_gives_its_stiffnesses_breakout_and_friction() {
        let (kp, k, f, a, period) = (0.5e6, 2e6, 3e3, 10e-3, 20.0);
        let n = 25_000;
        let (mut time, mut angle, mut moment) = (vec![], vec![], vec![]);
        let mut slider = 0.0_f64;
        for i in 0..=n {
            let t = 1.25 * period * i as f64 / n as f64;
            let x = a * (TAU * t / period).sin() * (4.0 * t / period).min(1.0);
            let m = k * (x - slider);
            let m = if m > f {
                slider = x - f / k;
                f
            } else if m < -f {
                slider = x + f / k;
                -f
            } else {
                m
            };
            time.push(t);
            angle.push(x);
            moment.push(kp * x + m);
        }
        let fig = loop_figures(&time, &angle, &moment, period);
        let near = |a: f64, b: f64, tol: f64| (a / b - 1.0).abs() < tol;
        assert!(
            near(fig.stiffness_before_breakout_n_m_per_rad, k + kp, 1e-2),
            "{fig:?}"
        );
        assert!(
            near(fig.stiffness_after_breakout_n_m_per_rad, kp, 1e-6),
            "{fig:?}"
        );
        assert!(near(fig.breakout_angle_rad, f / k, 1e-2), "{fig:?}");
        assert!(
            near(fig.breakout_moment_n_m, (k + kp) * f / k, 1e-2),
            "{fig:?}"
        );
        assert!(near(fig.peak_moment_n_m, kp * a + f, 1e-6), "{fig:?}");
        assert!(near(fig.friction_moment_n_m, f, 1e-3), "{fig:?}");
        // The loop's area: 4 F (A - F / k).
        assert!(
            near(fig.dissipated_energy_j, 4.0 * f * (a - f / k), 1e-3),
            "{fig:?}"
        );
    }
}
