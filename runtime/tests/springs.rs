//! Spring calculator against the source's figures (reference-wagon.md sections 2 and 4).

use runtime::springs::{
    bolster_bounce_frequency, Coil, Material, Nest, SetPosition, SpringError, SpringSet,
    SpringStiffness,
};

fn within(value: f64, expected: f64, tolerance: f64) -> bool {
    (value - expected).abs() <= tolerance
}

fn assert_within_percent(what: &str, value: f64, expected: f64, percent: f64) {
    let error = 100.0 * (value - expected).abs() / expected.abs();
    assert!(
        error <= percent,
        "{what}: {value:.4} vs {expected} ({error:.2}% > {percent}%)"
    );
}

const K: f64 = 1e3;

/// Table 2.1 (reference-wagon.md section 1).
const BOLSTER_MASS: f64 = 596.0;
const CAR_BODY_EMPTY: f64 = 12_400.0;
const CARGO: f64 = 58_000.0;

#[test]
fn inner_plus_outer_coil_gives_the_spec_checked_figures() {
    // reference-wagon.md section 2 "checked: 583 / 478 / 11.8 / 4.5 kN, kN m": each to
    // half a unit of its last printed digit.
    let s = SpringSet::three_piece_bogie().stiffness().unwrap();
    assert!(within(s.kz / K, 583.0, 0.5), "kz {}", s.kz);
    assert!(within(s.kx / K, 478.0, 0.5), "kx {}", s.kx);
    assert_eq!(s.kx, s.ky);
    assert!(within(s.ktheta / K, 11.8, 0.05), "ktheta {}", s.ktheta);
    assert_eq!(s.ktheta, s.kbeta);
    assert!(within(s.kpsi / K, 4.5, 0.05), "kpsi {}", s.kpsi);
}

#[test]
fn wedge_spring_matches_table_2_2() {
    let s = SpringSet::three_piece_bogie().stiffness().unwrap();
    assert_within_percent("kz", s.kz / K, 585.0, 3.0);
    assert_within_percent("kx", s.kx / K, 479.0, 3.0);
    assert_within_percent("ky", s.ky / K, 479.0, 3.0);
    assert_within_percent("ktheta", s.ktheta / K, 12.0, 3.0);
    assert_within_percent("kbeta", s.kbeta / K, 12.0, 3.0);
    // Table 2.2 prints k_psi to one figure ("5"); the checked value of reference-wagon.md section 2 is
    // 4.5 kN m/rad (tested above). 4.547 rounds to 5 in the table's precision.
    assert!(within(s.kpsi / K, 5.0, 0.5), "kpsi {}", s.kpsi);
}

#[test]
fn bolster_nest_matches_table_2_2() {
    let nest = Nest::bolster_nest();
    assert_eq!(nest.positions.len(), 5, "the source's nest has five sets");
    let n = nest.stiffness().unwrap();
    assert_within_percent("kz", n.kz / K, 2930.0, 3.0);
    assert_within_percent("kx", n.kx / K, 2397.0, 3.0);
    assert_within_percent("ky", n.ky / K, 2397.0, 3.0);
    assert_within_percent("ktheta (longitudinal)", n.ktheta / K, 73.0, 3.0);
    assert_within_percent("kbeta (lateral)", n.kbeta / K, 97.0, 3.0);
    // The table's 25 kN m/rad is five times its rounded set value 5; from the
    // unrounded 4.547 the nest has 22.7 (the gap is the table's rounding).
    let set = nest.set.stiffness().unwrap();
    assert_within_percent("kpsi", n.kpsi, 5.0 * set.kpsi, 1e-9);
    assert!(within(n.kpsi / K, 22.7, 0.05), "kpsi {}", n.kpsi);
}

#[test]
fn nest_bending_is_the_parallel_axis_sum() {
    // Two sets 2a apart along x: pitch gains 2 kz a^2, roll nothing; an
    // independent statement of the parallel-axis theorem for springs.
    let set = SpringSet::three_piece_bogie();
    let s = set.stiffness().unwrap();
    let a = 0.2;
    let pair = Nest {
        set: set.clone(),
        positions: vec![SetPosition { x: a, y: 0.0 }, SetPosition { x: -a, y: 0.0 }],
    };
    let n = pair.stiffness().unwrap();
    assert!(within(n.ktheta, 2.0 * s.ktheta + 2.0 * s.kz * a * a, 1e-6));
    assert!(within(n.kbeta, 2.0 * s.kbeta, 1e-6));
    assert!(within(n.kz, 2.0 * s.kz, 1e-6));
}

#[test]
fn the_layout_that_gives_73_97_is_not_a_buildable_one() {
    // Outer coil: mean radius 85 mm, wire 30 mm, so 200 mm across. Sets in a
    // nest stand at least 200 mm apart; the equivalent layout is tighter.
    let outer_diameter = 2.0 * 0.085 + 0.030;
    let nest = Nest::bolster_nest();
    let p = &nest.positions;
    let closest = (0..p.len())
        .flat_map(|i| (0..i).map(move |j| (i, j)))
        .map(|(i, j)| (p[i].x - p[j].x).hypot(p[i].y - p[j].y))
        .fold(f64::INFINITY, f64::min);
    assert!(closest < outer_diameter, "closest {closest}");
    // The most compact buildable nest: three sets in a lateral row at 200 mm
    // pitch and two behind them in the gaps (a piece of the triangular
    // lattice; a numerical search over five-set layouts with centres at
    // least 200 mm apart found no smaller second moment, sum r^2 = 3.4 D^2).
    // Its bending is 80 / 117 kN m/rad, above the table's 73 / 97.
    let h = outer_diameter * 3f64.sqrt() / 2.0;
    let d = outer_diameter;
    let cluster = [(0.0, -d), (0.0, 0.0), (0.0, d), (h, -d / 2.0), (h, d / 2.0)];
    let mean_x = cluster.iter().map(|p| p.0).sum::<f64>() / 5.0;
    let buildable = Nest {
        set: nest.set.clone(),
        positions: cluster
            .map(|(x, y)| SetPosition { x: x - mean_x, y })
            .to_vec(),
    };
    let b = buildable.stiffness().unwrap();
    assert_within_percent("compact ktheta", b.ktheta / K, 79.9, 0.5);
    assert_within_percent("compact kbeta", b.kbeta / K, 117.3, 0.5);
}

#[test]
fn stiffness_scales_with_the_coil_count_and_the_wire() {
    // Every term is proportional to 1/n (Phi does not depend on n), and k_z,
    // k_psi to d^4: properties of the formulas' form, not their values.
    let base = Coil {
        wire_diameter: 0.03,
        mean_radius: 0.085,
        active_coils: 4.0,
        height: 0.256,
        material: Material::SPRING_STEEL,
    };
    let s = base.stiffness().unwrap();
    let doubled = Coil {
        active_coils: 8.0,
        ..base
    }
    .stiffness()
    .unwrap();
    for (a, b) in [
        (s.kz, doubled.kz),
        (s.kx, doubled.kx),
        (s.ktheta, doubled.ktheta),
        (s.kpsi, doubled.kpsi),
    ] {
        assert!(within(a, 2.0 * b, 1e-9 * a));
    }
    let thick = Coil {
        wire_diameter: 0.03 * 1.1,
        ..base
    }
    .stiffness()
    .unwrap();
    assert!(within(thick.kz, s.kz * 1.1f64.powi(4), 1e-9 * s.kz));
    assert!(within(thick.kpsi, s.kpsi * 1.1f64.powi(4), 1e-9 * s.kpsi));
}

#[test]
fn a_long_thin_coil_bends_like_a_held_euler_column() {
    // When shear flexibility vanishes against bending (Phi -> 0, a very tall
    // spring), the held-end rotation stiffness tends to 4 EI/H with
    // EI/H = B = 2 k_psi / (2 + nu), and the lateral stiffness to 12 EI/H^3.
    let coil = Coil {
        wire_diameter: 0.01,
        mean_radius: 0.05,
        active_coils: 200.0,
        height: 20.0,
        material: Material::SPRING_STEEL,
    };
    let s = coil.stiffness().unwrap();
    let b = 2.0 * s.kpsi / (2.0 + 0.3);
    assert_within_percent("k_theta", s.ktheta, 4.0 * b, 0.1);
    let ei = b * coil.height;
    assert_within_percent("k_x", s.kx, 12.0 * ei / coil.height.powi(3), 0.1);
}

#[test]
fn bad_designs_are_refused_with_a_reason() {
    let good = SpringSet::three_piece_bogie().coils[0];
    let zero_wire = Coil {
        wire_diameter: 0.0,
        ..good
    };
    assert!(matches!(
        zero_wire.stiffness(),
        Err(SpringError::NotPositive {
            what: "wire diameter",
            ..
        })
    ));
    let nan_height = Coil {
        height: f64::NAN,
        ..good
    };
    assert!(nan_height.stiffness().is_err());
    let fat = Coil {
        wire_diameter: 0.2,
        ..good
    };
    assert!(fat
        .stiffness()
        .unwrap_err()
        .to_string()
        .contains("mean diameter"));
    let rubber = Coil {
        material: Material {
            youngs_modulus: 1e6,
            poisson_ratio: 0.6,
        },
        ..good
    };
    assert_eq!(rubber.stiffness(), Err(SpringError::PoissonRatio(0.6)));
    let off_centre = Nest {
        set: SpringSet::three_piece_bogie(),
        positions: vec![SetPosition { x: 0.1, y: 0.0 }],
    };
    assert!(matches!(
        off_centre.stiffness(),
        Err(SpringError::NotCentred { .. })
    ));
    assert!(SpringSet { coils: vec![] }.stiffness().is_err());
}

#[test]
fn bolster_bounce_resonance_of_spec_section_4() {
    // With Table 2.2 stiffnesses and Table 2.1 masses the formula gives 5.53 Hz
    // empty (the source reports 5.47 Hz) and 2.41 Hz loaded.
    let empty = bolster_bounce_frequency(2930e3, 585e3, BOLSTER_MASS, CAR_BODY_EMPTY).unwrap();
    let loaded =
        bolster_bounce_frequency(2930e3, 585e3, BOLSTER_MASS, CAR_BODY_EMPTY + CARGO).unwrap();
    assert!(within(empty, 5.53, 0.005), "empty {empty}");
    assert!(within(loaded, 2.41, 0.005), "loaded {loaded}");
    // The source's 5.47 Hz is 1.1% below the formula's value.
    assert_within_percent("empty vs source", empty, 5.47, 1.2);
    // From the computed springs: same figures within 0.5%.
    let nest = Nest::bolster_nest().stiffness().unwrap();
    let wedge: SpringStiffness = SpringSet::three_piece_bogie().stiffness().unwrap();
    let computed = |m_c| bolster_bounce_frequency(nest.kz, wedge.kz, BOLSTER_MASS, m_c).unwrap();
    assert_within_percent(
        "empty, computed springs",
        computed(CAR_BODY_EMPTY),
        5.53,
        0.5,
    );
    assert_within_percent(
        "loaded, computed springs",
        computed(CAR_BODY_EMPTY + CARGO),
        2.41,
        0.5,
    );
    assert!(bolster_bounce_frequency(2930e3, 585e3, 0.0, CAR_BODY_EMPTY).is_err());
}
