//! The `wheel_rail` law as the model compiler calls it: its conversion of
//! the generic two-frame inputs to the wheelset element's Cardan rates, and
//! the partials it returns, against finite differences of the law itself.

use model_core::laws::WHEEL_RAIL_FIELDS;
use runtime::laws::{evaluate, LawKind};

use crate::wheel_rail_law;
use wheel_rail_law::call;

const SPEED: f64 = 20.0;
const R0: f64 = 0.475;

/// Inputs: pose, velocities, then speed, no irregularity, position,
/// straight track, time.
fn inputs(kin: [f64; 12]) -> Vec<f64> {
    curved_inputs(kin, 0.0, 0.0)
}

/// [`inputs`] on the entry of a curve: a 20 m transition from 3 m on, to
/// `curvature` and `cant` (a registered alignment), the wheelset 5.6 m
/// ahead of the frame.
fn curved_inputs(kin: [f64; 12], curvature: f64, cant: f64) -> Vec<f64> {
    let mut u = kin.to_vec();
    let (position, alignment) = if curvature == 0.0 && cant == 0.0 {
        (0.0, 0.0)
    } else {
        let curve = runtime::track::Alignment::entry_curve(3.0, 20.0, curvature, cant).unwrap();
        (5.6, runtime::track::alignment::register(curve))
    };
    u.extend([SPEED, 0.0, 9.0, 100.0, position, alignment, 0.0, 0.3]);
    u
}

/// All the law's outputs: the wrench, then its fields.
fn outputs(u: &[f64]) -> Vec<f64> {
    let mut w = vec![0.0; LawKind::WheelRail.outputs()];
    evaluate(&[call()], u, &mut w, None);
    w
}

fn wrench(u: &[f64]) -> [f64; 6] {
    outputs(u)[..6].try_into().unwrap()
}

/// The named fields of the law's outputs.
fn field(w: &[f64], name: &str) -> f64 {
    let k = WHEEL_RAIL_FIELDS
        .iter()
        .position(|(n, _)| *n == name)
        .unwrap();
    w[6 + k]
}

#[test]
fn centred_rolling_wheelset_has_no_lateral_force_or_yaw_moment() {
    // Rolling freely at V / r0, centred, pressed 50 um into the rails.
    let u = inputs([
        0.0,
        0.0,
        -5e-5,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        SPEED / R0,
        0.0,
    ]);
    let w = wrench(&u);
    assert!(w[2] > 10e3, "the rails carry the wheelset: Fz = {}", w[2]);
    assert!(w[1].abs() < 1e-6 * w[2], "lateral force {}", w[1]);
    assert!(w[5].abs() < 1e-6 * w[2], "yaw moment {}", w[5]);
    // (Fx is not zero: pressed 50 um into the rails, the rolling radius is
    // below r0, so spinning at V / r0 is a small braking creepage.)
    assert!(
        w[0] < 0.0 && w[0].abs() < 0.1 * w[2],
        "small braking force {}",
        w[0]
    );
}

/// Off-centre, yawed, rolled, moving: a general point on the tread.
const GENERAL: [f64; 12] = [
    0.01,
    2e-3,
    -6e-5,
    1e-3,
    0.0,
    2e-3,
    0.01,
    0.02,
    -0.001,
    0.01,
    SPEED / R0 + 0.3,
    0.02,
];

#[test]
fn partials_equal_finite_differences_of_the_law() {
    partials_match(&inputs(GENERAL));
}

/// In a transition the frame turns, the track under the wheelset is offset,
/// turned and canted against the frame, and all of it depends on where the
/// wheelset is along the frame: the x column is no longer zero.
#[test]
fn partials_equal_finite_differences_in_a_curve_entry() {
    // 1/300 m and 0.1 rad at the end of the transition; at 6 m + 5.6 m the
    // wheelset is 8.6 m into it. The line is 12.8 mm to the left of the
    // frame's x axis there, turned by 5.4 mrad and canted 28 mrad more than
    // at the frame: place the wheelset on it.
    let mut kin = GENERAL;
    let (k, c) = (1.0 / 300.0, 0.1);
    let track = runtime::track::Alignment::entry_curve(3.0, 20.0, k, c)
        .unwrap()
        .local(6.0, 5.6 + kin[0]);
    // The local track is canted more, so the axle above its centre is r0
    // sin(Delta c) farther to the left (the right rail up).
    kin[1] += track.lateral + R0 * track.relative_cant.sin();
    kin[3] -= track.relative_cant;
    kin[5] += track.yaw;
    let u = curved_inputs(kin, k, c);
    assert!(wrench(&u)[2] > 10e3, "the wheelset is on the rails");
    partials_match(&u);
}

fn partials_match(u: &[f64]) {
    let mut w = vec![0.0; LawKind::WheelRail.outputs()];
    let mut d = vec![0.0; 72];
    evaluate(&[call()], u, &mut w, Some(&mut d));
    let steps = [
        1e-6, 1e-6, 1e-7, 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4,
    ];
    for (j, h) in steps.iter().enumerate() {
        let (mut up, mut um) = (u.to_vec(), u.to_vec());
        up[j] += h;
        um[j] -= h;
        let (wp, wm) = (wrench(&up), wrench(&um));
        for r in 0..6 {
            let fd = (wp[r] - wm[r]) / (2.0 * h);
            let an = d[r * 12 + j];
            let scale = (0..12)
                .map(|k| d[r * 12 + k].abs())
                .fold(fd.abs(), f64::max);
            assert!(
                (an - fd).abs() <= 2e-3 * scale,
                "d w{r} / d u{j}: law {an:e}, finite differences {fd:e}"
            );
        }
    }
}

#[test]
fn half_sine_irregularity_moves_both_rails_once() {
    use runtime::laws::lateral_irregularity as dy;
    assert_eq!(dy(99.0, 5e-3, 9.0, 100.0), 0.0);
    assert!(
        (dy(102.25, 5e-3, 9.0, 100.0) - 5e-3).abs() < 1e-15,
        "peak at a quarter wavelength"
    );
    assert!(dy(104.5, 5e-3, 9.0, 100.0).abs() < 1e-15);
    assert_eq!(dy(106.0, 5e-3, 9.0, 100.0), 0.0, "one half-sine only");
}

/// The general state moved to `y` on the rigid contact's height and roll.
fn on_the_rails_at(y: f64) -> [f64; 12] {
    let element = runtime::wheel_rail::WheelRailElement::standard().unwrap();
    let contact = |y| runtime::wheel_rail::conicity::rigid_contact(element.geometry(), y).unwrap();
    let (centred, here) = (contact(0.0), contact(y));
    let mut kin = GENERAL;
    kin[1] = y;
    kin[2] = here.vertical - centred.vertical - 6e-5;
    kin[3] = here.roll;
    kin
}

/// Per wheel, Q and Y are the parts of the wrench each wheel carries: the
/// loads add up to Fz and Y (positive pushing a rail outward) to Fy as
/// Y_right - Y_left; the wear numbers are work, never negative; the place
/// and angle of attack are the pose relative to the track.
#[test]
fn wheel_fields_add_up_to_the_wrench() {
    for u in [inputs(on_the_rails_at(2e-3)), inputs(on_the_rails_at(7e-3))] {
        let w = outputs(&u);
        let (ql, qr) = (field(&w, "q_left"), field(&w, "q_right"));
        assert!(ql > 1e3 && qr > 1e3, "both wheels loaded: {ql} {qr}");
        assert!((ql + qr - w[2]).abs() < 1e-9 * w[2]);
        let (yl, yr) = (field(&w, "y_left"), field(&w, "y_right"));
        assert!((yr - yl - w[1]).abs() < 1e-9 * w[2], "{yl} {yr} {}", w[1]);
        assert!(field(&w, "t_gamma_left") >= 0.0 && field(&w, "t_gamma_right") >= 0.0);
        assert_eq!(field(&w, "track_lateral"), u[1]);
        assert_eq!(field(&w, "attack_angle"), u[5]);
    }
    // 7 mm to the left the left wheel is on its flange and pushes its rail
    // outward; its Y/Q is far above the centred wheelset's.
    let w = outputs(&inputs(on_the_rails_at(7e-3)));
    let flange = field(&w, "y_left") / field(&w, "q_left");
    let centred = outputs(&inputs(on_the_rails_at(0.0)));
    let tread = field(&centred, "y_left") / field(&centred, "q_left");
    assert!(
        flange > 0.2 && flange > 5.0 * tread.abs(),
        "Y/Q {flange} against {tread}"
    );
}
