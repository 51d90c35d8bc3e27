//! The multibody compiler: from the flat [`ir::Model`] to straight-line
//! programs for the right-hand side, its sparse Jacobian, the inputs of the
//! runtime force laws, the initial state and the named outputs.
//!
//! # Formulation
//! Every body with a free joint has 12 states: the c.g. position in the
//! reference frame (x, y, z), three Cardan angles in the joint's order, the
//! c.g. velocity in the reference frame and the angular velocity in body axes
//! (Newton-Euler: the mass matrix is constant and block-diagonal, so the
//! equations are explicit). A spinning body (wheelset) carries the
//! perturbation of its spin angle and spin rate from the nominal rate, so its
//! states stay small. A body on a revolute or prismatic joint has 2 states,
//! its joint coordinate and speed; trees of such joints follow Kane's
//! equations with a configuration-dependent mass matrix (see `tree`).
//! Friction deformations of contact points follow as states of their own.
//!
//! Kinematics are symbolic; constitutive laws (contact with friction, the
//! wheel/rail contact) are runtime functions. The compiler builds:
//!
//! * `law_inputs(t, y, p) -> u`: each law's local inputs (penetration,
//!   sliding velocity, relative pose...) followed by its parameters;
//! * the runtime evaluates every law: outputs `w` and partials `d = dw/du`
//!   (kinematic inputs only);
//! * `rhs(t, y, p, w) -> dy/dt`;
//! * `jacobian(t, y, p, w, d) -> values` in CSC order, by the chain rule
//!   `df/dy + df/dw * d * du/dy`, all symbolic except the law partials.
//!
//! Program arguments are always, in order: `t` (length 1), `y`, `p`, `w`, `d`,
//! and for the Jacobian's later stages `m`, the earlier stages' values;
//! `p` holds the parameters and then the values derived from them alone
//! (`derived_params`, see `crate::hoist`).

mod elements;
mod kinematics;
mod tree;
mod vec3;

use crate::expr::{ExprId, Graph};
use crate::ir::{self, Expr, Joint, Model};
use crate::program::Program;
use crate::stage::Staged;
use std::collections::{BTreeMap, HashMap};

pub use kinematics::rotation_order_name;

/// Program argument numbers (see the module doc).
pub const ARG_T: usize = 0;
pub const ARG_Y: usize = 1;
pub const ARG_P: usize = 2;
pub const ARG_W: usize = 3;
pub const ARG_D: usize = 4;
/// The values of a staged program's earlier stages ([`Staged`]).
pub const ARG_M: usize = 5;
/// The net force and moment components as variables while the Jacobian is
/// derived; no program reads them.
const ARG_NET: usize = 6;
pub const ARG_NAMES: [&str; 6] = ["t", "y", "p", "w", "d", "m"];

pub use model_core::laws::{LawCall, LawKind};

/// A compiled model: programs plus the layout facts the runtime needs.
#[derive(Clone, Debug)]
pub struct CompiledModel {
    pub name: String,
    pub doc: String,
    pub params: Vec<ir::Param>,
    pub state_names: Vec<String>,
    /// Degrees of freedom (6 per free body, 1 per revolute or prismatic joint).
    pub dof: usize,
    pub laws: Vec<LawCall>,
    pub n_law_inputs: usize,
    pub n_law_outputs: usize,
    pub n_law_partials: usize,
    pub law_inputs: Program,
    pub rhs: Program,
    /// Jacobian values in the CSC order of `pattern`, in four stages: the
    /// values several parts' blocks read, what each part's factors compute
    /// alone, the parts' blocks, the terms outside the parts; then the
    /// blocks added to their entries (a part: a law, or an element's share
    /// of its bodies' net wrench).
    pub jacobian: Staged,
    /// `(row, col)` of every structurally nonzero Jacobian entry, sorted by
    /// column then row (CSC order).
    pub pattern: Vec<(usize, usize)>,
    pub initial_state: Program,
    /// The free bodies (those with states), in declaration order.
    pub free_bodies: Vec<String>,
    /// Of each free body: mass, then Ixx, Iyy, Izz about its c.g. in body
    /// axes (the kinetic energy of a mode's shape, for linear analysis).
    pub body_inertias: Program,
    pub output_names: Vec<String>,
    pub output_units: Vec<String>,
    pub outputs: Program,
    /// The values derived from the parameters alone (`crate::hoist`), from
    /// the parameters: every other program reads its `p` as the parameters
    /// followed by these ([`CompiledModel::parameter_values`]).
    pub derived_params: Program,
    /// Node count of the expression graph before scheduling.
    pub graph_nodes: usize,
}

impl CompiledModel {
    /// The `p` argument of the programs: `params` (declaration order, SI)
    /// followed by the values derived from them.
    pub fn parameter_values(&self, params: &[f64]) -> Vec<f64> {
        let mut values = params.to_vec();
        let mut derived = vec![0.0; self.derived_params.n_outputs()];
        self.derived_params
            .eval(&[&[0.0], &[], params, &[], &[]], &mut derived);
        values.extend(derived);
        values
    }
}

/// A model error found while compiling (the DSL reports spanned errors
/// before; these are the ones only the mechanics can see).
#[derive(Clone, Debug, PartialEq)]
pub struct CompileError(pub String);

impl std::fmt::Display for CompileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CompileError {}

/// Symbols shared by the whole compilation.
pub(crate) struct Ctx<'m> {
    pub g: Graph,
    pub model: &'m Model,
    pub time: ExprId,
}

impl<'m> Ctx<'m> {
    pub fn y(&mut self, i: usize) -> ExprId {
        self.g.input(ARG_Y, i)
    }

    /// An IR expression as a graph node (parameters, time; coordinates and
    /// element forces are resolved by the caller through `refs`).
    pub fn expr(&mut self, e: &Expr) -> ExprId {
        self.expr_with(e, &mut |_, _| None)
    }

    pub fn expr_with(
        &mut self,
        e: &Expr,
        refs: &mut dyn FnMut(&mut Graph, &Expr) -> Option<ExprId>,
    ) -> ExprId {
        if let Some(r) = refs(&mut self.g, e) {
            return r;
        }
        match e {
            Expr::Const(v) => self.g.constant(*v),
            Expr::Param(i) => self.g.input(ARG_P, *i),
            Expr::Time => self.time,
            Expr::Neg(a) => {
                let a = self.expr_with(a, refs);
                self.g.neg(a)
            }
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b) => {
                let (x, y) = (self.expr_with(a, refs), self.expr_with(b, refs));
                match e {
                    Expr::Add(..) => self.g.add(x, y),
                    Expr::Sub(..) => self.g.sub(x, y),
                    Expr::Mul(..) => self.g.mul(x, y),
                    Expr::Div(..) => self.g.div(x, y),
                    _ => match self.g.as_const(y) {
                        Some(n) if n.fract() == 0.0 && n.abs() < 64.0 => self.g.powi(x, n as i32),
                        _ => self.g.powf(x, y),
                    },
                }
            }
            Expr::Call(f, args) => {
                let a: Vec<ExprId> = args.iter().map(|a| self.expr_with(a, refs)).collect();
                use ir::Func::*;
                match f {
                    Sin => self.g.sin(a[0]),
                    Cos => self.g.cos(a[0]),
                    Tan => self.g.tan(a[0]),
                    Sqrt => self.g.sqrt(a[0]),
                    Exp => self.g.exp(a[0]),
                    Ln => self.g.ln(a[0]),
                    Abs => self.g.abs(a[0]),
                    Atan2 => self.g.atan2(a[0], a[1]),
                    Min => self.g.min(a[0], a[1]),
                    Max => self.g.max(a[0], a[1]),
                }
            }
            // Without a resolver these have no meaning: the DSL only allows
            // them in outputs, which pass one.
            Expr::Coord(..)
            | Expr::ElementForce(..)
            | Expr::ContactSlip(..)
            | Expr::LawField(..) => self.g.constant(f64::NAN),
        }
    }

    pub fn expr3(&mut self, e: &[Expr; 3]) -> [ExprId; 3] {
        [self.expr(&e[0]), self.expr(&e[1]), self.expr(&e[2])]
    }

    /// Total time derivative of an expression of time and parameters only
    /// (prescribed motions).
    pub fn dt(&mut self, e: ExprId) -> ExprId {
        crate::diff::derivative(&mut self.g, e, self.time)
    }
}

/// Compile a model to programs. Errors are those only the mechanics can see
/// (e.g. a generic law whose name the layout does not know).
pub fn compile(model: &Model) -> Result<CompiledModel, CompileError> {
    let mut g = Graph::new();
    let time = g.input(ARG_T, 0);
    let mut cx = Ctx { g, model, time };

    let mut layout = kinematics::StateLayout::new(model);
    let bodies = kinematics::body_kinematics(&mut cx, &layout)?;
    let mut forces = elements::Forces::new(&mut cx, &mut layout, &bodies)?;

    // Equations of motion.
    let n = layout.n_states;
    let zero = cx.g.constant(0.0);
    let mut f = vec![zero; n];
    kinematics::equations_of_motion(&mut cx, &layout, &bodies, &forces, &mut f);
    for (state, w) in &forces.state_rates {
        f[*state] = *w;
    }

    // Jacobian by the chain rule, in stages (see `Staged`): the values
    // several parts read, what each part's factors compute alone, each
    // part's block from those factors, so that equal parts have equal
    // blocks and run as one kernel, then the sums. A part is a law (its
    // block df/dw d du/dy) or an element's share of its bodies' net
    // forces and moments (its block df/dq dq_e/dy, q the net wrench).
    let y_leaves: Vec<ExprId> = (0..n).map(|i| cx.y(i)).collect();
    let w_leaves: Vec<ExprId> = (0..forces.n_w).map(|k| cx.g.input(ARG_W, k)).collect();
    // The net wrench components as variables: df/dy at fixed net wrench,
    // and df/dq.
    let mut q_of: HashMap<(usize, usize), usize> = HashMap::new();
    let mut to_q: HashMap<ExprId, ExprId> = HashMap::new();
    let mut from_q: HashMap<ExprId, ExprId> = HashMap::new();
    let mut q_leaves = Vec::new();
    for (bi, (force, moment)) in forces.force.iter().zip(&forces.moment).enumerate() {
        for (k, &net) in force.iter().chain(moment).enumerate() {
            if cx.g.is_leaf(net) || to_q.contains_key(&net) {
                continue;
            }
            let q = cx.g.input(ARG_NET, q_leaves.len());
            q_of.insert((bi, k), q_leaves.len());
            q_leaves.push(q);
            to_q.insert(net, q);
            from_q.insert(q, net);
        }
    }
    let f_q = crate::stage::substitute(&mut cx.g, &f, &to_q);
    // Both back in terms of the net wrench, each in one pass.
    let at_net = |g: &mut Graph, list: Vec<(usize, usize, ExprId)>| {
        let exprs: Vec<ExprId> = list.iter().map(|&(_, _, e)| e).collect();
        let back = crate::stage::substitute(g, &exprs, &from_q);
        list.into_iter()
            .zip(back)
            .map(|((i, j, _), e)| (i, j, e))
            .collect::<Vec<_>>()
    };
    let mut entries: BTreeMap<(usize, usize), Vec<ExprId>> = BTreeMap::new();
    let dfdy = crate::diff::jacobian(&mut cx.g, &f_q, &y_leaves);
    for (i, j, e) in at_net(&mut cx.g, dfdy) {
        entries.entry((i, j)).or_default().push(e);
    }
    let mut dfdq_by_q: Vec<Vec<(usize, ExprId)>> = vec![Vec::new(); q_leaves.len()];
    let dfdq = crate::diff::jacobian(&mut cx.g, &f_q, &q_leaves);
    for (i, q, e) in at_net(&mut cx.g, dfdq) {
        dfdq_by_q[q].push((i, e));
    }
    // Each element's share of each net component, and its derivative.
    let mut share: BTreeMap<usize, BTreeMap<usize, Vec<ExprId>>> = BTreeMap::new();
    for &(el, body, force, moment) in &forces.contributions {
        for (k, &c) in force.iter().chain(&moment).enumerate() {
            if let Some(&q) = q_of.get(&(body, k)) {
                if !cx.g.is_zero(c) {
                    share.entry(el).or_default().entry(q).or_default().push(c);
                }
            }
        }
    }
    let mut element_dq: Vec<Vec<(usize, Vec<(usize, ExprId)>)>> = Vec::new();
    for shares in share.values() {
        let qs: Vec<usize> = shares.keys().copied().collect();
        let sums: Vec<ExprId> = shares.values().map(|terms| cx.g.sum(terms)).collect();
        let mut by_q: Vec<Vec<(usize, ExprId)>> = vec![Vec::new(); qs.len()];
        for (r, j, e) in crate::diff::jacobian(&mut cx.g, &sums, &y_leaves) {
            by_q[r].push((j, e));
        }
        element_dq.push(qs.into_iter().zip(by_q).collect());
    }
    // Parameter inputs of the laws do not depend on y: they drop out here.
    let u_all = forces.u.clone();
    let mut du_by_input: Vec<Vec<(usize, ExprId)>> = vec![Vec::new(); u_all.len()];
    for (l, j, e) in crate::diff::jacobian(&mut cx.g, &u_all, &y_leaves) {
        du_by_input[l].push((j, e));
    }
    let mut dfdw_by_output: Vec<Vec<(usize, ExprId)>> = vec![Vec::new(); forces.n_w];
    for (i, k, e) in crate::diff::jacobian(&mut cx.g, &f, &w_leaves) {
        dfdw_by_output[k].push((i, e));
    }
    // The factors of each part's block, split at the values several parts
    // read (their bodies' kinematics, stage 0) from what each part
    // computes alone (stage 1).
    let mut part_factors: Vec<Vec<ExprId>> = Vec::new();
    let unique = |mut mine: Vec<ExprId>, g: &Graph| {
        mine.retain(|&e| !g.is_leaf(e));
        let mut seen = std::collections::HashSet::new();
        mine.retain(|e| seen.insert(*e));
        mine
    };
    for law in &forces.laws {
        let du = (0..law.n_kinematic).flat_map(|l| &du_by_input[law.u_offset + l]);
        let dfdw = (0..law.n_outputs).flat_map(|k| &dfdw_by_output[law.w_offset + k]);
        let mine: Vec<ExprId> = du.chain(dfdw).map(|&(_, e)| e).collect();
        part_factors.push(unique(mine, &cx.g));
    }
    for dq in &element_dq {
        let mut mine = Vec::new();
        for (q, dcs) in dq {
            mine.extend(dcs.iter().map(|&(_, e)| e));
            mine.extend(dfdq_by_q[*q].iter().map(|&(_, e)| e));
        }
        part_factors.push(unique(mine, &cx.g));
    }
    let varies = crate::hoist::varies(&cx.g, ARG_P, model.params.len());
    let invariant = |e: ExprId| !varies[e.index()];
    let (shared, own) = crate::stage::split_shared(&mut cx.g, &part_factors, &invariant, ARG_M, 0);
    let mut own_values: Vec<ExprId> = Vec::new();
    let mut own_leaf: HashMap<ExprId, ExprId> = HashMap::new();
    let mut factor_leaf: Vec<HashMap<ExprId, ExprId>> = Vec::with_capacity(part_factors.len());
    // A part's own factors are one group: its pieces need not share a node.
    let mut own_groups: Vec<u32> = Vec::new();
    for (part, (originals, rebuilt)) in part_factors.iter().zip(own).enumerate() {
        let mut map = HashMap::new();
        for (&e, r) in originals.iter().zip(rebuilt) {
            let leaf = if cx.g.is_leaf(r) {
                r
            } else {
                *own_leaf.entry(r).or_insert_with(|| {
                    own_values.push(r);
                    own_groups.push(part as u32);
                    cx.g.input(ARG_M, shared.len() + own_values.len() - 1)
                })
            };
            map.insert(e, leaf);
        }
        factor_leaf.push(map);
    }
    let factor = |part: usize, e: ExprId| factor_leaf[part].get(&e).copied().unwrap_or(e);
    // Stage 2: each part's block, by runs of its columns, each run one
    // group: a kernel per run keeps kernels under the emitters' size.
    let mut part_blocks: Vec<((usize, usize), ExprId, (usize, usize))> = Vec::new();
    let mut push_block =
        |block: BTreeMap<(usize, usize), Vec<ExprId>>, part: usize, g: &mut Graph| {
            let mut columns: Vec<usize> = block.keys().map(|&(_, j)| j).collect();
            columns.sort_unstable();
            columns.dedup();
            for ((i, j), terms) in block {
                let e = g.sum(&terms);
                let run = columns.binary_search(&j).expect("a block column") / BLOCK_COLUMNS;
                part_blocks.push(((i, j), e, (part, run)));
            }
        };
    for (n_law, law) in forces.laws.iter().enumerate() {
        // dw_k/dy_j = sum_l d_kl du_l/dy_j
        let mut dw_dy: Vec<BTreeMap<usize, Vec<ExprId>>> = vec![BTreeMap::new(); law.n_outputs];
        for (k, row) in dw_dy.iter_mut().enumerate() {
            for l in 0..law.n_kinematic {
                let dkl = cx.g.input(ARG_D, law.d_offset + k * law.n_kinematic + l);
                for &(j, e) in &du_by_input[law.u_offset + l] {
                    let term = cx.g.mul(dkl, factor(n_law, e));
                    row.entry(j).or_default().push(term);
                }
            }
        }
        let mut block: BTreeMap<(usize, usize), Vec<ExprId>> = BTreeMap::new();
        for (k, row) in dw_dy.into_iter().enumerate() {
            let row: Vec<(usize, ExprId)> =
                row.into_iter().map(|(j, t)| (j, cx.g.sum(&t))).collect();
            for &(i, dfdw) in &dfdw_by_output[law.w_offset + k] {
                let dfdw = factor(n_law, dfdw);
                for &(j, dwdy) in &row {
                    let term = cx.g.mul(dfdw, dwdy);
                    block.entry((i, j)).or_default().push(term);
                }
            }
        }
        push_block(block, n_law, &mut cx.g);
    }
    for (n_element, dq) in element_dq.iter().enumerate() {
        let part = forces.laws.len() + n_element;
        let mut block: BTreeMap<(usize, usize), Vec<ExprId>> = BTreeMap::new();
        for (q, dcs) in dq {
            for &(i, dfdq) in &dfdq_by_q[*q] {
                let dfdq = factor(part, dfdq);
                for &(j, dc) in dcs {
                    let term = cx.g.mul(dfdq, factor(part, dc));
                    block.entry((i, j)).or_default().push(term);
                }
            }
        }
        push_block(block, part, &mut cx.g);
    }
    // The blocks' values are added to their entries after the last stage,
    // in part order, from a table (`Staged::sums`): data, not code.
    let n_factors = shared.len() + own_values.len();
    let mut block_values = Vec::new();
    let mut block_groups = Vec::new();
    let mut group_of: HashMap<(usize, usize), u32> = HashMap::new();
    let mut block_terms: HashMap<(usize, usize), Vec<u32>> = HashMap::new();
    for (ij, e, run) in part_blocks {
        block_values.push(e);
        let next = group_of.len() as u32;
        block_groups.push(*group_of.entry(run).or_insert(next));
        let src = (n_factors + block_values.len() - 1) as u32;
        block_terms.entry(ij).or_default().push(src);
        entries.entry(ij).or_default();
    }
    // CSC order: by column, then row.
    let mut csc: Vec<((usize, usize), ExprId)> = Vec::with_capacity(entries.len());
    for ((i, j), terms) in entries {
        let e = cx.g.sum(&terms);
        csc.push(((i, j), e));
    }
    csc.sort_by_key(|((i, j), _)| (*j, *i));
    let pattern: Vec<(usize, usize)> = csc.iter().map(|(ij, _)| *ij).collect();
    let jac_exprs: Vec<ExprId> = csc.iter().map(|(_, e)| *e).collect();
    let mut sums = Vec::new();
    for (dst, ij) in pattern.iter().enumerate() {
        for &src in block_terms.get(ij).into_iter().flatten() {
            sums.push((dst as u32, src));
        }
    }

    let y0 = kinematics::initial_state(&mut cx, &layout);
    let mut free_bodies = Vec::new();
    let mut inertias = Vec::new();
    for b in model.bodies.iter().filter(|b| is_free(&b.joint)) {
        free_bodies.push(b.name.clone());
        inertias.push(cx.expr(&b.mass));
        for k in 0..3 {
            inertias.push(cx.expr(&b.inertia[k]));
        }
    }
    let (output_names, output_units, out_exprs) =
        elements::outputs(&mut cx, &layout, &bodies, &mut forces);

    // Parameter-only subexpressions run once per parameter change.
    let hoisted = crate::hoist::hoist(
        &mut cx.g,
        ARG_P,
        model.params.len(),
        &[
            &u_all,
            &f,
            &shared,
            &own_values,
            &block_values,
            &jac_exprs,
            &y0,
            &out_exprs,
            &inertias,
        ],
    );
    let [u_all, f, shared, own_values, block_values, jac_exprs, y0, out_exprs, inertias]: [Vec<
        ExprId,
    >;
        9] = hoisted.roots.try_into().expect("nine programs");

    let graph_nodes = cx.g.len();
    let g = &cx.g;
    Ok(CompiledModel {
        name: model.name.clone(),
        doc: model.doc.clone(),
        params: model.params.clone(),
        state_names: layout.names.clone(),
        dof: layout.dof,
        laws: forces.laws.clone(),
        n_law_inputs: u_all.len(),
        n_law_outputs: forces.n_w,
        n_law_partials: forces.n_d,
        law_inputs: Program::compile(g, &u_all),
        rhs: Program::compile(g, &f),
        jacobian: Staged {
            stages: vec![
                Program::compile(g, &shared),
                Program::compile(g, &own_values).with_groups(own_groups),
                Program::compile(g, &block_values).with_groups(block_groups),
                Program::compile(g, &jac_exprs),
            ],
            sums,
        },
        pattern,
        initial_state: Program::compile(g, &y0),
        free_bodies,
        body_inertias: Program::compile(g, &inertias),
        output_names,
        output_units,
        outputs: Program::compile(g, &out_exprs),
        derived_params: Program::compile(g, &hoisted.derived),
        graph_nodes,
    })
}

/// Columns of a part's Jacobian block computed by one kernel call: a
/// contact's block (about 26 columns, 2 200 operations) in four calls.
const BLOCK_COLUMNS: usize = 8;

/// Is the body's joint free (does it carry states)?
pub(crate) fn is_free(j: &Joint) -> bool {
    matches!(j, Joint::Free { .. })
}
