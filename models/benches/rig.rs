//! 10 s of the vertical empty rig (5 mm at 5.47 Hz, zeta = 0.1) at each
//! contact stiffness of the source's study. Wall time from divan; the steps
//! and mean step of each run are printed first as a table, so
//! `docs/results.md`'s table (written by `wagon figures --bench`) comes
//! from one `cargo bench` run. Real time is 10.05 s (10 s driven after the
//! 0.05 s settling phase): a wall time under 1.005 s is the "10x faster
//! than real time" target.
//!
//! Baselines in the same run, at 58 MN/m: the same integration with
//! nothing recorded (the solver alone), and with every state and output
//! recorded each 0.1 ms.

use models::rig::{self, Direction, Load, RigCase, DRIVE_START};
use runtime::solver::{Park, Recorder};

const KC: [f64; 3] = [8.29e6, 58e6, 165.8e6];

fn main() {
    // One run per stiffness for its step counts (the same in every sample).
    println!("| Kc | steps | rejected | mean step [ms] |\n|---|---|---|---|");
    for kc in KC {
        let result = rig::run(&case(kc), |_| {}).expect("the rig runs");
        let s = &result.summary.solver;
        println!(
            "| {} | {} | {} | {:.2} |",
            kc / 1e6,
            s.steps,
            s.rejected_steps,
            s.h_mean * 1e3
        );
    }
    println!();
    divan::main();
}

#[divan::bench(args = KC, sample_count = 7, sample_size = 1)]
fn vertical_empty_10s(kc: f64) {
    rig::run(divan::black_box(&case(kc)), |_| {}).expect("the rig runs");
}

fn case(kc: f64) -> RigCase {
    RigCase {
        kc,
        duration: 10.0,
        ..RigCase::new(Direction::Vertical, Load::Empty)
    }
}

/// The 58 MN/m case integrated with the rig's solver settings into `rec`.
fn integrate_58(mut rec: Recorder) -> usize {
    let case = case(58e6);
    let mut sys = case.model();
    let mut y = case.initial_state(&sys).expect("the initial state");
    Park::new(rig::solver_options())
        .integrate(&mut sys, 0.0, DRIVE_START + case.duration, &mut y, &mut rec)
        .expect("the rig runs");
    rec.len()
}

#[divan::bench(sample_count = 7, sample_size = 1)]
fn baseline_58_nothing_recorded() -> usize {
    integrate_58(Recorder::none())
}

#[divan::bench(sample_count = 7, sample_size = 1)]
fn baseline_58_every_state_each_0_1_ms() -> usize {
    integrate_58(Recorder::every(1e-4))
}
