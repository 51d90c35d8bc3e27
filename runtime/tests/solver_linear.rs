//! Park's method on linear systems with exact solutions.

use crate::solver_systems;

use runtime::solver::{Park, ParkOptions, Recorder};
use solver_systems::{t_inverse, Linear};
use std::f64::consts::PI;

/// Exact `x(t)` of the damped oscillator from `(x0, 0)`, `zeta < 1`.
fn damped_exact(omega: f64, zeta: f64, x0: f64, t: f64) -> (f64, f64) {
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let s = zeta * omega;
    let e = (-s * t).exp();
    let x = x0 * e * ((wd * t).cos() + s / wd * (wd * t).sin());
    let v = -x0 * e * (omega * omega / wd) * (wd * t).sin();
    (x, v)
}

fn fixed(h: f64) -> ParkOptions {
    // tight Newton tolerance: the weights only scale Newton's test at a fixed step
    ParkOptions {
        rtol: 1e-12,
        atol: 1e-14,
        fixed_step: Some(h),
        ..ParkOptions::default()
    }
}

#[test]
fn oscillator_at_fixed_step_converges_with_order_two() {
    let omega = 2.0 * PI;
    let t_end = 5.0;
    let errors: Vec<f64> = [0.01, 0.005, 0.0025, 0.00125]
        .iter()
        .map(|&h| {
            let mut sys = Linear::oscillator(omega, 0.0, 1.0);
            let mut y = sys.y0.clone();
            Park::new(fixed(h))
                .integrate(&mut sys, 0.0, t_end, &mut y, &mut Recorder::none())
                .unwrap();
            let (x, v) = damped_exact(omega, 0.0, 1.0, t_end);
            ((y[0] - x).powi(2) + ((y[1] - v) / omega).powi(2)).sqrt()
        })
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (1.9..=2.1).contains(&order),
            "observed order {order}, errors {errors:?}"
        );
    }
}

/// Error control per step keeps each local error below the tolerance; the
/// global error is at most their sum, and with steps `h ~ tol^(1/3)` for a
/// second-order method it scales as `tol^(2/3)`.
#[test]
fn damped_oscillator_with_variable_steps_meets_its_tolerance() {
    let (omega, zeta) = (2.0 * PI, 0.05);
    let mut errors = Vec::new();
    for tol in [1e-4, 1e-6, 1e-8] {
        let mut sys = Linear::oscillator(omega, zeta, 1.0);
        let mut y = sys.y0.clone();
        let mut rec = Recorder::every(0.01);
        let opts = ParkOptions {
            rtol: tol,
            atol: tol,
            h_init: 1e-6,
            ..ParkOptions::default()
        };
        let stats = Park::new(opts)
            .integrate(&mut sys, 0.0, 10.0, &mut y, &mut rec)
            .unwrap();
        assert_eq!(rec.len(), 1001);
        let worst = rec
            .times()
            .iter()
            .enumerate()
            .map(|(k, &t)| (rec.state(0)[k] - damped_exact(omega, zeta, 1.0, t).0).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < stats.steps as f64 * tol,
            "tol {tol}: max error {worst}, {stats:?}"
        );
        assert!(stats.rejected_steps * 10 < stats.steps, "{stats:?}");
        errors.push(worst);
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (8.0..60.0).contains(&ratio),
            "error ratio {ratio} per 100x tolerance, expected ~21.5: {errors:?}"
        );
    }
}

/// Principal root of Park's characteristic equation for `x' = i w x`:
/// `(10 z^3 - 15 z^2 + 6 z - 1) / 6 = i w h z^3`, returned as (modulus, argument).
fn principal_root(wh: f64) -> (f64, f64) {
    // complex arithmetic on (re, im) pairs; Newton from exp(i w h)
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let (mut z, lead) = ((wh.cos(), wh.sin()), (10.0, -6.0 * wh));
    for _ in 0..50 {
        let z2 = mul(z, z);
        let z3 = mul(z2, z);
        let lz3 = mul(lead, z3);
        let f = (
            lz3.0 - 15.0 * z2.0 + 6.0 * z.0 - 1.0,
            lz3.1 - 15.0 * z2.1 + 6.0 * z.1,
        );
        let lz2 = mul(lead, z2);
        let df = (3.0 * lz2.0 - 30.0 * z.0 + 6.0, 3.0 * lz2.1 - 30.0 * z.1);
        let d = df.0 * df.0 + df.1 * df.1;
        let q = ((f.0 * df.0 + f.1 * df.1) / d, (f.1 * df.0 - f.0 * df.1) / d);
        z = (z.0 - q.0, z.1 - q.1);
    }
    (z.0.hypot(z.1), z.1.atan2(z.0))
}

/// Fit `s_{n+1} = p s_n - q s_{n-1}` (a damped discrete sinusoid, `q = rho^2`,
/// `p = 2 rho cos phi`) to the step sequence by least squares.
fn fit_discrete_sinusoid(s: &[f64]) -> (f64, f64) {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for w in s.windows(3) {
        let (u, v, r) = (w[1], -w[0], w[2]);
        a11 += u * u;
        a12 += u * v;
        a22 += v * v;
        b1 += u * r;
        b2 += v * r;
    }
    let det = a11 * a22 - a12 * a12;
    let p = (b1 * a22 - b2 * a12) / det;
    let q = (a11 * b2 - a12 * b1) / det;
    let rho = q.sqrt();
    (rho, (p / (2.0 * rho)).acos())
}

#[test]
fn period_elongation_and_damping_match_the_characteristic_equation() {
    let omega = 2.0 * PI; // period 1
    for (h_over_t, quoted) in [(0.05, 0.017), (0.1, 0.067)] {
        let h = h_over_t;
        let wh = omega * h;
        let (rho, phi) = principal_root(wh);
        let elongation = wh / phi - 1.0;
        let decay_per_period = rho.powf(1.0 / h_over_t);
        assert!(
            (elongation - quoted).abs() < 0.1 * quoted,
            "analysis {elongation} vs quoted {quoted}"
        );

        let mut sys = Linear::oscillator(omega, 0.0, 1.0);
        let mut y = sys.y0.clone();
        let mut rec = Recorder::every_step();
        Park::new(fixed(h))
            .integrate(&mut sys, 0.0, 30.0, &mut y, &mut rec)
            .unwrap();
        // skip the start-up until the parasitic roots (|z| <= 0.32) have died out
        let (rho_num, phi_num) = fit_discrete_sinusoid(&rec.state(0)[40..]);
        let elongation_num = wh / phi_num - 1.0;
        let decay_num = rho_num.powf(1.0 / h_over_t);
        assert!(
            (elongation_num - elongation).abs() < 0.1 * elongation,
            "h/T = {h_over_t}: measured elongation {elongation_num}, analysis {elongation}"
        );
        let (damping_num, damping) = (1.0 - decay_num, 1.0 - decay_per_period);
        println!(
            "h/T = {h_over_t}: period elongation {elongation_num:.5} (analysis {elongation:.5}), \
             amplitude loss per period {damping_num:.5} (analysis {damping:.5})"
        );
        assert!(
            (damping_num - damping).abs() < 0.1 * damping,
            "h/T = {h_over_t}: amplitude loss per period {damping_num}, analysis {damping}"
        );
    }
}

/// Eigenvalues -1, -10, ..., -1e8 in a non-diagonal basis.
fn stiff_system() -> (Linear, Vec<f64>) {
    let lambda: Vec<f64> = (0..9).map(|k| -(10f64.powi(k))).collect();
    let y0 = vec![1.0; 9];
    (Linear::with_eigenvalues(&lambda, y0), lambda)
}

/// Modal coordinates `z = T^-1 y`.
fn modal(y: &[f64]) -> Vec<f64> {
    let n = y.len();
    (0..n)
        .map(|i| (0..n).map(|j| t_inverse(i, j) * y[j]).sum())
        .collect()
}

#[test]
fn stiff_linear_system_is_stable_far_beyond_the_explicit_limit() {
    let (mut sys, lambda) = stiff_system();
    let z0 = modal(&sys.y0);
    // explicit Euler would need h < 2e-8; take 2.5e6 times that
    let h = 0.05;
    let mut y = sys.y0.clone();
    let stats = Park::new(fixed(h))
        .integrate(&mut sys, 0.0, 2.0, &mut y, &mut Recorder::none())
        .unwrap();
    assert_eq!(stats.steps, 40);
    let z = modal(&y);
    // slow mode: second-order accurate
    let exact0 = z0[0] * (-2.0f64).exp();
    assert!(
        (z[0] - exact0).abs() < 2e-3 * exact0.abs(),
        "slow mode {} vs {exact0}",
        z[0]
    );
    // stiff modes (|lambda| h >= 50) annihilated: their exact values are below 1e-40
    for k in 3..lambda.len() {
        assert!(
            z[k].abs() < 1e-12 * z0[k].abs().max(1.0),
            "mode {k} (lambda {}) = {}",
            lambda[k],
            z[k]
        );
    }
}

#[test]
fn stiff_linear_system_with_variable_steps_meets_its_tolerance() {
    let (mut sys, lambda) = stiff_system();
    let z0 = modal(&sys.y0);
    let mut y = sys.y0.clone();
    let mut rec = Recorder::every(0.1);
    let tol = 1e-7;
    let opts = ParkOptions {
        rtol: tol,
        atol: tol,
        h_init: 1e-10,
        ..ParkOptions::default()
    };
    let stats = Park::new(opts)
        .integrate(&mut sys, 0.0, 5.0, &mut y, &mut rec)
        .unwrap();
    let mut worst = 0.0_f64;
    for (k, &t) in rec.times().iter().enumerate().skip(1) {
        let z = modal(&rec.state_at(k));
        for m in 0..lambda.len() {
            worst = worst.max((z[m] - z0[m] * (lambda[m] * t).exp()).abs());
        }
    }
    assert!(
        worst < stats.steps as f64 * tol,
        "max modal error {worst}, {stats:?}"
    );
    // the stiff start-up is resolved, then steps grow far past 2 / 1e8
    assert!(stats.h_max > 0.01 && stats.steps < 2000, "{stats:?}");
}
