//! Settings of the Park integrator.

/// Tolerances and step limits of [`super::Park`].
///
/// The local error of each step, per component, is measured against
/// `atol_i + rtol * |y_i|`; a step is accepted when the root-mean-square of
/// these ratios is at most one.
#[derive(Clone, Debug, PartialEq)]
pub struct ParkOptions {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance for every state (unless `atol_per_state` is given).
    pub atol: f64,
    /// Absolute tolerance per state, overriding `atol`; length `n_states`.
    pub atol_per_state: Option<Vec<f64>>,
    /// First step size.
    pub h_init: f64,
    /// Smallest step size; a step that must shrink below it ends the run with an error.
    pub h_min: f64,
    /// Largest step size.
    pub h_max: f64,
    /// Integrate at this constant step without error control (Newton still
    /// has to converge). The last step is shortened to end exactly at `t1`.
    pub fixed_step: Option<f64>,
    /// Most accepted steps before the run is stopped with an error.
    pub max_steps: usize,
    /// Systems with at most this many states factor `I - c J` as a dense
    /// matrix; larger ones use the sparse LU.
    pub dense_max_states: usize,
    /// Larger systems eliminate their weakly coupled states (coordinates,
    /// friction states) before a dense LU of the rest, where the pattern
    /// allows it (`solver/condensed.rs`); `false` always uses the general
    /// sparse LU.
    pub condense: bool,
    /// The rhs has kinks that recur (contacts opening, closing, sticking,
    /// slipping): on a Newton failure halve the step before renewing the
    /// Jacobian, and cap later steps below the step that failed. Pays where
    /// Jacobians and factorisations are dear, as in the wagon
    /// (`solver/park.rs`, `NEWTON_CAP`).
    pub nonsmooth: bool,
    /// Newton's remaining error at which the corrector is accepted, in
    /// units of the error tolerance (the default 0.1 is CVODE's coefficient
    /// for BDF: Hindmarsh et al., ACM TOMS 31(3), 2005, section 2.1).
    /// Larger values end Newton sooner; worth it where most steps take one
    /// iteration and the local error is far below the tolerance.
    pub newton_tol: f64,
    /// Refactor `I - c J` when `|c / c_M - 1|` exceeds this (`c_M`: the `c`
    /// of the last factorisation). The stale `c` leaves the contraction
    /// factor `|1 - c / c_M|` on the stiffest modes, so at most 0.5 or so.
    pub refactor_drift: f64,
    /// Let the system settle its local states (friction deformations,
    /// [`crate::System::settle_local_states`]) at every Newton iterate, so
    /// that Newton with a kept Jacobian only has to find the rest. `false`
    /// solves them with everything else.
    pub settle_local_states: bool,
}

impl Default for ParkOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-8,
            atol_per_state: None,
            h_init: 1e-6,
            h_min: 1e-12,
            h_max: f64::INFINITY,
            fixed_step: None,
            max_steps: 10_000_000,
            dense_max_states: super::linalg::IterationMatrix::DENSE_MAX,
            condense: true,
            nonsmooth: false,
            newton_tol: 0.1,
            refactor_drift: 0.2,
            settle_local_states: true,
        }
    }
}

impl ParkOptions {
    /// Check the settings against a system of `n` states; the message says what to change.
    pub(crate) fn validate(&self, n: usize) -> Result<(), String> {
        let positive = |name: &str, v: f64| {
            if v > 0.0 && !v.is_nan() {
                Ok(())
            } else {
                Err(format!("ParkOptions::{name} must be positive, got {v}"))
            }
        };
        if !(self.rtol >= 0.0 && self.rtol.is_finite()) {
            return Err(format!(
                "ParkOptions::rtol must be finite and >= 0, got {}",
                self.rtol
            ));
        }
        if !(self.newton_tol > 0.0 && self.newton_tol <= 1.0) {
            return Err(format!(
                "ParkOptions::newton_tol must be in (0, 1] (a fraction of the error tolerance), got {}",
                self.newton_tol
            ));
        }
        if !(self.refactor_drift > 0.0 && self.refactor_drift < 1.0) {
            return Err(format!(
                "ParkOptions::refactor_drift must be in (0, 1), got {}",
                self.refactor_drift
            ));
        }
        match &self.atol_per_state {
            Some(a) if a.len() != n => {
                return Err(format!(
                    "ParkOptions::atol_per_state has {} entries but the system has {n} states",
                    a.len()
                ))
            }
            Some(a) => {
                if let Some(i) = a.iter().position(|v| !(*v >= 0.0 && v.is_finite())) {
                    return Err(format!(
                        "ParkOptions::atol_per_state[{i}] must be finite and >= 0, got {}",
                        a[i]
                    ));
                }
                if self.rtol == 0.0 && a.contains(&0.0) {
                    return Err(
                        "a state with atol 0 needs rtol > 0, or its error could never be met"
                            .into(),
                    );
                }
            }
            None => {
                if !(self.atol >= 0.0 && self.atol.is_finite()) {
                    return Err(format!(
                        "ParkOptions::atol must be finite and >= 0, got {}",
                        self.atol
                    ));
                }
                if self.atol == 0.0 && self.rtol == 0.0 {
                    return Err(
                        "ParkOptions: rtol and atol are both 0; set at least one positive".into(),
                    );
                }
            }
        }
        positive("h_min", self.h_min)?;
        positive("h_max", self.h_max)?;
        positive("h_init", self.h_init)?;
        if self.h_min > self.h_max {
            return Err(format!(
                "ParkOptions::h_min ({}) exceeds h_max ({})",
                self.h_min, self.h_max
            ));
        }
        if let Some(h) = self.fixed_step {
            if !(h > 0.0 && h.is_finite()) {
                return Err(format!(
                    "ParkOptions::fixed_step must be positive and finite, got {h}"
                ));
            }
        }
        if self.max_steps == 0 {
            return Err("ParkOptions::max_steps must be at least 1".into());
        }
        Ok(())
    }

    /// Absolute tolerance of state `i`.
    pub(crate) fn atol_of(&self, i: usize) -> f64 {
        self.atol_per_state.as_ref().map_or(self.atol, |a| a[i])
    }
}
