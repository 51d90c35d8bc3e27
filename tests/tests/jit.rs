//! The JIT backend on every shipped model: its rhs, Jacobian and outputs
//! equal the interpreter's to 1e-12 relative (a NaN only where the
//! interpreter has one) at states around each model's initial state.

use interp::RunTimeModel;
use models::rig::WedgeRig;
use models::validation::{
    BlockOnBushing, BlockOnContacts, CapsuleWithArm, CartPole, CompoundPendulum, DoublePendulum,
    FreeRigidBody, HingedBarOnContact, HubWithPendulums, MassOnSpring,
    PendulumOnAcceleratingCarriage, SimplePendulum, SliderOnSpring, TwoBodyBushing,
};
use models::wagon::LoadedWheelset;
use runtime::System;
use tests::perturbed;
use vehicle_constant_contact::WagonConstantContact;
use vehicle_empty::Wagon;

/// The models `models` ships, by name, with their sources and the spread
/// of the states tried around their initial states.
const MODELS: &[(&str, &str, f64)] = &[
    ("mass_on_spring", MassOnSpring::SOURCE, 1e-3),
    ("free_rigid_body", FreeRigidBody::SOURCE, 0.3),
    ("block_on_bushing", BlockOnBushing::SOURCE, 1e-3),
    ("block_on_contacts", BlockOnContacts::SOURCE, 1e-4),
    ("two_body_bushing", TwoBodyBushing::SOURCE, 1e-2),
    ("simple_pendulum", SimplePendulum::SOURCE, 0.5),
    ("compound_pendulum", CompoundPendulum::SOURCE, 0.5),
    ("double_pendulum", DoublePendulum::SOURCE, 0.5),
    ("slider_on_spring", SliderOnSpring::SOURCE, 0.05),
    ("cart_pole", CartPole::SOURCE, 0.5),
    ("capsule_with_arm", CapsuleWithArm::SOURCE, 0.3),
    ("hub_with_pendulums", HubWithPendulums::SOURCE, 0.5),
    (
        "pendulum_on_accelerating_carriage",
        PendulumOnAcceleratingCarriage::SOURCE,
        0.5,
    ),
    ("hinged_bar_on_contact", HingedBarOnContact::SOURCE, 1e-3),
    ("wedge_rig", WedgeRig::SOURCE, 1e-5),
    ("loaded_wheelset", LoadedWheelset::SOURCE, 1e-5),
    ("wagon", Wagon::SOURCE, 1e-5),
    ("wagon_constant_contact", WagonConstantContact::SOURCE, 1e-5),
];

/// Where `a` and `b` differ by more than 1e-12 relative, or one is NaN and
/// the other not: the first such index.
fn first_difference(a: &[f64], b: &[f64]) -> Option<usize> {
    a.iter().zip(b).position(|(&x, &y)| {
        if x.is_nan() || y.is_nan() {
            x.is_nan() != y.is_nan()
        } else {
            (x - y).abs() > 1e-12 * x.abs().max(y.abs())
        }
    })
}

fn evaluations(sys: &mut dyn System, t: f64, y: &[f64]) -> [Vec<f64>; 3] {
    let mut f = vec![0.0; sys.n_states()];
    sys.rhs(t, y, &mut f);
    let mut j = vec![0.0; sys.jacobian_pattern().nnz()];
    sys.jacobian(t, y, &mut j);
    let mut o = vec![0.0; sys.output_names().len()];
    sys.outputs(t, y, &mut o);
    [f, j, o]
}

#[test]
fn every_shipped_model_on_the_jit_equals_the_interpreter() {
    for &(name, source, spread) in MODELS {
        let compiled = codegen::compile_source(source).expect("the model compiles");
        let mut interpreted = RunTimeModel::interpreted(compiled.clone());
        let mut jit = RunTimeModel::jit(compiled).expect("the JIT compiles it");
        assert_eq!(jit.backend(), "jit");
        let mut y0 = vec![0.0; jit.n_states()];
        jit.initial_state(&mut y0);
        for seed in 0..3 {
            let y = perturbed(&y0, spread, seed);
            let expected = evaluations(&mut interpreted, 0.3, &y);
            let got = evaluations(&mut jit, 0.3, &y);
            for (what, (e, g)) in ["rhs", "Jacobian", "outputs"]
                .iter()
                .zip(expected.iter().zip(&got))
            {
                assert!(
                    e.iter().any(|v| v.is_finite()) || e.is_empty(),
                    "{name}: the interpreter's {what} is not finite at seed {seed}"
                );
                if let Some(i) = first_difference(e, g) {
                    panic!(
                        "{name}, seed {seed}: {what}[{i}] jit {} against the interpreter's {}",
                        g[i], e[i]
                    );
                }
            }
        }
    }
}
