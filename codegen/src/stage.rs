//! Programs in stages, and the split that makes them. Values that many
//! repeated parts read (a body's kinematics, read by every contact on it)
//! are computed in an earlier stage and read back as input leaves, so that
//! the parts themselves read only leaves, are independent and run as
//! kernels ([`crate::repeat`]): the code of a vehicle's sixteen equal
//! wedges is emitted once.

use std::collections::HashMap;

use crate::expr::{ExprId, Graph};
use crate::program::Program;

/// A computation in stages. Stage k reads the program arguments and, as one
/// more argument after them, the outputs of the stages before it,
/// concatenated; the last stage writes the result, to which `sums` then
/// adds earlier stages' values.
#[derive(Clone, Debug)]
pub struct Staged {
    pub stages: Vec<Program>,
    /// `(output, value)`: after the last stage, `out[output] +=
    /// mid[value]`, in this order (the terms of many-term sums, as a table
    /// instead of code).
    pub sums: Vec<(u32, u32)>,
}

impl Staged {
    /// Operations per evaluation, over all stages and the sums.
    pub fn n_ops(&self) -> usize {
        self.stages.iter().map(Program::n_ops).sum::<usize>() + self.sums.len()
    }

    /// Outputs of the last stage.
    pub fn n_outputs(&self) -> usize {
        self.stages.last().map_or(0, Program::n_outputs)
    }

    /// Length of the buffer of intermediate values: the outputs of every
    /// stage but the last.
    pub fn mid_len(&self) -> usize {
        self.mid_offsets().last().copied().unwrap_or(0)
    }

    /// Where each stage's outputs start in the intermediate buffer, for
    /// every stage but the last, and the buffer's end.
    pub fn mid_offsets(&self) -> Vec<usize> {
        let mut offsets = vec![0];
        for stage in &self.stages[..self.stages.len().saturating_sub(1)] {
            offsets.push(offsets.last().unwrap() + stage.n_outputs());
        }
        offsets
    }

    /// Scratch any one stage needs.
    pub fn scratch_len(&self) -> usize {
        self.stages
            .iter()
            .map(Program::scratch_len)
            .max()
            .unwrap_or(0)
    }

    /// Runs the stages in order with `run(stage, args, out)`, where `args`
    /// are `args` followed by the intermediate values so far and `out` is
    /// the stage's part of `mid` (or `out`, for the last stage), then adds
    /// the `sums`. `mid` must hold [`Staged::mid_len`] values.
    pub fn run_stages(
        &self,
        args: &[&[f64]],
        mid: &mut [f64],
        out: &mut [f64],
        mut run: impl FnMut(usize, &[&[f64]], &mut [f64]),
    ) {
        let offsets = self.mid_offsets();
        let last = self.stages.len().saturating_sub(1);
        for k in 0..self.stages.len() {
            let (done, rest) = mid.split_at_mut(offsets[k]);
            let mut all: Vec<&[f64]> = args.to_vec();
            all.push(done);
            if k == last {
                run(k, &all, out);
            } else {
                run(k, &all, &mut rest[..offsets[k + 1] - offsets[k]]);
            }
        }
        for &(dst, src) in &self.sums {
            out[dst as usize] += mid[src as usize];
        }
    }
}

/// Who reaches a node from the roots of the parts.
#[derive(Copy, Clone, PartialEq)]
enum Owner {
    Nobody,
    Part(u32),
    Shared,
}

/// The parts' roots split at the nodes more than one part reaches. Returns
/// those nodes (the earlier stage's outputs, in the order first met) and
/// each part's roots rebuilt with every such node replaced by element
/// `offset + k` of argument `arg`, so that a part reads only leaves and its
/// own nodes. Nodes for which `invariant` holds (parameter-only values,
/// which `crate::hoist` makes leaves) are never split off.
pub fn split_shared(
    g: &mut Graph,
    parts: &[Vec<ExprId>],
    invariant: &dyn Fn(ExprId) -> bool,
    arg: usize,
    offset: usize,
) -> (Vec<ExprId>, Vec<Vec<ExprId>>) {
    let is_leaf = |g: &Graph, e: ExprId| g.is_leaf(e) || invariant(e);
    let mut owner: HashMap<ExprId, Owner> = HashMap::new();
    for (p, roots) in parts.iter().enumerate() {
        let me = Owner::Part(p as u32);
        let mut stack: Vec<ExprId> = roots.clone();
        while let Some(e) = stack.pop() {
            if is_leaf(g, e) {
                continue;
            }
            let seen = owner.entry(e).or_insert(Owner::Nobody);
            match *seen {
                Owner::Nobody => *seen = me,
                Owner::Part(q) if q != p as u32 => *seen = Owner::Shared,
                _ => continue,
            }
            stack.extend(g.node(e).children());
        }
    }
    // The shared nodes the parts' own nodes read, in the order first met.
    let mut shared: Vec<ExprId> = Vec::new();
    let mut leaf_of: HashMap<ExprId, ExprId> = HashMap::new();
    let mut seen: std::collections::HashSet<ExprId> = std::collections::HashSet::new();
    for roots in parts {
        let mut stack: Vec<ExprId> = roots.iter().rev().copied().collect();
        while let Some(e) = stack.pop() {
            if is_leaf(g, e) || !seen.insert(e) {
                continue;
            }
            if owner[&e] == Owner::Shared {
                leaf_of.insert(e, g.input(arg, offset + shared.len()));
                shared.push(e);
            } else {
                stack.extend(g.node(e).children());
            }
        }
    }
    let rebuilt_parts = parts
        .iter()
        .map(|roots| substitute(g, roots, &leaf_of))
        .collect();
    (shared, rebuilt_parts)
}

/// `roots` rebuilt with every node that `map` holds replaced by its image
/// (the nodes below a replaced one are not visited).
pub fn substitute(g: &mut Graph, roots: &[ExprId], map: &HashMap<ExprId, ExprId>) -> Vec<ExprId> {
    let mut done: HashMap<ExprId, ExprId> = HashMap::new();
    let mut result = Vec::with_capacity(roots.len());
    for &root in roots {
        let mut stack = vec![(root, false)];
        while let Some((e, children_done)) = stack.pop() {
            if done.contains_key(&e) {
                continue;
            }
            if let Some(&image) = map.get(&e) {
                done.insert(e, image);
                continue;
            }
            if g.is_leaf(e) {
                done.insert(e, e);
                continue;
            }
            if !children_done {
                stack.push((e, true));
                stack.extend(g.node(e).children().map(|c| (c, false)));
                continue;
            }
            let node = g.node(e).map_children(|c| done[&c]);
            let new = g.rebuild(node);
            done.insert(e, new);
        }
        result.push(done[&root]);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parts_keep_their_own_nodes_and_read_shared_ones_as_leaves() {
        let mut g = Graph::new();
        let (x, y, p) = (g.input(1, 0), g.input(1, 1), g.input(2, 0));
        // A value both parts read (a body's rotation), one each reads alone.
        let s = g.sin(x);
        let shared = g.mul(s, y);
        let scale = g.mul(p, p);
        let a = g.add(shared, x);
        let a2 = g.mul(a, scale);
        let b = g.cos(shared);
        let b2 = g.mul(b, scale);
        let invariant = |e: ExprId| e == scale;
        let (cut, parts) = split_shared(&mut g, &[vec![a2], vec![b2]], &invariant, 5, 3);
        assert_eq!(cut, vec![shared]);
        let m = g.input(5, 3);
        let a_new = g.add(m, x);
        let a_new = g.mul(a_new, scale);
        let b_new = g.cos(m);
        let b_new = g.mul(b_new, scale);
        assert_eq!(parts, vec![vec![a_new], vec![b_new]]);
        // Evaluated in two stages, the parts give the original values.
        let first = Program::compile(&g, &cut);
        let second = Program::compile(&g, &[a_new, b_new]);
        let whole = Program::compile(&g, &[a2, b2]);
        let args: [&[f64]; 3] = [&[], &[0.7, -1.3], &[2.0]];
        let mut mid = [0.0; 4];
        first.eval(&args, &mut mid[3..]);
        let (mut staged, mut direct) = ([0.0; 2], [0.0; 2]);
        second.eval(&[args[0], args[1], args[2], &[], &[], &mid], &mut staged);
        whole.eval(&args, &mut direct);
        assert_eq!(staged, direct);
    }
}
