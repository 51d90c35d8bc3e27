//! The wagon's wheelsets on the track against answers the code does not
//! compute: the static load (weight), symmetry (a centred wheelset stays
//! centred), Klingel's kinematic wavelength; and the generated Jacobian
//! against finite differences at a running state.

use models::wagon::{
    empty_axle_load, mass, FreightWagon, LoadedWheelset, StateKind, AXLE_LOADS,
    CONTACT_HALF_DISTANCE, GRAVITY, NOMINAL_RADIUS,
};
use runtime::solver::{Park, ParkOptions, Recorder};
use runtime::wheel_rail::conicity::{contact_table, static_penetration, DeltaR};
use runtime::wheel_rail::WheelRailElement;
use runtime::System;
use tests::check_jacobian;
use vehicle_empty::Wagon;

fn state_index(sys: &dyn System, name: &str) -> usize {
    (0..sys.n_states())
        .find(|&i| sys.state_name(i) == name)
        .unwrap_or_else(|| panic!("no state {name}"))
}

/// The loaded wheelset at `speed`, lowered onto the rails by the static
/// Hertz penetration of its wheel load (so it starts near equilibrium).
fn wheelset_on_track(speed: f64) -> (LoadedWheelset, Vec<f64>) {
    let mut sys = LoadedWheelset::new();
    sys.params.speed = speed;
    sys.params.axle_load = empty_axle_load();
    let element = WheelRailElement::standard().expect("standard profiles");
    let wheel_load = 0.5 * (sys.params.wheelset_mass * GRAVITY + sys.params.axle_load);
    let penetration = static_penetration(&element, wheel_load).expect("static contact");
    let mut y = vec![0.0; sys.n_states()];
    sys.initial_state(&mut y);
    y[state_index(&sys, "wheelset.z")] -= penetration;
    (sys, y)
}

fn options() -> ParkOptions {
    ParkOptions {
        rtol: 1e-6,
        atol: 1e-9,
        h_max: 1e-3,
        ..Default::default()
    }
}

fn total_weight(sys: &LoadedWheelset) -> f64 {
    sys.params.wheelset_mass * GRAVITY + sys.params.axle_load
}

#[test]
fn rolling_wheelset_carries_its_load_and_stays_centred() {
    for speed in [1.0, 23.0] {
        let (mut sys, mut y) = wheelset_on_track(speed);
        let mut rec = Recorder::every(1e-2);
        Park::new(options())
            .integrate(&mut sys, 0.0, 1.0, &mut y, &mut rec)
            .expect("runs");
        let fz = *rec.output("rail_force_z").unwrap().last().unwrap();
        let weight = total_weight(&sys);
        assert!(
            (fz / weight - 1.0).abs() < 1e-3,
            "at {speed} m/s the rails carry {fz} N of {weight} N"
        );
        // Mirror symmetry: nothing pushes a centred wheelset sideways.
        let lateral = rec.output("lateral").unwrap();
        let drift = lateral.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(drift < 1e-9, "at {speed} m/s it drifts {drift} m");
    }
}

#[test]
fn wheelset_jacobian_matches_finite_differences_while_rolling() {
    let (mut sys, mut y) = wheelset_on_track(10.0);
    let i = state_index(&sys, "wheelset.y");
    y[i] = 2e-3;
    Park::new(options())
        .integrate(&mut sys, 0.0, 0.05, &mut y, &mut Recorder::none())
        .expect("runs");
    let jc = check_jacobian(&mut sys, 0.05, &y);
    // The wheel/rail partials are themselves central differences (steps
    // 1e-7 m, 1e-5 m/s) of FASTSIM, whose cell grid makes the forces only
    // piecewise smooth: agreement is to about 1e-3, not to round-off (a
    // wrong sign or a missing chain-rule term shows as an O(1) error).
    jc.assert_within(3e-3, &sys);
}

#[test]
fn wagon_has_19_bodies_and_114_degrees_of_freedom() {
    assert_eq!(Wagon::DOF, 19 * 6);
    let bodies: std::collections::BTreeSet<&str> = Wagon::STATE_NAMES
        .iter()
        .filter_map(|n| n.strip_suffix(".vz"))
        .collect();
    assert_eq!(bodies.len(), 19, "{bodies:?}");
}

/// The solver's per-kind tolerances read the kind from the state's name;
/// the layout says it independently: per body six coordinates then six
/// speeds, the friction deformations after all bodies.
#[test]
fn state_kinds_from_names_follow_the_layout() {
    for (i, name) in Wagon::STATE_NAMES.iter().enumerate() {
        let expected = if i >= 2 * Wagon::DOF {
            StateKind::Friction
        } else if i % 12 < 6 {
            StateKind::Position
        } else {
            StateKind::Velocity
        };
        assert_eq!(StateKind::of(name), expected, "state {i} {name}");
    }
}

#[test]
fn wagon_at_rest_carries_its_weight_equally_on_four_axles() {
    // Slow rolling (the wheel/rail law needs V >= 0.1 m/s): creep damping is
    // large, the static loads are those of rest.
    let mut wagon = Wagon::at_speed(1.0);
    // From every body lowered by its contacts' static compression, settled
    // with damped nests for 1 s (`Wagon::settle`).
    let (y, _) = wagon.settle(1.0, &mut Recorder::none()).expect("settles");
    let names = wagon.output_names();
    let mut out = vec![0.0; names.len()];
    wagon.outputs(1.0, &y, &mut out);
    let load = |name: &str| out[names.iter().position(|n| n == name).unwrap()];
    let weight = mass::WAGON_EMPTY * GRAVITY;
    let loads: Vec<f64> = AXLE_LOADS.iter().map(|n| load(n)).collect();
    let total: f64 = loads.iter().sum();
    assert!(
        (total / weight - 1.0).abs() < 1e-3,
        "axle loads {loads:?} sum to {total} N, weight {weight} N"
    );
    for (name, l) in AXLE_LOADS.iter().zip(&loads) {
        assert!(
            (l / (0.25 * weight) - 1.0).abs() < 0.02,
            "{name} carries {l} N, a quarter of the weight is {} N",
            0.25 * weight
        );
    }
}

/// Times at which `x` changes sign, linearly interpolated.
fn sign_changes(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&k| (x[k - 1] < 0.0) != (x[k] < 0.0))
        .map(|k| t[k - 1] + x[k - 1] / (x[k - 1] - x[k]) * (t[k] - t[k - 1]))
        .collect()
}

#[test]
fn free_wheelset_released_off_centre_oscillates_with_klingel_wavelength() {
    let speed = 10.0;
    let amplitude = 3e-3;
    let (mut sys, mut y) = wheelset_on_track(speed);
    y[state_index(&sys, "wheelset.y")] = amplitude;
    let mut rec = Recorder::every(1e-3);
    Park::new(options())
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut rec)
        .expect("runs");
    let crossings = sign_changes(rec.times(), rec.output("lateral").unwrap());
    assert!(crossings.len() >= 4, "only {} crossings", crossings.len());
    // The first full period, while the (slowly growing) amplitude is still
    // near the 3 mm the conicity is taken at.
    let wavelength = speed * (crossings[2] - crossings[0]);
    // Independent: the quasi-static kinematic oscillation of the profiles'
    // rolling-radius difference, Klingel's L = 2 pi sqrt(e0 r0 / lambda).
    let element = WheelRailElement::standard().expect("standard profiles");
    let wheel_load = 0.5 * total_weight(&sys);
    let penetration = static_penetration(&element, wheel_load).expect("static contact");
    let table = contact_table(&element, 8e-3, 320, penetration).expect("table");
    let delta_r = DeltaR::from_table(&table).expect("Delta r");
    let conicity = delta_r
        .klingel_conicity(amplitude, CONTACT_HALF_DISTANCE, NOMINAL_RADIUS)
        .expect("conicity");
    let klingel =
        2.0 * std::f64::consts::PI * (CONTACT_HALF_DISTANCE * NOMINAL_RADIUS / conicity).sqrt();
    // Klingel's kinematics leave out the gravitational stiffness (the
    // lateral components of the wheel loads at unequal contact angles),
    // which stiffens the motion: the rolling wavelength comes out some 5 %
    // shorter (8.31 m against 8.75 m at 3 mm).
    assert!(
        (wavelength / klingel - 1.0).abs() < 0.08,
        "wavelength {wavelength:.2} m, Klingel {klingel:.2} m (conicity {conicity:.3})"
    );
}

/// The leading wheelset's lateral motion in the 0.2 s after a 5 mm push at
/// 23 m/s, every 1 ms, with the given solver settings.
fn pushed_response(opts: ParkOptions) -> (Vec<f64>, usize) {
    let mut wagon = Wagon::at_speed(23.0);
    let (mut y, _) = wagon.settle(0.1, &mut Recorder::none()).expect("settles");
    y[state_index(&wagon, "front.wheelset_front.y")] += 5e-3;
    let mut rec = Recorder::every(1e-3);
    let stats = Park::new(opts)
        .integrate(&mut wagon, 0.1, 0.3, &mut y, &mut rec)
        .expect("runs");
    (
        rec.output("lead_lateral").expect("output").to_vec(),
        stats.steps,
    )
}

/// The wagon's tolerances against a reference 10x tighter in rtol and
/// 100x in every atol (the accuracy the main job's figures rest on), with
/// the friction deformations settled point by point in Newton
/// (`ParkOptions::settle_local_states`) and without. Settled, where the
/// steps follow the error estimate, the response agrees with the reference
/// to under 50 um, 1 % of the push (measured 21.8 um). Unsettled, Newton
/// failures shorten the steps and decide where the contacts stick, so the
/// response moves with the Jacobian's last bits: measured 8 um, 53 um and
/// 3.3 um off with the same Jacobian summed in three orders (equal to
/// 1.4e-10 relative); it is held to 2 % of the push. Both against the
/// millimetres of hunting.
#[test]
fn wagon_tolerances_reproduce_a_tight_reference() {
    let wagon = Wagon::solver_options();
    let tight = ParkOptions {
        rtol: wagon.rtol * 0.1,
        atol_per_state: wagon
            .atol_per_state
            .as_ref()
            .map(|a| a.iter().map(|v| v * 0.01).collect()),
        ..wagon.clone()
    };
    let (reference, tight_steps) = pushed_response(tight);
    let mut worst_of = Vec::new();
    for settle in [true, false] {
        let (lateral, steps) = pushed_response(ParkOptions {
            settle_local_states: settle,
            ..wagon.clone()
        });
        let worst = lateral
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "settle {settle}: {steps} steps (reference {tight_steps}), largest difference {:.2} um",
            worst * 1e6
        );
        assert_eq!(lateral.len(), reference.len());
        worst_of.push(worst);
    }
    for (settle, worst) in [true, false].iter().zip(worst_of) {
        let bound = if *settle { 50e-6 } else { 100e-6 };
        assert!(worst < bound, "settle {settle}: {:.2} um off", worst * 1e6);
    }
}
