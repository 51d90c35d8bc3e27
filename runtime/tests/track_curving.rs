//! Curved track: the centre line against the circle and the clothoid it
//! approximates, and a free wheelset of cones in a large-radius curve,
//! which must settle where its rolling radii meet the curve's steering
//! demand, y = -e0 r0 / (R tan gamma) (the outer rail on the right).

use runtime::track::{Alignment, Segment};
use runtime::wheel_rail::conicity::rigid_contact;
use runtime::wheel_rail::curving::RidingFrame;
use runtime::wheel_rail::{
    ContactOutput, ContactParameters, TrackInput, WheelRailElement, WheelsetState,
};

use crate::cone;
use cone::{cone, cone_layout, knife_edge};

#[test]
fn a_circle_seen_from_its_own_tangent() {
    // On a 300 m circle the line x ahead lies R - sqrt(R^2 - x^2) to the
    // left (x^2 / 2R to x^2 / 4R^2 = 1e-4 of itself at 6 m) and turned by
    // asin(x / R).
    let r = 300.0;
    let track = Alignment::from_segments(&[Segment::Circular {
        length: 500.0,
        curvature: 1.0 / r,
        cant: 0.1,
    }])
    .unwrap();
    for x in [-6.0, -1.0, 2.5, 6.0] {
        let local = track.local(100.0, x);
        let exact = r - (r * r - x * x).sqrt();
        assert!(
            (local.lateral - exact).abs() < 1.5e-4 * exact,
            "x {x}: {local:?}"
        );
        assert!((local.yaw - (x / r as f64).asin()).abs() < 1e-4 * (x / r).abs());
        assert_eq!(local.relative_cant, 0.0);
        assert_eq!(local.frame_curvature, 1.0 / r);
    }
}

#[test]
fn a_clothoid_entry_offsets_by_s_cubed_over_6_r_l() {
    // From a straight into a clothoid of length L to radius R, the line at
    // distance s past the start lies s^3 / (6 R L) from the straight's
    // axis and is turned by s^2 / (2 R L); the cant grows linearly.
    let (start, l, r, cant) = (50.0, 40.0, 400.0, 0.08);
    let track = Alignment::entry_curve(start, l, 1.0 / r, cant).unwrap();
    for s in [5.0, 20.0, 39.0] {
        let local = track.local(start - 3.0, 3.0 + s);
        let lateral = s * s * s / (6.0 * r * l);
        assert!((local.lateral - lateral).abs() < 1e-12, "{s}: {local:?}");
        assert!((local.yaw - s * s / (2.0 * r * l)).abs() < 1e-12);
        assert!((local.relative_cant - cant * s / l).abs() < 1e-12);
        assert!((local.cant_gradient - cant / l).abs() < 1e-12);
    }
    // Past the transition: the circle.
    assert_eq!(track.curvature(start + l + 10.0), 1.0 / r);
    assert_eq!(track.cant(start + l + 10.0), cant);
    assert_eq!(track.curvature(start - 1.0), 0.0);
}

#[test]
fn a_track_file_and_its_mistakes() {
    let text = "# entry of a 600 m curve\ndistance_m,curvature_1_per_m,cant_rad\n0,0,0\n100,0,0\n160,0.0016667,0.06\n";
    let track = Alignment::from_csv(text).unwrap();
    assert!((track.curvature(130.0) - 0.0016667 / 2.0).abs() < 1e-12);
    // Past the last point its values hold.
    assert_eq!(track.cant(200.0), 0.06);
    for (bad, says) in [
        ("distance_m,curvature_1_per_m\n0,0\n", "header"),
        ("distance_m,curvature_1_per_m,cant_rad\n0,0,x\n", "line 2"),
        (
            "distance_m,curvature_1_per_m,cant_rad\n10,0,0\n5,0,0\n",
            "before",
        ),
        (
            "distance_m,curvature_1_per_m,cant_rad\n0,0,150\n",
            "radians",
        ),
        ("distance_m,curvature_1_per_m,cant_rad\n", "no points"),
    ] {
        let e = Alignment::from_csv(bad).unwrap_err();
        assert!(e.0.contains(says), "{bad:?}: {e}");
    }
    let e = Alignment::from_segments(&[Segment::Straight { length: -1.0 }]).unwrap_err();
    assert!(e.0.contains("segment 1"), "{e}");
}

/// The wrench of the cone wheelset at unknowns `q` = (y, z, roll, yaw in
/// the riding frame, spin perturbation), `x` ahead of the frame.
fn wrench(
    element: &WheelRailElement,
    frame: &RidingFrame,
    x: f64,
    q: [f64; 5],
    out: &mut ContactOutput,
) -> [f64; 6] {
    let state = WheelsetState {
        position: [x, q[0], q[1], q[2], 0.0, q[3]],
        velocity: [0.0, 0.0, 0.0, 0.0, q[4], 0.0],
    };
    let r0 = element.geometry().layout().wheel_radius;
    let local = frame.local(&state, r0);
    let input = TrackInput {
        speed: frame.speed,
        ..TrackInput::default()
    };
    element
        .evaluate(&local.state, &input, out)
        .expect("in contact")
        .as_array()
}

/// Newton on the quasi-static balance of a free wheelset carrying `load`:
/// no lateral force, the rails carry the load, no roll or yaw moment, no
/// longitudinal force (it rolls freely).
fn settle(element: &WheelRailElement, frame: &RidingFrame, x: f64, load: f64) -> [f64; 5] {
    let touch = rigid_contact(element.geometry(), 0.0).unwrap().vertical;
    let mut q = [frame.track.lateral, touch - 5e-5, 0.0, frame.track.yaw, 0.0];
    let mut out = ContactOutput::default();
    // Spin it at the rate that rolls the centred cones freely.
    wrench(element, frame, x, q, &mut out);
    let rolling = 0.5 * (out.patches[0].rolling_radius + out.patches[1].rolling_radius);
    let r0 = element.geometry().layout().wheel_radius;
    q[4] = frame.speed * (1.0 / rolling - 1.0 / r0);
    let residual = |q: [f64; 5], out: &mut ContactOutput| {
        let w = wrench(element, frame, x, q, out);
        [w[1], w[2] - load, w[3], w[5], w[0]]
    };
    for _ in 0..40 {
        let r = residual(q, &mut out);
        if r.iter().all(|v| v.abs() < 1e-6 * load) {
            return q;
        }
        let steps = [1e-7, 1e-8, 1e-7, 1e-7, 1e-4];
        let mut jac = [[0.0; 5]; 5];
        for (j, h) in steps.iter().enumerate() {
            let (mut qp, mut qm) = (q, q);
            qp[j] += h;
            qm[j] -= h;
            let (rp, rm) = (residual(qp, &mut out), residual(qm, &mut out));
            for i in 0..5 {
                jac[i][j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let dq = solve(jac, r.map(|v| -v));
        // Steps of at most 1 mm sideways: the creep forces saturate.
        let scale = (1e-3 / dq[0].abs()).min(1.0);
        for k in 0..5 {
            q[k] += scale * dq[k];
        }
    }
    panic!(
        "the wheelset did not settle: {q:?}, residual {:?}",
        residual(q, &mut out)
    );
}

/// Gaussian elimination with partial pivoting.
fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> [f64; N] {
    for c in 0..N {
        let p = (c..N)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..N {
            let f = a[r][c] / a[c][c];
            for k in c..N {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for r in (0..N).rev() {
        let s: f64 = (r + 1..N).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

#[test]
fn a_free_cone_wheelset_settles_at_the_rolling_radius_difference_the_curve_needs() {
    let lambda = 0.02;
    let element = WheelRailElement::new(
        &cone(lambda),
        &knife_edge(),
        cone_layout(),
        ContactParameters::default(),
    )
    .unwrap();
    let radius = 1500.0;
    let track = Alignment::from_segments(&[Segment::Circular {
        length: 1000.0,
        curvature: 1.0 / radius,
        cant: 0.0,
    }])
    .unwrap();
    // At the frame's origin, and 5 m ahead of it, where the line is 8 mm to
    // the left and turned by 3.3 mrad.
    for x in [0.0, 5.0] {
        let frame = RidingFrame {
            speed: 20.0,
            track: track.local(200.0, x),
        };
        let q = settle(&element, &frame, x, 50e3);
        let mut out = ContactOutput::default();
        wrench(&element, &frame, x, q, &mut out);
        let [left, right] = [out.patches[0], out.patches[1]];
        // Half the distance between the contact points, the mean rolling radius.
        let e0 = 0.5 * (left.position[1] - right.position[1]);
        let r0 = 0.5 * (left.rolling_radius + right.rolling_radius);
        let y = q[0] - frame.track.lateral;
        let classical = -e0 * r0 / (radius * lambda);
        assert!(
            (y - classical).abs() < 0.02 * classical.abs(),
            "x {x} m: y {:.4} mm against {:.4} mm (e0 {e0:.4} m, r0 {r0:.4} m)",
            y * 1e3,
            classical * 1e3
        );
        // The classical value neglects the roll: on knife edges the wheelset
        // rolls by Delta r / 2 e0, which shifts the contacts by r0 times that
        // (wheel_rail_geometry.rs), so Delta r = 2 lambda y / (1 - lambda r0
        // / e0), 1.3 % more here.
        let with_roll = classical * (1.0 - lambda * r0 / e0);
        assert!(
            (y - with_roll).abs() < 2e-3 * with_roll.abs(),
            "x {x} m: y {:.4} mm against {:.4} mm with the roll",
            y * 1e3,
            with_roll * 1e3
        );
        // It runs along the line: no angle of attack to speak of.
        assert!((q[3] - frame.track.yaw).abs() < 1e-4, "yaw {:?}", q[3]);
    }
}

/// The `track_alignment` law, as a model's `track:` line calls it: no
/// wrench, the registered line's curvature and cant at s = V t (a reverse
/// curve, so both signs), straight track for handle 0, and a NaN for a
/// handle never registered rather than a silent straight track.
#[test]
fn the_track_law_reads_the_registered_line_under_the_frame() {
    use model_core::laws::{LawCall, LawKind, TRACK_ALIGNMENT_PARAMS};
    use runtime::track::alignment;
    let line = Alignment::from_csv(
        "distance_m,curvature_1_per_m,cant_rad\n\
         100,0,0\n150,0.004,0.1\n250,0.004,0.1\n300,-0.002,-0.05\n400,-0.002,-0.05\n450,0,0\n",
    )
    .unwrap();
    let handle = alignment::register(line);
    let call = LawCall {
        kind: LawKind::TrackAlignment,
        name: "track".into(),
        u_offset: 0,
        n_kinematic: 12,
        n_params: TRACK_ALIGNMENT_PARAMS.len() + 1,
        w_offset: 0,
        n_outputs: LawKind::TrackAlignment.outputs(),
        d_offset: 0,
        deformation_states: None,
    };
    let law = |handle: f64, t: f64| {
        let mut u = vec![0.0; 12];
        u.extend([handle, 20.0, t]);
        let mut w = vec![1.0; call.n_outputs];
        let mut d = vec![1.0; call.n_outputs * 12];
        runtime::laws::evaluate(std::slice::from_ref(&call), &u, &mut w, Some(&mut d));
        assert!(
            d.iter().all(|&x| x == 0.0),
            "constant inputs, zero partials"
        );
        w
    };
    // (t, curvature, cant) by hand from the table: 20 m/s.
    for (t, k, c) in [
        (2.0, 0.0, 0.0),
        (6.25, 0.002, 0.05),
        (10.0, 0.004, 0.1),
        (13.75, 0.001, 0.025),
        (17.5, -0.002, -0.05),
        (21.25, -0.001, -0.025),
        (30.0, 0.0, 0.0),
    ] {
        let w = law(handle, t);
        assert!(w[..6].iter().all(|&x| x == 0.0), "no wrench");
        assert!(
            (w[6] - k).abs() < 1e-15 && (w[7] - c).abs() < 1e-15,
            "at {t} s: {w:?}"
        );
    }
    assert!(
        law(0.0, 10.0).iter().all(|&x| x == 0.0),
        "handle 0 is straight"
    );
    assert!(
        law(handle + 1000.0, 10.0)[6].is_nan(),
        "an unknown handle is an error"
    );
}
