//! Static condensation of the Newton matrix `M = I - c J` onto a few kept
//! states.
//!
//! In a multibody model most states touch few others: a body's coordinates
//! depend on its own coordinates and speeds (`q' = G(q) u`), a friction
//! state on its own deformation and the two bodies it joins. Only the speeds
//! gather forces from everywhere. Split the states into kept ones `R` and
//! eliminated ones `E` such that `M_EE`, read as a graph, has only small
//! strongly connected components: `M_EE` is then block triangular with small
//! diagonal blocks, and
//!
//! ```text
//! Y = M_EE^-1 M_ER        (block forward substitution, sparse rows)
//! S = M_RR - M_RE Y       (the Schur complement, dense |R| x |R|)
//! ```
//!
//! cost little; `S` gets a dense LU with partial pivoting. A solve runs
//! `y = M_EE^-1 b_E`, `x_R = S^-1 (b_R - M_RE y)`, `x_E = y - Y x_R`.
//! Timed on the wagon against faer's general sparse LU by
//! `cargo bench -p models --bench wagon`.
//!
//! The kept set comes from the pattern alone (once per run): while a
//! component of the eliminated graph is larger than [`MAX_BLOCK`], its
//! state with the most links inside the component is kept. Pivoting is
//! partial inside each block and in `S`, none between blocks; a zero or
//! non-finite pivot fails the factorisation, which the caller treats as a
//! singular matrix.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor as dense_factor, solve as dense_solve};
use faer::{MatMut, MatRef, Par};

use super::linalg::FactorError;
use crate::system::SparsityPattern;

/// Largest diagonal block of `M_EE` eliminated by a dense LU.
pub(crate) const MAX_BLOCK: usize = 12;

/// An entry of an eliminated row in a column of an earlier block.
struct EarlierEntry {
    /// position in `CondensedLu::values`
    value: usize,
    block: usize,
    /// the state's row within its block
    row: usize,
    /// start in `Block::maps` of that block's `Y` columns in this block's
    map: usize,
}

/// One row of `M_EE`, its entries sorted by where they go.
struct EliminatedRow {
    state: usize,
    /// (value position, column within the block)
    own: Vec<(usize, usize)>,
    /// (value position, column within the block's rows of `Y`)
    kept: Vec<(usize, usize)>,
    earlier: Vec<EarlierEntry>,
    /// The `earlier` entries as (value position, state) in
    /// `CondensedLu::solve_entries`, for the solve.
    solve: std::ops::Range<usize>,
}

/// One diagonal block of `M_EE`: its rows, its LU and its rows of `Y`.
struct Block {
    rows: Vec<EliminatedRow>,
    /// Kept states (positions in `S`) the block's rows of `Y` may touch.
    y_cols: Vec<usize>,
    /// For each `EarlierEntry::map`: the earlier block's `Y` columns as
    /// columns of this block's.
    maps: Vec<usize>,
    /// `s x s` LU, row-major, with its row permutation.
    lu: Vec<f64>,
    perm: Vec<usize>,
    /// `s x y_cols.len()` rows of `Y`, row-major.
    y: Vec<f64>,
}

/// One kept row of `M`, split into kept and eliminated columns.
struct KeptRow {
    state: usize,
    /// (value position, index in the column-major `S`)
    kept: Vec<(usize, usize)>,
    /// (value position, its block, its row there)
    eliminated: Vec<(usize, usize, usize)>,
    /// The `eliminated` entries as (value position, state) in
    /// `CondensedLu::solve_entries`, for the solve.
    solve: std::ops::Range<usize>,
}

pub(crate) struct CondensedLu {
    n: usize,
    kept: Vec<KeptRow>,
    /// Eliminated blocks in solve order (each depends only on earlier ones).
    blocks: Vec<Block>,
    values: Vec<f64>,
    /// (value position, state) of the off-block entries the solve sums,
    /// compact and in the order it reads them.
    solve_entries: Vec<SolveEntry>,
    /// Jacobian position (CSC order) -> position in `values` (`M` by rows).
    jac_to_row: Vec<usize>,
    diag: Vec<usize>,
    /// The Schur complement, column-major, and its LU permutation.
    schur: Vec<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: MemBuffer,
    /// work: the kept part of a solve, and its eliminated part by state
    kept_work: Vec<f64>,
    work: Vec<f64>,
}

impl CondensedLu {
    /// Plan the condensation of `I - c J` for the pattern of `J`; `None` if
    /// fewer than half of the states would be eliminated (a general sparse
    /// LU is then the better choice).
    pub(crate) fn plan(pattern: &SparsityPattern) -> Option<Self> {
        let n = pattern.n;
        // rows of M (J's pattern plus the diagonal), sorted
        let mut rows: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (r, c, _) in pattern.iter() {
            rows[r].push(c);
        }
        for (i, row) in rows.iter_mut().enumerate() {
            row.push(i);
            row.sort_unstable();
            row.dedup();
        }
        let kept_mask = choose_kept(&rows);
        let kept_states: Vec<usize> = (0..n).filter(|&i| kept_mask[i]).collect();
        if 2 * kept_states.len() > n {
            return None;
        }
        let m = kept_states.len();
        let mut kept_pos = vec![usize::MAX; n];
        for (a, &i) in kept_states.iter().enumerate() {
            kept_pos[i] = a;
        }
        let mut row_ptr = vec![0];
        for row in &rows {
            row_ptr.push(row_ptr.last().expect("starts at 0") + row.len());
        }
        let value_at = |i: usize, e: usize| row_ptr[i] + e;
        let components = strongly_connected(&rows, &kept_mask);
        let mut block_of = vec![(usize::MAX, 0); n];
        let mut solve_entries: Vec<SolveEntry> = Vec::new();
        let mut blocks: Vec<Block> = Vec::with_capacity(components.len());
        for states in components {
            let b = blocks.len();
            for (l, &i) in states.iter().enumerate() {
                block_of[i] = (b, l);
            }
            // Y's columns for these rows: their own kept columns and those of
            // the earlier blocks they depend on
            let mut y_cols: Vec<usize> = Vec::new();
            for &i in &states {
                for &j in &rows[i] {
                    if kept_mask[j] {
                        y_cols.push(kept_pos[j]);
                    } else if block_of[j].0 != b {
                        y_cols.extend_from_slice(&blocks[block_of[j].0].y_cols);
                    }
                }
            }
            y_cols.sort_unstable();
            y_cols.dedup();
            let local = |a: usize| y_cols.binary_search(&a).expect("collected above");
            let mut maps = Vec::new();
            let block_rows = states
                .iter()
                .map(|&i| {
                    let mut row = EliminatedRow {
                        state: i,
                        own: Vec::new(),
                        kept: Vec::new(),
                        earlier: Vec::new(),
                        solve: 0..0,
                    };
                    for (e, &j) in rows[i].iter().enumerate() {
                        let value = value_at(i, e);
                        if kept_mask[j] {
                            row.kept.push((value, local(kept_pos[j])));
                        } else if block_of[j].0 == b {
                            row.own.push((value, block_of[j].1));
                        } else {
                            let (block, r) = block_of[j];
                            row.earlier.push(EarlierEntry {
                                value,
                                block,
                                row: r,
                                map: maps.len(),
                            });
                            maps.extend(blocks[block].y_cols.iter().map(|&a| local(a)));
                        }
                    }
                    let start = solve_entries.len();
                    solve_entries.extend(
                        rows[i]
                            .iter()
                            .enumerate()
                            .filter(|&(_, &j)| !kept_mask[j] && block_of[j].0 != b)
                            .map(|(e, &j)| SolveEntry::new(value_at(i, e), j)),
                    );
                    row.solve = start..solve_entries.len();
                    row
                })
                .collect();
            let s = states.len();
            blocks.push(Block {
                rows: block_rows,
                maps,
                lu: vec![0.0; s * s],
                perm: vec![0; s],
                y: vec![0.0; s * y_cols.len()],
                y_cols,
            });
        }
        let kept = kept_states
            .iter()
            .enumerate()
            .map(|(a, &i)| {
                let mut row = KeptRow {
                    state: i,
                    kept: Vec::new(),
                    eliminated: Vec::new(),
                    solve: 0..0,
                };
                let start = solve_entries.len();
                for (e, &j) in rows[i].iter().enumerate() {
                    if kept_mask[j] {
                        row.kept.push((value_at(i, e), kept_pos[j] * m + a));
                    } else {
                        let (block, r) = block_of[j];
                        row.eliminated.push((value_at(i, e), block, r));
                        solve_entries.push(SolveEntry::new(value_at(i, e), j));
                    }
                }
                row.solve = start..solve_entries.len();
                row
            })
            .collect();
        let position = |r: usize, c: usize| {
            value_at(
                r,
                rows[r]
                    .binary_search(&c)
                    .expect("M's pattern holds J's and the diagonal"),
            )
        };
        let jac_to_row = pattern.iter().map(|(r, c, _)| position(r, c)).collect();
        let diag = (0..n).map(|i| position(i, i)).collect();
        let req =
            dense_factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default()).or(
                dense_solve::solve_in_place_scratch::<usize, f64>(m, 1, Par::Seq),
            );
        Some(Self {
            n,
            kept,
            blocks,
            values: vec![0.0; row_ptr[n]],
            solve_entries,
            jac_to_row,
            diag,
            schur: vec![0.0; m * m],
            perm: vec![0; m],
            perm_inv: vec![0; m],
            mem: MemBuffer::new(req),
            kept_work: vec![0.0; m],
            work: vec![0.0; n],
        })
    }

    /// Number of kept states (the size of the dense Schur complement).
    pub(crate) fn kept_states(&self) -> usize {
        self.kept.len()
    }

    /// Factor `M = I - c J`, with `jac` the Jacobian values in pattern order.
    pub(crate) fn factor(&mut self, c: f64, jac: &[f64]) -> Result<(), FactorError> {
        self.values.fill(0.0);
        for (&k, &v) in self.jac_to_row.iter().zip(jac) {
            self.values[k] = -c * v;
        }
        for &k in &self.diag {
            self.values[k] += 1.0;
        }
        let values = &self.values;
        // Y block by block: Y_b = M_bb^-1 (M_bR - sum_{b' < b} M_bb' Y_b')
        for b in 0..self.blocks.len() {
            let (done, rest) = self.blocks.split_at_mut(b);
            let block = &mut rest[0];
            let s = block.rows.len();
            let w = block.y_cols.len();
            block.y.fill(0.0);
            block.lu.fill(0.0);
            for (l, row) in block.rows.iter().enumerate() {
                for &(k, col) in &row.own {
                    block.lu[l * s + col] = values[k];
                }
                let y_row = &mut block.y[l * w..(l + 1) * w];
                for &(k, col) in &row.kept {
                    y_row[col] += values[k];
                }
                for e in &row.earlier {
                    let other = &done[e.block];
                    let ow = other.y_cols.len();
                    let v = values[e.value];
                    let map = &block.maps[e.map..e.map + ow];
                    for (&col, &y) in map.iter().zip(&other.y[e.row * ow..(e.row + 1) * ow]) {
                        y_row[col] -= v * y;
                    }
                }
            }
            small_lu(&mut block.lu, &mut block.perm, s)?;
            small_solve_rows(&block.lu, &block.perm, s, &mut block.y, w);
        }
        // S = M_RR - M_RE Y, column-major
        let m = self.kept.len();
        self.schur.fill(0.0);
        for (a, row) in self.kept.iter().enumerate() {
            for &(k, at) in &row.kept {
                self.schur[at] += values[k];
            }
            for &(k, b, r) in &row.eliminated {
                let block = &self.blocks[b];
                let w = block.y_cols.len();
                let v = values[k];
                for (&col, &y) in block.y_cols.iter().zip(&block.y[r * w..(r + 1) * w]) {
                    self.schur[col * m + a] -= v * y;
                }
            }
        }
        let stack = MemStack::new(&mut self.mem);
        dense_factor::lu_in_place(
            MatMut::from_column_major_slice_mut(&mut self.schur, m, m),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        if (0..m).any(|i| {
            let d = self.schur[i * m + i];
            d == 0.0 || !d.is_finite()
        }) {
            return Err(FactorError);
        }
        Ok(())
    }

    /// Solve `M x = rhs` in place with the last factorisation.
    pub(crate) fn solve(&mut self, rhs: &mut [f64]) {
        debug_assert_eq!(rhs.len(), self.n);
        let (values, y, entries) = (&self.values, &mut self.work, &self.solve_entries);
        // y_E = M_EE^-1 b_E, block by block
        for block in &self.blocks {
            let s = block.rows.len();
            let mut local = [0.0; MAX_BLOCK];
            for (l, row) in block.rows.iter().enumerate() {
                local[l] = rhs[row.state] - sparse_dot(values, y, &entries[row.solve.clone()]);
            }
            small_solve_rows(&block.lu, &block.perm, s, &mut local[..s], 1);
            for (l, row) in block.rows.iter().enumerate() {
                y[row.state] = local[l];
            }
        }
        // x_R = S^-1 (b_R - M_RE y)
        let m = self.kept.len();
        for (a, row) in self.kept.iter().enumerate() {
            self.kept_work[a] = rhs[row.state] - sparse_dot(values, y, &entries[row.solve.clone()]);
        }
        let stack = MemStack::new(&mut self.mem);
        let lu = MatRef::from_column_major_slice(&self.schur, m, m);
        let perm = faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, m);
        dense_solve::solve_in_place(
            lu,
            lu,
            perm,
            MatMut::from_column_major_slice_mut(&mut self.kept_work, m, 1),
            Par::Seq,
            stack,
        );
        // x_E = y - Y x_R
        for block in &self.blocks {
            let w = block.y_cols.len();
            for (l, row) in block.rows.iter().enumerate() {
                let dot = gather_dot(&block.y[l * w..(l + 1) * w], &block.y_cols, &self.kept_work);
                rhs[row.state] = y[row.state] - dot;
            }
        }
        for (a, row) in self.kept.iter().enumerate() {
            rhs[row.state] = self.kept_work[a];
        }
    }
}

/// An off-block entry of `M` read by the solve: its value position and its
/// column's state, as `u32`s (half the memory traffic of `usize`s).
#[derive(Clone, Copy)]
struct SolveEntry {
    value: u32,
    state: u32,
}

impl SolveEntry {
    fn new(value: usize, state: usize) -> Self {
        let narrow = |v: usize| u32::try_from(v).expect("Newton matrix beyond 4e9 entries");
        Self {
            value: narrow(value),
            state: narrow(state),
        }
    }
}

/// `sum values[e.value] * x[e.state]` over `entries`, with four partial sums
/// (one running sum is a chain of dependent additions).
#[inline]
fn sparse_dot(values: &[f64], x: &[f64], entries: &[SolveEntry]) -> f64 {
    let mut acc = [0.0; 4];
    let chunks = entries.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for (a, e) in acc.iter_mut().zip(c) {
            *a += values[e.value as usize] * x[e.state as usize];
        }
    }
    for (a, e) in acc.iter_mut().zip(rest) {
        *a += values[e.value as usize] * x[e.state as usize];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `sum row[k] * x[cols[k]]`, with four partial sums.
#[inline]
fn gather_dot(row: &[f64], cols: &[usize], x: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (row_chunks, col_chunks) = (row.chunks_exact(4), cols.chunks_exact(4));
    let (row_rest, col_rest) = (row_chunks.remainder(), col_chunks.remainder());
    for (r, c) in row_chunks.zip(col_chunks) {
        for k in 0..4 {
            acc[k] += r[k] * x[c[k]];
        }
    }
    for (a, (r, &c)) in acc.iter_mut().zip(row_rest.iter().zip(col_rest)) {
        *a += r * x[c];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// Kept states: break every strongly connected component of the eliminated
/// graph larger than [`MAX_BLOCK`] by keeping its best-linked state.
fn choose_kept(rows: &[Vec<usize>]) -> Vec<bool> {
    let n = rows.len();
    let mut kept = vec![false; n];
    loop {
        let big: Vec<Vec<usize>> = strongly_connected(rows, &kept)
            .into_iter()
            .filter(|c| c.len() > MAX_BLOCK)
            .collect();
        if big.is_empty() {
            return kept;
        }
        let mut component_of = vec![usize::MAX; n];
        for (k, c) in big.iter().enumerate() {
            for &i in c {
                component_of[i] = k;
            }
        }
        // links inside the component, both directions
        let mut links = vec![0usize; n];
        for (i, row) in rows.iter().enumerate() {
            for &j in row {
                if i != j && component_of[i] != usize::MAX && component_of[i] == component_of[j] {
                    links[i] += 1;
                    links[j] += 1;
                }
            }
        }
        for c in &big {
            let best = *c
                .iter()
                .max_by_key(|&&i| (links[i], std::cmp::Reverse(i)))
                .expect("a big component is not empty");
            kept[best] = true;
        }
    }
}

/// Strongly connected components of the graph `i -> j` for `j` in
/// `rows[i]`, over the states not `excluded`, in an order where each
/// component depends only on earlier ones (Tarjan's order, iterative).
fn strongly_connected(rows: &[Vec<usize>], excluded: &[bool]) -> Vec<Vec<usize>> {
    let n = rows.len();
    const UNSEEN: usize = usize::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut stack = Vec::new();
    let mut components = Vec::new();
    let mut next = 0;
    for root in 0..n {
        if excluded[root] || index[root] != UNSEEN {
            continue;
        }
        // (state, next edge to look at)
        let mut calls = vec![(root, 0usize)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut edge)) = calls.last_mut() {
            if let Some(&w) = rows[v].get(*edge) {
                *edge += 1;
                if excluded[w] {
                    continue;
                }
                if index[w] == UNSEEN {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    calls.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            } else {
                calls.pop();
                if let Some(&(parent, _)) = calls.last() {
                    low[parent] = low[parent].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut component = Vec::new();
                    loop {
                        let w = stack.pop().expect("v is on the stack");
                        on_stack[w] = false;
                        component.push(w);
                        if w == v {
                            break;
                        }
                    }
                    component.sort_unstable();
                    components.push(component);
                }
            }
        }
    }
    components
}

/// LU with partial pivoting of a small row-major `s x s` matrix in place.
fn small_lu(a: &mut [f64], perm: &mut [usize], s: usize) -> Result<(), FactorError> {
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..s {
        let p = (k..s)
            .max_by(|&x, &y| a[x * s + k].abs().total_cmp(&a[y * s + k].abs()))
            .expect("k < s");
        let pivot = a[p * s + k];
        if pivot == 0.0 || !pivot.is_finite() {
            return Err(FactorError);
        }
        if p != k {
            for j in 0..s {
                a.swap(k * s + j, p * s + j);
            }
            perm.swap(k, p);
        }
        for i in k + 1..s {
            let f = a[i * s + k] / pivot;
            a[i * s + k] = f;
            for j in k + 1..s {
                a[i * s + j] -= f * a[k * s + j];
            }
        }
    }
    Ok(())
}

/// Solve `A X = B` in place for the `s x w` row-major `B`, with `A`'s LU
/// from [`small_lu`].
fn small_solve_rows(lu: &[f64], perm: &[usize], s: usize, b: &mut [f64], w: usize) {
    if s == 1 {
        // a block of one state
        b.iter_mut().for_each(|v| *v /= lu[0]);
        return;
    }
    let mut permuted = [0.0; MAX_BLOCK];
    for col in 0..w {
        for (i, &p) in perm.iter().enumerate() {
            permuted[i] = b[p * w + col];
        }
        for i in 0..s {
            for j in 0..i {
                permuted[i] -= lu[i * s + j] * permuted[j];
            }
        }
        for i in (0..s).rev() {
            for j in i + 1..s {
                permuted[i] -= lu[i * s + j] * permuted[j];
            }
            permuted[i] /= lu[i * s + i];
        }
        for (i, v) in permuted[..s].iter().enumerate() {
            b[i * w + col] = *v;
        }
    }
}
