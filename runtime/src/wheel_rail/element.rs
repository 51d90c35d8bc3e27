//! The wheel/rail force element of a wheelset: pose and velocities in,
//! wrench on the wheelset out, with its 6 x 12 partial derivatives.
//!
//! Frames: track frame, x forward along the track, y left, z up (reference-wagon.md,
//! DESIGN.md); the pose convention is that of [`WheelsetState`]. The wrench
//! is the force and the moment about the wheelset centre exerted by both
//! rails on the wheelset, in track-frame components; the track receives the
//! opposite forces at the contact points (per patch in [`ContactOutput`]).
//!
//! Per wheel: contact search ([`ContactGeometry`]), Hertz ellipse and normal
//! force from the penetration ([`Hertz`]), creepages ([`WheelsetMotion`]),
//! FASTSIM tangential forces ([`fastsim`]). No allocation on this path: the
//! patches live in fixed arrays.
//!
//! Partial derivatives: x and the pitch perturbation do not change the
//! wrench (uniform track at the given irregularity, axisymmetric wheels):
//! their columns are exactly zero. The other pose columns are central
//! finite differences of this one element; the velocity columns are exact
//! (the creep law's derivatives chained with the creepages, which are
//! affine in the velocities), on the unperturbed contact geometry.

use super::creepage::{cross, Vec3, WheelsetMotion, WheelsetState};
use super::fastsim::{
    fastsim, fastsim_with_derivatives, linear_kalker, CreepDerivatives, CreepForces, Creepages,
    FastsimGrid, FastsimInput, TractionBound,
};
use super::geometry::{
    ContactError, ContactGeometry, RailOffset, Side, TrackLayout, WheelsetPose, MAX_PATCHES,
};
use super::hertz::Hertz;
use super::kalker::KalkerTable;
use super::profile::{RailProfile, WheelProfile};

/// Smallest forward speed accepted: creepages are slip velocities divided by V [m/s].
pub const MIN_SPEED: f64 = 0.1;
/// Contact angle above which a patch counts as flange contact [rad]: 45 deg,
/// between the tread and flange-root angles of S1002 on UIC 60 (up to 0.55
/// rad before the contact jumps) and its flange flank (1.22 rad, 70 deg).
pub const FLANGE_ANGLE: f64 = std::f64::consts::FRAC_PI_4;
/// Largest penetration accepted [m]: the static one is about 0.05 mm; far
/// beyond a millimetre the wheelset is inside the rail (a bad pose), not in
/// Hertzian contact.
pub const MAX_PENETRATION: f64 = 2e-3;
/// Patches of both wheels.
pub const MAX_WHEELSET_PATCHES: usize = 2 * MAX_PATCHES;

/// Tangential contact law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CreepLaw {
    /// Kalker's FASTSIM with saturation (reference-wagon.md section 5).
    #[default]
    Fastsim,
    /// Kalker's linear theory without saturation (for linear stability and as a baseline).
    LinearKalker,
}

/// Material and friction parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParameters {
    /// Shear modulus of wheel and rail [Pa] (reference-wagon.md section 7: 82 GPa).
    pub shear_modulus: f64,
    /// Poisson ratio (reference-wagon.md section 7: 0.28).
    pub poisson_ratio: f64,
    /// Friction coefficient on tread and flange (reference-wagon.md section 5: 0.25).
    pub friction: f64,
    pub grid: FastsimGrid,
    pub bound: TractionBound,
    pub creep_law: CreepLaw,
}

impl Default for ContactParameters {
    fn default() -> Self {
        Self {
            shear_modulus: 82.0e9,
            poisson_ratio: 0.28,
            friction: 0.25,
            grid: FastsimGrid::default(),
            bound: TractionBound::Elliptic,
            creep_law: CreepLaw::Fastsim,
        }
    }
}

/// The track at the wheelset: forward speed and rail offsets (irregularity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackInput {
    /// Forward speed V [m/s].
    pub speed: f64,
    pub left: RailOffset,
    pub right: RailOffset,
}

/// One contact patch, for output (forces act on the wheel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatchOutput {
    pub side: Side,
    /// Contact angle above [`FLANGE_ANGLE`].
    pub flange: bool,
    pub normal_force: f64,
    /// Creep forces along t1 (rolling direction) and t2 (lateral) [N].
    pub creep_force: [f64; 2],
    pub spin_moment: f64,
    /// Contact point in the track frame [m].
    pub position: Vec3,
    /// Contact normal (rail into wheel), track frame.
    pub normal: Vec3,
    /// Contact angle, positive toward the flange [rad].
    pub angle: f64,
    pub rolling_radius: f64,
    pub penetration: f64,
    /// Hertz semi-axes: rolling direction, lateral [m].
    pub semi_axes: [f64; 2],
    pub creepages: Creepages,
    /// Contact position on the wheel profile (from the tread datum) [m].
    pub wheel_s: f64,
    /// Contact position on the rail (from the gauge point, field side positive) [m].
    pub rail_v: f64,
    /// Lever from the wheelset centre to the contact point [m].
    lever: Vec3,
    kalker: super::kalker::KalkerCoefficients,
}

impl Default for PatchOutput {
    fn default() -> Self {
        Self {
            side: Side::Left,
            flange: false,
            normal_force: 0.0,
            creep_force: [0.0; 2],
            spin_moment: 0.0,
            position: [0.0; 3],
            normal: [0.0, 0.0, 1.0],
            angle: 0.0,
            rolling_radius: 0.0,
            penetration: 0.0,
            semi_axes: [0.0; 2],
            creepages: Creepages::default(),
            wheel_s: 0.0,
            rail_v: 0.0,
            lever: [0.0; 3],
            kalker: super::kalker::KalkerCoefficients {
                c11: 0.0,
                c22: 0.0,
                c23: 0.0,
            },
        }
    }
}

/// The patches of both wheels (fixed capacity).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactOutput {
    pub count: usize,
    pub patches: [PatchOutput; MAX_WHEELSET_PATCHES],
}

impl ContactOutput {
    pub fn as_slice(&self) -> &[PatchOutput] {
        &self.patches[..self.count]
    }
}

/// Force and moment (about the wheelset centre) on the wheelset, track frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    pub force: Vec3,
    pub moment: Vec3,
}

impl Wrench {
    pub fn as_array(&self) -> [f64; 6] {
        [
            self.force[0],
            self.force[1],
            self.force[2],
            self.moment[0],
            self.moment[1],
            self.moment[2],
        ]
    }
}

/// d(wrench)/d(position, velocity): rows Fx, Fy, Fz, Mx, My, Mz; columns the
/// six coordinates of [`WheelsetState::position`] then the six velocities.
pub type WrenchJacobian = [[f64; 12]; 6];

/// Finite-difference steps of the pose columns: positions [m], angles [rad].
/// FASTSIM's cells and the Hertz patch make the wrench piecewise smooth on a
/// scale of a fraction of a micrometre: at a running state of the wagon a
/// kink 0.1 um away put a central difference over +-0.1 um a third off the
/// derivative (-66 against -98 1/s2 in d wy_pert / d y), where +-10 nm
/// agrees to 0.3 %; round-off at 10 nm is still below 1e-8 of the entries.
const STEP_POSITION: f64 = 1e-8;
const STEP_ANGLE: f64 = 1e-8;

/// The wheel/rail contact of one wheelset.
#[derive(Clone, Debug)]
pub struct WheelRailElement {
    geometry: ContactGeometry,
    hertz: Hertz,
    kalker: KalkerTable,
    params: ContactParameters,
}

impl WheelRailElement {
    pub fn new(
        wheel: &WheelProfile,
        rail: &RailProfile,
        layout: TrackLayout,
        params: ContactParameters,
    ) -> Result<Self, ContactError> {
        let checks = [
            (
                "shear modulus",
                params.shear_modulus,
                params.shear_modulus > 0.0,
            ),
            (
                "friction coefficient",
                params.friction,
                params.friction >= 0.0,
            ),
        ];
        for (name, v, ok) in checks {
            if !(v.is_finite() && ok) {
                return Err(ContactError::new(format!("{name} {v} is not valid")));
            }
        }
        let geometry =
            ContactGeometry::new(wheel, rail, layout).map_err(|e| ContactError::new(e.0))?;
        Ok(Self {
            geometry,
            hertz: Hertz::new(params.shear_modulus, params.poisson_ratio),
            kalker: KalkerTable::new(params.poisson_ratio)?,
            params,
        })
    }

    /// S1002 wheels on UIC 60 rails with the layout of reference-wagon.md section 5 and materials.
    pub fn standard() -> Result<Self, ContactError> {
        Self::new(
            &super::s1002(),
            &super::uic60(),
            TrackLayout::default(),
            ContactParameters::default(),
        )
    }

    pub fn geometry(&self) -> &ContactGeometry {
        &self.geometry
    }

    pub fn hertz(&self) -> &Hertz {
        &self.hertz
    }

    pub fn params(&self) -> &ContactParameters {
        &self.params
    }

    /// Contact search and normal contact for both wheels: fills `out` with
    /// the patches' geometry, normal forces and ellipses.
    pub fn normal_contact(
        &self,
        state: &WheelsetState,
        input: &TrackInput,
        out: &mut ContactOutput,
    ) -> Result<(), ContactError> {
        if let Some(v) = state
            .position
            .iter()
            .chain(state.velocity.iter())
            .find(|v| !v.is_finite())
        {
            return Err(ContactError::new(format!(
                "wheelset state holds a non-finite value {v}"
            )));
        }
        let [_, y, z, roll, _, _] = state.position;
        let pose = WheelsetPose {
            lateral: y,
            vertical: z,
            roll,
        };
        let r0 = self.geometry.layout().wheel_radius;
        let (sy, cy) = state.position[5].sin_cos();
        out.count = 0;
        for (side, rail) in [(Side::Left, &input.left), (Side::Right, &input.right)] {
            let contacts = self.geometry.wheel_contacts(side, &pose, rail)?;
            let sign = side.sign();
            for c in contacts.as_slice() {
                if c.penetration > MAX_PENETRATION {
                    return Err(ContactError::new(format!(
                        "{side:?} wheel penetrates its rail by {:.2} mm (more than {} mm): \
                         the wheelset is inside the rail; start from a pose in contact \
                         (conicity::rigid_contact)",
                        c.penetration * 1e3,
                        MAX_PENETRATION * 1e3
                    )));
                }
                let ellipse = self.hertz.from_penetration(
                    c.curvature_longitudinal,
                    c.curvature_lateral,
                    c.penetration,
                );
                let (sin, cos) = c.angle.sin_cos();
                let lateral_offset = c.lateral - y;
                let vertical_offset = c.height - (r0 + z);
                let lever = [-sy * lateral_offset, cy * lateral_offset, vertical_offset];
                out.patches[out.count] = PatchOutput {
                    side,
                    flange: c.angle > FLANGE_ANGLE,
                    normal_force: ellipse.normal_force,
                    position: [
                        state.position[0] + lever[0],
                        y + lever[1],
                        r0 + z + lever[2],
                    ],
                    normal: [0.0, -sign * sin, cos],
                    angle: c.angle,
                    rolling_radius: c.rolling_radius,
                    penetration: c.penetration,
                    semi_axes: [ellipse.a, ellipse.b],
                    wheel_s: c.wheel_s,
                    rail_v: c.rail_v,
                    lever,
                    kalker: self.kalker.at(ellipse.a / ellipse.b),
                    ..PatchOutput::default()
                };
                out.count += 1;
            }
        }
        Ok(())
    }

    /// Creep forces of the patches in `out` (their geometry and normal
    /// forces already set) at the state's velocities, and the wrench.
    pub fn tangential_contact(
        &self,
        state: &WheelsetState,
        input: &TrackInput,
        out: &mut ContactOutput,
    ) -> Wrench {
        self.creep_wrench::<false>(state, input, out).0
    }

    /// [`Self::tangential_contact`] with `d wrench / d velocity` (6 x 6):
    /// the velocities enter only through the creepages, which are affine in
    /// them, so the derivatives are the creep law's (exact for FASTSIM's
    /// discrete algorithm, see [`fastsim_with_derivatives`]) times the
    /// creepages of unit velocities.
    fn creep_wrench<const DERIVATIVES: bool>(
        &self,
        state: &WheelsetState,
        input: &TrackInput,
        out: &mut ContactOutput,
    ) -> (Wrench, [[f64; 6]; 6]) {
        let r0 = self.geometry.layout().wheel_radius;
        let motion = WheelsetMotion::new(state, input.speed, r0);
        let unit_rates: [WheelsetMotion; 6] = if DERIVATIVES {
            std::array::from_fn(|j| WheelsetMotion::unit_rate(state, input.speed, j))
        } else {
            [motion; 6]
        };
        let mut wrench = Wrench::default();
        let mut d_velocity = [[0.0; 6]; 6];
        for p in out.patches[..out.count].iter_mut() {
            let n = p.normal;
            let t1 = [1.0, 0.0, 0.0];
            let t2 = cross(n, t1);
            p.creepages = motion.creepages(p.lever, t1, t2, n);
            let fastsim_input = FastsimInput {
                a: p.semi_axes[0],
                b: p.semi_axes[1],
                normal_force: p.normal_force,
                friction: self.params.friction,
                shear_modulus: self.params.shear_modulus,
                coefficients: p.kalker,
            };
            let (f, d_creep) = self.creep_law::<DERIVATIVES>(&fastsim_input, &p.creepages);
            p.creep_force = [f.longitudinal, f.lateral];
            p.spin_moment = f.spin_moment;
            let force: Vec3 = std::array::from_fn(|k| {
                p.normal_force * n[k] + f.longitudinal * t1[k] + f.lateral * t2[k]
            });
            let m = cross(p.lever, force);
            for k in 0..3 {
                wrench.force[k] += force[k];
                wrench.moment[k] += m[k] + f.spin_moment * n[k];
            }
            if DERIVATIVES {
                for (j, unit) in unit_rates.iter().enumerate() {
                    let c = unit.creepages(p.lever, t1, t2, n);
                    let dc = [c.longitudinal, c.lateral, c.spin];
                    let [dfx, dfy, dmz]: [f64; 3] =
                        std::array::from_fn(|r| (0..3).map(|k| d_creep[r][k] * dc[k]).sum::<f64>());
                    let df: Vec3 = std::array::from_fn(|k| dfx * t1[k] + dfy * t2[k]);
                    let dm = cross(p.lever, df);
                    for k in 0..3 {
                        d_velocity[k][j] += df[k];
                        d_velocity[3 + k][j] += dm[k] + dmz * n[k];
                    }
                }
            }
        }
        (wrench, d_velocity)
    }

    /// The tangential law of the parameters, with its creepage derivatives
    /// when asked.
    fn creep_law<const DERIVATIVES: bool>(
        &self,
        input: &FastsimInput,
        creep: &Creepages,
    ) -> (CreepForces, CreepDerivatives) {
        let (grid, bound) = (self.params.grid, self.params.bound);
        match self.params.creep_law {
            CreepLaw::Fastsim if DERIVATIVES => fastsim_with_derivatives(input, creep, grid, bound),
            CreepLaw::Fastsim => (fastsim(input, creep, grid, bound), [[0.0; 3]; 3]),
            CreepLaw::LinearKalker => {
                let (a, b) = (input.a, input.b);
                let gab = input.shear_modulus * a * b;
                let c = input.coefficients;
                let d = [
                    [-gab * c.c11, 0.0, 0.0],
                    [0.0, -gab * c.c22, -gab * (a * b).sqrt() * c.c23],
                    [0.0; 3],
                ];
                (linear_kalker(input, creep), d)
            }
        }
    }

    fn check_speed(input: &TrackInput) -> Result<(), ContactError> {
        if !(input.speed.is_finite() && input.speed >= MIN_SPEED) {
            return Err(ContactError::new(format!(
                "forward speed {} m/s: the wheel/rail element needs V >= {MIN_SPEED} m/s \
                 (creepages are divided by V)",
                input.speed
            )));
        }
        let offsets = [
            input.left.lateral,
            input.left.vertical,
            input.right.lateral,
            input.right.vertical,
        ];
        if offsets.iter().any(|v| !v.is_finite()) {
            return Err(ContactError::new(
                "track irregularity holds a non-finite rail offset",
            ));
        }
        Ok(())
    }

    /// The wrench on the wheelset; `out` receives the per-patch details.
    pub fn evaluate(
        &self,
        state: &WheelsetState,
        input: &TrackInput,
        out: &mut ContactOutput,
    ) -> Result<Wrench, ContactError> {
        Self::check_speed(input)?;
        self.normal_contact(state, input, out)?;
        Ok(self.tangential_contact(state, input, out))
    }

    /// The wrench and its partial derivatives (see the module comment).
    pub fn evaluate_with_jacobian(
        &self,
        state: &WheelsetState,
        input: &TrackInput,
        out: &mut ContactOutput,
    ) -> Result<(Wrench, WrenchJacobian), ContactError> {
        let wrench = self.evaluate(state, input, out)?;
        let mut jacobian = [[0.0; 12]; 6];
        let mut scratch = ContactOutput::default();
        let mut column = |j: usize, plus: [f64; 6], minus: [f64; 6], h: f64| {
            for r in 0..6 {
                jacobian[r][j] = (plus[r] - minus[r]) / (2.0 * h);
            }
        };
        // Pose columns that change the geometry: y, z, roll, yaw.
        for (j, h) in [
            (1, STEP_POSITION),
            (2, STEP_POSITION),
            (3, STEP_ANGLE),
            (5, STEP_ANGLE),
        ] {
            let mut s = *state;
            s.position[j] = state.position[j] + h;
            let plus = self.evaluate(&s, input, &mut scratch)?.as_array();
            s.position[j] = state.position[j] - h;
            let minus = self.evaluate(&s, input, &mut scratch)?.as_array();
            column(j, plus, minus, h);
        }
        // Velocity columns: exact, on the patches of the unperturbed pose.
        let (_, d_velocity) = self.creep_wrench::<true>(state, input, out);
        for (row, d_row) in jacobian.iter_mut().zip(&d_velocity) {
            row[6..].copy_from_slice(d_row);
        }
        Ok((wrench, jacobian))
    }
}
