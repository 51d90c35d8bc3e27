//! Contact geometry: cone wheels on knife-edge rails (analytic), and the
//! S1002 / UIC 60 1:40 contact pattern (single-point tread, two-point,
//! flange), flat Delta r and tables that end where contact does.

use runtime::wheel_rail::conicity::{
    contact_table, contact_table_to_edge, rigid_contact, static_penetration, DeltaR,
};
use runtime::wheel_rail::{
    ContactErrorKind, ContactGeometry, ContactParameters, RailOffset, Side, TrackLayout,
    WheelRailElement, WheelsetPose,
};
use std::path::Path;

use crate::cone;
use cone::{cone, cone_layout, knife_edge};

/// Cone wheels on knife edges, no roll: Delta r = 2 lambda y exactly (the
/// contact stays at the knife edge; r = r0 - lambda (contact - datum)).
#[test]
fn cone_on_knife_edge_delta_r_is_2_lambda_y() {
    let lambda = 0.05;
    let g = ContactGeometry::new(&cone(lambda), &knife_edge(), cone_layout()).unwrap();
    for y_mm in [-8.0, -3.0, -0.5, 0.0, 1.0, 4.0, 8.0] {
        let y = y_mm * 1e-3;
        let pose = WheelsetPose {
            lateral: y,
            vertical: -1e-3,
            roll: 0.0,
        };
        let rail = RailOffset::default();
        let l = g.wheel_contacts(Side::Left, &pose, &rail).unwrap();
        let r = g.wheel_contacts(Side::Right, &pose, &rail).unwrap();
        assert_eq!((l.count, r.count), (1, 1));
        let dr = l.points[0].rolling_radius - r.points[0].rolling_radius;
        assert!((dr - 2.0 * lambda * y).abs() < 1e-12, "y {y_mm} mm: {dr}");
    }
}

/// With the roll of the rigid contact the wheel under a knife edge shifts by
/// r sin(roll): Delta r = 2 lambda (y + r0 sin(roll)) holds exactly, and the
/// roll satisfies the geometry of two touching cones.
#[test]
fn cone_rigid_contact_with_roll() {
    let lambda = 0.05;
    let layout = cone_layout();
    let g = ContactGeometry::new(&cone(lambda), &knife_edge(), layout).unwrap();
    for y_mm in [-6.0, -2.0, 3.0, 7.0] {
        let y = y_mm * 1e-3;
        let pose = rigid_contact(&g, y).unwrap();
        let rail = RailOffset::default();
        let probe = WheelsetPose {
            vertical: pose.vertical - 1e-9,
            ..pose
        };
        let l = g.wheel_contacts(Side::Left, &probe, &rail).unwrap();
        let r = g.wheel_contacts(Side::Right, &probe, &rail).unwrap();
        let dr = l.points[0].rolling_radius - r.points[0].rolling_radius;
        // Under a knife edge at lateral c: eta = (c - y) / cos(roll) - r tan(roll)
        // (mirrored for the right wheel); the radius follows the cone. On the
        // knife's 0.33 mm tip radius the contact moves by tip radius * (wheel
        // slope in the track frame) < 20 um, so the radius by < 1 um.
        // The knife's apex lies 14 mm above the gauge point: k (root - eps) = 0.014.
        let root: f64 = 0.014 / 3.0 + 1e-3;
        let c = 0.5 * layout.gauge + (root * root - 1e-6).sqrt();
        let expect = |side: f64, radius: f64| {
            let eta = (c - side * y) / (side * pose.roll).cos() - radius * (side * pose.roll).tan();
            layout.wheel_radius - lambda * (eta - g.wheel_datum())
        };
        assert!(
            (l.points[0].rolling_radius - expect(1.0, l.points[0].rolling_radius)).abs() < 1e-6
        );
        assert!(
            (r.points[0].rolling_radius - expect(-1.0, r.points[0].rolling_radius)).abs() < 1e-6
        );
        let linear = 2.0 * lambda * (y + layout.wheel_radius * pose.roll.sin());
        assert!(
            (dr - linear).abs() < 2e-3 * linear.abs(),
            "y {y_mm}: {dr} vs {linear}"
        );
    }
}

/// The equivalent conicity of Delta r = 2 lambda y is lambda for any
/// amplitude, by both EN 15302 methods.
#[test]
fn equivalent_conicity_of_a_cone_is_lambda() {
    let lambda = 0.05;
    let g = ContactGeometry::new(&cone(lambda), &knife_edge(), cone_layout()).unwrap();
    let ys: Vec<f64> = (0..=200).map(|i| -10e-3 + 1e-4 * i as f64).collect();
    let rail = RailOffset::default();
    let dr: Vec<f64> = ys
        .iter()
        .map(|&y| {
            let pose = WheelsetPose {
                lateral: y,
                vertical: -1e-3,
                roll: 0.0,
            };
            g.wheel_contacts(Side::Left, &pose, &rail).unwrap().points[0].rolling_radius
                - g.wheel_contacts(Side::Right, &pose, &rail).unwrap().points[0].rolling_radius
        })
        .collect();
    let f = DeltaR::new(ys, dr).unwrap();
    let e0 = g.wheel_datum();
    for amplitude in [1e-3, 3e-3, 8e-3] {
        let h = f.harmonic_conicity(amplitude).unwrap();
        let k = f.klingel_conicity(amplitude, e0, 0.475).unwrap();
        assert!((h - lambda).abs() < 1e-9 * lambda, "harmonic {h}");
        assert!((k - lambda).abs() < 1e-4 * lambda, "Klingel {k}");
    }
}

/// S1002 on UIC 60 at 1:40, standard layout, virtual penetration = static
/// penetration under 50 kN. reference-wagon.md section 5 (from the source): single-point
/// tread contact up to 6.7 mm, then two-point, then flange. Found here: the
/// contact stays on the tread and flange root (angle < 0.6 rad) up to the
/// jump onto the flange flank (70 deg) at 6.3 mm, inside the source's
/// "about 6-7 mm"; the two-point contact (tread + flange root) lies before
/// it, at 4.6-5.0 mm; after the jump the flange carries alone.
#[test]
fn s1002_uic60_contact_pattern() {
    let element = WheelRailElement::standard().unwrap();
    let penetration = static_penetration(&element, 50e3).unwrap();
    let table = contact_table(&element, 9e-3, 90, penetration).unwrap();
    let leading = |r: &runtime::wheel_rail::conicity::TableRow| r.left;
    let flange_onset = table
        .iter()
        .find(|r| r.lateral >= 0.0 && leading(r).flange)
        .map(|r| r.lateral)
        .expect("flange contact");
    assert!(
        flange_onset > 6.0e-3 - 1e-9 && flange_onset < 7.0e-3,
        "flange contact from {flange_onset}"
    );
    for r in table.iter().filter(|r| r.lateral >= 0.0) {
        let l = leading(r);
        if r.lateral < flange_onset {
            assert!(l.angle < 0.6, "y {}: angle {}", r.lateral, l.angle);
        } else {
            // Flange only: one patch at more than 45 deg; the other wheel on its tread.
            assert_eq!(l.patches, 1, "y {}", r.lateral);
            assert!(l.angle > 0.85, "y {}: angle {}", r.lateral, l.angle);
            assert!(r.right.angle < 0.05);
        }
    }
    let two_point = table
        .iter()
        .filter(|r| r.lateral > 2e-3 && r.lateral < flange_onset && leading(r).patches == 2)
        .count();
    assert!(two_point >= 2, "two-point contact before the flange");
    // Up to 4.5 mm: one tread patch on each wheel (past the central jump at 0.3 mm).
    for r in table
        .iter()
        .filter(|r| r.lateral > 0.5e-3 && r.lateral < 4.5e-3)
    {
        assert_eq!((r.left.patches, r.right.patches), (1, 1), "y {}", r.lateral);
        assert!(r.left.angle < 0.15);
    }
}

/// A wheel pushed past the end of its rail contact gets an error, not a
/// force: here the knife edge lies beyond the cone's inner end.
#[test]
fn contact_at_the_profile_edge_is_an_error() {
    let g = ContactGeometry::new(&cone(0.05), &knife_edge(), cone_layout()).unwrap();
    let pose = WheelsetPose {
        lateral: 0.035,
        vertical: -5e-3,
        roll: 0.0,
    };
    let err = g
        .wheel_contacts(Side::Left, &pose, &RailOffset::default())
        .unwrap_err();
    assert_eq!(err.kind(), ContactErrorKind::LeftTheRail, "{err}");
    assert!(err.to_string().contains("left the rail"), "{err}");
}

/// A Delta r that is flat over the amplitude gives no kinematic oscillation:
/// the wavelength is infinite and the equivalent conicity 0 (EN 15302); a
/// Delta r that pushes the wheelset away (negative slope) neither
/// oscillates. Outside the flat part the Klingel value is the cone's.
#[test]
fn flat_or_non_restoring_delta_r_has_zero_klingel_conicity() {
    let ys: Vec<f64> = (0..=200).map(|i| -10e-3 + 1e-4 * i as f64).collect();
    // Flat within +-2 mm, then a cone of 0.1 on either side.
    let lambda = 0.1;
    let flat: Vec<f64> = ys
        .iter()
        .map(|&y: &f64| 2.0 * lambda * (y.abs() - 2e-3).max(0.0) * y.signum())
        .collect();
    let f = DeltaR::new(ys.clone(), flat).unwrap();
    for a in [0.25e-3, 1e-3, 2e-3] {
        assert_eq!(f.klingel_conicity(a, 0.75, 0.475).unwrap(), 0.0, "{a}");
        assert!(f.harmonic_conicity(a).unwrap().abs() < 1e-15, "{a}");
    }
    let k = f.klingel_conicity(8e-3, 0.75, 0.475).unwrap();
    assert!(k > 0.0 && k < lambda, "8 mm: {k}");
    let away: Vec<f64> = ys.iter().map(|&y| -2.0 * lambda * y).collect();
    let f = DeltaR::new(ys, away).unwrap();
    assert_eq!(f.klingel_conicity(3e-3, 0.75, 0.475).unwrap(), 0.0);
}

/// EN 15302's reference wheel R-UIC519-I on rail S-UIC519-A (upright, no
/// inclination): the rail file covers the head only, so the flange runs off
/// its end at about 6.5 mm. The table ends there on both sides (mirror
/// profiles, so at the same |y|) with the reason, instead of failing; the
/// strict table refuses the same range.
#[test]
fn a_table_ends_where_the_wheel_leaves_the_rail() {
    let data = |name: &str| {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/en15302")
            .join(name)
    };
    let wheel = runtime::wheel_rail::read_wheel(&data("RUIC519I.dat")).unwrap();
    let rail = runtime::wheel_rail::read_rail(&data("SUIC519A.dat")).unwrap();
    let layout = TrackLayout {
        inclination: 0.0,
        ..TrackLayout::default()
    };
    let element =
        WheelRailElement::new(&wheel, &rail, layout, ContactParameters::default()).unwrap();
    let penetration = static_penetration(&element, 50e3).unwrap();
    let table = contact_table_to_edge(&element, 9e-3, 360, penetration).unwrap();
    let end = table.ends.expect("contact ends inside 9 mm");
    assert!(end.reason.wheel_left_the_rail(), "{}", end.reason);
    let (below, above) = (end.below.unwrap(), end.above.unwrap());
    assert!((below + above).abs() < 1e-12, "{below} {above}");
    assert!(above > 5e-3 && above < 8e-3, "{above}");
    let rows = &table.rows;
    assert!(rows.windows(2).all(|w| w[1].lateral > w[0].lateral));
    assert!(rows[0].lateral > below && rows[rows.len() - 1].lateral < above);
    let strict_error = contact_table(&element, 9e-3, 360, penetration).unwrap_err();
    assert_eq!(
        strict_error.kind(),
        ContactErrorKind::LeftTheRail,
        "{strict_error}"
    );
    // A bad range is an input fault, not the end of contact.
    let bad = contact_table_to_edge(&element, -1e-3, 360, penetration).unwrap_err();
    assert_eq!(bad.kind(), ContactErrorKind::Invalid, "{bad}");
    // Inside the range the strict table is the same table.
    let strict = contact_table(&element, 5e-3, 200, penetration).unwrap();
    let to_edge = contact_table_to_edge(&element, 5e-3, 200, penetration).unwrap();
    assert!(to_edge.ends.is_none());
    assert_eq!(strict.len(), to_edge.rows.len());
}

/// The lead of a yawed wheel's contact against a brute-force search: the
/// lowest point of a yawed cone (and of a wheel whose radius falls along an
/// arc) over a straight rail line, found by scanning the line.
#[test]
fn a_yawed_wheel_touches_its_rail_ahead_of_the_axle_plane() {
    use runtime::wheel_rail::conicity::contact_lead;
    let r0 = 0.46;
    // Radius against u (m, along the axle from the contact, to the field
    // side) and its slope: a cone of 1/20 and a flange-like arc at 60 deg.
    let cone = |u: f64| (r0 - 0.05 * u, -0.05);
    let flank = |u: f64| {
        let (a, rho) = (60f64.to_radians(), 0.02);
        // An arc of radius rho whose tangent at u = 0 is at angle a.
        let s0 = -rho * a.sin();
        let z = |u: f64| (rho * rho - (u + s0) * (u + s0)).sqrt() - rho * a.cos();
        let dz = |u: f64| -(u + s0) / (rho * rho - (u + s0) * (u + s0)).sqrt();
        (r0 + z(u), dz(u))
    };
    for (name, wheel) in [
        ("cone", &cone as &dyn Fn(f64) -> (f64, f64)),
        ("flank", &flank),
    ] {
        for yaw in [-8e-3f64, 3e-3, 10e-3] {
            for (side, sign) in [(Side::Left, 1.0), (Side::Right, -1.0)] {
                // The rail line at the wheel's contact (u = 0), lateral y_r in
                // the track frame; the wheel seen from a point x on the line.
                let y_r = sign * 0.75;
                let height = |x: f64| {
                    let u = sign * (y_r * yaw.cos() - x * yaw.sin() - y_r);
                    let xi = x * yaw.cos() + y_r * yaw.sin();
                    let (r, _) = wheel(u);
                    -(r * r - xi * xi).sqrt()
                };
                // The lowest point of the surface over the line, by golden section.
                let (mut a, mut b) = (-0.2, 0.2);
                let g = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..200 {
                    let (c, d) = (b - g * (b - a), a + g * (b - a));
                    if height(c) < height(d) {
                        b = d;
                    } else {
                        a = c;
                    }
                }
                let x = 0.5 * (a + b);
                // Ahead of the axle's plane: along the wheel's own direction.
                let lead = x * yaw.cos() + y_r * yaw.sin();
                let (r, slope) = wheel(0.0);
                let predicted = contact_lead(side, r, slope, yaw);
                // The cone's slope is constant, so the lead is exact to first
                // order in the yaw; on the 20 mm arc the contact's own shift
                // along the axle (x yaw) changes the slope: 2.5 % at 10 mrad.
                let tolerance = if name == "cone" { 0.005 } else { 0.04 };
                assert!(
                    (lead - predicted).abs() < tolerance * predicted.abs() + 1e-9,
                    "{name} {side:?} yaw {yaw}: searched {lead:e} m, contact_lead {predicted:e} m"
                );
            }
        }
    }
}
