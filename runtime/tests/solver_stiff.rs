//! Park's method on the classic stiff nonlinear problems, against the
//! published references of the Test Set for IVP Solvers (F. Mazzia and
//! C. Magherini, release 2.4, University of Bari, 2008).

use crate::solver_systems;

use runtime::solver::{Park, ParkOptions, Recorder};
use solver_systems::{MassChain, Robertson, VanDerPol};

/// Test Set problem VDPOL: eps = 1e-6 (mu = 1000), reference y(2).
#[allow(clippy::excessive_precision)] // digits as published
const VDPOL_REF: [f64; 2] = [1.706167732170483, -0.8928097010247975];

#[test]
fn van_der_pol_mu_1000_matches_the_test_set_reference() {
    let mut previous = f64::INFINITY;
    for tol in [1e-6, 1e-8] {
        let mut sys = VanDerPol::new(1e-6);
        let mut y = [2.0, 0.0];
        let opts = ParkOptions {
            rtol: tol,
            atol: tol,
            h_init: 1e-8,
            ..ParkOptions::default()
        };
        let stats = Park::new(opts)
            .integrate(&mut sys, 0.0, 2.0, &mut y, &mut Recorder::none())
            .unwrap();
        // relative error in each component
        let err = (0..2)
            .map(|i| ((y[i] - VDPOL_REF[i]) / VDPOL_REF[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            err < 1e4 * tol,
            "tol {tol}: relative error {err}, y = {y:?}, {stats:?}"
        );
        assert!(err < previous);
        previous = err;
    }
}

/// Test Set problem ROBER: reference y(1e11).
#[allow(clippy::excessive_precision)] // digits as published
const ROBER_REF_1E11: [f64; 3] = [
    0.2083340149701255e-07,
    0.8333360770334713e-13,
    0.9999999791665050,
];

/// y(1e5) from SciPy's Radau IIA at rtol 1e-13, atol 1e-14 (an independent
/// fifth-order implicit Runge-Kutta code, not a publication).
#[allow(clippy::excessive_precision)]
const ROBER_RADAU_1E5: [f64; 3] = [
    1.7865921142252432e-02,
    7.2747514684997379e-08,
    9.8213400611023105e-01,
];

fn robertson_options(rtol: f64) -> ParkOptions {
    // y2 stays below 4e-5: its absolute tolerance must be far smaller
    ParkOptions {
        rtol,
        atol_per_state: Some(vec![1e-4 * rtol, 1e-8 * rtol, 1e-4 * rtol]),
        h_init: 1e-8,
        ..ParkOptions::default()
    }
}

#[test]
fn robertson_to_1e5_matches_the_reference_and_conserves_mass() {
    let mut sys = Robertson::new();
    let mut y = [1.0, 0.0, 0.0];
    let mut rec = Recorder::every(1e3);
    let stats = Park::new(robertson_options(1e-8))
        .integrate(&mut sys, 0.0, 1e5, &mut y, &mut rec)
        .unwrap();
    for i in 0..3 {
        let rel = (y[i] - ROBER_RADAU_1E5[i]).abs() / ROBER_RADAU_1E5[i];
        assert!(
            rel < 1e-5,
            "{}: {} vs {} (rel {rel}), {stats:?}",
            i,
            y[i],
            ROBER_RADAU_1E5[i]
        );
    }
    // y1 + y2 + y3 = 1 is conserved by the equations and by any linear multistep method
    for k in 0..rec.len() {
        let s: f64 = rec.state_at(k).iter().sum();
        assert!(
            (s - 1.0).abs() < 1e-12,
            "mass {s} at t = {}",
            rec.times()[k]
        );
    }
}

#[test]
fn robertson_to_1e11_matches_the_test_set_reference() {
    let mut sys = Robertson::new();
    let mut y = [1.0, 0.0, 0.0];
    let stats = Park::new(robertson_options(1e-8))
        .integrate(&mut sys, 0.0, 1e11, &mut y, &mut Recorder::none())
        .unwrap();
    for i in 0..3 {
        let rel = (y[i] - ROBER_REF_1E11[i]).abs() / ROBER_REF_1E11[i];
        assert!(
            rel < 1e-3,
            "{}: {} vs {} (rel {rel}), {stats:?}",
            i,
            y[i],
            ROBER_REF_1E11[i]
        );
    }
}

/// The sparse LU path gives the same trajectory as the dense one.
#[test]
fn sparse_and_dense_newton_agree_on_a_stiff_mass_chain() {
    let run = |dense_max_states| {
        let mut sys = MassChain::new(30, 1e8, 1e2, 1.0);
        let mut y = vec![0.0; 60];
        runtime::System::initial_state(&sys, &mut y);
        let opts = ParkOptions {
            rtol: 1e-10,
            atol: 1e-14,
            fixed_step: Some(1e-4),
            dense_max_states,
            ..ParkOptions::default()
        };
        let stats = Park::new(opts)
            .integrate(&mut sys, 0.0, 0.05, &mut y, &mut Recorder::none())
            .unwrap();
        (y, stats)
    };
    let (y_dense, s_dense) = run(100);
    let (y_sparse, s_sparse) = run(0);
    assert_eq!(s_dense.steps, 500);
    assert_eq!(s_sparse.steps, 500);
    // both solve each corrector to Newton's tolerance, 0.03 (atol + rtol |y|)
    let scale = y_dense.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let diff = y_dense
        .iter()
        .zip(&y_sparse)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        diff < 1e-9 * scale,
        "dense and sparse differ by {diff} (scale {scale})"
    );
}
