//! The bogie test stand against hand calculations: the centre plate's
//! friction moment under the bolster (rotation), the axle box crowns'
//! friction couple and a spring's lever (warp).

use models::wagon::{axle_load, mass, GRAVITY};
use studies::bogie_test::{run_bogie_test, BogieTest, BogieTestResult, StandSettings};
use studies::vehicle::vehicle;

/// A short cycle (the hand calculations hold at any slow rate): 4 s for
/// rotation, whose sliding moment is within 2 % there (at 2 s it is 14 %
/// low), 2 s for warp, whose crown couple and brace lever come within 1 %
/// there.
fn settings(test: BogieTest) -> StandSettings {
    StandSettings {
        period_s: match test {
            BogieTest::Rotation => 4.0,
            BogieTest::Warp => 2.0,
        },
        ..StandSettings::default()
    }
}

fn run(test: BogieTest, set: &[(&str, f64)]) -> BogieTestResult {
    let mut wagon = vehicle("empty").unwrap().build().unwrap();
    for (name, value) in set {
        wagon.set_parameter(name, *value).unwrap();
    }
    run_bogie_test(wagon.as_mut(), test, &settings(test), |_| true).unwrap()
}

/// Centre plate: four face points at radius r = 0.14 m share half the car
/// body's weight N; turned under it they slide with mu_inf = 0.17 and
/// break away at mu0 = 0.20 (Table 2.3): M = mu N r. The side
/// bearings' 4 mm gap stays open, and the stand carries the whole weight.
#[test]
fn rotation_meets_the_centre_plates_friction_moment() {
    studies::vehicle::install(vehicles::REGISTRY);
    let r = run(BogieTest::Rotation, &[]);
    let plate_load = mass::CAR_BODY_EMPTY * GRAVITY / 2.0;
    let sliding = 0.17 * plate_load * 0.14;
    let breakaway = 0.20 * plate_load * 0.14;
    let f = &r.figures;
    assert!(
        (f.friction_moment_n_m / sliding - 1.0).abs() < 0.02,
        "{f:?} against {sliding} N m"
    );
    // The first breakaway from rest rings (the stand's bodies start to
    // slide), so it is held to a looser bound.
    assert!(
        (f.breakout_moment_n_m / breakaway - 1.0).abs() < 0.1,
        "{f:?} against {breakaway} N m"
    );
    let wheelset_load = (mass::CAR_BODY_EMPTY + 2.0 * mass::BOGIE) * GRAVITY / 4.0;
    assert!(
        (r.axle_load_n / wheelset_load - 1.0).abs() < 1e-3,
        "{} N",
        r.axle_load_n
    );
    let x = r.x_factor.unwrap();
    assert!(
        (x - sliding / (1.85 * wheelset_load)).abs() < 0.02 * x,
        "X = {x}"
    );
    let side_bearings = r
        .groups
        .iter()
        .find(|g| g.group == "side bearings")
        .unwrap();
    assert_eq!(side_bearings.slip_share_of_cycle, 0.0);
    let plate = r.groups.iter().find(|g| g.group == "centre plate").unwrap();
    assert!(plate.slip_share_of_cycle > 0.8, "{plate:?}");
}

/// Warp turns each axle box under its pedestal roof: two crown points a
/// either side of the box centre, each with half the box load Q, slide
/// with mu_inf = 0.30 (Table 2.3), a couple mu Q a per box, four boxes.
/// Halving a removes 4 mu Q (0.05 m) from the loop's friction moment; the
/// wedges' share stays. A brace k between the frames at the bogie centre
/// (each end 0.978 m from its frame) adds k (2 x 0.978 m)^2 of stiffness.
#[test]
fn warp_meets_the_crowns_friction_couple_and_a_braces_lever() {
    studies::vehicle::install(vehicles::REGISTRY);
    let base = run(BogieTest::Warp, &[]);
    let close_crowns = run(BogieTest::Warp, &[("axle_box_crown_half_spacing", 0.05)]);
    let box_load = axle_load(mass::CAR_BODY_EMPTY) / 2.0;
    let removed = 4.0 * 0.30 * box_load * 0.05;
    let measured = base.figures.friction_moment_n_m - close_crowns.figures.friction_moment_n_m;
    assert!(
        (measured / removed - 1.0).abs() < 0.05,
        "crowns: {measured} N m against {removed} N m ({:?}, {:?})",
        base.figures,
        close_crowns.figures
    );
    let crowns = base
        .groups
        .iter()
        .find(|g| g.group == "axle box roofs")
        .unwrap();
    assert!(crowns.slip_share_of_cycle > 0.5, "{crowns:?}");

    let k = 0.3e6;
    let braced = run(BogieTest::Warp, &[("side_frame_brace_stiffness", k)]);
    let added = k * (2.0_f64 * 0.978).powi(2);
    let measured = braced.figures.stiffness_after_breakout_n_m_per_rad
        - base.figures.stiffness_after_breakout_n_m_per_rad;
    assert!(
        (measured / added - 1.0).abs() < 0.05,
        "brace: {measured} N m/rad against {added} N m/rad ({:?}, {:?})",
        base.figures,
        braced.figures
    );
}
