//! Normal and tangential contact: Hertz against reference values and the
//! classic coefficient table, FASTSIM against Kalker's linear theory,
//! saturation and cell-count independence.

use std::f64::consts::PI;
use std::path::Path;

use runtime::wheel_rail::fastsim::{
    fastsim, fastsim_with_derivatives, linear_kalker, Creepages, FastsimGrid, FastsimInput,
    TractionBound,
};
use runtime::wheel_rail::hertz::{coefficients_exact, elliptic_integrals, Hertz};
use runtime::wheel_rail::kalker::KalkerTable;

/// Complete elliptic integrals at parameter m = k^2 = 0.5: Abramowitz &
/// Stegun, Handbook of Mathematical Functions, Table 17.1
/// (K = 1.85407 46773, E = 1.35064 38810); and K = E = pi/2 at k = 0.
#[test]
fn elliptic_integrals_reference_values() {
    let (k, e) = elliptic_integrals(0.5f64.sqrt());
    assert!((k - 1.854_074_677_3).abs() < 1e-9, "{k}");
    assert!((e - 1.350_643_881_0).abs() < 1e-9, "{e}");
    let (k0, e0) = elliptic_integrals(0.0);
    assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
}

/// The classic printed table of the Hertz coefficients m, n against theta,
/// cos(theta) = |B - A| / (A + B) (data/hertz_mn_table.csv, with its
/// sources), against the coefficients solved from the elliptic integrals.
/// The table's gamma column is twice our approach factor.
#[test]
fn hertz_coefficients_match_the_classic_table() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/hertz_mn_table.csv"),
    )
    .unwrap();
    let mut rows = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("theta"))
    {
        let v: Vec<f64> = line.split(',').map(|f| f.trim().parse().unwrap()).collect();
        let c = (v[0] * PI / 180.0).cos();
        let ratio = (1.0 + c) / (1.0 - c);
        let h = coefficients_exact(ratio);
        // Printed to 3-4 significant digits; the hand-computed entries at
        // 10 and 20 deg are off by 1-2.5 % (m at 10 deg agrees to 4 digits,
        // n = m b/a does not), the others agree to 0.3 %.
        let tol = if v[0] < 25.0 { 3e-2 } else { 3e-3 };
        assert!(
            (h.m - v[1]).abs() < tol * v[1],
            "theta {}: m {} vs {}",
            v[0],
            h.m,
            v[1]
        );
        assert!(
            (h.n - v[2]).abs() < tol * v[2],
            "theta {}: n {} vs {}",
            v[0],
            h.n,
            v[2]
        );
        assert!(
            (2.0 * h.r_delta - v[3]).abs() < tol * v[3],
            "theta {}: gamma {} vs {}",
            v[0],
            2.0 * h.r_delta,
            v[3]
        );
        rows += 1;
    }
    assert_eq!(rows, 15);
}

/// The tabulated coefficients (linear in ln(B/A)) agree with the direct
/// solution to the accuracy stated in the module (2e-5 relative).
#[test]
fn hertz_table_accuracy() {
    let hertz = Hertz::new(82e9, 0.28);
    for i in 0..400 {
        let ratio = (i as f64 * 0.0086).exp();
        let (t, e) = (hertz.coefficients(ratio), coefficients_exact(ratio));
        for (a, b) in [(t.m, e.m), (t.n, e.n), (t.r_delta, e.r_delta)] {
            assert!((a - b).abs() < 2e-5 * b, "ratio {ratio}: {a} vs {b}");
        }
    }
}

/// Sphere (radius R) on a plane (Hertz 1882; Johnson, Contact Mechanics,
/// 1985, eqs. 4.22-4.23): a = (3 N R / (4 E*))^(1/3), delta = a^2 / R; and
/// load and penetration are inverse of each other.
#[test]
fn hertz_sphere_on_plane() {
    let (g, nu) = (82e9, 0.28);
    let hertz = Hertz::new(g, nu);
    let e_star = 2.0 * g * (1.0 + nu) / (2.0 * (1.0 - nu * nu));
    assert!((hertz.contact_modulus() - e_star).abs() < 1e-6 * e_star);
    let (r, n) = (0.5, 80e3);
    let (ellipse, delta) = hertz.from_load(1.0 / r, 1.0 / r, n);
    let a = (3.0 * n * r / (4.0 * e_star)).cbrt();
    assert!((ellipse.a - a).abs() < 1e-9 * a && (ellipse.b - a).abs() < 1e-9 * a);
    assert!((delta - a * a / r).abs() < 1e-9 * delta);
    // Elliptic case: the penetration of a load gives the load back.
    let (e1, d1) = hertz.from_load(2.1, 7.3, n);
    let e2 = hertz.from_penetration(2.1, 7.3, d1);
    assert!((e2.normal_force - n).abs() < 1e-6 * n);
    assert!((e2.a - e1.a).abs() < 1e-9 && (e2.b - e1.b).abs() < 1e-9);
    // Longitudinal curvature (wheel) smaller than the lateral: a > b.
    assert!(e1.a > e1.b);
}

fn input(a_over_b: f64, table: &KalkerTable) -> FastsimInput {
    // A 50 kN contact of area about that of a 6 mm circle.
    let (a, b) = (6e-3 * a_over_b.sqrt(), 6e-3 / a_over_b.sqrt());
    FastsimInput {
        a,
        b,
        normal_force: 50e3,
        friction: 0.25,
        shear_modulus: 82e9,
        coefficients: table.at(a / b),
    }
}

/// At small creepage FASTSIM gives Kalker's linear theory,
/// F_x = -G a b C11 xi, F_y = -G a b (C22 eta + sqrt(ab) C23 phi),
/// within 2 % for a/b from 0.2 to 5 (default 10 x 20 cells).
#[test]
fn fastsim_small_creepage_is_linear_theory() {
    let table = KalkerTable::new(0.28).unwrap();
    for a_over_b in [0.2, 0.35, 0.5, 1.0, 2.0, 3.5, 5.0] {
        let inp = input(a_over_b, &table);
        let cases = [
            Creepages {
                longitudinal: 1e-6,
                ..Creepages::default()
            },
            Creepages {
                lateral: 1e-6,
                ..Creepages::default()
            },
            Creepages {
                spin: 1e-4,
                ..Creepages::default()
            },
        ];
        for creep in cases {
            let f = fastsim(
                &inp,
                &creep,
                FastsimGrid::default(),
                TractionBound::Elliptic,
            );
            let lin = linear_kalker(&inp, &creep);
            for (got, expect) in [(f.longitudinal, lin.longitudinal), (f.lateral, lin.lateral)] {
                if expect != 0.0 {
                    assert!(
                        (got - expect).abs() < 0.02 * expect.abs(),
                        "a/b {a_over_b} {creep:?}: {got} vs {expect}"
                    );
                } else {
                    assert!(got.abs() < 1e-9 * inp.normal_force, "{got}");
                }
            }
        }
    }
}

/// At large creepage the force saturates at mu N. (FASTSIM with three
/// flexibilities slides in the direction of the elastic increment,
/// (xi / L1, eta / L2) ~ (C11 xi, C22 eta), not exactly along the creepage.)
#[test]
fn fastsim_saturates_at_mu_n() {
    let table = KalkerTable::new(0.28).unwrap();
    for bound in [TractionBound::Elliptic, TractionBound::Parabolic] {
        for a_over_b in [0.2, 1.0, 5.0] {
            let inp = input(a_over_b, &table);
            let mu_n = inp.friction * inp.normal_force;
            let creep = Creepages {
                longitudinal: 0.06,
                lateral: -0.08,
                spin: 0.0,
            };
            let f = fastsim(&inp, &creep, FastsimGrid::default(), bound);
            let magnitude = f.longitudinal.hypot(f.lateral);
            assert!(
                magnitude < mu_n * (1.0 + 1e-12) && magnitude > 0.99 * mu_n,
                "{magnitude}"
            );
            let c = inp.coefficients;
            let (dx, dy) = (c.c11 * creep.longitudinal, c.c22 * creep.lateral);
            let norm = dx.hypot(dy);
            assert!((f.longitudinal / magnitude + dx / norm).abs() < 0.01);
            assert!((f.lateral / magnitude + dy / norm).abs() < 0.01);
        }
    }
}

/// The forces hardly depend on the cells: the default 10 x 20 and 40 x 80
/// agree to 1 % of mu N across the creep curve, for both traction bounds.
#[test]
fn fastsim_cell_count_independence() {
    let table = KalkerTable::new(0.28).unwrap();
    let fine = FastsimGrid::new(80, 40).unwrap();
    for bound in [TractionBound::Elliptic, TractionBound::Parabolic] {
        for a_over_b in [0.2, 1.0, 5.0] {
            let inp = input(a_over_b, &table);
            let mu_n = inp.friction * inp.normal_force;
            for scale in [1e-4, 3e-4, 1e-3, 3e-3, 1e-2] {
                let creep = Creepages {
                    longitudinal: scale,
                    lateral: 0.5 * scale,
                    spin: 20.0 * scale,
                };
                let c = fastsim(&inp, &creep, FastsimGrid::default(), bound);
                let f = fastsim(&inp, &creep, fine, bound);
                for (x, y) in [(c.longitudinal, f.longitudinal), (c.lateral, f.lateral)] {
                    assert!(
                        (x - y).abs() < 0.01 * mu_n,
                        "a/b {a_over_b} creep {scale}: {x} vs {y}"
                    );
                }
            }
        }
    }
}

/// The creepage derivatives of FASTSIM are those of its discrete
/// algorithm: equal to central differences of the forces in adhesion, in
/// partial slip and in full slip, for both traction bounds.
#[test]
fn fastsim_derivatives_match_central_differences() {
    let table = KalkerTable::new(0.28).unwrap();
    for bound in [TractionBound::Elliptic, TractionBound::Parabolic] {
        for a_over_b in [0.3, 1.0, 4.0] {
            let inp = input(a_over_b, &table);
            for scale in [1e-5, 3e-4, 2e-3, 3e-2] {
                let creep = Creepages {
                    longitudinal: scale,
                    lateral: -0.6 * scale,
                    spin: 15.0 * scale,
                };
                let (f, d) = fastsim_with_derivatives(&inp, &creep, FastsimGrid::default(), bound);
                assert_eq!(f, fastsim(&inp, &creep, FastsimGrid::default(), bound));
                for k in 0..3 {
                    // a step well inside a cell's adhesion/slip switch
                    let h = 1e-7 * [1.0, 1.0, 15.0][k] * scale.max(1e-4);
                    let at = |sign: f64| {
                        let mut c = creep;
                        match k {
                            0 => c.longitudinal += sign * h,
                            1 => c.lateral += sign * h,
                            _ => c.spin += sign * h,
                        }
                        let f = fastsim(&inp, &c, FastsimGrid::default(), bound);
                        [f.longitudinal, f.lateral, f.spin_moment]
                    };
                    let (plus, minus) = (at(1.0), at(-1.0));
                    for r in 0..3 {
                        let numeric = (plus[r] - minus[r]) / (2.0 * h);
                        let tol = 1e-4
                            * numeric
                                .abs()
                                .max(d[r][k].abs())
                                .max(1e-3 * inp.normal_force);
                        assert!(
                            (numeric - d[r][k]).abs() < tol,
                            "{bound:?} a/b {a_over_b} creep {scale}: d{r}/d{k} {} vs {numeric}",
                            d[r][k]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn bad_fastsim_grids_are_rejected() {
    assert!(FastsimGrid::new(0, 20)
        .unwrap_err()
        .to_string()
        .contains("1..256"));
    assert!(FastsimGrid::new(10, 1000).is_err());
    assert!(KalkerTable::new(0.7)
        .unwrap_err()
        .to_string()
        .contains("0 .. 0.5"));
}
