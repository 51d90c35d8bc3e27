//! The Newton iteration matrix `M = I - c J` and its LU factorisation.
//!
//! Three paths with one interface: a dense partial-pivoting LU for small
//! systems, where it is faster than sparse bookkeeping; for large ones,
//! static condensation onto the strongly coupled states
//! ([`super::condensed`]) where the pattern allows it, else faer's sparse
//! LU. The sparse paths analyse the pattern once (column ordering and
//! symbolic structure, or the condensation plan) and afterwards only
//! refactor the numbers into storage allocated at the first factorisation.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor as dense_factor, solve as dense_solve};
use faer::sparse::linalg::lu::{
    factorize_symbolic_lu, LuRef, LuSymbolicParams, NumericLu, SymbolicLu,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, MatRef, Par};

use super::condensed::CondensedLu;
use crate::system::SparsityPattern;

/// Why the iteration matrix could not be factored: it is singular, or holds
/// a non-finite value.
#[derive(Debug)]
pub struct FactorError;

/// The Newton matrix `M = I - c J` of a system's Jacobian pattern, factored
/// and solved on the path its size and pattern call for.
pub struct IterationMatrix {
    n: usize,
    path: Path,
    mem: MemBuffer,
}

enum Path {
    Dense {
        /// Jacobian position -> index into the column-major `n x n` array.
        jac_to_mat: Vec<usize>,
        lu: Vec<f64>,
        perm: Vec<usize>,
        perm_inv: Vec<usize>,
    },
    Condensed(Box<CondensedLu>),
    Sparse(Box<SparseLu>),
}

struct SparseLu {
    /// Pattern of `M`: the Jacobian's pattern plus the diagonal.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    /// Jacobian position -> position in `values`.
    jac_to_mat: Vec<usize>,
    /// Position of `M[i][i]` in `values`.
    diag: Vec<usize>,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factored: bool,
}

impl IterationMatrix {
    /// Systems with at most this many states use the dense path by default.
    pub const DENSE_MAX: usize = 40;

    /// Plan the matrix for `pattern` (the Jacobian's): dense up to
    /// `dense_max` states, else condensed if `condense` and the pattern
    /// allows, else sparse.
    pub fn new(
        pattern: &SparsityPattern,
        dense_max: usize,
        condense: bool,
    ) -> Result<Self, String> {
        let n = pattern.n;
        if pattern.col_ptr.len() != n + 1 || pattern.col_ptr[n] != pattern.row_idx.len() {
            return Err(format!(
                "the Jacobian pattern is malformed: {} column pointers and {} row indices for n = {n}",
                pattern.col_ptr.len(),
                pattern.row_idx.len()
            ));
        }
        if n <= dense_max {
            let jac_to_mat = pattern.iter().map(|(r, c, _)| c * n + r).collect();
            let req =
                dense_factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
                    .or(dense_solve::solve_in_place_scratch::<usize, f64>(
                        n,
                        1,
                        Par::Seq,
                    ));
            return Ok(Self {
                n,
                path: Path::Dense {
                    jac_to_mat,
                    lu: vec![0.0; n * n],
                    perm: vec![0; n],
                    perm_inv: vec![0; n],
                },
                mem: MemBuffer::new(req),
            });
        }
        if condense {
            if let Some(plan) = CondensedLu::plan(pattern) {
                return Ok(Self {
                    n,
                    path: Path::Condensed(Box::new(plan)),
                    mem: MemBuffer::new(faer::dyn_stack::StackReq::EMPTY),
                });
            }
        }
        let mat_pattern = SparsityPattern::from_entries(
            n,
            pattern
                .iter()
                .map(|(r, c, _)| (r, c))
                .chain((0..n).map(|i| (i, i))),
        );
        let position = |r: usize, c: usize| {
            mat_pattern
                .position(r, c)
                .expect("the matrix pattern contains the Jacobian pattern and the diagonal")
        };
        let jac_to_mat = pattern.iter().map(|(r, c, _)| position(r, c)).collect();
        let diag = (0..n).map(|i| position(i, i)).collect();
        let structure = SymbolicSparseColMatRef::new_checked(
            n,
            n,
            &mat_pattern.col_ptr,
            None,
            &mat_pattern.row_idx,
        );
        // faer's automatic choice picks the simplicial (column by column)
        // factorisation for the wagon's pattern, which the supernodal one
        // (dense kernels on column blocks) beats there (docs/performance.md,
        // "Why the solver is set as it is").
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_lu(structure, params)
            .map_err(|e| format!("symbolic LU analysis of the Jacobian pattern failed: {e:?}"))?;
        let req = symbolic
            .factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let nnz = mat_pattern.nnz();
        Ok(Self {
            n,
            path: Path::Sparse(Box::new(SparseLu {
                col_ptr: mat_pattern.col_ptr,
                row_idx: mat_pattern.row_idx,
                values: vec![0.0; nnz],
                jac_to_mat,
                diag,
                symbolic,
                numeric: NumericLu::new(),
                factored: false,
            })),
            mem: MemBuffer::new(req),
        })
    }

    /// Which path factors the matrix: `"dense"`, `"condensed onto N states"`
    /// or `"sparse"`.
    pub fn describe(&self) -> String {
        match &self.path {
            Path::Dense { .. } => "dense".into(),
            Path::Condensed(c) => format!("condensed onto {} states", c.kept_states()),
            Path::Sparse(_) => "sparse".into(),
        }
    }

    /// Factor `M = I - c J`, with `jac` the Jacobian values in pattern order.
    pub fn factor(&mut self, c: f64, jac: &[f64]) -> Result<(), FactorError> {
        let n = self.n;
        let stack = MemStack::new(&mut self.mem);
        match &mut self.path {
            Path::Dense {
                jac_to_mat,
                lu,
                perm,
                perm_inv,
            } => {
                lu.fill(0.0);
                for (&k, &v) in jac_to_mat.iter().zip(jac) {
                    lu[k] = -c * v;
                }
                for i in 0..n {
                    lu[i * n + i] += 1.0;
                }
                dense_factor::lu_in_place(
                    MatMut::from_column_major_slice_mut(lu, n, n),
                    perm,
                    perm_inv,
                    Par::Seq,
                    stack,
                    Default::default(),
                );
                // A zero pivot means M is singular: the solve would divide by zero.
                if (0..n).any(|i| lu[i * n + i] == 0.0 || !lu[i * n + i].is_finite()) {
                    return Err(FactorError);
                }
                Ok(())
            }
            Path::Condensed(cond) => cond.factor(c, jac),
            Path::Sparse(s) => {
                s.values.fill(0.0);
                for (&k, &v) in s.jac_to_mat.iter().zip(jac) {
                    s.values[k] = -c * v;
                }
                for &k in &s.diag {
                    s.values[k] += 1.0;
                }
                s.factored = false;
                let structure =
                    SymbolicSparseColMatRef::new_checked(n, n, &s.col_ptr, None, &s.row_idx);
                let mat = SparseColMatRef::new(structure, &s.values);
                s.symbolic
                    .factorize_numeric_lu(&mut s.numeric, mat, Par::Seq, stack, Default::default())
                    .map_err(|_| FactorError)?;
                s.factored = true;
                Ok(())
            }
        }
    }

    /// Solve `M x = rhs` in place with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        let n = self.n;
        let stack = MemStack::new(&mut self.mem);
        match &mut self.path {
            Path::Dense {
                lu, perm, perm_inv, ..
            } => {
                let lu = MatRef::from_column_major_slice(lu, n, n);
                let perm = faer::perm::PermRef::new_checked(perm, perm_inv, n);
                let x = MatMut::from_column_major_slice_mut(rhs, n, 1);
                dense_solve::solve_in_place(lu, lu, perm, x, Par::Seq, stack);
            }
            Path::Condensed(cond) => cond.solve(rhs),
            Path::Sparse(s) => {
                assert!(s.factored, "solve called before a successful factorisation");
                let x = MatMut::from_column_major_slice_mut(rhs, n, 1);
                LuRef::new_unchecked(&s.symbolic, &s.numeric).solve_in_place_with_conj(
                    faer::Conj::No,
                    x,
                    Par::Seq,
                    stack,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// `max |b - (I - c J) x|`, computed from the pattern directly.
    fn residual(pattern: &SparsityPattern, jac: &[f64], c: f64, b: &[f64], x: &[f64]) -> f64 {
        let mut r: Vec<f64> = b.iter().zip(x).map(|(b, x)| b - x).collect();
        for (row, col, k) in pattern.iter() {
            r[row] += c * jac[k] * x[col];
        }
        r.iter().fold(0.0_f64, |a, v| a.max(v.abs()))
    }

    /// Solve `(I - c J) x = b` on every path the pattern allows; returns the
    /// paths used and their residuals.
    fn solve_on_every_path(
        pattern: &SparsityPattern,
        jac: &[f64],
        c: f64,
        b: &[f64],
    ) -> Vec<(String, f64)> {
        let n = pattern.n;
        [(n, false), (0, false), (0, true)]
            .into_iter()
            .map(|(dense_max, condense)| {
                let mut m = IterationMatrix::new(pattern, dense_max, condense).unwrap();
                m.factor(c, jac).unwrap();
                let mut x = b.to_vec();
                m.solve(&mut x);
                (m.describe(), residual(pattern, jac, c, b, &x))
            })
            .collect()
    }

    /// Every path solves the same tridiagonal `(I - c J) x = b` to rounding;
    /// the chain condenses onto states that cut it into short blocks.
    #[test]
    fn every_path_solves_a_tridiagonal_system() {
        let n = 50;
        let pattern = SparsityPattern::from_entries(
            n,
            (0..n).flat_map(|i| [(i, i), (i, i.saturating_sub(1)), (i, (i + 1).min(n - 1))]),
        );
        let jac: Vec<f64> = pattern
            .iter()
            .map(|(r, c, _)| if r == c { -2.0e3 } else { 1.0e3 + r as f64 })
            .collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let solved = solve_on_every_path(&pattern, &jac, 0.3, &b);
        assert_eq!(solved[0].0, "dense");
        assert_eq!(solved[1].0, "sparse");
        // 50 states in blocks of at most 12 need at least 3 cuts; the plan
        // condenses only if it eliminates at least half
        assert!(
            solved[2].0.starts_with("condensed onto "),
            "{}",
            solved[2].0
        );
        let kept: usize = solved[2].0["condensed onto ".len()..]
            .trim_end_matches(" states")
            .parse()
            .unwrap();
        assert!((3..=25).contains(&kept), "{kept} kept states");
        for (path, worst) in solved {
            assert!(worst < 1e-10, "residual {worst} on the {path} path");
        }
    }

    /// The structure condensation is for: bodies whose coordinates follow
    /// their own speeds (`q' = G(q) u`), friction states driven by the two
    /// bodies a contact joins, speeds driven by everything attached.
    fn multibody_pattern(bodies: usize, contacts: &[(usize, usize)]) -> (SparsityPattern, usize) {
        // states: per body 6 coordinates then 6 speeds; then 2 per contact
        let q = |b: usize, k: usize| 12 * b + k;
        let u = |b: usize, k: usize| 12 * b + 6 + k;
        let z = |c: usize, k: usize| 12 * bodies + 2 * c + k;
        let n = 12 * bodies + 2 * contacts.len();
        let mut entries = Vec::new();
        for b in 0..bodies {
            for i in 0..6 {
                for k in 0..6 {
                    entries.push((q(b, i), q(b, k)));
                    entries.push((q(b, i), u(b, k)));
                    entries.push((u(b, i), q(b, k)));
                    entries.push((u(b, i), u(b, k)));
                }
            }
        }
        for (c, &(b1, b2)) in contacts.iter().enumerate() {
            for i in 0..2 {
                for k in 0..2 {
                    entries.push((z(c, i), z(c, k)));
                }
                for body in [b1, b2] {
                    for k in 0..6 {
                        entries.push((z(c, i), q(body, k)));
                        entries.push((z(c, i), u(body, k)));
                        entries.push((u(body, k), z(c, i)));
                        for other in [b1, b2] {
                            entries.push((u(body, k), q(other, i)));
                            entries.push((u(body, k), u(other, i)));
                        }
                    }
                }
            }
        }
        (SparsityPattern::from_entries(n, entries), 6 * bodies)
    }

    #[test]
    fn a_multibody_pattern_condenses_onto_its_speeds() {
        // a chain of 8 bodies, 4 contacts between neighbours and 2 to body 0
        let contacts: Vec<(usize, usize)> = (0..7)
            .flat_map(|b| [(b, b + 1); 4])
            .chain([(0, 3), (2, 7)])
            .collect();
        let (pattern, speeds) = multibody_pattern(8, &contacts);
        let n = pattern.n;
        let jac: Vec<f64> = pattern
            .iter()
            .map(|(r, c, k)| {
                let v = ((k as f64) * 0.618).sin() * 1e3;
                if r == c {
                    -2e4 - v.abs()
                } else {
                    v
                }
            })
            .collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).cos()).collect();
        let solved = solve_on_every_path(&pattern, &jac, 1e-4, &b);
        assert_eq!(solved[2].0, format!("condensed onto {speeds} states"));
        for (path, worst) in solved {
            assert!(worst < 1e-10, "residual {worst} on the {path} path");
        }
    }

    proptest! {
        /// Whatever the pattern, the condensed path solves the system as the
        /// general sparse LU does.
        #[test]
        fn any_pattern_solves_on_every_path(
            n in 20usize..70,
            density in 0.01f64..0.15,
            seed in 0u64..u64::MAX,
        ) {
            let mut state = seed | 1;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let entries: Vec<(usize, usize)> = (0..n)
                .flat_map(|r| (0..n).map(move |c| (r, c)))
                .filter(|_| next() < density)
                .collect();
            let pattern = SparsityPattern::from_entries(n, entries);
            let mut values = move || next();
            let jac: Vec<f64> = pattern.iter().map(|_| 2.0 * values() - 1.0).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
            for (path, worst) in solve_on_every_path(&pattern, &jac, 0.5, &b) {
                prop_assert!(worst < 1e-8, "residual {} on the {} path", worst, path);
            }
        }
    }
}
