//! Park-method stiff solver with sparse Newton (reference-wagon.md section 4).
//!
//! - Method: Park's formula, the mean of the variable-step BDF2 and BDF3
//!   operators, started with BDF1 then BDF2 (`solver/formula.rs` derives the
//!   variable-step coefficients, error constants and the step-ratio limit
//!   1.5 that keeps it zero-stable).
//! - Step control: local error from the predictor-corrector difference
//!   (Milne's device), weighted RMS norm with `rtol` and per-state `atol`;
//!   or a fixed step.
//! - Newton: simplified Newton on `I - c J` (`c = 0.6 h` at constant step),
//!   Jacobian and LU reused across steps (`solver/park.rs` says when they are
//!   renewed); dense LU up to `ParkOptions::dense_max_states`; above it the
//!   weakly coupled states (coordinates, friction states) are condensed out
//!   and the rest gets a dense LU (`solver/condensed.rs`), or, where the
//!   pattern does not allow that, faer's sparse LU (symbolic analysis once).
//! - Output: [`Recorder`] interpolates onto a fixed grid and keeps the
//!   system's named outputs; [`SolveStats`] counts the work; [`SolveError`]
//!   names the time, step and worst states.
//!
//! Being second order, Park's method needs many more steps than a
//! variable-order BDF code at tight accuracy: `cargo bench -p
//! solver-comparison --bench solver` compares it with diffsol's BDF at matched errors.
//!
//! ```no_run
//! # use runtime::System;
//! # fn demo(sys: &mut impl System) -> Result<(), runtime::solver::SolveError> {
//! use runtime::solver::{Park, ParkOptions, Recorder};
//! let opts = ParkOptions { rtol: 1e-6, atol: 1e-8, h_max: 1e-3, ..ParkOptions::default() };
//! let mut rec = Recorder::every(1e-3);
//! let mut y = vec![0.0; sys.n_states()];
//! sys.initial_state(&mut y);
//! let stats = Park::new(opts).integrate(sys, 0.0, 10.0, &mut y, &mut rec)?;
//! println!("{} steps, {:?}", stats.steps, rec.output("bolster_vertical_force"));
//! # Ok(()) }
//! ```

mod condensed;
mod error;
mod formula;
mod linalg;
mod options;
mod park;
mod recorder;
mod stats;

pub use error::{SolveError, StateReport, StopReason, Stopped};
pub use linalg::{FactorError, IterationMatrix};
pub use options::ParkOptions;
pub use park::Park;
pub use recorder::Recorder;
pub use stats::SolveStats;
