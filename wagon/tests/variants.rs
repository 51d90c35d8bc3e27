//! Every registered wagon, compiled model or parameter-file variant
//! (`studies::vehicle::vehicles`): at rest it carries its weight equally on
//! four axles, the constant-contact side bearings carry their preload, the
//! generated Jacobian equals differences of the rhs at a running state;
//! snapshots of each compiled model's generated-code summary and of every
//! vehicle's short hunting response, one file each, so a change to one
//! variant shows in its own diff. The variants' responses are those the
//! same numbers gave as compiled models of their own.

use models::wagon::{mass, StateKind, AXLE_LOADS, GRAVITY};
use runtime::solver::{Park, Recorder};
use runtime::System;
use studies::vehicle::{vehicles, HuntingVehicle, VehicleEntry};
use tests::{check_jacobian_with_steps, perturbed};

fn output(sys: &mut dyn System, t: f64, y: &[f64], name: &str) -> f64 {
    let names = sys.output_names();
    let mut out = vec![0.0; names.len()];
    sys.outputs(t, y, &mut out);
    out[names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no output {name}"))]
}

fn state_index(sys: &dyn System, name: &str) -> usize {
    (0..sys.n_states())
        .find(|&i| sys.state_name(i) == name)
        .unwrap_or_else(|| panic!("no state {name}"))
}

fn parameter(sys: &dyn HuntingVehicle, name: &str) -> f64 {
    sys.parameters()
        .into_iter()
        .find(|(n, _, _)| *n == name)
        .unwrap_or_else(|| panic!("no parameter {name}"))
        .2
}

fn all() -> Vec<(VehicleEntry, Box<dyn HuntingVehicle>)> {
    vehicles()
        .expect("the registry's files parse")
        .into_iter()
        .map(|e| {
            let v = e.build().unwrap_or_else(|err| panic!("{}: {err}", e.name));
            (e, v)
        })
        .collect()
}

/// The state after settling at `speed` and running from `t_settle` to
/// `t_end` with the leading wheelset pushed `push` aside, recorded in `rec`.
fn pushed_run(
    wagon: &mut dyn HuntingVehicle,
    speed: f64,
    push: f64,
    (t_settle, t_end): (f64, f64),
    rec: &mut Recorder,
) -> Vec<f64> {
    wagon.set_speed(speed);
    let (mut y, _) = wagon.settle(t_settle).expect("settles");
    y[state_index(wagon, "front.wheelset_front.y")] += push;
    Park::new(wagon.solver_options())
        .integrate(wagon, t_settle, t_end, &mut y, rec)
        .expect("runs");
    y
}

#[test]
fn the_registry_holds_the_compiled_models_and_the_variant_files() {
    studies::vehicle::install(vehicles::REGISTRY);
    let all = all();
    let names: Vec<&str> = all.iter().map(|(e, _)| e.name).collect();
    assert_eq!(
        names,
        [
            "empty",
            "constant-contact",
            "wedge-37.5",
            "loaded",
            "wedge-preload-6"
        ]
    );
    // A variant runs its compiled model with the file's values (SI).
    let by_name = |name: &str| &all.iter().find(|(e, _)| e.name == name).unwrap().1;
    assert_eq!(
        parameter(by_name("loaded").as_ref(), "car_body_mass"),
        70_400.0
    );
    assert_eq!(
        parameter(by_name("loaded").as_ref(), "car_body_height"),
        2.26
    );
    let angle = parameter(by_name("wedge-37.5").as_ref(), "wedge_angle");
    assert!((angle - 37.5f64.to_radians()).abs() < 1e-15);
}

/// At rest (rolling at 1 m/s, settled 1 s): the axle loads sum to the
/// weight within 0.1 % and each is within 2 % of a quarter; the
/// constant-contact pads carry their 10 kN preload within 5 %.
#[test]
fn every_wagon_at_rest_carries_its_weight_on_four_axles() {
    studies::vehicle::install(vehicles::REGISTRY);
    for (entry, mut wagon) in all() {
        let name = entry.name;
        wagon.set_speed(1.0);
        let (y, _) = wagon.settle(1.0).expect("settles");
        let weight = (parameter(wagon.as_ref(), "car_body_mass") + 2.0 * mass::BOGIE) * GRAVITY;
        let loads: Vec<f64> = AXLE_LOADS
            .iter()
            .map(|n| output(wagon.as_mut(), 1.0, &y, n))
            .collect();
        let total: f64 = loads.iter().sum();
        assert!(
            (total / weight - 1.0).abs() < 1e-3,
            "{name}: axle loads {loads:?} sum to {total} N, weight {weight} N"
        );
        for l in &loads {
            assert!(
                (l / (0.25 * weight) - 1.0).abs() < 0.02,
                "{name}: an axle carries {l} N of a quarter {} N",
                0.25 * weight
            );
        }
        if entry.compiled == "constant-contact" {
            for bogie in ["front", "rear"] {
                for side in ["left", "right"] {
                    let f = output(
                        wagon.as_mut(),
                        1.0,
                        &y,
                        &format!("{bogie}.side_bearings.force_{side}"),
                    );
                    assert!(
                        (f / 10e3 - 1.0).abs() < 0.05,
                        "{bogie} {side} side bearing {f} N"
                    );
                }
            }
        } else {
            // With 4 mm clearance the car body rests on its centre plates only.
            let f = output(wagon.as_mut(), 1.0, &y, "front.side_bearings.force_left");
            assert_eq!(f, 0.0, "{name}: side bearing carries {f} N at rest");
        }
    }
}

/// The generated Jacobian against differences of the rhs at a state
/// reached after 0.1 s of a hunting-like run (speed 23 m/s, the leading
/// wheelset pushed 3 mm aside), nudged off the friction laws' kinks.
#[test]
fn every_wagon_jacobian_matches_differences_at_speed() {
    studies::vehicle::install(vehicles::REGISTRY);
    for (entry, mut wagon) in all() {
        let y = pushed_run(
            wagon.as_mut(),
            23.0,
            3e-3,
            (0.05, 0.1),
            &mut Recorder::none(),
        );
        let ys = perturbed(&y, 1e-9, 7);
        // Steps: 10 nm (or nrad) on coordinates: the Hertz patch and
        // FASTSIM's cells make the rhs piecewise smooth on a sub-micrometre
        // scale, and 1e-6 of a wheelset's 0.475 m height (0.5 um) straddled
        // those pieces, while differences at 10 nm agree with the Jacobian
        // to 2e-4; 1e-6 of the speeds (at least 1 nm/s); 1e-11 m, 1e-6 of
        // the 10 um stick deformation, on the friction states (the slip
        // blend spans 2 % of it).
        let steps: Vec<f64> = (0..wagon.n_states())
            .zip(&ys)
            .map(|(i, v)| match StateKind::of(&wagon.state_name(i)) {
                StateKind::Position => 1e-8,
                StateKind::Velocity => 1e-6 * v.abs().max(1e-3),
                StateKind::Friction => 1e-11,
            })
            .collect();
        let jc = check_jacobian_with_steps(wagon.as_mut(), 0.1, &ys, &steps);
        println!("{}: {:e}", entry.name, jc.max_rel_error);
        jc.assert_within(6e-2, wagon.as_ref());
    }
}

/// What the generated code of a compiled model is: the state layout and
/// the Jacobian pattern's nonzeros per state (a variant shares its model's).
#[test]
fn generated_code_summaries() {
    studies::vehicle::install(vehicles::REGISTRY);
    for (entry, wagon) in all().into_iter().filter(|(e, _)| e.variant.is_none()) {
        let pattern = wagon.jacobian_pattern();
        let mut rows = vec![0usize; wagon.n_states()];
        for (r, _, _) in pattern.iter() {
            rows[r] += 1;
        }
        let mut s = format!(
            "model {}: {} states, Jacobian {} nonzeros\n",
            entry.name,
            wagon.n_states(),
            pattern.nnz()
        );
        for i in 0..wagon.n_states() {
            s += &format!(
                "{i:4} {:<48} {:3} nonzeros in its row\n",
                wagon.state_name(i),
                rows[i]
            );
        }
        insta::assert_snapshot!(format!("code_{}", entry.name), s);
    }
}

/// A short hunting response, rounded: 0.5 s at 23 m/s after the leading
/// wheelset is pushed 5 mm aside, its lateral position every 50 ms (0.01 mm)
/// and the axle loads averaged over the last 0.1 s (0.1 kN: the loads at
/// one instant ride on the wheels' contact vibration and move by up to
/// 70 kN with the solver's step sequence).
#[test]
fn short_hunting_responses() {
    studies::vehicle::install(vehicles::REGISTRY);
    for (entry, mut wagon) in all() {
        let mut rec = Recorder::every(1e-3);
        pushed_run(wagon.as_mut(), 23.0, 5e-3, (0.1, 0.6), &mut rec);
        let lateral = rec.output("lead_lateral").expect("output");
        let mut s = format!(
            "model {}: leading wheelset lateral [mm] every 50 ms\n",
            entry.name
        );
        for v in lateral.iter().step_by(50) {
            s += &format!("{:.2}\n", v * 1e3);
        }
        s += "axle loads, mean over 0.5-0.6 s [kN]:";
        let window = rec.times().iter().filter(|&&t| t >= 0.5 - 1e-9).count();
        for n in AXLE_LOADS {
            let load = rec.output(n).expect("axle load output");
            let mean = load[load.len() - window..].iter().sum::<f64>() / window as f64;
            s += &format!(" {:.1}", mean * 1e-3);
        }
        insta::assert_snapshot!(format!("response_{}", entry.name), s + "\n");
    }
}
