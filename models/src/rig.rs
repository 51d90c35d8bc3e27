//! The friction-wedge test rig of reference-wagon.md section 4: the bolster, driven
//! vertically or laterally, between two fixed side frames, with four 6-DoF
//! friction wedges pressed by their springs against the side-frame columns
//! and the bolster pockets. Geometry and every number not in reference-wagon.md are listed
//! with their sources in `models/ASSUMPTIONS.md`.
//!
//! Axes: x forward, y lateral (left +), z up, heights above the rail top.
//! A wedge is a right triangular prism, 45 deg: vertical face (against the
//! column) and bottom (on its spring) 0.2 m, width 0.14 m; its c.g. lies a
//! third of the way in from the vertical face and up from the bottom.
//! In the wedge template (`models/library/friction_wedge.model`), `e` (front +1 / rear -1) mirrors x and `s` (left +1 /
//! right -1) mirrors y.

use model_dsl::model;
use runtime::solver::{Park, ParkOptions, Recorder, SolveError, SolveStats, StopReason};
use runtime::System;
use serde::Serialize;

model! {
    /// Bolster and four friction wedges between fixed side frames (reference-wagon.md section 4).
    pub struct WedgeRig;
    gravity: 9.81 m/s2;
    params {
        /// Normal stiffness of every wedge contact (Table 2.3: 58 MN/m).
        kc: 58 MN/m,
        /// Damping ratio of the wedge contacts: Cc = 2 zeta sqrt(Kc 21 kg).
        zeta: 0.1,
        /// Amplitude of the bolster's harmonic displacement.
        amplitude: 5 mm,
        frequency: 5.47 Hz,
        /// 1 for a vertical drive, else 0.
        vertical: 1,
        /// 1 for a lateral drive, else 0.
        lateral: 0,
        /// The drive starts after this settling time.
        drive_start: 0.05 s,
        /// Static force of each wedge spring (empty car: 585 kN/m x 8.13 mm).
        wedge_preload: 4.755 kN,
        /// Static force of each bolster nest (empty car: 2930 kN/m x 8.13 mm).
        nest_preload: 23.81 kN,
    }
    // The wedges: the bogie's (models/library/friction_wedge.model, shared
    // with the wagon), every face with the rig's contact stiffness and damping.
    include "library/friction_wedge.model";
    // The side frames, the right one the mirror image of the left.
    body side_frame[s] for s in (left, right) mirrored: fixed at (0, side_frame_y, 0.480 m) {
        marker column[e] for e in (front, rear) at (e * (wedge_x + wedge_centroid), 0, 0.087 m) rotated (0, -e * 90 deg, 0);
        marker seat[e] for e in (front, rear) at (e * wedge_x, 0, 0.087 m - wedge_centroid);
        marker nest at (0, 0, 0.071 m);
    }
    body bolster {
        mass: 596 kg,
        inertia: (323, 7.25, 326.3) kg m2,
        at: (0, 0, 0.701 m),
        joint: prescribed {
            y: lateral * amplitude * sin(2 * pi * frequency * max(t - drive_start, 0)),
            z: vertical * amplitude * sin(2 * pi * frequency * max(t - drive_start, 0)),
        },
        // Pocket slopes through the top edge of each wedge's inclined face,
        // normal (e, 0, -1) / sqrt 2 toward the wedge.
        marker slope[s][e] for s in (left, right), e in (front, rear) at (e * (wedge_x + wedge_centroid), s * side_frame_y, 0.567 m + 0.4 m / 3 - 0.701 m) rotated (0, e * 135 deg, 0);
        // Pocket walls level with the wedge's side walls (0.07 m either side
        // of its c.g.); the 1 mm gap is the contacts' clearance.
        marker wall_plus[s][e] for s in (left, right), e in (front, rear) at (e * wedge_x, s * side_frame_y + 0.07 m, -0.134 m) rotated (90 deg, 0, 0);
        marker wall_minus[s][e] for s in (left, right), e in (front, rear) at (e * wedge_x, s * side_frame_y - 0.07 m, -0.134 m) rotated (-90 deg, 0, 0);
        marker nest[s] for s in (left, right) at (0, s * side_frame_y, -0.15 m);
    }
    // Bolster nests (Table 2.2; bending 97 kN m/rad in roll, 73 in pitch).
    spring nest[s] for s in (left, right): bushing(side_frame[s].nest -> bolster.nest[s]) {
        k: (2397 kN/m, 2397 kN/m, 2930 kN/m, 97 kN m/rad, 73 kN m/rad, 25 kN m/rad),
        preload: (0, 0, nest_preload, 0, 0, 0),
    }
    instance wedge[s][e] for s in (left, right), e in (front, rear) = friction_wedge(s, e,
        preload: wedge_preload, kc: kc, cc: 2 * zeta * sqrt(kc * 21 kg));
    output bolster_y = bolster.y;
    output bolster_z = bolster.z;
    output bolster_vy = bolster.vy;
    output bolster_vz = bolster.vz;
    // Contact force on the bolster, the force the source plots (its Figure
    // 2.6: "Lateral Contact Force on Bolster"): the wedges' slope and wall
    // contacts. A contact's force is reported on the wedge, so the bolster
    // feels its opposite. The nests push the bolster directly; their force
    // is reported apart (with the contacts' it is what the drive carries).
    output bolster_contact_fz = -sum(wedge_*.slope.fz) - sum(wedge_*.wall_*.fz);
    output bolster_contact_fy = -sum(wedge_*.slope.fy) - sum(wedge_*.wall_*.fy);
    output bolster_nest_fz = sum(nest_*.fz);
    output bolster_nest_fy = sum(nest_*.fy);
}

/// Which way the bolster is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Vertical,
    Lateral,
}

/// Static load on the springs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Load {
    /// The empty car: car body (12.4 t, half per bogie) and bolster on the springs.
    Empty,
    /// Static spring deflection raised to 30 mm (reference-wagon.md section 4).
    Loaded,
}

/// Each wedge's slip outputs: contact groups A (column), B (slope), C (walls).
pub const SLIP_GROUPS: [&str; 3] = ["column_slip", "slope_slip", "wall_slip"];

/// Masses and stiffnesses the static preload follows from (Tables 2.1, 2.2).
use crate::wagon::mass::{
    BOLSTER as BOLSTER_MASS, CAR_BODY_EMPTY as CAR_BODY_MASS, WEDGE as WEDGE_MASS,
};
use crate::wagon::{GRAVITY as G, NEST_KZ, WEDGE_SPRING_KZ};
const NEST_KX: f64 = 2397e3;
const WEDGE_SPRING_KX: f64 = 479e3;
/// Loaded static deflection of the springs (reference-wagon.md section 4).
const LOADED_DEFLECTION: f64 = 0.030;
/// Settling time before the drive starts (wedges find their equilibrium
/// under friction; ASSUMPTIONS.md).
pub const DRIVE_START: f64 = 0.05;
/// Wedge instances, in output order.
pub const WEDGES: [&str; 4] = [
    "wedge_left_front",
    "wedge_left_rear",
    "wedge_right_front",
    "wedge_right_rear",
];

impl Load {
    /// Static deflection of the springs: the empty car's share, or 30 mm.
    /// Empty: (m_b + m_c / 2) g on two nests and four wedge springs.
    pub fn static_deflection(self) -> f64 {
        match self {
            Load::Empty => {
                (BOLSTER_MASS + 0.5 * CAR_BODY_MASS) * G / (2.0 * NEST_KZ + 4.0 * WEDGE_SPRING_KZ)
            }
            Load::Loaded => LOADED_DEFLECTION,
        }
    }

    /// The bolster's vertical resonance the source drives the rig at (reference-wagon.md section 4).
    pub fn resonance(self) -> f64 {
        match self {
            Load::Empty => 5.47,
            Load::Loaded => 2.41,
        }
    }
}

/// One rig run: drive, load and wedge contact parameters, all SI.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigCase {
    pub direction: Direction,
    pub load: Load,
    /// Normal stiffness of the wedge contacts, N/m.
    pub kc: f64,
    /// Damping ratio of the wedge contacts.
    pub zeta: f64,
    /// Drive amplitude, m.
    pub amplitude: f64,
    /// Drive frequency, Hz.
    pub frequency: f64,
    /// Time driven (after the settling time), s.
    pub duration: f64,
}

impl RigCase {
    /// The source's case: 5 mm at the bolster resonance vertically (5.47 Hz
    /// empty, 2.41 Hz loaded) or at 1 Hz laterally, Kc = 58 MN/m, zeta = 0.1,
    /// three cycles.
    pub fn new(direction: Direction, load: Load) -> RigCase {
        let frequency = match direction {
            Direction::Vertical => load.resonance(),
            Direction::Lateral => 1.0,
        };
        RigCase {
            direction,
            load,
            kc: 58e6,
            zeta: 0.1,
            amplitude: 5e-3,
            frequency,
            duration: 3.0 / frequency,
        }
    }

    /// Checks every parameter; the error says which is out of range and how to fix it.
    pub fn validate(&self) -> Result<(), RigError> {
        let check = |name: &str, v: f64, ok: bool, hint: &str| {
            if ok && v.is_finite() {
                Ok(())
            } else {
                Err(RigError::BadCase(format!("{name} = {v}: {hint}")))
            }
        };
        check(
            "kc",
            self.kc,
            self.kc > 0.0,
            "the contact stiffness must be positive, e.g. 58MN/m",
        )?;
        check(
            "zeta",
            self.zeta,
            self.zeta >= 0.0,
            "the damping ratio must be >= 0, e.g. 0.1",
        )?;
        check(
            "amplitude",
            self.amplitude,
            self.amplitude > 0.0 && self.amplitude <= 0.025,
            "the amplitude must be positive and at most 25 mm (the wedges leave their pockets beyond), e.g. 5mm",
        )?;
        check(
            "frequency",
            self.frequency,
            self.frequency > 0.0 && self.frequency <= 50.0,
            "the frequency must be in (0, 50] Hz, e.g. 5.47Hz",
        )?;
        let cycles = self.duration * self.frequency;
        check(
            "duration",
            self.duration,
            cycles >= 1.0 && self.duration <= 600.0,
            "the duration must cover at least one drive cycle and at most 600 s",
        )
    }

    /// The model with this case's parameters.
    pub fn model(&self) -> WedgeRig {
        let mut rig = WedgeRig::new();
        let p = &mut rig.params;
        p.kc = self.kc;
        p.zeta = self.zeta;
        p.amplitude = self.amplitude;
        p.frequency = self.frequency;
        let (v, l) = match self.direction {
            Direction::Vertical => (1.0, 0.0),
            Direction::Lateral => (0.0, 1.0),
        };
        p.vertical = v;
        p.lateral = l;
        p.drive_start = DRIVE_START;
        let d = self.load.static_deflection();
        p.wedge_preload = WEDGE_SPRING_KZ * d;
        p.nest_preload = NEST_KZ * d;
        rig
    }

    /// Initial state: each wedge moved from its drawn position (where the
    /// contacts just touch) to where, frictionless, its spring preload,
    /// weight and the column and slope contacts balance in x and z.
    pub fn initial_state(&self, rig: &WedgeRig) -> Result<Vec<f64>, RigError> {
        let mut y = vec![0.0; rig.n_states()];
        rig.initial_state(&mut y);
        let (dx_out, dz) =
            wedge_static_offset(self.kc, WEDGE_SPRING_KZ * self.load.static_deflection());
        for (wedge, e) in WEDGES.iter().zip([1.0, -1.0, 1.0, -1.0]) {
            for (axis, d) in [("x", e * dx_out), ("z", dz)] {
                let name = format!("{wedge}.wedge.{axis}");
                let i = WedgeRig::STATE_NAMES
                    .iter()
                    .position(|n| *n == name)
                    .ok_or_else(|| RigError::Failed(format!("the rig has no state {name}")))?;
                y[i] += d;
            }
        }
        Ok(y)
    }
}

/// Frictionless static offset of a wedge from touching contact: outward
/// (toward the column) and upward. Four points on each face, column normal
/// horizontal, slope normal at 45 deg; x: (4 Kc + kx) u = 4 Kc d_B / sqrt 2,
/// z: 4 Kc d_B / sqrt 2 = F_w - m g - kz dz with the slope penetration
/// d_B = (dz - u) / sqrt 2.
fn wedge_static_offset(kc: f64, spring_force: f64) -> (f64, f64) {
    let kx = WEDGE_SPRING_KX;
    let kz = WEDGE_SPRING_KZ;
    let ratio = 2.0 * kc / (6.0 * kc + kx);
    let dz = (spring_force - WEDGE_MASS * G) / (2.0 * kc * (1.0 - ratio) + kz);
    (ratio * dz, dz)
}

/// Why a rig run failed.
#[derive(Debug)]
pub enum RigError {
    /// A case parameter is out of range; the message says which and how to fix it.
    BadCase(String),
    /// The solver stopped.
    Solver(SolveError),
    Failed(String),
}

impl RigError {
    /// Whether the run was stopped by its caller ([`run_until`]).
    pub fn interrupted(&self) -> bool {
        matches!(self, RigError::Solver(SolveError::Stopped(s)) if s.reason == StopReason::Interrupted)
    }
}

impl std::fmt::Display for RigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RigError::BadCase(m) | RigError::Failed(m) => write!(f, "rig: {m}"),
            RigError::Solver(e) => write!(f, "rig: the solver stopped: {e}"),
        }
    }
}

impl std::error::Error for RigError {}

/// Figures of one run, over its last full drive cycle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigSummary {
    /// Energy the drive puts into the rig over the last full cycle,
    /// -integral of F v dt (F the contact force on the bolster along the
    /// drive; the nests, being elastic, give back over a cycle what they
    /// take), J.
    pub dissipated_energy_per_cycle: f64,
    /// Smallest and largest contact force on the bolster along the drive in that cycle, N.
    pub force_min: f64,
    pub force_max: f64,
    /// force_max - force_min, N.
    pub force_range: f64,
    /// The bolster's lateral contact force range in that cycle (a check of the lateral case), N.
    pub lateral_force_min: f64,
    pub lateral_force_max: f64,
    /// Solver work, whole run.
    pub solver: SolveStats,
    /// Wall time of the integration, s.
    pub wall_time: f64,
}

/// Sampled response of one run. `force` and `displacement` are along the
/// drive direction; the wedge columns are named `wedge_left_front.column_fx` etc.
#[derive(Clone, Debug)]
pub struct RigResult {
    pub case: RigCase,
    pub time: Vec<f64>,
    pub displacement: Vec<f64>,
    pub velocity: Vec<f64>,
    /// Vertical and lateral contact force on the bolster (the wedges'
    /// slope and wall contacts), N.
    pub vertical_force: Vec<f64>,
    pub lateral_force: Vec<f64>,
    /// Vertical and lateral force of the two nests on the bolster, N.
    pub vertical_nest_force: Vec<f64>,
    pub lateral_nest_force: Vec<f64>,
    /// Each wedge's contact forces (on the wedge, ground axes), N.
    pub wedge_forces: Vec<(String, Vec<f64>)>,
    /// Slip speed of each wedge's contact groups (`column_slip` A,
    /// `slope_slip` B, `wall_slip` C), m/s: 0 while the group sticks.
    pub wedge_slip: Vec<(String, Vec<f64>)>,
    pub summary: RigSummary,
}

impl RigResult {
    /// The contact force on the bolster along the drive.
    pub fn force(&self) -> &[f64] {
        match self.case.direction {
            Direction::Vertical => &self.vertical_force,
            Direction::Lateral => &self.lateral_force,
        }
    }

    /// Start and end times of the last full drive cycle.
    pub fn last_cycle_times(&self) -> (f64, f64) {
        let period = 1.0 / self.case.frequency;
        let last = self.time[self.time.len() - 1];
        let cycles = ((last - DRIVE_START) / period + 1e-9).floor();
        let t_end = DRIVE_START + cycles * period;
        (t_end - period, t_end)
    }

    /// Sample indices of the last full drive cycle.
    pub fn last_cycle(&self) -> std::ops::Range<usize> {
        let (t_start, t_end) = self.last_cycle_times();
        let first = self.time.partition_point(|&t| t < t_start - 1e-12);
        let last = self.time.partition_point(|&t| t <= t_end + 1e-12);
        first..last
    }
}

/// Solver settings of the rig: absolute error tolerances per kind of state,
/// no relative one (the wedges' coordinates are measured from the rail top,
/// so a relative tolerance would loosen with their height): positions
/// 0.1 um and angles 0.1 urad (contact penetrations are about 20 um),
/// velocities 10 um/s and 10 urad/s (the drive peaks at 172 mm/s), friction
/// deformations 10 nm (0.1 % of their 10 um stick deformation); steps up to
/// 1 ms as in the source. Against a run a hundred times tighter, the last
/// cycle's force differs by 0.03 to 0.07 % of its range (RMS) at the three
/// contact stiffnesses of the study, a tenth of the 58 vs 165.8 MN/m
/// difference the study measures (test
/// `rig_tolerances_reproduce_a_tight_reference`).
pub fn solver_options() -> ParkOptions {
    let atol = WedgeRig::STATE_NAMES
        .iter()
        .map(|name| match name.rsplit('.').next() {
            Some("zx" | "zy") => 1e-8,
            Some("vx" | "vy" | "vz" | "wx" | "wy" | "wz") => 1e-5,
            _ => 1e-7,
        })
        .collect();
    ParkOptions {
        rtol: 0.0,
        atol: 1e-7,
        atol_per_state: Some(atol),
        h_max: 1e-3,
        ..ParkOptions::default()
    }
}

/// Run a case, calling `progress(t)` after every step.
pub fn run(case: &RigCase, progress: impl FnMut(f64)) -> Result<RigResult, RigError> {
    run_with(case, &solver_options(), progress)
}

/// [`run`] with given solver settings.
pub fn run_with(
    case: &RigCase,
    opts: &ParkOptions,
    mut progress: impl FnMut(f64),
) -> Result<RigResult, RigError> {
    run_until(case, opts, |t| {
        progress(t);
        true
    })
}

/// [`run_with`], stopping when `go_on(t)` returns false after a step (the
/// error is then [`RigError::Solver`] with [`runtime::solver::StopReason::Interrupted`]).
pub fn run_until(
    case: &RigCase,
    opts: &ParkOptions,
    mut go_on: impl FnMut(f64) -> bool,
) -> Result<RigResult, RigError> {
    case.validate()?;
    let mut rig = case.model();
    let mut y = case.initial_state(&rig)?;
    let t_end = DRIVE_START + case.duration;
    let mut rec = Recorder::every(sample_interval(case.frequency)).outputs_only();
    let start = std::time::Instant::now();
    let stats = Park::new(opts.clone())
        .integrate_until(&mut rig, 0.0, t_end, &mut y, &mut rec, |t, _| go_on(t))
        .map_err(RigError::Solver)?;
    let wall_time = start.elapsed().as_secs_f64();
    let column = |name: &str| -> Result<Vec<f64>, RigError> {
        rec.output(name)
            .map(|v| v.to_vec())
            .ok_or_else(|| RigError::Failed(format!("the rig has no output {name}")))
    };
    let (d, v) = match case.direction {
        Direction::Vertical => ("bolster_z", "bolster_vz"),
        Direction::Lateral => ("bolster_y", "bolster_vy"),
    };
    let mut displacement = column(d)?;
    if case.direction == Direction::Vertical {
        let z0 = displacement[0];
        displacement.iter_mut().for_each(|z| *z -= z0);
    }
    let mut wedge_forces = Vec::new();
    let mut wedge_slip = Vec::new();
    for wedge in WEDGES {
        for field in ["column_fx", "column_fz", "slope_fx", "slope_fz", "wall_fy"] {
            let name = format!("{wedge}.{field}");
            wedge_forces.push((name.clone(), column(&name)?));
        }
        for field in SLIP_GROUPS {
            let name = format!("{wedge}.{field}");
            wedge_slip.push((name.clone(), column(&name)?));
        }
    }
    let mut result = RigResult {
        case: case.clone(),
        time: rec.times().to_vec(),
        displacement,
        velocity: column(v)?,
        vertical_force: column("bolster_contact_fz")?,
        lateral_force: column("bolster_contact_fy")?,
        vertical_nest_force: column("bolster_nest_fz")?,
        lateral_nest_force: column("bolster_nest_fy")?,
        wedge_forces,
        wedge_slip,
        summary: RigSummary {
            dissipated_energy_per_cycle: 0.0,
            force_min: 0.0,
            force_max: 0.0,
            force_range: 0.0,
            lateral_force_min: 0.0,
            lateral_force_max: 0.0,
            solver: stats,
            wall_time,
        },
    };
    for (what, series) in [
        ("vertical contact force", &result.vertical_force),
        ("lateral contact force", &result.lateral_force),
        ("vertical nest force", &result.vertical_nest_force),
        ("lateral nest force", &result.lateral_nest_force),
    ] {
        if let Some(i) = series.iter().position(|f| !f.is_finite()) {
            return Err(RigError::Failed(format!(
                "the bolster's {what} is not finite at t = {} s (sample {i})",
                result.time[i]
            )));
        }
    }
    let cycle = result.last_cycle();
    let power: Vec<f64> = result
        .force()
        .iter()
        .zip(&result.velocity)
        .map(|(f, u)| f * u)
        .collect();
    let (start, end) = result.last_cycle_times();
    let energy = -cycle_integral(&result.time, &power, start, end);
    let (lo, hi) = min_max(&result.force()[cycle.clone()]);
    let (llo, lhi) = min_max(&result.lateral_force[cycle]);
    let s = &mut result.summary;
    s.dissipated_energy_per_cycle = energy;
    s.force_min = lo;
    s.force_max = hi;
    s.force_range = hi - lo;
    s.lateral_force_min = llo;
    s.lateral_force_max = lhi;
    Ok(result)
}

/// Recording interval: 500 samples per drive cycle, at most 0.2 ms apart
/// (5 kHz: 11 samples per period of the stiffest contact's 450 Hz mode,
/// 914 per cycle at 5.47 Hz). Each sample evaluates every contact law, so
/// a denser record costs run time. The energy per cycle is
/// integrated over exactly one period ([`cycle_integral`]), so it does not
/// depend on where the samples fall (0.1 and 0.2 ms agree to 0.001 J).
pub fn sample_interval(frequency: f64) -> f64 {
    (1.0 / (500.0 * frequency)).min(2e-4)
}

/// Integral of the piecewise-linear interpolant of `p(t)` from `a` to `b`
/// (segments cut at `a` and `b`, so a window that does not start or end on
/// a sample is integrated whole).
pub fn cycle_integral(t: &[f64], p: &[f64], a: f64, b: f64) -> f64 {
    (1..t.len())
        .filter(|&k| t[k] > a && t[k - 1] < b)
        .map(|k| {
            let (t0, t1) = (t[k - 1], t[k]);
            let at = |s: f64| p[k - 1] + (p[k] - p[k - 1]) * (s - t0) / (t1 - t0);
            let (c0, c1) = (t0.max(a), t1.min(b));
            0.5 * (at(c0) + at(c1)) * (c1 - c0)
        })
        .sum()
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// The spring constants the rig uses, for checks against `runtime::springs`.
pub const SPRING_TABLE: [(&str, f64); 4] = [
    ("nest kz", NEST_KZ),
    ("nest kx", NEST_KX),
    ("wedge spring kz", WEDGE_SPRING_KZ),
    ("wedge spring kx", WEDGE_SPRING_KX),
];
