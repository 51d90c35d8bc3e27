//! The wheel/rail force element: kinematics of the creepages, symmetry,
//! the wrench assembly, its partial derivatives against analytic Hertz and
//! linear-theory stiffnesses, and errors for bad input.

use runtime::wheel_rail::conicity::{rigid_contact, static_penetration};
use runtime::wheel_rail::element::WrenchJacobian;
use runtime::wheel_rail::kalker::KalkerTable;
use runtime::wheel_rail::{
    ContactOutput, ContactParameters, CreepLaw, Side, TrackInput, WheelRailElement, WheelsetState,
    Wrench,
};

const V: f64 = 20.0;
const R0: f64 = 0.475;
const G: f64 = 82e9;

fn input() -> TrackInput {
    TrackInput {
        speed: V,
        ..TrackInput::default()
    }
}

/// The wheelset at lateral `y` in rigid contact, lowered by the static
/// penetration under 50 kN per wheel.
fn loaded_state(element: &WheelRailElement, y: f64) -> WheelsetState {
    let pose = rigid_contact(element.geometry(), y).unwrap();
    let delta = static_penetration(element, 50e3).unwrap();
    WheelsetState {
        position: [0.0, y, pose.vertical - delta, pose.roll, 0.0, 0.0],
        velocity: [0.0; 6],
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rolling without yaw: xi = (V + (V/r0) rho_z) / V = 1 + rho_z / r0 and
/// spin = omega . n / V = n_y / r0 (omega = (0, V/r0, 0)), from the contact
/// point and normal; the centred wheelset is symmetric.
#[test]
fn centred_wheelset_creepages_and_symmetry() {
    let e = WheelRailElement::standard().unwrap();
    let state = loaded_state(&e, 0.0);
    let mut out = ContactOutput::default();
    let w = e.evaluate(&state, &input(), &mut out).unwrap();
    assert!(out.count >= 2);
    let z_axle = R0 + state.position[2];
    for p in out.as_slice() {
        let rho_z = p.position[2] - z_axle;
        assert!((p.creepages.longitudinal - (1.0 + rho_z / R0)).abs() < 1e-12);
        assert!((p.creepages.spin - p.normal[1] / R0).abs() < 1e-12);
        assert!(p.creepages.lateral.abs() < 1e-12);
        assert!(!p.flange);
    }
    // Vertical: normal forces and the spin-driven lateral creep forces along
    // t2 = n x t1 (whose z component is -n_y).
    let fz: f64 = out
        .as_slice()
        .iter()
        .map(|p| p.normal_force * p.normal[2] - p.creep_force[1] * p.normal[1])
        .sum();
    assert!(
        (w.force[2] - fz).abs() < 1e-6 * fz,
        "{} vs {fz}",
        w.force[2]
    );
    assert!(w.force[1].abs() < 1e-6 * fz && w.moment[0].abs() < 1e-6 * fz);
    assert!(w.moment[2].abs() < 1e-6 * fz);
}

/// The wrench is the sum of the patch forces N n + Fx t1 + Fy t2 and their
/// moments about the wheelset centre, plus the spin moments.
#[test]
fn wrench_is_the_sum_of_the_patches() {
    let e = WheelRailElement::standard().unwrap();
    let mut state = loaded_state(&e, 3e-3);
    state.position[5] = 2e-3;
    state.velocity = [0.1, 0.05, 0.0, 0.01, 0.2, 0.03];
    let mut out = ContactOutput::default();
    let w = e.evaluate(&state, &input(), &mut out).unwrap();
    let centre = [state.position[0], state.position[1], R0 + state.position[2]];
    let mut sum = Wrench::default();
    for p in out.as_slice() {
        let t1 = [1.0, 0.0, 0.0];
        let t2 = cross(p.normal, t1);
        let f: [f64; 3] = std::array::from_fn(|k| {
            p.normal_force * p.normal[k] + p.creep_force[0] * t1[k] + p.creep_force[1] * t2[k]
        });
        let lever: [f64; 3] = std::array::from_fn(|k| p.position[k] - centre[k]);
        let m = cross(lever, f);
        for k in 0..3 {
            sum.force[k] += f[k];
            sum.moment[k] += m[k] + p.spin_moment * p.normal[k];
        }
    }
    for k in 0..3 {
        assert!((sum.force[k] - w.force[k]).abs() < 1e-6, "force {k}");
        assert!((sum.moment[k] - w.moment[k]).abs() < 1e-6, "moment {k}");
    }
}

/// An element whose friction is so high that FASTSIM stays in its linear
/// range: for comparisons with Kalker's linear theory.
fn linear_range_element() -> WheelRailElement {
    WheelRailElement::new(
        &runtime::wheel_rail::s1002(),
        &runtime::wheel_rail::uic60(),
        runtime::wheel_rail::TrackLayout::default(),
        ContactParameters {
            friction: 50.0,
            ..ContactParameters::default()
        },
    )
    .unwrap()
}

/// A yawed wheelset (psi = 0.1 mrad, no other motion) has lateral creepage
/// eta = -sin(psi) n_z per patch, and the lateral force of Kalker's linear
/// theory, dF_y/dpsi = sum G a b C22 n_z^2 (positive: the rails push the
/// wheelset toward the side it points to).
#[test]
fn yaw_gives_lateral_creep_force() {
    let e = linear_range_element();
    let table = KalkerTable::new(0.28).unwrap();
    let mut state = loaded_state(&e, 2e-3);
    let psi = 1e-4;
    state.position[5] = psi;
    let mut out = ContactOutput::default();
    e.evaluate(&state, &input(), &mut out).unwrap();
    for p in out.as_slice() {
        let eta = p.creepages.lateral;
        assert!((eta + psi.sin() * p.normal[2]).abs() < 1e-2 * psi, "{eta}");
    }
    // Left and right spin and longitudinal terms differ; compare the
    // derivative with respect to yaw, in which only eta changes to first order.
    let (_, j) = e
        .evaluate_with_jacobian(&state, &input(), &mut out)
        .unwrap();
    let expect: f64 = out
        .as_slice()
        .iter()
        .map(|p| {
            let (a, b) = (p.semi_axes[0], p.semi_axes[1]);
            G * a * b * table.at(a / b).c22 * p.normal[2] * p.normal[2]
        })
        .sum();
    assert!(
        (j[1][5] - expect).abs() < 0.05 * expect,
        "dFy/dpsi {} vs {expect}",
        j[1][5]
    );
}

fn numeric_column(e: &WheelRailElement, state: &WheelsetState, j: usize) -> [f64; 6] {
    let h = if j < 6 { 1e-6 } else { 1e-4 };
    let mut out = ContactOutput::default();
    let mut plus = *state;
    let mut minus = *state;
    if j < 6 {
        plus.position[j] += h;
        minus.position[j] -= h;
    } else {
        plus.velocity[j - 6] += h;
        minus.velocity[j - 6] -= h;
    }
    let wp = e.evaluate(&plus, &input(), &mut out).unwrap().as_array();
    let wm = e.evaluate(&minus, &input(), &mut out).unwrap().as_array();
    std::array::from_fn(|r| (wp[r] - wm[r]) / (2.0 * h))
}

/// Partial derivatives: vertical stiffness from Hertz (N ~ delta^1.5, so
/// dFz/dz = -1.5 sum N cos^2 / delta), lateral damping from the linear
/// theory (dFy/dy' = -sum G a b C22 n_z^2 / V), zero columns for x and
/// pitch, and every column equal to a coarser independent difference.
#[test]
fn jacobian_against_hertz_and_linear_theory() {
    let e = linear_range_element();
    let table = KalkerTable::new(0.28).unwrap();
    let state = loaded_state(&e, 2e-3);
    let mut out = ContactOutput::default();
    let (_, j): (Wrench, WrenchJacobian) = e
        .evaluate_with_jacobian(&state, &input(), &mut out)
        .unwrap();
    assert_eq!(out.count, 2, "one tread patch per wheel at y = 2 mm");
    let stiffness: f64 = out
        .as_slice()
        .iter()
        .map(|p| -1.5 * p.normal_force * p.normal[2] * p.normal[2] / p.penetration)
        .sum();
    assert!(
        (j[2][2] - stiffness).abs() < 0.02 * stiffness.abs(),
        "{} vs {stiffness}",
        j[2][2]
    );
    let damping: f64 = out
        .as_slice()
        .iter()
        .map(|p| {
            let (a, b) = (p.semi_axes[0], p.semi_axes[1]);
            -G * a * b * table.at(a / b).c22 * p.normal[2] * p.normal[2] / V
        })
        .sum();
    assert!(
        (j[1][7] - damping).abs() < 0.05 * damping.abs(),
        "{} vs {damping}",
        j[1][7]
    );
    for r in 0..6 {
        assert_eq!(j[r][0], 0.0);
        assert_eq!(j[r][4], 0.0);
    }
    for col in [1, 2, 3, 5, 6, 7, 8, 9, 10, 11] {
        let n = numeric_column(&e, &state, col);
        for r in 0..6 {
            let scale = n[r].abs().max(j[r][col].abs()).max(1.0);
            assert!(
                (n[r] - j[r][col]).abs() < 2e-3 * scale + 1e-3,
                "d row {r} / d col {col}: {} vs {}",
                j[r][col],
                n[r]
            );
        }
    }
}

/// With the standard friction (0.25) and a yawed, sliding wheelset the
/// patches are in partial slip, where FASTSIM's force bends over: the exact
/// velocity columns still equal central differences of the wrench, on
/// tread and on two-point (flange) contact, and with both creep laws.
#[test]
fn velocity_columns_match_differences_in_partial_slip() {
    for creep_law in [CreepLaw::Fastsim, CreepLaw::LinearKalker] {
        let e = WheelRailElement::new(
            &runtime::wheel_rail::s1002(),
            &runtime::wheel_rail::uic60(),
            runtime::wheel_rail::TrackLayout::default(),
            ContactParameters {
                creep_law,
                ..ContactParameters::default()
            },
        )
        .unwrap();
        for y in [2e-3, 7e-3] {
            let mut state = loaded_state(&e, y);
            state.position[5] = 4e-3;
            state.velocity = [0.05, 0.12, 0.0, 0.02, 0.3, -0.05];
            let mut out = ContactOutput::default();
            let (_, j) = e
                .evaluate_with_jacobian(&state, &input(), &mut out)
                .unwrap();
            let slipping = out.as_slice().iter().any(|p| {
                let f = p.creep_force[0].hypot(p.creep_force[1]);
                f > 0.3 * 0.25 * p.normal_force
            });
            assert!(slipping, "y = {y}: the case must reach partial slip");
            for col in 6..12 {
                let n = numeric_column(&e, &state, col);
                for r in 0..6 {
                    let scale = n[r].abs().max(j[r][col].abs()).max(1.0);
                    assert!(
                        (n[r] - j[r][col]).abs() < 1e-4 * scale,
                        "{creep_law:?} y {y}: d row {r} / d col {col}: {} vs {}",
                        j[r][col],
                        n[r]
                    );
                }
            }
        }
    }
}

/// Flange contact: at 7 mm the left wheel runs on its flange.
#[test]
fn flange_contact_is_flagged() {
    let e = WheelRailElement::standard().unwrap();
    let state = loaded_state(&e, 7e-3);
    let mut out = ContactOutput::default();
    let w = e.evaluate(&state, &input(), &mut out).unwrap();
    let flange: Vec<_> = out.as_slice().iter().filter(|p| p.flange).collect();
    assert_eq!(flange.len(), 1);
    assert_eq!(flange[0].side, Side::Left);
    // The flange pushes the wheelset back to the right.
    assert!(w.force[1] < 0.0);
}

#[test]
fn bad_input_gives_errors() {
    let e = WheelRailElement::standard().unwrap();
    let state = loaded_state(&e, 0.0);
    let mut out = ContactOutput::default();
    let slow = TrackInput {
        speed: 0.0,
        ..input()
    };
    let err = e.evaluate(&state, &slow, &mut out).unwrap_err().to_string();
    assert!(err.contains("V >= 0.1"), "{err}");
    let mut nan = state;
    nan.velocity[1] = f64::NAN;
    assert!(e
        .evaluate(&nan, &input(), &mut out)
        .unwrap_err()
        .to_string()
        .contains("non-finite"));
    let mut inside = state;
    inside.position[2] = -0.03;
    let err = e
        .evaluate(&inside, &input(), &mut out)
        .unwrap_err()
        .to_string();
    assert!(err.contains("inside the rail"), "{err}");
}
