//! 10 s of the vertical empty rig (5 mm at 5.47 Hz, zeta = 0.1) at each
//! contact stiffness of the source's study. Wall time from divan; the steps
//! and mean step of each run are printed to stderr, so `docs/results.md`'s table
//! (wall time, steps, mean step per Kc) comes from one `cargo bench` run.
//! Real time is 10.05 s (10 s driven after the 0.05 s settling phase): a
//! wall time under 1.005 s is the "10x faster than real time" target.
//!
//! Baselines in the same run, at 58 MN/m: the same integration with
//! nothing recorded (the solver alone), and recorded as until session 6
//! (every state and output every 0.1 ms).

use models::rig::{self, Direction, Load, RigCase, DRIVE_START};
use runtime::solver::{Park, Recorder};

fn main() {
    divan::main();
}

#[divan::bench(args = [8.29e6, 58e6, 165.8e6], sample_count = 7, sample_size = 1)]
fn vertical_empty_10s(kc: f64) {
    let case = case(kc);
    let result = rig::run(divan::black_box(&case), |_| {}).expect("the rig runs");
    let s = &result.summary.solver;
    eprintln!(
        "Kc = {:.2} MN/m: {} steps ({} rejected), mean step {:.4} ms, min {:.2e} s, wall {:.3} s",
        kc / 1e6,
        s.steps,
        s.rejected_steps,
        s.h_mean * 1e3,
        s.h_min,
        result.summary.wall_time
    );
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
fn baseline_58_recorded_as_in_session_6() -> usize {
    integrate_58(Recorder::every(1e-4))
}
