//! What every freight wagon of `models/wagon.model` shares (the empty
//! wagon of reference-wagon.md section 1 is `vehicle_empty::Wagon`): the
//! single wheelset it is checked with (`LoadedWheelset`), static drops,
//! settling, solver settings, and the traits the studies reach a wagon
//! through ([`FreightWagon`], [`HuntingVehicle`]). The hunting run is the
//! `studies` crate's (`studies/src/hunting.rs`).
//!
//! # Assumptions (not in reference-wagon.md; to be merged into `models/ASSUMPTIONS.md`)
//! - Axle load of the single wheelset: the empty wagon's total mass shared by
//!   four axles (Table 2.1: 12 400 + 2 (2 x 1500 + 596 + 2 x 526.3 +
//!   4 x 21.6) = 21 870 kg, 5467.5 kg per axle), less the wheelset's own
//!   1500 kg, applied as a constant vertical force at the axle centre: the
//!   side frames rest on the axle boxes at the axle's height.
//! - Vertical damper of the single wheelset's load, 20 kN s/m: it stands for
//!   the axle box - side frame contact damping (Table 2.3: 30 kN s/m per
//!   contact) so the wheel on its Hertz spring settles; it does not act on
//!   the lateral and yaw motion the wheelset tests look at.
//! - Wedges, their springs and contacts, bolster pockets, nests and their
//!   preloads: the rig's values (`crate::rig`, `models/ASSUMPTIONS.md`).
//! - Drawing heights: the Table 2.1 c.g. heights are taken as the static
//!   positions of the empty wagon with every contact just touching; the
//!   springs' preloads balance the loads there. `Wagon::near_equilibrium_state`
//!   lowers each body by the static compression of the contacts under it
//!   (Hertz at the wheels, `Kc` of the axle boxes and centre plates).
//! - Centre plate - centre bowl: bowl 300 mm across, 30 mm deep, its face
//!   0.806 m above the rail top (reference-wagon.md section 7, GOST 9246-2013); four face
//!   points at radius 0.14 m, 10 mm in from the plate's edge as in the
//!   models Iwnicki et al. (VSD 53(7), 2015) describe (yaw friction,
//!   rocking), and four rim points at radius 0.15 m, half the depth up,
//!   against four wall planes with 1 mm
//!   radial clearance (chosen: no source found for the bowl's clearance).
//! - Side bearings at y = +-0.762 m (reference-wagon.md section 7), level with the plate
//!   face, 4 mm clearance (reference-wagon.md section 3).
//! - Axle box - side frame (`axle_box_in_pedestal`): the box's crown on the
//!   pedestal roof through two points on its fore and aft edges, 0.1 m from
//!   the axle and 0.1 m above it, so the roof's friction resists the box
//!   turning as well as sliding; the pedestal jaws fore and aft of the box
//!   (two points across each face, 0.1 m either side of the box centre,
//!   0.13 m from the axle) and the lateral stops beside it (0.12 m out), all
//!   with Table 2.3's axle-box law, after 2 mm (jaws) and 5 mm (stops) of
//!   clearance. The contact layout follows the models Iwnicki et al. (VSD
//!   53(7), 2015) describe; the sizes and clearances are chosen (no
//!   published 18-100 figure found) and are run-time parameters.
//! - Settling: the nests get viscous damping (`settling_damping`, about
//!   critical for the bogie's bounce) for the settling run only, 1 s at rest
//!   (tests, 1 m/s) or 0.2 s before a hunting run.

use model_dsl::model;
use runtime::solver::{Park, ParkOptions, Recorder, SolveError, SolveStats};
use runtime::wheel_rail::conicity::static_penetration;
use runtime::wheel_rail::WheelRailElement;
use runtime::{ModelInfo, System};

/// Standard gravity used by the models (the DSL's default) [m/s2].
pub const GRAVITY: f64 = 9.81;

/// Nominal rolling radius r0 = wheelset c.g. height (reference-wagon.md section 1) [m].
pub const NOMINAL_RADIUS: f64 = 0.475;

/// Half the lateral distance of the contact points, e0 (reference-wagon.md section 1: 1.5 m apart) [m].
pub const CONTACT_HALF_DISTANCE: f64 = 0.75;

/// Masses of Table 2.1 [kg].
pub mod mass {
    pub const WHEELSET: f64 = 1500.0;
    pub const BOLSTER: f64 = 596.0;
    pub const SIDE_FRAME: f64 = 526.3;
    pub const WEDGE: f64 = 21.6;
    pub const CAR_BODY_EMPTY: f64 = 12_400.0;
    /// One bogie: two wheelsets, two side frames, the bolster, four wedges.
    pub const BOGIE: f64 = 2.0 * WHEELSET + 2.0 * SIDE_FRAME + BOLSTER + 4.0 * WEDGE;
    /// The empty wagon: car body and two bogies.
    pub const WAGON_EMPTY: f64 = CAR_BODY_EMPTY + 2.0 * BOGIE;
}

/// Normal stiffness of the axle box and centre plate contacts (Table 2.3) [N/m].
const AXLE_BOX_KC: f64 = 100e6;
const CENTRE_PLATE_KC: f64 = 135e6;
/// Contact points on one axle box roof.
const AXLE_BOX_ROOF_POINTS: f64 = 2.0;
/// Contact points on one centre plate face.
const CENTRE_PLATE_FACE_POINTS: f64 = 4.0;

/// Vertical force a wagon puts on one wheelset's axle (its share of the
/// total weight less the wheelset's own) [N].
pub fn axle_load(car_body_mass: f64) -> f64 {
    ((car_body_mass + 2.0 * mass::BOGIE) / 4.0 - mass::WHEELSET) * GRAVITY
}

/// [`axle_load`] of the empty wagon.
pub fn empty_axle_load() -> f64 {
    axle_load(mass::CAR_BODY_EMPTY)
}

model! {
    /// One wheelset (Table 2.1) on straight S1002 / UIC 60 track at
    /// forward speed `speed`, loaded by a constant vertical force at its
    /// axle centre (a damped vertical load, see the module doc).
    pub struct LoadedWheelset;
    params {
        /// Forward speed V.
        speed: 10 m/s,
        /// Vertical force on the axle from the vehicle above.
        axle_load: 38.92 kN,
        /// Vertical damping of the load path (settles the Hertz bounce).
        load_damping: 20 kN s/m,
        /// Half-sine lateral track irregularity: amplitude, wavelength, start.
        irregularity_amplitude: 0 m,
        irregularity_wavelength: 9 m,
        irregularity_start: 5 m,
        wheelset_mass: 1500 kg,
    }
    body ground {
        marker track at (0, 0, 0.475 m);
    }
    body wheelset {
        mass: wheelset_mass,
        inertia: (925, 200, 925) kg m2,
        at: (0, 0, 0.475 m),
        joint: free(z, x, y) spin speed / 0.475 m,
        marker axle at (0, 0, 0) unspun;
    }
    element rails: wheel_rail(ground.track -> wheelset.axle) {
        params: (speed, irregularity_amplitude, irregularity_wavelength, irregularity_start, 0, 0, 0),
    }
    spring load: bushing(ground.track -> wheelset.axle) {
        k: (0, 0, 0, 0, 0, 0),
        c: (0, 0, load_damping, 0, 0, 0),
        preload: (0, 0, -axle_load, 0, 0, 0),
    }
    output lateral = wheelset.y;
    output lateral_velocity = wheelset.vy;
    output yaw = wheelset.rz;
    output rail_force_y = rails.fy;
    output rail_force_z = rails.fz;
}

/// Bodies of one bogie (instance prefix `front.` or `rear.`).
pub const BOGIE_BODIES: [&str; 9] = [
    "wheelset_front",
    "wheelset_rear",
    "side_frame_left",
    "side_frame_right",
    "bolster",
    "wedge_left_front.wedge",
    "wedge_left_rear.wedge",
    "wedge_right_front.wedge",
    "wedge_right_rear.wedge",
];

/// The four axle-load outputs, leading wheelset first.
pub const AXLE_LOADS: [&str; 4] = [
    "front.axle_load_front",
    "front.axle_load_rear",
    "rear.axle_load_front",
    "rear.axle_load_rear",
];

/// Static drops of the wagon's bodies below their drawing heights (the
/// Table 2.1 heights at which every contact just touches): each body sinks
/// by the compression of the contacts under it, at the empty wagon's static
/// loads [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticDrops {
    /// Wheelsets: the Hertz penetration of one wheel's load.
    pub wheelset: f64,
    /// Side frames, bolsters and wedges: plus the axle box roof contact.
    pub bogie: f64,
    /// Car body: plus the centre plate face.
    pub car_body: f64,
}

impl StaticDrops {
    /// From the static loads of a wagon whose car body (with cargo) weighs
    /// `car_body_mass` (bogies of Table 2.1; weights shared equally by the
    /// axles, the boxes and the centre plates).
    pub fn of_wagon(car_body_mass: f64) -> Result<Self, String> {
        let element = WheelRailElement::standard().map_err(|e| e.to_string())?;
        let wheel_load = (car_body_mass + 2.0 * mass::BOGIE) * GRAVITY / 8.0;
        let wheelset = static_penetration(&element, wheel_load).map_err(|e| e.to_string())?;
        Ok(Self::above_wheelsets(car_body_mass, wheelset))
    }

    /// The same wagon on the test stand (`test_stand`): the supports under
    /// the axles, of stiffness `stiffness`, raise it by `lift` less their
    /// static compression under each wheelset's share of the weight (a
    /// negative drop is a rise).
    pub fn on_stand(car_body_mass: f64, stiffness: f64, lift: f64) -> Self {
        let wheelset_load = (car_body_mass + 2.0 * mass::BOGIE) * GRAVITY / 4.0;
        Self::above_wheelsets(car_body_mass, wheelset_load / stiffness - lift)
    }

    /// The drops of the bodies above the wheelsets, given the wheelsets'.
    fn above_wheelsets(car_body_mass: f64, wheelset: f64) -> Self {
        let box_load = axle_load(car_body_mass) / 2.0;
        let bogie = wheelset + box_load / (AXLE_BOX_ROOF_POINTS * AXLE_BOX_KC);
        let plate_load = car_body_mass * GRAVITY / 2.0;
        let car_body = bogie + plate_load / (CENTRE_PLATE_FACE_POINTS * CENTRE_PLATE_KC);
        Self {
            wheelset,
            bogie,
            car_body,
        }
    }
}

/// Axial stiffness of a wedge spring set and of a bolster nest (reference-wagon.md,
/// Table 2.2) [N/m].
pub const WEDGE_SPRING_KZ: f64 = 585e3;
pub const NEST_KZ: f64 = 2930e3;

/// Vertical stiffness of one bogie's spring sets: two nests and four
/// wedge springs [N/m].
pub const BOGIE_VERTICAL_STIFFNESS: f64 = 2.0 * NEST_KZ + 4.0 * WEDGE_SPRING_KZ;

/// The `wedge_preload` and `nest_preload` of a car body of `car_body_mass`
/// (with cargo): each spring's stiffness times [`static_deflection`] [N].
pub fn spring_preloads(car_body_mass: f64) -> (f64, f64) {
    let deflection = static_deflection(car_body_mass);
    (WEDGE_SPRING_KZ * deflection, NEST_KZ * deflection)
}

/// Static deflection of the spring sets under half the car body and the
/// bolster (the wedges' friction left out) [m]: 8.13 mm empty.
pub fn static_deflection(car_body_mass: f64) -> f64 {
    (car_body_mass / 2.0 + mass::BOLSTER) * GRAVITY / BOGIE_VERTICAL_STIFFNESS
}

/// A wagon written from `models/wagon.model` (the baseline or a variant
/// that extends it): the parameters and names the studies use, read by
/// name through [`ModelInfo`], and its set-up (static start, settling,
/// solver settings). A compiled wagon model implements it with `impl
/// FreightWagon for Model {}`; the registry's test (`wagon/tests/variants.rs`)
/// checks that each has the
/// parameters these methods read.
pub trait FreightWagon: ModelInfo + Sized {
    /// The model with its default parameters at forward speed `speed`, on
    /// track without irregularity.
    fn at_speed(speed: f64) -> Self {
        let mut wagon = Self::default();
        wagon.set_speed(speed);
        wagon
    }
    /// Forward speed [m/s].
    fn speed(&self) -> f64 {
        self.known("speed")
    }
    /// Sets the forward speed; the caller keeps it within the model's
    /// declared range (the command line checks it).
    fn set_speed(&mut self, speed: f64) {
        self.set_known("speed", speed);
    }
    /// Half-sine lateral irregularity: amplitude, wavelength, start [m].
    fn set_irregularity(&mut self, amplitude: f64, wavelength: f64, start: f64) {
        self.set_known("irregularity_amplitude", amplitude);
        self.set_known("irregularity_wavelength", wavelength);
        self.set_known("irregularity_start", start);
    }
    /// Car body mass with cargo [kg].
    fn car_body_mass(&self) -> f64 {
        self.known("car_body_mass")
    }
    /// The test stand's support stiffness [N/m] and lift [m] when the
    /// wagon stands on it (`stand_stiffness` > 0), None on the rails.
    fn stand_support(&self) -> Option<(f64, f64)> {
        let stiffness = self.known("stand_stiffness");
        (stiffness > 0.0).then(|| (stiffness, self.known("stand_lift")))
    }
    fn state_names() -> &'static [&'static str] {
        Self::STATE_NAMES
    }
    /// Mechanical degrees of freedom.
    fn dof() -> usize {
        Self::DOF
    }
    /// SI units of the outputs, in the order of `System::output_names`.
    fn output_units() -> &'static [&'static str] {
        Self::OUTPUT_UNITS
    }
    /// Run-time parameters: name, SI unit, value.
    fn parameters(&self) -> Vec<(&'static str, &'static str, f64)> {
        let values = self.parameter_values();
        (0..values.len())
            .map(|i| (Self::PARAM_NAMES[i], Self::PARAM_UNITS[i], values[i]))
            .collect()
    }
    /// The declared range of each parameter (SI, ends included), in the
    /// order of `parameters`.
    fn parameter_ranges() -> &'static [Option<(f64, f64)>] {
        Self::PARAM_RANGES
    }
    /// Each parameter's default and range as the model writes them (`45 deg`,
    /// `[30 deg, 60 deg]`; an empty range where none is declared).
    fn parameters_as_written() -> (&'static [&'static str], &'static [&'static str]) {
        (Self::PARAM_WRITTEN, Self::PARAM_RANGES_WRITTEN)
    }

    /// A parameter every wagon of `models/wagon.model` has.
    fn known(&self, name: &str) -> f64 {
        self.parameter(name)
            .unwrap_or_else(|| panic!("a wagon model has the parameter `{name}`"))
    }
    /// Sets a parameter every wagon has, to a value the caller checked.
    fn set_known(&mut self, name: &str, value: f64) {
        if let Err(e) = self.set_parameter(name, value) {
            panic!("{e}");
        }
    }

    /// Index of the state called `name`.
    fn state_index(name: &str) -> Option<usize> {
        Self::state_names().iter().position(|n| *n == name)
    }

    /// The declared initial state with every body lowered by its static drop
    /// (the contacts then carry about their static loads from the start).
    fn near_equilibrium_state(&self, drops: &StaticDrops) -> Vec<f64> {
        near_equilibrium_state(self, drops)
    }

    /// [`settle`] this wagon.
    fn settle(
        &mut self,
        duration: f64,
        rec: &mut Recorder,
    ) -> Result<(Vec<f64>, SolveStats), SolveError> {
        settle(self, duration, rec)
    }

    /// [`solver_options`] for this wagon's states.
    fn solver_options() -> ParkOptions {
        solver_options(Self::STATE_NAMES.iter().copied())
    }
}

/// What the hunting, sweep and critical-speed studies need of a vehicle.
pub trait HuntingVehicle: System {
    /// Sets the forward speed; the wheelsets' nominal spin (speed / r0)
    /// follows it, as it is written in terms of the parameter.
    fn set_speed(&mut self, speed: f64);
    /// The half-sine lateral irregularity: amplitude [m], wavelength [m],
    /// start (track distance) [m]; amplitude 0 for smooth track.
    fn set_irregularity(&mut self, amplitude: f64, wavelength: f64, start: f64);
    /// Settles from its near-equilibrium start at the current speed for
    /// `duration` seconds on smooth track; returns the settled state.
    fn settle(&mut self, duration: f64) -> Result<(Vec<f64>, SolveStats), SolveError>;
    /// The vehicle's solver settings (tolerances per kind of state).
    fn solver_options(&self) -> ParkOptions;
    /// Nominal longitudinal position of the leading wheelset [m].
    fn leading_wheelset_x(&self) -> f64;
    /// Unit of an output, as the DSL inferred it ("N", "m", ...).
    fn output_unit(&self, name: &str) -> Option<&'static str>;
    /// Run-time parameters: name, SI unit, value.
    fn parameters(&self) -> Vec<(&'static str, &'static str, f64)>;
    /// The declared range of each parameter (SI), in the order of `parameters`.
    fn parameter_ranges(&self) -> &'static [Option<(f64, f64)>];
    /// Each parameter's default and range as the model writes them.
    fn parameters_as_written(&self) -> (&'static [&'static str], &'static [&'static str]);
    /// Sets a run-time parameter by name (SI value).
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String>;
}

/// Every wagon of `models/wagon.model` (baseline or variant) is a hunting vehicle.
impl<W: FreightWagon> HuntingVehicle for W {
    fn set_speed(&mut self, speed: f64) {
        FreightWagon::set_speed(self, speed);
    }
    fn set_irregularity(&mut self, amplitude: f64, wavelength: f64, start: f64) {
        FreightWagon::set_irregularity(self, amplitude, wavelength, start);
    }
    fn settle(&mut self, duration: f64) -> Result<(Vec<f64>, SolveStats), SolveError> {
        FreightWagon::settle(self, duration, &mut Recorder::none())
    }
    fn solver_options(&self) -> ParkOptions {
        W::solver_options()
    }
    fn leading_wheelset_x(&self) -> f64 {
        LEADING_WHEELSET_X
    }
    fn output_unit(&self, name: &str) -> Option<&'static str> {
        let names = self.output_names();
        let i = names.iter().position(|n| n == name)?;
        W::output_units().get(i).copied()
    }
    fn parameters(&self) -> Vec<(&'static str, &'static str, f64)> {
        FreightWagon::parameters(self)
    }
    fn parameter_ranges(&self) -> &'static [Option<(f64, f64)>] {
        W::parameter_ranges()
    }
    fn parameters_as_written(&self) -> (&'static [&'static str], &'static [&'static str]) {
        W::parameters_as_written()
    }
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), String> {
        runtime::ModelInfo::set_parameter(self, name, value)
    }
}

/// The wagons' leading wheelset: front bogie centre at 4.325 m, its front
/// axle 0.925 m ahead [m].
pub const LEADING_WHEELSET_X: f64 = 4.325 + 0.925;

/// What the set-up needs of a wagon of `models/wagon.model`, whether its
/// code was generated or it runs from a model file: a system with its
/// parameters by name.
pub trait WagonSetup: System {
    /// The parameter `name` (SI), None if the model has none.
    fn parameter_value(&self, name: &str) -> Option<f64>;
    fn set_parameter_value(&mut self, name: &str, value: f64) -> Result<(), String>;
}

impl<W: ModelInfo> WagonSetup for W {
    fn parameter_value(&self, name: &str) -> Option<f64> {
        self.parameter(name)
    }
    fn set_parameter_value(&mut self, name: &str, value: f64) -> Result<(), String> {
        self.set_parameter(name, value)
    }
}

/// A parameter the set-up reads, or an error naming it.
fn wagon_parameter(wagon: &dyn WagonSetup, name: &str) -> Result<f64, SolveError> {
    wagon.parameter_value(name).ok_or_else(|| {
        SolveError::InvalidInput(format!(
            "the model has no parameter `{name}`: it is not a wagon of models/wagon.model"
        ))
    })
}

/// The declared initial state of `wagon` with every body lowered by its
/// static drop (the contacts then carry about their static loads from the
/// start). A body of [`BOGIE_BODIES`] or the car body the model lacks is
/// left where it is declared.
pub fn near_equilibrium_state(wagon: &dyn System, drops: &StaticDrops) -> Vec<f64> {
    let mut y = vec![0.0; wagon.n_states()];
    wagon.initial_state(&mut y);
    let names: Vec<String> = (0..wagon.n_states()).map(|i| wagon.state_name(i)).collect();
    let mut lower = |body: &str, dz: f64| {
        let z = format!("{body}.z");
        if let Some(i) = names.iter().position(|n| *n == z) {
            y[i] -= dz;
        }
    };
    lower("car_body", drops.car_body);
    for bogie in ["front", "rear"] {
        for body in BOGIE_BODIES {
            let dz = if body.starts_with("wheelset") {
                drops.wheelset
            } else {
                drops.bogie
            };
            lower(&format!("{bogie}.{body}"), dz);
        }
    }
    y
}

/// Settle `wagon` from the near-equilibrium start for `duration` at the
/// current speed (no irregularity met: the caller keeps it out of reach),
/// with the nests damped (about critically, [`settling_damping`]): the
/// start's small bounce dies out and the friction contacts find their
/// stuck deformations. Damping forces vanish at rest, so the state reached
/// is an equilibrium of the undamped wagon. Returns the settled state.
pub fn settle(
    wagon: &mut dyn WagonSetup,
    duration: f64,
    rec: &mut Recorder,
) -> Result<(Vec<f64>, SolveStats), SolveError> {
    let car_body_mass = wagon_parameter(wagon, "car_body_mass")?;
    let stand_stiffness = wagon_parameter(wagon, "stand_stiffness")?;
    let drops = if stand_stiffness > 0.0 {
        let lift = wagon_parameter(wagon, "stand_lift")?;
        StaticDrops::on_stand(car_body_mass, stand_stiffness, lift)
    } else {
        StaticDrops::of_wagon(car_body_mass).map_err(SolveError::InvalidInput)?
    };
    let mut y = near_equilibrium_state(wagon, &drops);
    let run = wagon_parameter(wagon, "settling_damping")?;
    wagon
        .set_parameter_value("settling_damping", settling_damping(car_body_mass))
        .map_err(SolveError::InvalidInput)?;
    let names: Vec<String> = (0..wagon.n_states()).map(|i| wagon.state_name(i)).collect();
    let options = solver_options(names.iter().map(String::as_str));
    let stats = Park::new(options).integrate(wagon, 0.0, duration, &mut y, rec);
    wagon
        .set_parameter_value("settling_damping", run)
        .map_err(SolveError::InvalidInput)?;
    Ok((y, stats?))
}

/// Solver settings, per kind of state (the model's state names say
/// which: `body.x .. body.rz`, `body.vx .. body.wz`, and the friction
/// deformations `contact.point.zx/zy`).
///
/// Absolute tolerances: 1 um on positions and angles (2 % of the wheels'
/// static Hertz penetration, 0.02 % of a hunting amplitude), 0.1 mm/s on
/// velocities (0.07 % of the hunting's peak lateral velocity), 1 um on
/// the friction deformations (a tenth of the stick deformation
/// `z_stick`), and rtol 1e-4. A wedge's angles and angular speeds get
/// the linear tolerances divided by [`WEDGE_LEVER`] (1e-5 rad,
/// 1e-3 rad/s): they then move its contact points, 0.12-0.15 m from its
/// centre, by about the linear tolerances, as a metre's lever does on the
/// other bodies. Checked against
/// settings ten to a hundred times tighter (rtol 1e-5, atol 1e-8 on
/// everything, Newton's defaults): 0.5 s after the leading wheelset is
/// pushed 5 mm aside at 23 m/s its lateral motion agrees to 0.004 mm
/// (5 864 steps against 1.33 million), and the 3 s case's amplitude and
/// peak lateral velocity agree to the digits shown (6.33 mm, 143 mm/s).
pub fn solver_options<'a>(state_names: impl Iterator<Item = &'a str>) -> ParkOptions {
    let atol = state_names
        .map(|name| {
            let atol = match StateKind::of(name) {
                StateKind::Position => 1e-6,
                // With the friction deformations settled in Newton the
                // steps follow the error estimate; this keeps the response
                // within the tight reference of test
                // `wagon_tolerances_reproduce_a_tight_reference` at half
                // the cost of a tighter one (docs/performance.md)
                StateKind::Velocity => 1e-4,
                StateKind::Friction => 1e-6,
            };
            if is_wedge_rotation(name) {
                atol / WEDGE_LEVER
            } else {
                atol
            }
        })
        .collect();
    ParkOptions {
        rtol: 1e-4,
        atol_per_state: Some(atol),
        h_max: 1e-3,
        // contacts open, close, stick and slip all the time, and a
        // Jacobian and factorisation cost 30 rhs evaluations
        // (`ParkOptions::nonsmooth`)
        nonsmooth: true,
        // Keep a factorisation over a 50 % change of the step: cheaper,
        // the response unchanged (docs/performance.md, "Why the solver
        // is set as it is").
        refactor_drift: 0.5,
        ..ParkOptions::default()
    }
}

/// Lever that turns a wedge's angular tolerances into motions of its
/// contact points [m] (the points lie 0.12-0.15 m from its centre of mass,
/// `wedge` template).
const WEDGE_LEVER: f64 = 0.1;

/// An angle or angular speed of a wedge (`*.wedge.rx .. wz`).
fn is_wedge_rotation(name: &str) -> bool {
    let mut parts = name.rsplit('.');
    let coordinate = parts.next().unwrap_or(name);
    parts.next() == Some("wedge") && matches!(coordinate, "rx" | "ry" | "rz" | "wx" | "wy" | "wz")
}

/// Nest damping while settling: about critical for the bounce of half the
/// car body and a bolster on one bogie's springs, whose stuck wedges hardly
/// damp small motions: 2 sqrt(k m) / 2 nests (230 kN s/m empty) [N s/m].
pub fn settling_damping(car_body_mass: f64) -> f64 {
    (BOGIE_VERTICAL_STIFFNESS * (car_body_mass / 2.0 + mass::BOLSTER)).sqrt()
}

/// What a state of a DSL model is, from its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateKind {
    /// Body coordinate: `x y z rx ry rz` (and a wheelset's `ry_pert`).
    Position,
    /// Body speed: `vx vy vz wx wy wz` (and `wy_pert`).
    Velocity,
    /// Friction deformation of a contact point: `zx zy`.
    Friction,
}

impl StateKind {
    pub fn of(name: &str) -> Self {
        let last = name.rsplit('.').next().unwrap_or(name);
        match last.trim_end_matches("_pert") {
            "x" | "y" | "z" | "rx" | "ry" | "rz" => StateKind::Position,
            "vx" | "vy" | "vz" | "wx" | "wy" | "wz" => StateKind::Velocity,
            _ => StateKind::Friction,
        }
    }
}
