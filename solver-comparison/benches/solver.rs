//! Park's method against diffsol's BDF (variable-order NDF, orders 1 to 5)
//! on the same `System`s at equal accuracy.
//!
//! For each problem and accuracy target, each solver gets the loosest
//! tolerance (half-decade grid) whose error against the reference meets the
//! target; those matched runs are printed side by side (error, steps, rhs
//! and Jacobian evaluations, median wall time and ratios) and then timed by divan.
//! Both solvers call the same `System::rhs` and `System::jacobian`
//! (diffsol through this package's library, `src/lib.rs`, with dense nalgebra matrices
//! and its LU).
//!
//! Run: `cargo bench -p solver-comparison --bench solver`

#[path = "../../runtime/tests/solver_systems/mod.rs"]
mod solver_systems;

use std::sync::OnceLock;
use std::time::Instant;

use diffsol_bdf::{DiffsolSettings, LinearAlgebra};
use runtime::solver::{Park, ParkOptions, Recorder};
use runtime::System;
use solver_systems::{t_inverse, Linear, MassChain, Robertson, VanDerPol};

/// One benchmark problem: a system, an end time, a reference end state, and
/// per-state absolute tolerances as multiples of the relative tolerance.
struct Problem {
    name: &'static str,
    make: fn() -> Box<dyn System>,
    t_end: f64,
    reference: fn() -> Vec<f64>,
    atol_scale: Vec<f64>,
    h0: f64,
    /// Accuracy targets (largest relative error of the end state).
    targets: [f64; 2],
    /// Components below `error_floor * atol_scale` are compared absolutely.
    error_floor: f64,
}

#[allow(clippy::excessive_precision)] // reference digits as published
fn problems() -> Vec<Problem> {
    vec![
        Problem {
            name: "van_der_pol_mu1000",
            make: || Box::new(VanDerPol::new(1e-6)),
            t_end: 2.0,
            // Test Set for IVP Solvers (Mazzia, Magherini), problem VDPOL
            reference: || vec![1.706167732170483, -0.8928097010247975],
            atol_scale: vec![1.0, 1.0],
            h0: 1e-8,
            targets: [1e-3, 1e-5],
            error_floor: 1e-3,
        },
        Problem {
            name: "robertson_1e11",
            make: || Box::new(Robertson::new()),
            t_end: 1e11,
            // Test Set for IVP Solvers, problem ROBER
            reference: || {
                vec![
                    0.2083340149701255e-07,
                    0.8333360770334713e-13,
                    0.9999999791665050,
                ]
            },
            atol_scale: vec![1e-4, 1e-8, 1e-4],
            h0: 1e-8,
            targets: [1e-3, 1e-4],
            error_floor: 1e-3,
        },
        Problem {
            name: "stiff_linear_1_to_1e8",
            make: || Box::new(stiff_linear()),
            t_end: 5.0,
            reference: stiff_linear_exact,
            atol_scale: vec![1.0; 9],
            h0: 1e-10,
            targets: [1e-3, 1e-5],
            error_floor: 1e-3,
        },
        Problem {
            name: "mass_chain_100_states",
            make: || Box::new(MassChain::new(50, 1e6, 10.0, 1.0)),
            t_end: 0.05,
            reference: mass_chain_reference,
            atol_scale: vec![1e-3; 100],
            h0: 1e-8,
            targets: [1e-3, 1e-5],
            // compared on the scale of its largest speed, 0.16 m/s
            error_floor: 100.0,
        },
    ]
}

fn stiff_linear() -> Linear {
    let lambda: Vec<f64> = (0..9).map(|k| -(10f64.powi(k))).collect();
    Linear::with_eigenvalues(&lambda, vec![1.0; 9])
}

/// `y(t) = T exp(D t) T^-1 y0` with `T = I + N` (see `Linear::with_eigenvalues`).
fn stiff_linear_exact() -> Vec<f64> {
    let n = 9;
    let z: Vec<f64> = (0..n)
        .map(|i| {
            (0..n).map(|j| t_inverse(i, j)).sum::<f64>() * (-(10f64.powi(i as i32)) * 5.0).exp()
        })
        .collect();
    (0..n)
        .map(|i| z[i] + if i + 1 < n { z[i + 1] } else { 0.0 })
        .collect()
}

/// The chain is linear: its reference is the matrix exponential, computed
/// here by diffsol at a tolerance far below the targets (1e-13), an
/// independent code from the one under test.
fn mass_chain_reference() -> Vec<f64> {
    static REF: OnceLock<Vec<f64>> = OnceLock::new();
    REF.get_or_init(|| {
        let p = problems()
            .into_iter()
            .find(|p| p.name == "mass_chain_100_states")
            .unwrap();
        run_diffsol(&p, 1e-13).expect("diffsol reference run").y
    })
    .clone()
}

struct Outcome {
    y: Vec<f64>,
    steps: usize,
    rhs_evals: usize,
    /// Jacobian evaluations (diffsol's products at one point share one).
    jac_evals: usize,
    factorizations: usize,
}

fn atol(p: &Problem, rtol: f64) -> Vec<f64> {
    p.atol_scale.iter().map(|s| s * rtol).collect()
}

/// `None` when the run stops early (a tolerance too tight for the start-up).
fn run_park(p: &Problem, rtol: f64) -> Option<Outcome> {
    let mut sys = (p.make)();
    let mut y = vec![0.0; sys.n_states()];
    sys.initial_state(&mut y);
    let opts = ParkOptions {
        rtol,
        atol_per_state: Some(atol(p, rtol)),
        h_init: p.h0,
        h_min: 1e-14,
        ..ParkOptions::default()
    };
    let s = Park::new(opts)
        .integrate(sys.as_mut(), 0.0, p.t_end, &mut y, &mut Recorder::none())
        .ok()?;
    Some(Outcome {
        y,
        steps: s.steps,
        rhs_evals: s.rhs_evals,
        jac_evals: s.jac_evals,
        factorizations: s.factorizations,
    })
}

fn run_diffsol(p: &Problem, rtol: f64) -> Option<Outcome> {
    let mut sys = (p.make)();
    let mut y0 = vec![0.0; sys.n_states()];
    sys.initial_state(&mut y0);
    let settings = DiffsolSettings {
        rtol,
        atol: atol(p, rtol),
        h0: p.h0,
        t0: 0.0,
        t_end: p.t_end,
        sample_times: &[],
        linear_algebra: LinearAlgebra::Dense,
    };
    let run = diffsol_bdf::run(sys.as_mut(), &y0, &settings, |_, _, _| {})?;
    Some(Outcome {
        y: run.y,
        steps: run.steps,
        rhs_evals: run.rhs_evals,
        jac_evals: run.jac_evals,
        factorizations: run.factorizations,
    })
}

/// Largest component error relative to the reference (floored for
/// components that are nearly zero).
fn error(p: &Problem, y: &[f64]) -> f64 {
    let r = (p.reference)();
    (0..r.len())
        .map(|i| (y[i] - r[i]).abs() / r[i].abs().max(p.atol_scale[i] * p.error_floor))
        .fold(0.0, f64::max)
}

/// Loosest tolerance on a half-decade grid whose error meets `target`.
fn matched_tolerance(
    p: &Problem,
    target: f64,
    solver: &str,
    run: fn(&Problem, f64) -> Option<Outcome>,
) -> f64 {
    (4..=26)
        .map(|k| 10f64.powf(-(k as f64) / 2.0))
        .find(|&tol| run(p, tol).is_some_and(|o| error(p, &o.y) <= target))
        .unwrap_or_else(|| {
            panic!(
                "{}: no tolerance gives {solver} an error of {target}",
                p.name
            )
        })
}

fn median_seconds(mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[3]
}

/// Matched tolerances: (problem, target, Park rtol, diffsol rtol).
static MATCHED: OnceLock<Vec<(&'static str, f64, f64, f64)>> = OnceLock::new();

fn matched() -> &'static [(&'static str, f64, f64, f64)] {
    MATCHED.get_or_init(|| {
        let mut rows = Vec::new();
        for p in problems() {
            for target in p.targets {
                let park = matched_tolerance(&p, target, "Park", run_park);
                rows.push((
                    p.name,
                    target,
                    park,
                    matched_tolerance(&p, target, "diffsol", run_diffsol),
                ));
            }
        }
        rows
    })
}

fn print_comparison() {
    println!("| problem | target error | solver | rtol | error | steps | rhs evals | Jacobian evals | LU | median time |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut ratios = Vec::new();
    for &(name, target, park_tol, diffsol_tol) in matched() {
        let p = problems().into_iter().find(|p| p.name == name).unwrap();
        let park = run_park(&p, park_tol).unwrap();
        let ds = run_diffsol(&p, diffsol_tol).unwrap();
        let t_park = median_seconds(|| drop(run_park(&p, park_tol)));
        let t_ds = median_seconds(|| drop(run_diffsol(&p, diffsol_tol)));
        for (solver, tol, o, t) in [
            ("Park", park_tol, &park, t_park),
            ("diffsol BDF", diffsol_tol, &ds, t_ds),
        ] {
            println!(
                "| {name} | {target:.0e} | {solver} | {tol:.1e} | {:.2e} | {} | {} | {} | {} | {:.3} ms |",
                error(&p, &o.y),
                o.steps,
                o.rhs_evals,
                o.jac_evals,
                o.factorizations,
                t * 1e3
            );
        }
        ratios.push(format!(
            "| {name} | {target:.0e} | {:.2} | {:.2} | {:.2} | {:.2} / {:.2} us |",
            park.steps as f64 / ds.steps as f64,
            park.rhs_evals as f64 / ds.rhs_evals as f64,
            t_park / t_ds,
            t_park / park.steps as f64 * 1e6,
            t_ds / ds.steps as f64 * 1e6,
        ));
    }
    // The ratios in docs/results.md's form (`wagon figures --bench`).
    println!("\n| problem | error | steps | rhs evals | time | time per step, Park / diffsol |");
    println!("|---|---|---|---|---|---|");
    for row in ratios {
        println!("{row}");
    }
    println!();
}

fn lookup(label: &str) -> (Problem, f64, f64) {
    let (name, target) = label.rsplit_once('@').unwrap();
    let target: f64 = target.parse().unwrap();
    let &(_, _, park_tol, diffsol_tol) = matched()
        .iter()
        .find(|m| m.0 == name && m.1 == target)
        .unwrap();
    (
        problems().into_iter().find(|p| p.name == name).unwrap(),
        park_tol,
        diffsol_tol,
    )
}

const CASES: [&str; 8] = [
    "van_der_pol_mu1000@1e-3",
    "van_der_pol_mu1000@1e-5",
    "robertson_1e11@1e-3",
    "robertson_1e11@1e-4",
    "stiff_linear_1_to_1e8@1e-3",
    "stiff_linear_1_to_1e8@1e-5",
    "mass_chain_100_states@1e-3",
    "mass_chain_100_states@1e-5",
];

#[divan::bench(args = CASES)]
fn park(bencher: divan::Bencher, label: &str) {
    let (p, tol, _) = lookup(label);
    bencher.bench_local(|| run_park(&p, tol).map(|o| o.steps));
}

#[divan::bench(args = CASES)]
fn diffsol_bdf(bencher: divan::Bencher, label: &str) {
    let (p, _, tol) = lookup(label);
    bencher.bench_local(|| run_diffsol(&p, tol).map(|o| o.steps));
}

fn main() {
    print_comparison();
    divan::main();
}
