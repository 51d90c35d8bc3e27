//! Scheduling of the nodes reachable from a set of outputs into a
//! straight-line program. Hash-consing already merged equal subexpressions,
//! so each shared node becomes one instruction; constants and inputs are
//! inlined as operands; temporaries get scratch slots, reused once their last
//! reader has run (linear-scan allocation over the fixed schedule).

use crate::expr::{Binary, ExprId, Graph, Node, Unary};

/// Where an instruction reads a value from.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Operand {
    /// A temporary computed earlier, in scratch slot `slot`.
    Temp {
        instr: u32,
        slot: u32,
    },
    Const(f64),
    Input {
        arg: u16,
        index: u32,
    },
}

/// An operation over operands.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Op {
    Unary(Unary, Operand),
    Binary(Binary, Operand, Operand),
    Powi(Operand, i32),
    Select(Operand, Operand, Operand),
}

/// One step of the program: compute a temporary, or copy a value to an output.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Step {
    /// Instruction number `instr` (its position among computations) writes
    /// scratch slot `slot`.
    Compute {
        instr: u32,
        slot: u32,
        op: Op,
    },
    Store {
        out: u32,
        value: Operand,
    },
}

/// A straight-line program computing `outputs` from input slices.
#[derive(Clone, Debug)]
pub struct Program {
    pub(crate) steps: Vec<Step>,
    n_outputs: usize,
    n_ops: usize,
    scratch_len: usize,
    /// Minimum length of each input slice, by argument number.
    input_lens: Vec<usize>,
    /// For each instruction number, the index of the last step that reads it.
    pub(crate) last_use: Vec<usize>,
    /// The group of each output, or empty: outputs of one group are kept
    /// in one repeated component ([`crate::repeat`]), for the parts of a
    /// program that share no node but belong together (a law's block).
    pub(crate) groups: Vec<u32>,
}

impl Program {
    /// Schedules the nodes reachable from `outputs` depth first, output by
    /// output. Output `i` is written to `out[i]` right after its value is
    /// computed.
    pub fn compile(g: &Graph, outputs: &[ExprId]) -> Program {
        let top = outputs.iter().map(|e| e.index() + 1).max().unwrap_or(0);
        let mut reachable = vec![false; top];
        let mut stack: Vec<ExprId> = outputs.to_vec();
        while let Some(e) = stack.pop() {
            if !std::mem::replace(&mut reachable[e.index()], true) {
                stack.extend(g.node(e).children());
            }
        }
        // Outputs reading each node, in output order.
        let mut stores_of: Vec<Vec<u32>> = vec![Vec::new(); top];
        for (i, e) in outputs.iter().enumerate() {
            stores_of[e.index()].push(i as u32);
        }

        let mut input_lens = Vec::new();
        let mut operand_of: Vec<Option<Operand>> = vec![None; top];
        let mut steps = Vec::new();
        // Leaves first: they become operands; outputs equal to a leaf are stored at the start.
        for i in (0..top).filter(|&i| reachable[i]) {
            let e = ExprId::from_index(i);
            let operand = match *g.node(e) {
                Node::Const(v) => Operand::Const(v),
                Node::Input { arg, index } => {
                    let arg_us = arg as usize;
                    if input_lens.len() <= arg_us {
                        input_lens.resize(arg_us + 1, 0);
                    }
                    input_lens[arg_us] = input_lens[arg_us].max(index as usize + 1);
                    Operand::Input { arg, index }
                }
                _ => continue,
            };
            operand_of[i] = Some(operand);
            for &out in &stores_of[i] {
                steps.push(Step::Store {
                    out,
                    value: operand,
                });
            }
        }
        let mut n_instr = 0u32;
        for i in depth_first_order(g, outputs) {
            if operand_of[i].is_some() {
                continue;
            }
            let arg =
                |c: ExprId| operand_of[c.index()].expect("children are scheduled before parents");
            let op = match *g.node(ExprId::from_index(i)) {
                Node::Unary(u, a) => Op::Unary(u, arg(a)),
                Node::Binary(b, x, y) => Op::Binary(b, arg(x), arg(y)),
                Node::Powi(a, n) => Op::Powi(arg(a), n),
                Node::Select { cond, a, b } => Op::Select(arg(cond), arg(a), arg(b)),
                Node::Const(_) | Node::Input { .. } => unreachable!("leaves were handled above"),
            };
            // Slots are assigned by `allocate_slots`; until then slot = instr.
            let value = Operand::Temp {
                instr: n_instr,
                slot: n_instr,
            };
            steps.push(Step::Compute {
                instr: n_instr,
                slot: n_instr,
                op,
            });
            operand_of[i] = Some(value);
            for &out in &stores_of[i] {
                steps.push(Step::Store { out, value });
            }
            n_instr += 1;
        }
        let mut program = Program {
            steps,
            n_outputs: outputs.len(),
            n_ops: n_instr as usize,
            scratch_len: 0,
            input_lens,
            last_use: Vec::new(),
            groups: Vec::new(),
        };
        program.allocate_slots();
        program
    }

    /// The program with output `i` in group `groups[i]` (see `groups`).
    pub fn with_groups(mut self, groups: Vec<u32>) -> Program {
        assert_eq!(groups.len(), self.n_outputs, "one group per output");
        self.groups = groups;
        self
    }

    /// The group of each output, or empty.
    pub fn groups(&self) -> &[u32] {
        &self.groups
    }

    /// Linear-scan reuse of scratch slots: a slot is free again after the
    /// last step reading its value. Freed slots are reused most recent first
    /// (deterministic).
    fn allocate_slots(&mut self) {
        let last_use = last_uses(&self.steps, self.n_ops);
        let mut slot_of = vec![0u32; self.n_ops];
        let mut free: Vec<u32> = Vec::new();
        let mut n_slots = 0u32;
        for pos in 0..self.steps.len() {
            let relabel = |o: &mut Operand| {
                if let Operand::Temp { instr, slot } = o {
                    *slot = slot_of[*instr as usize];
                }
            };
            match &mut self.steps[pos] {
                Step::Compute { instr, slot, op } => {
                    op_operands_mut(op).for_each(relabel);
                    // Operands read for the last time here free their slots first,
                    // so the result may overwrite one of them.
                    let mut dying: Vec<u32> = Vec::new();
                    for o in op_operands(op) {
                        if let Operand::Temp { instr: j, slot: s } = o {
                            if last_use[j as usize] == pos && !dying.contains(&s) {
                                dying.push(s);
                            }
                        }
                    }
                    free.extend(dying.iter().rev());
                    let s = free.pop().unwrap_or_else(|| {
                        n_slots += 1;
                        n_slots - 1
                    });
                    *slot = s;
                    slot_of[*instr as usize] = s;
                    if last_use[*instr as usize] == pos {
                        // Never read: free at once.
                        free.push(s);
                    }
                }
                Step::Store { value, .. } => {
                    relabel(value);
                    if let Operand::Temp { instr, slot } = *value {
                        if last_use[instr as usize] == pos {
                            free.push(slot);
                        }
                    }
                }
            }
        }
        self.scratch_len = n_slots as usize;
        self.last_use = last_use;
    }

    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// Arithmetic operations per evaluation (one per instruction).
    pub fn n_ops(&self) -> usize {
        self.n_ops
    }

    /// Scratch slots the evaluator and the emitted code need.
    pub fn scratch_len(&self) -> usize {
        self.scratch_len
    }

    /// Minimum length of each input slice, indexed by argument number
    /// (arguments the program never reads have length 0).
    pub fn input_lens(&self) -> &[usize] {
        &self.input_lens
    }

    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// The program cut down to the steps `keep` (indices, in order), for
    /// code emitted around kernels. Instruction numbers and scratch slots
    /// stay: leaving steps out only shortens live ranges.
    pub fn restricted(&self, keep: &[usize]) -> Program {
        let steps: Vec<Step> = keep.iter().map(|&s| self.steps[s]).collect();
        let n_ops = steps
            .iter()
            .filter(|s| matches!(s, Step::Compute { .. }))
            .count();
        let last_use = last_uses(&steps, self.last_use.len());
        Program {
            steps,
            n_outputs: self.n_outputs,
            n_ops,
            scratch_len: self.scratch_len,
            input_lens: self.input_lens.clone(),
            last_use,
            groups: self.groups.clone(),
        }
    }
}

/// For each instruction number below `n_instr`, the index of the last step
/// that computes or reads it (0 for instructions not in `steps`).
fn last_uses(steps: &[Step], n_instr: usize) -> Vec<usize> {
    let mut last_use = vec![0usize; n_instr];
    for (pos, step) in steps.iter().enumerate() {
        if let Step::Compute { instr, .. } = *step {
            last_use[instr as usize] = pos;
        }
        for operand in step_operands(step) {
            if let Operand::Temp { instr, .. } = operand {
                last_use[instr as usize] = pos;
            }
        }
    }
    last_use
}

/// Node indices in depth-first post-order from the outputs, in output order:
/// each value is computed just before its first reader needs it, which
/// keeps live ranges (registers, scratch) short.
fn depth_first_order(g: &Graph, outputs: &[ExprId]) -> Vec<usize> {
    let top = outputs.iter().map(|e| e.index() + 1).max().unwrap_or(0);
    let mut visited = vec![false; top];
    let mut order = Vec::new();
    let mut stack: Vec<(ExprId, bool)> = Vec::new();
    for &root in outputs {
        stack.push((root, false));
        while let Some((e, children_done)) = stack.pop() {
            if children_done {
                order.push(e.index());
                continue;
            }
            if std::mem::replace(&mut visited[e.index()], true) {
                continue;
            }
            stack.push((e, true));
            // Pushed in reverse, so the first operand is scheduled first.
            let children: Vec<ExprId> = g.node(e).children().collect();
            stack.extend(children.into_iter().rev().map(|c| (c, false)));
        }
    }
    order
}

/// Operands read by a step.
pub(crate) fn step_operands(step: &Step) -> impl Iterator<Item = Operand> + '_ {
    let (op, store) = match step {
        Step::Compute { op, .. } => (Some(op), None),
        Step::Store { value, .. } => (None, Some(*value)),
    };
    op.into_iter().flat_map(op_operands).chain(store)
}

pub(crate) fn op_operands(op: &Op) -> impl Iterator<Item = Operand> {
    let (list, n) = match *op {
        Op::Unary(_, a) | Op::Powi(a, _) => ([a, a, a], 1),
        Op::Binary(_, a, b) => ([a, b, b], 2),
        Op::Select(c, a, b) => ([c, a, b], 3),
    };
    list.into_iter().take(n)
}

fn op_operands_mut(op: &mut Op) -> impl Iterator<Item = &mut Operand> {
    let v: Vec<&mut Operand> = match op {
        Op::Unary(_, a) | Op::Powi(a, _) => vec![a],
        Op::Binary(_, a, b) => vec![a, b],
        Op::Select(c, a, b) => vec![c, a, b],
    };
    v.into_iter()
}

/// Number of nodes the outputs would have written out as trees (no sharing
/// at all): the size before common-subexpression elimination. A float,
/// because it grows exponentially with depth.
pub fn tree_node_count(g: &Graph, outputs: &[ExprId]) -> f64 {
    let top = outputs.iter().map(|e| e.index() + 1).max().unwrap_or(0);
    let mut size = vec![0.0f64; top];
    for i in 0..top {
        size[i] = 1.0
            + g.node(ExprId::from_index(i))
                .children()
                .map(|c| size[c.index()])
                .sum::<f64>();
    }
    outputs.iter().map(|e| size[e.index()]).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_nodes_are_computed_once_and_slots_reused() {
        let mut g = Graph::new();
        let x = g.input(1, 0);
        let y = g.input(2, 3);
        let s = g.sin(x);
        let a = g.mul(s, y);
        let b = g.add(s, y);
        let c = g.mul(a, b);
        let d = g.cos(c);
        let p = Program::compile(&g, &[d, a, x]);
        // sin, mul, add, mul, cos
        assert_eq!(p.n_ops(), 5);
        assert_eq!(p.n_outputs(), 3);
        assert_eq!(p.input_lens(), &[0, 1, 4]);
        // b overwrites sin's slot (its last reader), c and d reuse a's.
        assert_eq!(p.scratch_len(), 2);
        assert_eq!(tree_node_count(&g, &[c]), 1.0 + (1.0 + 2.0 + 1.0) * 2.0);
    }
}
