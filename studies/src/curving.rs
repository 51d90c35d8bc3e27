//! A curving run (docs/curving.md): the wagon settles on straight track,
//! runs through a clothoid into a circular curve with cant (or along the
//! alignment of a track file), and runs on until it is steady. The steady
//! curving result (each wheelset's place and angle of attack, the
//! wheel/rail forces per wheel, the bogies' turn under the car body) is
//! the mean over the end of the run; the safety and wear quantities of
//! EN 14363 (`crate::assessment`) are taken over the whole run,
//! transition included.

use crate::assessment::{assess, output, wheelset_output, Assessment, WHEELSETS};
use crate::hunting::{check_speed, run_from_settled, HuntingError, SettledRun, SETTLING_TIME};
use crate::vehicle::{HuntingVehicle, LEADING_WHEELSET_X};
use runtime::solver::{Recorder, SolveStats};
use runtime::track::{alignment, Alignment};
use serde::{Deserialize, Serialize};

/// The base a cant height is measured over on standard gauge (EN 13803): a
/// cant h turns the track plane by asin(h / 1.5 m) [m].
pub const CANT_BASE: f64 = 1.5;
/// Standard gravity, as the wagon model's field has it [m/s^2].
pub const GRAVITY: f64 = 9.81;
/// Distance the leading wheelset runs on straight track before the
/// transition [m].
pub const RUN_IN: f64 = 5.0;
/// Length of the end of the run the steady values are the mean of [m].
pub const STEADY_WINDOW: f64 = 40.0;
/// One curving case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvingCase {
    #[serde(rename = "speed_m_per_s")]
    pub speed: f64,
    /// The track's line.
    #[serde(flatten)]
    pub line: CurvingLine,
    /// Distance the vehicle runs in the circular curve once it is all in it [m].
    #[serde(rename = "steady_m")]
    pub steady: f64,
}

/// The line a curving case runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum CurvingLine {
    /// Straight track, a clothoid, then a circular curve.
    EntryCurve {
        /// Curve radius, positive for a curve to the left [m].
        #[serde(rename = "radius_m")]
        radius: f64,
        /// Cant: the outer rail's height over the inner one on 1500 mm [m].
        #[serde(rename = "cant_m")]
        cant: f64,
        /// Length of the clothoid from straight track into the curve [m].
        #[serde(rename = "transition_m")]
        transition: f64,
    },
    /// A track file's alignment: the run follows it from its first point
    /// on, and the steady values are those after its last point.
    File { alignment_file: TrackFile },
}

/// The alignment of a track file as a curving case runs it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackFile {
    /// The file, as given.
    pub path: String,
    /// Its points: distance from its first point [m], curvature [1/m],
    /// cant [rad].
    #[serde(skip)]
    pub points: Vec<[f64; 3]>,
}

/// Sharpest curve a case may take (R = 100 m) [1/m].
const MAX_CURVATURE: f64 = 0.01;
/// Largest cant angle a case may take (200 mm on 1500 mm) [rad].
const MAX_CANT_ANGLE: f64 = 0.1337;

/// The curving case's checks, with what to give instead.
impl CurvingCase {
    pub fn check(&self) -> Result<(), HuntingError> {
        check_speed(self.speed)?;
        let bad = |m: String| Err(HuntingError::BadCase(m));
        if !(self.steady.is_finite() && self.steady >= STEADY_WINDOW) {
            return bad(format!(
                "--steady: the run in the curve must be at least {STEADY_WINDOW} m (the steady \
                 values are its last {STEADY_WINDOW} m), got {} m",
                self.steady
            ));
        }
        match &self.line {
            CurvingLine::File {
                alignment_file: file,
            } => {
                if file
                    .points
                    .first()
                    .is_none_or(|p| p[1] != 0.0 || p[2] != 0.0)
                {
                    return bad(format!(
                        "--alignment {}: the first point must be on straight track (curvature \
                         0, cant 0), since the wagon settles on straight track before it",
                        file.path
                    ));
                }
                for (i, &[s, k, c]) in file.points.iter().enumerate() {
                    if !(k.abs() <= MAX_CURVATURE && c.abs() <= MAX_CANT_ANGLE) {
                        return bad(format!(
                            "--alignment {}: point {} (at {s} m): curvature {k} 1/m and cant \
                             {c} rad must be within +-{MAX_CURVATURE} 1/m (R 100 m) and \
                             +-{MAX_CANT_ANGLE} rad (200 mm)",
                            file.path,
                            i + 1
                        ));
                    }
                }
            }
            &CurvingLine::EntryCurve {
                radius,
                cant,
                transition,
            } => {
                if !(radius.is_finite() && radius.abs() >= 100.0) {
                    return bad(format!(
                        "--radius: the curve radius must be 100 m or more (negative for a curve \
                         to the right), got {radius} m"
                    ));
                }
                if !(cant.is_finite() && cant.abs() <= 0.2) {
                    return bad(format!(
                        "--cant: the cant must be within +-200 mm, got {} mm",
                        cant * 1e3
                    ));
                }
                if !(transition.is_finite() && transition >= 1.0) {
                    return bad(format!(
                        "--transition: the transition must be 1 m or longer, got {transition} m"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The line from the transition's start: (distance [m], curvature
    /// [1/m], cant [rad]), the file's points or the entry of the curve.
    pub fn points(&self) -> Vec<[f64; 3]> {
        match self.line {
            CurvingLine::File {
                alignment_file: ref file,
            } => file.points.clone(),
            CurvingLine::EntryCurve {
                radius,
                cant,
                transition,
            } => vec![
                [0.0, 0.0, 0.0],
                [
                    transition,
                    1.0 / radius,
                    (cant / CANT_BASE).asin() * radius.signum(),
                ],
            ],
        }
    }

    /// The line with its first point at `start` [m].
    pub fn alignment(&self, start: f64) -> Result<Alignment, HuntingError> {
        let points: Vec<(f64, f64, f64)> = self
            .points()
            .iter()
            .map(|p| (p[0] + start, p[1], p[2]))
            .collect();
        Alignment::from_points(&points).map_err(|e| HuntingError::BadCase(e.to_string()))
    }

    /// The line's last point, which holds for the steady run.
    fn last_point(&self) -> [f64; 3] {
        self.points().last().copied().unwrap_or_default()
    }

    /// Curvature of the steady run, 1 / R [1/m].
    pub fn curvature(&self) -> f64 {
        self.last_point()[1]
    }

    /// The cant of the steady run as the model's angle, positive raising
    /// the right rail (the outer one in a left curve) [rad].
    pub fn cant_angle(&self) -> f64 {
        self.last_point()[2]
    }

    /// Lateral acceleration of the steady run that the cant does not
    /// balance, in the track plane, to the left [m/s^2].
    pub fn lateral_acceleration(&self) -> f64 {
        let c = self.cant_angle();
        self.speed * self.speed * self.curvature() * c.cos() - GRAVITY * c.sin()
    }

    /// [`Self::lateral_acceleration`] toward the outside of the curve
    /// (to the right on straight track) [m/s^2].
    pub fn unbalanced_acceleration(&self) -> f64 {
        let outside = if self.curvature() < 0.0 { -1.0 } else { 1.0 };
        self.lateral_acceleration() * outside
    }

    /// Simulated time after settling: run-in, the line to its last point,
    /// the whole wagon past it (its two leading-wheelset distances), the
    /// steady run.
    pub fn duration(&self) -> f64 {
        (RUN_IN + self.last_point()[0] + 2.0 * LEADING_WHEELSET_X + self.steady) / self.speed
    }
}

/// A wheel's steady values (the mean over the steady window).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SteadyWheel {
    pub vertical_force_n: f64,
    /// The wheel's lateral force on its rail, positive outward [N].
    pub lateral_force_n: f64,
    pub y_over_q: f64,
    pub t_gamma_n: f64,
}

/// A wheelset's steady curving.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SteadyWheelset {
    pub wheelset: String,
    /// Lateral place on the track under it, positive to the left [m].
    pub lateral_m: f64,
    /// Angle of attack: yaw against the track under it, positive to the left [rad].
    pub attack_angle_rad: f64,
    /// Lateral force of the wheelset on the track, positive to the left [N].
    pub track_shift_force_n: f64,
    pub left: SteadyWheel,
    pub right: SteadyWheel,
}

#[derive(Clone, Debug, Serialize)]
pub struct CurvingSummary {
    /// The acceleration the cant leaves unbalanced [m/s^2].
    pub unbalanced_acceleration_m_per_s2: f64,
    pub steady: Vec<SteadyWheelset>,
    /// Each bogie's turn under the car body, steady (front, rear) [rad].
    pub bogie_rotation_rad: [f64; 2],
    /// Lateral force balance over the steady window: the wheel/rail forces
    /// on the wheelsets equal the vehicle's mass times the unbalanced
    /// acceleration, plus the rate at which the vehicle's lateral momentum
    /// changed over the window (the part of the motion that is not steady) [N].
    pub lateral_rail_forces_n: f64,
    pub mass_times_unbalanced_acceleration_n: f64,
    pub lateral_momentum_rate_n: f64,
    pub vehicle_mass_kg: f64,
    /// Static wheel load, the mean of the eight after settling [N].
    pub static_wheel_load_n: f64,
    pub assessment: Assessment,
    pub settling: SolveStats,
    pub solver: SolveStats,
    pub wall_time_s: f64,
}

/// Histories and summary of a curving run.
pub struct CurvingResult {
    /// Times from the end of settling [s].
    pub time: Vec<f64>,
    pub record: Recorder,
    pub summary: CurvingSummary,
}

impl CurvingResult {
    /// Distance run from the end of settling [m].
    pub fn distance(&self, speed: f64) -> Vec<f64> {
        self.time.iter().map(|t| t * speed).collect()
    }
}

/// Mean of the samples from `from` on.
fn mean_from(v: &[f64], from: usize) -> f64 {
    let tail = &v[from.min(v.len())..];
    tail.iter().sum::<f64>() / tail.len().max(1) as f64
}

/// Runs a curving case: settle on straight track, then the curve.
pub fn run_curving(
    vehicle: &mut dyn HuntingVehicle,
    case: &CurvingCase,
    mut progress: impl FnMut(f64),
) -> Result<CurvingResult, HuntingError> {
    case.check()?;
    vehicle
        .set_parameter("speed", case.speed)
        .map_err(|e| HuntingError::BadCase(format!("the speed: {e}")))?;
    vehicle.set_speed(case.speed);
    vehicle.set_irregularity(0.0, 9.0, 0.0);
    // The frame at the vehicle's centre reaches the line's first point when
    // the leading wheelset has run RUN_IN past the settling.
    let start = case.speed * SETTLING_TIME + LEADING_WHEELSET_X + RUN_IN;
    let line = alignment::register(case.alignment(start)?);
    // Straight track while settling.
    let set_alignment = |vehicle: &mut dyn HuntingVehicle, handle: f64| {
        vehicle
            .set_parameter("alignment", handle)
            .map_err(|e| HuntingError::BadCase(format!("the model's alignment: {e}")))
    };
    set_alignment(vehicle, 0.0)?;
    let (mut y, settling) = vehicle
        .settle(SETTLING_TIME)
        .map_err(HuntingError::Solver)?;
    set_alignment(vehicle, line)?;
    let options = vehicle.solver_options();
    let SettledRun {
        time,
        record,
        solver,
        wall_time_s,
    } = run_from_settled(vehicle, &mut y, case.duration(), options, &mut progress)?;
    let bodies = vehicle.bodies();
    let summary = summarise(case, &time, &record, &bodies, settling, solver, wall_time_s)?;
    Ok(CurvingResult {
        time,
        record,
        summary,
    })
}

fn summarise(
    case: &CurvingCase,
    time: &[f64],
    record: &Recorder,
    bodies: &[runtime::RigidBody],
    settling: SolveStats,
    solver: SolveStats,
    wall_time_s: f64,
) -> Result<CurvingSummary, HuntingError> {
    let end = time.last().copied().unwrap_or(0.0);
    let from = time.partition_point(|&t| t < end - STEADY_WINDOW / case.speed);
    let mut steady = Vec::new();
    let mut lateral_rail_forces_n = 0.0;
    for w in WHEELSETS {
        let out = |name: &str| output(record, &wheelset_output(w, name));
        let wheel = |side: &str| -> Result<SteadyWheel, HuntingError> {
            let q = mean_from(out(&format!("wheel_load_{side}"))?, from);
            let y = mean_from(out(&format!("wheel_lateral_{side}"))?, from);
            Ok(SteadyWheel {
                vertical_force_n: q,
                lateral_force_n: y,
                y_over_q: y / q,
                t_gamma_n: mean_from(out(&format!("t_gamma_{side}"))?, from),
            })
        };
        let rail_y = mean_from(out("rail_force_y")?, from);
        lateral_rail_forces_n += rail_y;
        steady.push(SteadyWheelset {
            wheelset: format!("{}.wheelset_{}", w.0, w.1),
            lateral_m: mean_from(out("track_lateral")?, from),
            attack_angle_rad: mean_from(out("attack_angle")?, from),
            track_shift_force_n: -rail_y,
            left: wheel("left")?,
            right: wheel("right")?,
        });
    }
    let (assessment, static_wheel_load_n) = assess(time, record, case.speed)?;
    let rotation =
        |b: &str| output(record, &format!("{b}.bogie_rotation")).map(|v| mean_from(v, from));
    let vehicle_mass_kg = bodies.iter().map(|b| b.mass).sum();
    // The vehicle's lateral momentum at the window's ends.
    let mut momentum = [0.0; 2];
    for b in bodies {
        let v = record
            .state_by_name(&format!("{}.vy", b.name))
            .ok_or_else(|| {
                HuntingError::BadCase(format!("the model has no state {}.vy", b.name))
            })?;
        let last = v.len().saturating_sub(1);
        momentum[0] += b.mass * v.get(from.min(last)).copied().unwrap_or(0.0);
        momentum[1] += b.mass * v.get(last).copied().unwrap_or(0.0);
    }
    let span = end - time.get(from).copied().unwrap_or(end);
    let a_u = case.lateral_acceleration();
    Ok(CurvingSummary {
        unbalanced_acceleration_m_per_s2: case.unbalanced_acceleration(),
        steady,
        bogie_rotation_rad: [rotation("front")?, rotation("rear")?],
        lateral_rail_forces_n,
        mass_times_unbalanced_acceleration_n: vehicle_mass_kg * a_u,
        lateral_momentum_rate_n: if span > 0.0 {
            (momentum[1] - momentum[0]) / span
        } else {
            0.0
        },
        vehicle_mass_kg,
        static_wheel_load_n,
        assessment,
        settling,
        solver,
        wall_time_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cant_deficiency_of_a_case() {
        // 600 m, 20 m/s, 100 mm: 400 / 600 - 9.81 x 0.1 / 1.5 x cos = 0.013 m/s2.
        let entry = |radius: f64| CurvingLine::EntryCurve {
            radius,
            cant: 0.1,
            transition: 60.0,
        };
        let case = CurvingCase {
            speed: 20.0,
            line: entry(600.0),
            steady: 100.0,
        };
        let c = (0.1f64 / 1.5).asin();
        let a = 400.0 / 600.0 * c.cos() - 9.81 * c.sin();
        assert!((case.unbalanced_acceleration() - a).abs() < 1e-12);
        let right = CurvingCase {
            line: entry(-600.0),
            ..case.clone()
        };
        assert!((right.unbalanced_acceleration() - a).abs() < 1e-12);
        assert!(right.cant_angle() < 0.0 && case.cant_angle() > 0.0);
        assert!(CurvingCase {
            line: entry(50.0),
            ..case.clone()
        }
        .check()
        .is_err());
        assert!(CurvingCase {
            steady: 10.0,
            ..case.clone()
        }
        .check()
        .is_err());
    }

    #[test]
    fn a_case_records_only_the_line_it_runs() {
        let case = CurvingCase {
            speed: 20.0,
            line: CurvingLine::File {
                alignment_file: TrackFile {
                    path: "line.csv".into(),
                    points: vec![[0.0, 0.0, 0.0], [50.0, 1.0 / 600.0, 0.0]],
                },
            },
            steady: 100.0,
        };
        let json = serde_json::to_value(&case).unwrap();
        assert_eq!(json["alignment_file"]["path"], "line.csv");
        assert!(json.get("radius_m").is_none() && json.get("cant_m").is_none());
        let entry = CurvingCase {
            line: CurvingLine::EntryCurve {
                radius: 300.0,
                cant: 0.1,
                transition: 40.0,
            },
            ..case
        };
        let json = serde_json::to_value(&entry).unwrap();
        assert_eq!(
            (json["radius_m"].as_f64(), json.get("alignment_file")),
            (Some(300.0), None)
        );
    }
}
