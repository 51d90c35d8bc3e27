//! The integrator: step control, Newton iteration, failure reports.
//!
//! Each step solves the corrector `x = psi + c f(t_{n+1}, x)` (see
//! [`super::formula`]) by a simplified Newton iteration with the matrix
//! `M = I - c_M J`. The Jacobian and the factorisation are kept across steps:
//! `M` is refactored only when `c` has drifted from `c_M` by more than
//! [`ParkOptions::refactor_drift`] or the Jacobian was re-evaluated; `J` is re-evaluated
//! when Newton converges slowly or fails. A stale `c` leaves the iteration
//! error factor `c lambda (1 - r) / (1 - c_M lambda)` (`r = c / c_M`) on an
//! eigenvalue `lambda` of `J`: near 0 on slow modes, `|1 - r|` on stiff ones.
//! (Scaling the correction by `2 / (1 + r)`, as CVODE does, balances the two
//! ends at `|1 - r| / (1 + r)` but slows the slow modes, where a second-order
//! predictor leaves the larger corrections.)
//! With [`ParkOptions::settle_local_states`] the system first settles the
//! states it can solve on their own (friction deformations,
//! [`System::settle_local_states`]) in the predictor and after each
//! correction, and the convergence test measures the correction as taken.
//! Convergence test after Hairer and Wanner, Solving ODEs II (2nd ed.,
//! section IV.8): the rate `theta` of successive corrections predicts the
//! remaining error `theta / (1 - theta) |dx|`, which must be below
//! [`ParkOptions::newton_tol`] in the tolerance-weighted norm (default 0.1,
//! CVODE's coefficient for BDF, at the top of Hairer and Wanner's range
//! 0.01..0.1; measured on the wagon in docs/performance.md, "Why the
//! solver is set as it is").

use super::formula::{lagrange_weights, Formula, MAX_STEP_RATIO};
use super::linalg::IterationMatrix;
use super::{ParkOptions, Recorder, SolveError, SolveStats, StateReport, StopReason, Stopped};
use crate::system::System;

/// A contraction rate above this marks the Jacobian as stale.
const SLOW_RATE: f64 = 0.3;
/// Newton iterations per attempt with error control; more at a fixed step.
const NEWTON_ITERS: usize = 7;
const NEWTON_ITERS_FIXED: usize = 10;
/// Step controller safety factor and bounds of the step ratio after a rejection.
const SAFETY: f64 = 0.9;
const MIN_STEP_RATIO: f64 = 0.2;
/// Step reduction after a Newton failure with a fresh Jacobian.
const NEWTON_FAIL_RATIO: f64 = 0.25;
/// With [`ParkOptions::nonsmooth`] (a rhs whose kinks recur: contacts
/// opening, closing, sticking, slipping), a Newton failure with a stale
/// Jacobian first halves the step, keeping the Jacobian, and any step cut
/// caps later steps at this fraction of the step that failed, the cap
/// released by [`NEWTON_CAP_RELEASE`] per accepted step. In a vehicle the
/// kinks recur on the time scale of its motion: the error estimate alone
/// grows the step back by 1.5 per step into the next failure, and a new
/// Jacobian does not help a step that straddles a kink. Where a Jacobian
/// and a factorisation cost little against the steps the cap adds (the
/// rig's 4 wedges) it does not pay; the wagon's measurements are in
/// docs/performance.md, "Why the solver is set as it is".
const NEWTON_CAP: f64 = 0.5;
const NEWTON_CAP_RELEASE: f64 = 1.02;
/// Do not grow the step for gains below this (saves refactorisations).
const MIN_GROWTH: f64 = 1.2;

/// Park's stiffly stable method with variable steps and sparse Newton.
#[derive(Clone, Debug, Default)]
pub struct Park {
    opts: ParkOptions,
}

impl Park {
    pub fn new(opts: ParkOptions) -> Self {
        Self { opts }
    }

    pub fn options(&self) -> &ParkOptions {
        &self.opts
    }

    /// Integrate `sys` from `t0` to `t1` starting at `y`; on return `y` holds
    /// the state at `t1` (or, on error, the last accepted state).
    pub fn integrate<S: System + ?Sized>(
        &self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        rec: &mut Recorder,
    ) -> Result<SolveStats, SolveError> {
        self.integrate_with(sys, t0, t1, y, rec, |_, _| {})
    }

    /// As [`Park::integrate`], calling `observer(t, y)` after every accepted step.
    pub fn integrate_with<S: System + ?Sized>(
        &self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        rec: &mut Recorder,
        mut observer: impl FnMut(f64, &[f64]),
    ) -> Result<SolveStats, SolveError> {
        self.integrate_until(sys, t0, t1, y, rec, |t, y| {
            observer(t, y);
            true
        })
    }

    /// As [`Park::integrate_with`], the observer saying whether to go on:
    /// `false` stops the run after that step with [`StopReason::Interrupted`]
    /// (a user's Ctrl-C), `y` and the record holding the last accepted state.
    pub fn integrate_until<S: System + ?Sized>(
        &self,
        sys: &mut S,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        rec: &mut Recorder,
        mut observer: impl FnMut(f64, &[f64]) -> bool,
    ) -> Result<SolveStats, SolveError> {
        let n = sys.n_states();
        self.opts.validate(n).map_err(SolveError::InvalidInput)?;
        if y.len() != n {
            return Err(SolveError::InvalidInput(format!(
                "the state has {} entries but the system has {n} states",
                y.len()
            )));
        }
        if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
            return Err(SolveError::InvalidInput(format!(
                "the interval must be finite and forward, got t0 = {t0}, t1 = {t1}"
            )));
        }
        if sys.jacobian_pattern().n != n {
            return Err(SolveError::InvalidInput(format!(
                "the Jacobian pattern is {0} x {0} but the system has {n} states",
                sys.jacobian_pattern().n
            )));
        }
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(SolveError::InvalidInput(format!(
                "the initial state {} (y[{i}]) is {}",
                sys.state_name(i),
                y[i]
            )));
        }
        let matrix = IterationMatrix::new(
            sys.jacobian_pattern(),
            self.opts.dense_max_states,
            self.opts.condense,
        )
        .map_err(SolveError::InvalidInput)?;
        rec.begin(sys, t0, y).map_err(SolveError::InvalidInput)?;
        let mut run = Run::new(&self.opts, matrix, sys.jacobian_pattern().nnz(), t0, y);
        let result = run.integrate(sys, t1, rec, &mut observer);
        y.copy_from_slice(&run.hist_y[0]);
        run.stats.finish(t0, run.hist_t[0]);
        match result {
            Ok(()) => Ok(run.stats),
            Err(reason) => Err(run.stopped(sys, reason)),
        }
    }
}

/// Why one Newton attempt failed.
enum NewtonFailure {
    /// Diverging, too slow, or a singular matrix.
    NoConvergence,
    NonFinite,
}

struct Run<'o> {
    opts: &'o ParkOptions,
    n: usize,
    matrix: IterationMatrix,
    jac: Vec<f64>,
    /// `J` was evaluated during the current step's attempts.
    jac_fresh: bool,
    need_jac: bool,
    /// `c` of the current factorisation (`None`: must factor).
    c_factored: Option<f64>,
    /// Newton's contraction memory (Hairer-Wanner's eta).
    eta: f64,
    /// Accepted history, newest first: `hist_t[j] = t_{n-j}`.
    hist_t: [f64; 3],
    hist_y: [Vec<f64>; 3],
    history: usize,
    f0: Vec<f64>,
    // work vectors of one attempt
    pred: Vec<f64>,
    psi: Vec<f64>,
    x: Vec<f64>,
    f: Vec<f64>,
    dx: Vec<f64>,
    weights: Vec<f64>,
    /// Per-state blame of the last failure (weighted error or correction).
    blame: Vec<f64>,
    h: f64,
    /// Largest step allowed since the last Newton failure (see [`NEWTON_CAP`]).
    newton_cap: f64,
    /// This step was halved once already after a Newton failure.
    halved: bool,
    /// The system settles its local states (until it says it has none).
    settle: bool,
    /// The iterate before the last correction (with `settle`).
    x_prev: Vec<f64>,
    stats: SolveStats,
}

impl<'o> Run<'o> {
    fn new(
        opts: &'o ParkOptions,
        matrix: IterationMatrix,
        nnz: usize,
        t0: f64,
        y0: &[f64],
    ) -> Self {
        let n = y0.len();
        let h = opts
            .fixed_step
            .unwrap_or(opts.h_init.clamp(opts.h_min, opts.h_max));
        Self {
            opts,
            n,
            matrix,
            jac: vec![0.0; nnz],
            jac_fresh: false,
            need_jac: true,
            c_factored: None,
            eta: 1.0,
            hist_t: [t0; 3],
            hist_y: [y0.to_vec(), vec![0.0; n], vec![0.0; n]],
            history: 1,
            f0: vec![0.0; n],
            pred: vec![0.0; n],
            psi: vec![0.0; n],
            x: vec![0.0; n],
            f: vec![0.0; n],
            dx: vec![0.0; n],
            weights: vec![0.0; n],
            blame: vec![0.0; n],
            h,
            newton_cap: f64::INFINITY,
            halved: false,
            settle: opts.settle_local_states,
            x_prev: vec![0.0; n],
            stats: SolveStats::default(),
        }
    }

    fn update_weights(&mut self) {
        let rtol = self.opts.rtol;
        for (i, w) in self.weights.iter_mut().enumerate() {
            *w = 1.0 / (self.opts.atol_of(i) + rtol * self.hist_y[0][i].abs());
        }
    }

    fn norm(&self, v: &[f64]) -> f64 {
        let s: f64 = v
            .iter()
            .zip(&self.weights)
            .map(|(a, w)| (a * w) * (a * w))
            .sum();
        (s / self.n.max(1) as f64).sqrt()
    }

    fn integrate<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t1: f64,
        rec: &mut Recorder,
        observer: &mut impl FnMut(f64, &[f64]) -> bool,
    ) -> Result<(), StopReason> {
        let t0 = self.hist_t[0];
        sys.rhs(t0, &self.hist_y[0], &mut self.f0);
        self.stats.rhs_evals += 1;
        if let Some(i) = self.f0.iter().position(|v| !v.is_finite()) {
            self.blame.fill(0.0);
            self.blame[i] = f64::INFINITY;
            self.x.copy_from_slice(&self.f0);
            return Err(StopReason::NonFinite);
        }
        self.update_weights();
        let mut rejected_in_a_row = 0usize;
        while self.hist_t[0] < t1 {
            if self.stats.steps >= self.opts.max_steps {
                self.blame.fill(0.0);
                self.x.copy_from_slice(&self.hist_y[0]);
                return Err(StopReason::TooManySteps);
            }
            let t = self.hist_t[0];
            // the requested step; the realised one, t_new - t, differs by rounding
            let h_req = self.opts.fixed_step.unwrap_or(self.h.min(self.opts.h_max));
            let t_new = match self.opts.fixed_step {
                // constant steps on the grid t0 + k h, the last one shortened
                Some(hf) => (t0 + (self.stats.steps + 1) as f64 * hf).min(t1),
                // stretch by at most 1 % rather than leave a sliver before t1
                None if t + 1.01 * h_req >= t1 => t1,
                None => t + h_req,
            };
            let h = t_new - t;
            let at_h_min = h_req <= self.opts.h_min;
            if h <= 0.0 {
                // t is so large that h_min is below its rounding
                self.blame.fill(0.0);
                self.x.copy_from_slice(&self.hist_y[0]);
                self.h = h_req;
                return Err(StopReason::StepBelowMinimum);
            }
            let formula = self.formula(h);
            self.predict(&formula);
            let iters = match self.solve_corrector(sys, t_new, &formula) {
                Ok(iters) => iters,
                Err(failure) => {
                    self.stats.newton_failures += 1;
                    // cheapest remedy first: factor with the current c, then a new J
                    if self.c_factored.is_some_and(|cm| cm != formula.c()) {
                        self.c_factored = None;
                        continue;
                    }
                    if !self.jac_fresh {
                        if self.opts.nonsmooth && !self.halved && !at_h_min {
                            self.halved = true;
                            self.newton_cap = NEWTON_CAP * h_req;
                            self.h = (h_req * 0.5).max(self.opts.h_min);
                            continue;
                        }
                        self.need_jac = true;
                        continue;
                    }
                    let fixed = self.opts.fixed_step.is_some();
                    if fixed || at_h_min {
                        self.h = h_req;
                        return Err(match failure {
                            NewtonFailure::NonFinite => StopReason::NonFinite,
                            NewtonFailure::NoConvergence => StopReason::NewtonFailed,
                        });
                    }
                    self.h = (h_req * NEWTON_FAIL_RATIO).max(self.opts.h_min);
                    if self.opts.nonsmooth {
                        self.newton_cap = NEWTON_CAP * h_req;
                    }
                    continue;
                }
            };
            // local error: Milne's estimate from the predictor-corrector difference
            for i in 0..self.n {
                self.dx[i] = formula.milne * (self.x[i] - self.pred[i]);
            }
            let err = self.norm(&self.dx);
            let exponent = 1.0 / (formula.order as f64 + 1.0);
            // written so that a NaN error is a rejection
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let rejected = !(err <= 1.0);
            if self.opts.fixed_step.is_none() && rejected {
                self.stats.rejected_steps += 1;
                rejected_in_a_row += 1;
                let mut ratio = (SAFETY * err.powf(-exponent)).clamp(MIN_STEP_RATIO, 1.0);
                if rejected_in_a_row > 1 || !err.is_finite() {
                    ratio = ratio.min(0.5);
                }
                let h_new = h * ratio;
                if h_new < self.opts.h_min {
                    if at_h_min {
                        self.h = h_req;
                        for i in 0..self.n {
                            self.blame[i] = (self.dx[i] * self.weights[i]).abs();
                        }
                        return Err(StopReason::StepBelowMinimum);
                    }
                    self.h = self.opts.h_min;
                } else {
                    self.h = h_new;
                }
                continue;
            }
            // accepted
            self.stats.record_step(t_new - t);
            if self.eta_rate_is_slow(iters) {
                self.need_jac = true;
            }
            self.jac_fresh = false;
            self.accept(sys, t_new, rec);
            if !observer(t_new, &self.hist_y[0]) {
                return Err(StopReason::Interrupted);
            }
            if self.opts.fixed_step.is_none() {
                let mut ratio = (SAFETY * err.max(1e-10).powf(-exponent)).min(MAX_STEP_RATIO);
                if rejected_in_a_row > 0 {
                    ratio = ratio.min(1.0);
                } else if (1.0..MIN_GROWTH).contains(&ratio) {
                    ratio = 1.0;
                }
                self.h = (h * ratio)
                    .min(self.newton_cap)
                    .clamp(self.opts.h_min, self.opts.h_max);
                self.newton_cap *= NEWTON_CAP_RELEASE;
            }
            rejected_in_a_row = 0;
            self.halved = false;
        }
        Ok(())
    }

    /// Newton converged, but slowly enough that a new Jacobian pays.
    fn eta_rate_is_slow(&self, iters: usize) -> bool {
        iters > 2 && self.eta / (1.0 + self.eta) > SLOW_RATE
    }

    fn formula(&self, h: f64) -> Formula {
        let t = self.hist_t[0];
        let mut past = [0.0; 3];
        for (p, tj) in past.iter_mut().zip(&self.hist_t).take(self.history) {
            *p = t - tj;
        }
        Formula::new(h, &past[..self.history])
    }

    /// Predictor and the explicit part `psi` of the corrector.
    fn predict(&mut self, formula: &Formula) {
        let c = formula.c();
        for i in 0..self.n {
            let mut p = formula.pred_f0 * self.f0[i];
            let mut s = 0.0;
            for j in 0..self.history {
                p += formula.pred[j] * self.hist_y[j][i];
                s += formula.a[j + 1] * self.hist_y[j][i];
            }
            self.pred[i] = p;
            self.psi[i] = -c * s;
        }
    }

    /// Solve `x = psi + c f(t, x)` from the predictor; returns the iterations used.
    fn solve_corrector<S: System + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        formula: &Formula,
    ) -> Result<usize, NewtonFailure> {
        let c = formula.c();
        self.x.copy_from_slice(&self.pred);
        self.settle_local_states(sys, t, c);
        if self.need_jac {
            sys.jacobian(t, &self.x, &mut self.jac);
            self.stats.jac_evals += 1;
            self.need_jac = false;
            self.jac_fresh = true;
            self.c_factored = None;
        }
        let refactor = match self.c_factored {
            None => true,
            Some(cm) => (c / cm - 1.0).abs() > self.opts.refactor_drift,
        };
        if refactor {
            self.stats.factorizations += 1;
            if self.jac.iter().any(|v| !v.is_finite()) || self.matrix.factor(c, &self.jac).is_err()
            {
                self.c_factored = None;
                self.blame.fill(0.0);
                self.x.copy_from_slice(&self.pred);
                return Err(NewtonFailure::NoConvergence);
            }
            self.c_factored = Some(c);
            self.eta = 1.0;
        }
        let cm = self.c_factored.expect("factored above");
        // worst contraction left by a stale c (stiff modes)
        let theta_c = (1.0 - c / cm).abs();
        let mut eta = self
            .eta
            .max(f64::EPSILON)
            .powf(0.8)
            .max(theta_c / (1.0 - theta_c));
        let max_iters = if self.opts.fixed_step.is_some() {
            NEWTON_ITERS_FIXED
        } else {
            NEWTON_ITERS
        };
        let mut prev = f64::INFINITY;
        for k in 0..max_iters {
            sys.rhs(t, &self.x, &mut self.f);
            self.stats.rhs_evals += 1;
            self.stats.newton_iters += 1;
            if self.f.iter().any(|v| !v.is_finite()) {
                for i in 0..self.n {
                    self.blame[i] = if self.f[i].is_finite() {
                        0.0
                    } else {
                        f64::INFINITY
                    };
                }
                return Err(NewtonFailure::NonFinite);
            }
            for i in 0..self.n {
                self.dx[i] = self.psi[i] + c * self.f[i] - self.x[i];
            }
            self.matrix.solve(&mut self.dx);
            if self.settle {
                // the correction as taken: Newton's, then the local states settled
                self.x_prev.copy_from_slice(&self.x);
                for i in 0..self.n {
                    self.x[i] += self.dx[i];
                }
                self.settle_local_states(sys, t, c);
                for i in 0..self.n {
                    self.dx[i] = self.x[i] - self.x_prev[i];
                }
            }
            let size = self.norm(&self.dx);
            if !size.is_finite() {
                for i in 0..self.n {
                    self.blame[i] = if self.dx[i].is_finite() {
                        0.0
                    } else {
                        f64::INFINITY
                    };
                }
                return Err(NewtonFailure::NonFinite);
            }
            if k > 0 {
                let theta = size / prev;
                let remaining = (max_iters - 1 - k) as i32;
                if theta >= 0.9
                    || theta.powi(remaining) / (1.0 - theta) * size > self.opts.newton_tol
                {
                    for i in 0..self.n {
                        self.blame[i] = (self.dx[i] * self.weights[i]).abs();
                    }
                    return Err(NewtonFailure::NoConvergence);
                }
                eta = theta / (1.0 - theta);
            }
            if !self.settle {
                for i in 0..self.n {
                    self.x[i] += self.dx[i];
                }
            }
            if eta * size <= self.opts.newton_tol || size == 0.0 {
                self.eta = eta;
                return Ok(k + 1);
            }
            prev = size;
        }
        for i in 0..self.n {
            self.blame[i] = (self.dx[i] * self.weights[i]).abs();
        }
        Err(NewtonFailure::NoConvergence)
    }

    /// Let the system settle its local states in the iterate `x`.
    fn settle_local_states<S: System + ?Sized>(&mut self, sys: &mut S, t: f64, c: f64) {
        if self.settle && !sys.settle_local_states(t, c, &self.psi, &mut self.x) {
            self.settle = false;
        }
    }

    /// Record the accepted step and shift the history.
    fn accept<S: System + ?Sized>(&mut self, sys: &mut S, t_new: f64, rec: &mut Recorder) {
        // Dense output: the polynomial through the new point and up to two
        // history points, the same degree as the method's order.
        let k = self.history.min(2);
        let mut nodes = [t_new, 0.0, 0.0];
        nodes[1..=k].copy_from_slice(&self.hist_t[..k]);
        {
            let (x, hist) = (&self.x, &self.hist_y);
            rec.step(sys, t_new, x, |s, out| {
                let mut w = [0.0; 3];
                lagrange_weights(&nodes[..=k], s, &mut w[..=k]);
                for (i, o) in out.iter_mut().enumerate() {
                    *o = w[0] * x[i] + (0..k).map(|j| w[j + 1] * hist[j][i]).sum::<f64>();
                }
            });
        }
        self.hist_y.rotate_right(1);
        self.hist_t.rotate_right(1);
        self.hist_y[0].copy_from_slice(&self.x);
        self.hist_t[0] = t_new;
        self.history = (self.history + 1).min(3);
        self.update_weights();
    }

    fn stopped<S: System + ?Sized>(&self, sys: &S, reason: StopReason) -> SolveError {
        // An interrupted run has no state to blame.
        let interrupted = reason == StopReason::Interrupted;
        let mut order: Vec<usize> = (0..self.n)
            .filter(|&i| !interrupted && (self.blame[i] > 0.0 || self.blame[i].is_nan()))
            .collect();
        order.sort_by(|&a, &b| {
            let key = |i: usize| {
                if self.blame[i].is_nan() {
                    f64::INFINITY
                } else {
                    self.blame[i]
                }
            };
            key(b).total_cmp(&key(a))
        });
        let worst = order
            .into_iter()
            .take(3)
            .map(|i| StateReport {
                index: i,
                name: sys.state_name(i),
                value: self.hist_y[0][i],
                attempted: self.x[i],
                weighted_error: self.blame[i],
            })
            .collect();
        SolveError::Stopped(Box::new(Stopped {
            reason,
            t: self.hist_t[0],
            h: self.h,
            step: self.stats.steps + 1,
            worst,
            stats: self.stats.clone(),
        }))
    }
}
