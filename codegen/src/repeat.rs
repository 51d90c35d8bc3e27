//! Repeated subsystems of a program. Outputs that share no substantial
//! interior node form independent components; components of the same
//! shape (the same operations wired the same way, only their leaves and
//! output positions differ: the bodies of a vehicle) are emitted once, as
//! a kernel called per instance with index tables, so that the machine code
//! of a system of many equal bodies stays small enough for the instruction
//! cache. The schedule and the interpreter are not changed: a kernel
//! computes exactly the operations of each instance, on the same operands.
//!
//! Cheap nodes (at most `CHEAP_OPS` operations in their cone) do not tie
//! components together by themselves. A cheap node read by every member of a
//! class of equal components (time, a track position common to all bodies)
//! is recomputed by each reader, so its readers stay separate; any other
//! cheap node (a body's rotation entries, read by that body's points only)
//! joins its readers into one component.
//!
//! Kernels evaluate sums and products with their operands in a structural
//! order (see `commuted`), which gives the same f64 values.

use std::collections::HashMap;

use crate::expr::{Binary, Unary};
use crate::program::{op_operands, Op, Operand, Program, Step};

/// Operations in the cone of a node up to which it is cheap enough to be
/// recomputed by each component that reads it.
const CHEAP_OPS: usize = 8;

/// Operations a repeated component needs for a kernel: below, the call and
/// its index tables cost more than the straight-line code they save.
pub const MIN_KERNEL_OPS: usize = 64;

/// A leaf read by one instance of a kernel.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Leaf {
    Input { arg: u16, index: u32 },
    Const(f64),
}

/// A value inside a kernel: the result of its operation k, or its leaf k.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Local {
    Value(u32),
    Leaf(u32),
}

/// An operation of a kernel over its local values.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    Unary(Unary, Local),
    Binary(Binary, Local, Local),
    Powi(Local, i32),
    Select(Local, Local, Local),
}

/// What kind of leaf a kernel's leaf k is: an element of input argument
/// `arg` or a constant, the same for every instance.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
enum LeafKind {
    Input(u16),
    Const,
}

/// The canonical form of a component: equal forms compute the same function
/// of their leaves.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Form {
    ops: Vec<Shape>,
    leaves: Vec<LeafKind>,
    /// Operation whose value each store writes, in output order.
    stored: Vec<u32>,
}

/// One component in canonical form and what is particular to it.
struct Instance {
    form: Form,
    leaves: Vec<Leaf>,
    outputs: Vec<u32>,
}

/// A repeated component, emitted once and called per instance.
#[derive(Clone, Debug)]
pub struct Kernel {
    pub(crate) ops: Vec<Shape>,
    /// Operation whose value each store writes.
    pub(crate) stored: Vec<u32>,
    /// The leaves of each instance, by instance then leaf number.
    pub(crate) leaves: Vec<Vec<Leaf>>,
    /// The output positions of each instance, by instance then store.
    pub(crate) outputs: Vec<Vec<u32>>,
}

impl Kernel {
    /// Operations of one call.
    pub fn n_ops(&self) -> usize {
        self.ops.len()
    }

    pub fn n_instances(&self) -> usize {
        self.outputs.len()
    }

    /// Its operations over local values, in order.
    pub fn ops(&self) -> &[Shape] {
        &self.ops
    }

    /// The operation whose value each of its stores writes.
    pub fn stored(&self) -> &[u32] {
        &self.stored
    }

    /// The leaves of instance `i`, by leaf number (of one kind, input
    /// argument or constant, in every instance).
    pub fn leaves(&self, i: usize) -> &[Leaf] {
        &self.leaves[i]
    }

    /// The output positions of instance `i`, by store.
    pub fn outputs(&self, i: usize) -> &[u32] {
        &self.outputs[i]
    }
}

/// How a program is emitted: kernels for its repeated components, and the
/// steps of everything else as straight-line code.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Indices of the steps not covered by kernels, in program order.
    pub(crate) straight: Vec<usize>,
    pub(crate) kernels: Vec<Kernel>,
}

impl Layout {
    /// Finds the repeated components of `program` with between
    /// [`MIN_KERNEL_OPS`] and `max_kernel_ops` operations.
    pub fn of(program: &Program, max_kernel_ops: usize) -> Layout {
        let ops = instructions(program);
        let cheap = cheap_nodes(&ops);
        // Components joined through nodes that are not cheap.
        let mut sets = UnionFind::new(ops.len());
        for (i, op) in ops.iter().enumerate() {
            for j in temps(op) {
                if !cheap[j] {
                    sets.union(i, j);
                }
            }
        }
        // Outputs of one group in one component, cheap ones included.
        let mut grouped = vec![false; ops.len()];
        let mut first_of_group: HashMap<u32, usize> = HashMap::new();
        for step in program.steps() {
            if let Step::Store {
                out,
                value: Operand::Temp { instr, .. },
            } = *step
            {
                if let Some(&group) = program.groups().get(out as usize) {
                    let instr = instr as usize;
                    grouped[instr] = true;
                    let first = *first_of_group.entry(group).or_insert(instr);
                    sets.union(first, instr);
                }
            }
        }
        let ops = commuted(&ops);
        let fine = components(program, &ops, &cheap, &grouped, &mut sets);
        let class_of = classify(&fine);
        let mut class_size = vec![0usize; class_of.iter().max().map_or(0, |&c| c + 1)];
        for &c in &class_of {
            class_size[c] += 1;
        }
        let component_of: HashMap<usize, usize> = fine
            .iter()
            .enumerate()
            .map(|(k, (root, _))| (*root, k))
            .collect();

        // Fine components reading each cheap node, directly or through
        // cheap readers: readers have higher instruction numbers.
        let mut readers: Vec<Vec<usize>> = vec![Vec::new(); ops.len()];
        for i in (0..ops.len()).rev() {
            let mut mine = std::mem::take(&mut readers[i]);
            mine.sort_unstable();
            mine.dedup();
            for j in temps(&ops[i]).filter(|&j| cheap[j]) {
                if cheap[i] {
                    readers[j].extend_from_slice(&mine);
                } else {
                    readers[j].push(component_of[&sets.find(i)]);
                }
            }
            readers[i] = mine;
        }
        // Join the readers of a cheap node unless they include every member
        // of a class: then it is common to all instances, like time.
        let mut covered = vec![0usize; class_size.len()];
        for (i, mine) in readers.iter().enumerate() {
            if !cheap[i] || mine.len() < 2 {
                continue;
            }
            for &k in mine {
                covered[class_of[k]] += 1;
            }
            let common = mine.iter().any(|&k| {
                let c = class_of[k];
                class_size[c] >= 2 && covered[c] == class_size[c]
            });
            for &k in mine {
                covered[class_of[k]] = 0;
            }
            if !common {
                for &k in &mine[1..] {
                    sets.union(fine[mine[0]].0, fine[k].0);
                }
            }
        }

        let joined = components(program, &ops, &cheap, &grouped, &mut sets);
        // Classes in order of their first member; each form kept once.
        let mut class_of_form: HashMap<Form, usize> = HashMap::new();
        let mut classes: Vec<(Form, Vec<(Vec<Leaf>, Vec<u32>)>)> = Vec::new();
        for (_, instance) in joined {
            let Instance {
                form,
                leaves,
                outputs,
            } = instance;
            let class = match class_of_form.get(&form) {
                Some(&c) => c,
                None => {
                    class_of_form.insert(form.clone(), classes.len());
                    classes.push((form, Vec::new()));
                    classes.len() - 1
                }
            };
            classes[class].1.push((leaves, outputs));
        }
        let mut kernels = Vec::new();
        for (form, instances) in classes {
            let n = form.ops.len();
            if instances.len() < 2 || n < MIN_KERNEL_OPS || n > max_kernel_ops {
                continue;
            }
            let (leaves, outputs) = instances.into_iter().unzip();
            kernels.push(Kernel {
                ops: form.ops,
                stored: form.stored,
                leaves,
                outputs,
            });
        }
        // Kernels are ordered by their first output (components are listed in
        // output order), so the layout does not depend on hashing.
        let straight = straight_steps(program, &ops, &kernels);
        Layout { straight, kernels }
    }

    pub fn kernels(&self) -> &[Kernel] {
        &self.kernels
    }

    /// Operations run inside kernels: each kernel's operations times its calls.
    pub fn kernel_ops_run(&self) -> usize {
        self.kernels
            .iter()
            .map(|k| k.n_ops() * k.n_instances())
            .sum()
    }

    /// The steps of the program not covered by kernels, in program order
    /// (`Program::restricted` makes them a program).
    pub fn straight(&self) -> &[usize] {
        &self.straight
    }

    /// Operations emitted as straight-line code.
    pub fn straight_ops(&self, program: &Program) -> usize {
        self.straight
            .iter()
            .filter(|&&s| matches!(program.steps()[s], Step::Compute { .. }))
            .count()
    }
}

/// The operation of each instruction, by instruction number.
fn instructions(program: &Program) -> Vec<Op> {
    let mut ops = Vec::with_capacity(program.n_ops());
    for step in program.steps() {
        if let Step::Compute { instr, op, .. } = *step {
            debug_assert_eq!(
                instr as usize,
                ops.len(),
                "instructions are numbered in order"
            );
            ops.push(op);
        }
    }
    ops
}

/// The operations with the operands of each sum and product in an order
/// that depends on their structure only, not on node numbers (the graph
/// orders them by node number, which differs between equal bodies whose
/// parameters were created in a different order). Sums and products of
/// f64 are commutative, so the values do not change.
fn commuted(ops: &[Op]) -> Vec<Op> {
    let mut shape_hash: Vec<u64> = Vec::with_capacity(ops.len());
    let mut result = Vec::with_capacity(ops.len());
    let leaf = |o: Operand, shape_hash: &[u64]| -> u64 {
        match o {
            Operand::Temp { instr, .. } => shape_hash[instr as usize],
            Operand::Const(_) => mix(1, 0),
            Operand::Input { arg, .. } => mix(2, arg as u64),
        }
    };
    for op in ops {
        let mut op = *op;
        if let Op::Binary(Binary::Add | Binary::Mul, x, y) = &mut op {
            if leaf(*y, &shape_hash) < leaf(*x, &shape_hash) {
                std::mem::swap(x, y);
            }
        }
        let h = match op {
            Op::Unary(u, a) => mix(mix(3, u as u64), leaf(a, &shape_hash)),
            Op::Binary(b, x, y) => mix(
                mix(mix(4, b as u64), leaf(x, &shape_hash)),
                leaf(y, &shape_hash),
            ),
            Op::Powi(a, n) => mix(mix(5, n as u64), leaf(a, &shape_hash)),
            Op::Select(c, a, b) => [c, a, b]
                .iter()
                .fold(6, |h, &o| mix(h, leaf(o, &shape_hash))),
        };
        shape_hash.push(h);
        result.push(op);
    }
    result
}

/// One step of a structural hash: cheap, which matters over hundreds of
/// thousands of operations, and good enough for ordering operands (the
/// shapes are not chosen to collide).
fn mix(h: u64, v: u64) -> u64 {
    (h.rotate_left(5) ^ v).wrapping_mul(0x517c_c1b7_2722_0a95)
}

/// Instructions an operation reads.
fn temps(op: &Op) -> impl Iterator<Item = usize> {
    op_operands(op).filter_map(|o| match o {
        Operand::Temp { instr, .. } => Some(instr as usize),
        _ => None,
    })
}

/// Whether each instruction has at most `CHEAP_OPS` instructions in its cone
/// (itself included).
fn cheap_nodes(ops: &[Op]) -> Vec<bool> {
    let mut cheap = vec![false; ops.len()];
    let mut cone: Vec<usize> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    for i in 0..ops.len() {
        cone.clear();
        stack.clear();
        stack.push(i);
        while let Some(j) = stack.pop() {
            if cone.contains(&j) {
                continue;
            }
            cone.push(j);
            if cone.len() > CHEAP_OPS {
                break;
            }
            stack.extend(temps(&ops[j]));
        }
        cheap[i] = cone.len() <= CHEAP_OPS;
    }
    cheap
}

/// The components of `sets` that store outputs, each with its root and its
/// canonical form, ordered by their first output. Stores of leaves, and of
/// cheap values outside a group, belong to no component.
fn components(
    program: &Program,
    ops: &[Op],
    cheap: &[bool],
    grouped: &[bool],
    sets: &mut UnionFind,
) -> Vec<(usize, Instance)> {
    let mut stores: HashMap<usize, Vec<(u32, usize)>> = HashMap::new();
    let mut roots = Vec::new();
    for step in program.steps() {
        if let Step::Store {
            out,
            value: Operand::Temp { instr, .. },
        } = *step
        {
            let instr = instr as usize;
            if !cheap[instr] || grouped[instr] {
                let root = sets.find(instr);
                let list = stores.entry(root).or_default();
                if list.is_empty() {
                    roots.push(root);
                }
                list.push((out, instr));
            }
        }
    }
    let mut listed: Vec<(usize, Vec<(u32, usize)>)> = roots
        .into_iter()
        .map(|r| {
            let mut list = stores.remove(&r).expect("every root has stores");
            list.sort_unstable();
            (r, list)
        })
        .collect();
    listed.sort_by_key(|(_, list)| list[0].0);
    let mut local = vec![UNSET; ops.len()];
    listed
        .into_iter()
        .map(|(root, list)| (root, canonical(ops, &list, &mut local)))
        .collect()
}

/// A component in canonical form: its operations in depth-first post-order
/// from its stores (in output order), numbered locally, leaves numbered by
/// first use.
/// `local`'s mark of an instruction not (yet) in the component.
const UNSET: u32 = u32::MAX;

/// `local` maps an instruction to its number in the component, [`UNSET`]
/// outside it (a table over all instructions, reset before returning:
/// components are many and a hash map per component was most of the time).
fn canonical(ops: &[Op], stores: &[(u32, usize)], local: &mut [u32]) -> Instance {
    let mut members: Vec<usize> = Vec::new();
    let mut leaf_number: HashMap<(u16, u32, u64), u32> = HashMap::new();
    let mut form = Form {
        ops: Vec::new(),
        leaves: Vec::new(),
        stored: Vec::new(),
    };
    let mut leaves = Vec::new();
    let mut stack: Vec<(usize, bool)> = Vec::new();
    for &(_, root) in stores {
        stack.push((root, false));
        while let Some((i, children_done)) = stack.pop() {
            if local[i] != UNSET {
                continue;
            }
            if !children_done {
                stack.push((i, true));
                let children: Vec<usize> = temps(&ops[i]).collect();
                stack.extend(children.into_iter().rev().map(|c| (c, false)));
                continue;
            }
            let mut operand = |o: Operand| match o {
                Operand::Temp { instr, .. } => Local::Value(local[instr as usize]),
                Operand::Input { arg, index } => {
                    let next = leaf_number.len() as u32;
                    let k = *leaf_number.entry((arg, index, 0)).or_insert(next);
                    if k == next {
                        form.leaves.push(LeafKind::Input(arg));
                        leaves.push(Leaf::Input { arg, index });
                    }
                    Local::Leaf(k)
                }
                Operand::Const(v) => {
                    let next = leaf_number.len() as u32;
                    let k = *leaf_number
                        .entry((u16::MAX, 0, v.to_bits()))
                        .or_insert(next);
                    if k == next {
                        form.leaves.push(LeafKind::Const);
                        leaves.push(Leaf::Const(v));
                    }
                    Local::Leaf(k)
                }
            };
            let shape = match ops[i] {
                Op::Unary(u, a) => Shape::Unary(u, operand(a)),
                Op::Binary(b, x, y) => {
                    let x = operand(x);
                    Shape::Binary(b, x, operand(y))
                }
                Op::Powi(a, n) => Shape::Powi(operand(a), n),
                Op::Select(c, a, b) => {
                    let c = operand(c);
                    let a = operand(a);
                    Shape::Select(c, a, operand(b))
                }
            };
            local[i] = form.ops.len() as u32;
            members.push(i);
            form.ops.push(shape);
        }
        form.stored.push(local[root]);
    }
    for i in members {
        local[i] = UNSET;
    }
    Instance {
        form,
        leaves,
        outputs: stores.iter().map(|&(out, _)| out).collect(),
    }
}

/// The class of each component: components of equal form share a class.
fn classify(components: &[(usize, Instance)]) -> Vec<usize> {
    let mut class_of_form: HashMap<&Form, usize> = HashMap::new();
    components
        .iter()
        .map(|(_, c)| {
            let next = class_of_form.len();
            *class_of_form.entry(&c.form).or_insert(next)
        })
        .collect()
}

/// Steps left to straight-line code: the stores kernels do not make and
/// the computations they read.
fn straight_steps(program: &Program, ops: &[Op], kernels: &[Kernel]) -> Vec<usize> {
    let mut in_kernel = vec![false; program.n_outputs()];
    for out in kernels.iter().flat_map(|k| k.outputs.iter().flatten()) {
        in_kernel[*out as usize] = true;
    }
    let mut needed = vec![false; ops.len()];
    let mut stack = Vec::new();
    for step in program.steps() {
        if let Step::Store {
            out,
            value: Operand::Temp { instr, .. },
        } = *step
        {
            if !in_kernel[out as usize] {
                stack.push(instr as usize);
            }
        }
    }
    while let Some(i) = stack.pop() {
        if !std::mem::replace(&mut needed[i], true) {
            stack.extend(temps(&ops[i]));
        }
    }
    (0..program.steps().len())
        .filter(|&s| match program.steps()[s] {
            Step::Compute { instr, .. } => needed[instr as usize],
            Step::Store { out, .. } => !in_kernel[out as usize],
        })
        .collect()
}

/// Disjoint sets of instructions (path halving, union by size).
struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::Graph;

    /// Two laws' blocks: many cheap products of leaves, nothing shared.
    fn two_blocks(g: &mut Graph) -> Vec<crate::expr::ExprId> {
        let mut outputs = Vec::new();
        for law in 0..2 {
            for k in 0..40 {
                let d = g.input(4, 100 * law + k);
                let m = g.input(5, 100 * law + k);
                let e = g.mul(d, m);
                outputs.push(g.add(e, m));
            }
        }
        outputs
    }

    #[test]
    fn grouped_cheap_outputs_form_one_kernel_per_group() {
        let mut g = Graph::new();
        let outputs = two_blocks(&mut g);
        let program = Program::compile(&g, &outputs);
        assert!(Layout::of(&program, 2000).kernels().is_empty());
        let groups = (0..80).map(|i| i / 40).collect();
        let grouped = program.with_groups(groups);
        let layout = Layout::of(&grouped, 2000);
        assert_eq!(layout.kernels().len(), 1);
        let kernel = &layout.kernels()[0];
        assert_eq!((kernel.n_instances(), kernel.n_ops()), (2, 80));
        assert_eq!(kernel.outputs(1)[0], 40);
        assert_eq!(layout.straight_ops(&grouped), 0);
    }
}
