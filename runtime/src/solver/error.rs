//! Why an integration stopped early.

use std::fmt;

use super::SolveStats;

/// The error of [`super::Park::integrate`]. The [`super::Recorder`] keeps
/// everything recorded up to the failure.
#[derive(Clone, Debug)]
pub enum SolveError {
    /// The call itself was wrong (options, state length, interval, recorder).
    InvalidInput(String),
    /// The integration started but could not continue.
    Stopped(Box<Stopped>),
}

/// Where and why an integration stopped.
#[derive(Clone, Debug)]
pub struct Stopped {
    pub reason: StopReason,
    /// Time of the last accepted state.
    pub t: f64,
    /// Step size of the failed attempt.
    pub h: f64,
    /// Number of the step that failed (accepted steps + 1).
    pub step: usize,
    /// The states that caused the failure, worst first.
    pub worst: Vec<StateReport>,
    pub stats: SolveStats,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The local error test asked for a step below `ParkOptions::h_min`.
    StepBelowMinimum,
    /// Newton did not converge at the smallest allowed step (`h_min`, or the
    /// fixed step) even with a fresh Jacobian.
    NewtonFailed,
    /// The right-hand side or the state became NaN or infinite and a smaller
    /// step did not help.
    NonFinite,
    /// `ParkOptions::max_steps` accepted steps did not reach the end.
    TooManySteps,
    /// The observer asked to stop ([`super::Park::integrate_until`]).
    Interrupted,
}

/// One state named in an error.
#[derive(Clone, Debug)]
pub struct StateReport {
    pub index: usize,
    pub name: String,
    /// Its value in the last accepted state.
    pub value: f64,
    /// Its value in the failed attempt (NaN or infinite for [`StopReason::NonFinite`]).
    pub attempted: f64,
    /// Its contribution to the failed test: local error or last Newton
    /// correction divided by its tolerance `atol + rtol |y|`.
    pub weighted_error: f64,
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StopReason::StepBelowMinimum => {
                "the local error test needs a step below h_min (loosen rtol/atol or lower h_min)"
            }
            StopReason::NewtonFailed => {
                "Newton's iteration did not converge at the smallest allowed step, even with a fresh Jacobian \
                 (check the Jacobian against the rhs, or lower h_min / the fixed step)"
            }
            StopReason::NonFinite => "the state or its derivative became NaN or infinite",
            StopReason::TooManySteps => "max_steps accepted steps did not reach the end (raise ParkOptions::max_steps)",
            StopReason::Interrupted => "interrupted (the run was asked to stop)",
        })
    }
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::InvalidInput(msg) => write!(f, "invalid solver input: {msg}"),
            SolveError::Stopped(s) => {
                write!(
                    f,
                    "integration stopped at t = {:e} s, step {} (h = {:e} s): {}",
                    s.t, s.step, s.h, s.reason
                )?;
                if !s.worst.is_empty() {
                    f.write_str("; worst states:")?;
                    for (k, w) in s.worst.iter().enumerate() {
                        let sep = if k == 0 { " " } else { ", " };
                        write!(
                            f,
                            "{sep}{} (y[{}] = {:e}, attempted {:e}, weighted error {:.3e})",
                            w.name, w.index, w.value, w.attempted, w.weighted_error
                        )?;
                    }
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for SolveError {}
