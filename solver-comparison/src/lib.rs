//! diffsol's BDF (variable-order NDF, orders 1 to 5) run on a
//! `runtime::System`, for the benchmarks that set it against Park's method.
//! Shared by the benches `solver` (smooth test problems) and `solvers` (the
//! rig and the wagon); a package of its own so that `cargo test` does not
//! build diffsol.
//!
//! diffsol calls the same `System::rhs`; it gets the Jacobian as a
//! Jacobian-vector product over the system's pattern, finds the pattern by
//! probing it and assembles its matrix from coloured products, dense
//! (nalgebra, its LU) or sparse (faer's sparse LU). Assembling takes one
//! product per colour, so the Jacobian is evaluated once per point and kept
//! while diffsol asks for products at that point: `jac_evals` counts the
//! evaluations, `jac_vecs` the products.

use std::cell::{Cell, RefCell};

use diffsol::{
    FaerSparseLU, FaerSparseMat, NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod,
    OdeSolverStopReason, Vector,
};
use runtime::System;

/// What a run did.
pub struct DiffsolRun {
    /// State at the end time.
    pub y: Vec<f64>,
    pub steps: usize,
    pub rhs_evals: usize,
    pub jac_evals: usize,
    pub jac_vecs: usize,
    pub factorizations: usize,
}

/// diffsol's matrices and linear solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearAlgebra {
    /// nalgebra matrices and LU.
    Dense,
    /// faer sparse matrices and sparse LU.
    Sparse,
}

/// The settings of one run.
pub struct DiffsolSettings<'a> {
    pub rtol: f64,
    pub atol: Vec<f64>,
    pub h0: f64,
    pub t0: f64,
    pub t_end: f64,
    /// Times at which `sample` is called with the interpolated state
    /// (increasing, within `[0, t_end]`).
    pub sample_times: &'a [f64],
    pub linear_algebra: LinearAlgebra,
}

/// Integrate `sys` from `y0` at `t0`; `None` when diffsol stops early.
pub fn run(
    sys: &mut dyn System,
    y0: &[f64],
    settings: &DiffsolSettings,
    mut sample: impl FnMut(&mut dyn System, f64, &[f64]),
) -> Option<DiffsolRun> {
    let n = sys.n_states();
    let pattern = sys.jacobian_pattern().clone();
    let sys = RefCell::new(sys);
    let jac = RefCell::new((f64::NAN, vec![f64::NAN; n], vec![0.0; pattern.nnz()]));
    let (rhs_evals, jac_evals, jac_vecs) = (Cell::new(0usize), Cell::new(0usize), Cell::new(0));
    let y_init = y0.to_vec();
    // diffsol's builder and solver types differ per backend: one body for both
    macro_rules! integrate {
        ($mat:ty, $lu:ty) => {{
            let problem = OdeBuilder::<$mat>::new()
                .rtol(settings.rtol)
                .atol(settings.atol.clone())
                .t0(settings.t0)
                .h0(settings.h0)
                .rhs_implicit(
                    |x: &[f64], _p: &[f64], t: f64, dy: &mut [f64]| {
                        rhs_evals.set(rhs_evals.get() + 1);
                        sys.borrow_mut().rhs(t, x, dy);
                    },
                    |x: &[f64], _p: &[f64], t: f64, v: &[f64], out: &mut [f64]| {
                        jac_vecs.set(jac_vecs.get() + 1);
                        let mut guard = jac.borrow_mut();
                        let (t_at, x_at, j) = &mut *guard;
                        if *t_at != t || x_at.as_slice() != x {
                            jac_evals.set(jac_evals.get() + 1);
                            sys.borrow_mut().jacobian(t, x, j);
                            *t_at = t;
                            x_at.copy_from_slice(x);
                        }
                        out.fill(0.0);
                        for (r, c, k) in pattern.iter() {
                            out[r] += j[k] * v[c];
                        }
                    },
                )
                .init(
                    move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&y_init),
                    n,
                )
                .build()
                .ok()?;
            let mut solver = problem.bdf::<$lu>().ok()?;
            solver.config_mut().maximum_number_timesteps = 100_000_000;
            solver.set_stop_time(settings.t_end).ok()?;
            let mut next = 0;
            loop {
                let reason = solver.step().ok()?;
                let t = solver.state().t;
                while next < settings.sample_times.len() && settings.sample_times[next] <= t {
                    let ts = settings.sample_times[next];
                    let y = solver.interpolate(ts).ok()?.clone_as_vec();
                    sample(&mut **sys.borrow_mut(), ts, &y);
                    next += 1;
                }
                if matches!(reason, OdeSolverStopReason::TstopReached) {
                    break;
                }
            }
            let y = solver.state().y.clone_as_vec();
            let stats = solver.get_statistics();
            Some(DiffsolRun {
                y,
                steps: stats.number_of_steps,
                rhs_evals: rhs_evals.get(),
                jac_evals: jac_evals.get(),
                jac_vecs: jac_vecs.get(),
                factorizations: stats.number_of_linear_solver_setups,
            })
        }};
    }
    match settings.linear_algebra {
        LinearAlgebra::Dense => integrate!(NalgebraMat<f64>, NalgebraLU<f64>),
        LinearAlgebra::Sparse => integrate!(FaerSparseMat<f64>, FaerSparseLU<f64>),
    }
}
