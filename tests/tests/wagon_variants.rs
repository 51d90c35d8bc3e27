//! Every wagon model of the family (`models::wagon_variants::WAGON_MODELS`):
//! at rest it carries its weight equally on four axles, the
//! constant-contact side bearings carry their preload, the generated
//! Jacobian equals differences of the rhs at a running state; snapshots of
//! each model's generated-code summary and of a short hunting response,
//! one file per model, so a change to one variant shows in its own diff.

use models::wagon::{mass, FreightWagon, StateKind, AXLE_LOADS, GRAVITY};
use models::wagon_variants::{visit_wagon, WagonVisitor, WAGON_MODELS};
use runtime::solver::{Park, Recorder};
use runtime::System;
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

/// At rest (rolling at 1 m/s, settled 1 s): the axle loads sum to the
/// weight within 0.1 % and each is within 2 % of a quarter; the
/// constant-contact pads carry their 10 kN preload within 5 %.
struct AtRest;
impl WagonVisitor for AtRest {
    type Output = ();
    fn visit<W: FreightWagon + 'static>(self, name: &'static str) {
        let mut wagon = W::at_speed(1.0);
        let (y, _) = wagon.settle(1.0, &mut Recorder::none()).expect("settles");
        let weight = (wagon.car_body_mass() + 2.0 * mass::BOGIE) * GRAVITY;
        let loads: Vec<f64> = AXLE_LOADS
            .iter()
            .map(|n| output(&mut wagon, 1.0, &y, n))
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
        if name == "constant-contact" {
            for bogie in ["front", "rear"] {
                for side in ["left", "right"] {
                    let f = output(
                        &mut wagon,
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
            // With 4 mm clearance the empty car body rests on its centre plates only.
            let f = output(&mut wagon, 1.0, &y, "front.side_bearings.force_left");
            assert_eq!(f, 0.0, "{name}: side bearing carries {f} N at rest");
        }
    }
}

#[test]
fn every_wagon_at_rest_carries_its_weight_on_four_axles() {
    for (name, _) in WAGON_MODELS {
        visit_wagon(name, AtRest).expect("listed model");
    }
}

/// The generated Jacobian against differences of the rhs at a state
/// reached after 0.1 s of a hunting-like run (speed 23 m/s, the leading
/// wheelset pushed 3 mm aside), nudged off the friction laws' kinks.
struct JacobianAtSpeed;
impl WagonVisitor for JacobianAtSpeed {
    type Output = ();
    fn visit<W: FreightWagon + 'static>(self, name: &'static str) {
        let mut wagon = W::at_speed(23.0);
        let (mut y, _) = wagon.settle(0.05, &mut Recorder::none()).expect("settles");
        let i = W::state_index("front.wheelset_front.y").expect("leading wheelset");
        y[i] += 3e-3;
        Park::new(W::solver_options())
            .integrate(&mut wagon, 0.05, 0.1, &mut y, &mut Recorder::none())
            .expect("runs");
        let ys = perturbed(&y, 1e-9, 7);
        // Steps: 10 nm (or nrad) on coordinates: the Hertz patch and
        // FASTSIM's cells make the rhs piecewise smooth on a sub-micrometre
        // scale, and 1e-6 of a wheelset's 0.475 m height (0.5 um) straddled
        // those pieces (8 % off in d wz / d z of one wheelset, while
        // differences at 10 nm agree with the Jacobian to 2e-4); 1e-6 of the
        // speeds (at least 1 nm/s); 1e-11 m, 1e-6 of the 10 um stick
        // deformation, on the friction states (the slip blend spans 2 % of it).
        let steps: Vec<f64> = W::state_names()
            .iter()
            .zip(&ys)
            .map(|(n, v)| match StateKind::of(n) {
                StateKind::Position => 1e-8,
                StateKind::Velocity => 1e-6 * v.abs().max(1e-3),
                StateKind::Friction => 1e-11,
            })
            .collect();
        let jc = check_jacobian_with_steps(&mut wagon, 0.1, &ys, &steps);
        println!("{name}: {:e}", jc.max_rel_error);
        jc.assert_within(6e-2, &wagon);
    }
}

#[test]
fn every_wagon_jacobian_matches_differences_at_speed() {
    for (name, _) in WAGON_MODELS {
        visit_wagon(name, JacobianAtSpeed).expect("listed model");
    }
}

/// What the generated code of a model is: sizes and operation counts, the
/// state layout and the Jacobian pattern's nonzeros per state.
struct CodeSummary;
impl WagonVisitor for CodeSummary {
    type Output = String;
    fn visit<W: FreightWagon + 'static>(self, name: &'static str) -> String {
        let wagon = W::at_speed(23.0);
        let pattern = wagon.jacobian_pattern();
        let mut rows = vec![0usize; wagon.n_states()];
        for (r, _, _) in pattern.iter() {
            rows[r] += 1;
        }
        let mut s = format!(
            "model {name}: {} states, Jacobian {} nonzeros\n",
            wagon.n_states(),
            pattern.nnz()
        );
        for (i, n) in W::state_names().iter().enumerate() {
            s += &format!("{i:4} {n:<48} {:3} nonzeros in its row\n", rows[i]);
        }
        s
    }
}

#[test]
fn generated_code_summaries() {
    for (name, _) in WAGON_MODELS {
        let summary = visit_wagon(name, CodeSummary).expect("listed model");
        insta::assert_snapshot!(format!("code_{name}"), summary);
    }
}

/// A short hunting response, rounded: 0.5 s at 23 m/s after the leading
/// wheelset is pushed 5 mm aside, its lateral position every 50 ms (0.01 mm)
/// and the axle loads averaged over the last 0.1 s (0.1 kN: the loads at
/// one instant ride on the wheels' contact vibration and moved by up to
/// 70 kN with the solver's step sequence).
struct ShortResponse;
impl WagonVisitor for ShortResponse {
    type Output = String;
    fn visit<W: FreightWagon + 'static>(self, name: &'static str) -> String {
        let mut wagon = W::at_speed(23.0);
        let (mut y, _) = wagon.settle(0.1, &mut Recorder::none()).expect("settles");
        let i = W::state_index("front.wheelset_front.y").expect("leading wheelset");
        y[i] += 5e-3;
        let mut rec = Recorder::every(1e-3);
        Park::new(W::solver_options())
            .integrate(&mut wagon, 0.1, 0.6, &mut y, &mut rec)
            .expect("runs");
        let lateral = rec.output("lead_lateral").expect("output");
        let mut s = format!("model {name}: leading wheelset lateral [mm] every 50 ms\n");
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
        s + "\n"
    }
}

#[test]
fn short_hunting_responses() {
    for (name, _) in WAGON_MODELS {
        let response = visit_wagon(name, ShortResponse).expect("listed model");
        insta::assert_snapshot!(format!("response_{name}"), response);
    }
}
