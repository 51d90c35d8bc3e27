//! The parameter stage: subexpressions of the run-time parameters alone
//! (`tan(wedge_angle)`, `b * half_centre_distance + 0.14 m`, a preset's
//! `mu0 * 0.25 / 0.30`, a constant Jacobian entry `k / m`) are lifted out
//! of the programs that run on every rhs call into one program that runs
//! when a parameter changes. Geometry written as parameters then costs the
//! hot programs what the same numbers cost as constants: one operand each.

use crate::expr::{ExprId, Graph, Node};

/// Programs with their parameter-only subexpressions lifted out.
#[derive(Clone, Debug)]
pub struct Hoisted {
    /// The lifted subexpressions: the rewritten programs read derived value
    /// `k` as input `(arg, n_params + k)`.
    pub derived: Vec<ExprId>,
    /// Each program's roots, rewritten.
    pub roots: Vec<Vec<ExprId>>,
}

/// What a node depends on.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Dependence {
    /// Nothing: a constant.
    None,
    /// Parameters only.
    Params,
    /// Some other input (time, state, law outputs...).
    Other,
}

/// What each node of `g` depends on.
fn dependence(g: &Graph, arg: usize, n_params: usize) -> Vec<Dependence> {
    let n = g.len();
    let mut dep = vec![Dependence::None; n];
    for i in 0..n {
        let node = *g.node(ExprId::from_index(i));
        dep[i] = match node {
            Node::Const(_) => Dependence::None,
            Node::Input { arg: a, index } => {
                if a as usize == arg && (index as usize) < n_params {
                    Dependence::Params
                } else {
                    Dependence::Other
                }
            }
            _ => node
                .children()
                .map(|c| dep[c.index()])
                .fold(Dependence::None, |acc, d| match (acc, d) {
                    (Dependence::Other, _) | (_, Dependence::Other) => Dependence::Other,
                    (Dependence::Params, _) | (_, Dependence::Params) => Dependence::Params,
                    _ => Dependence::None,
                }),
        };
    }
    dep
}

/// Whether each node of `g` depends on more than the parameters and
/// constants: the nodes [`hoist`] leaves in the programs.
pub fn varies(g: &Graph, arg: usize, n_params: usize) -> Vec<bool> {
    dependence(g, arg, n_params)
        .into_iter()
        .map(|d| d == Dependence::Other)
        .collect()
}

/// Lifts the largest parameter-only subexpressions of `programs` (lists of
/// roots) out of them. Parameters are the inputs `(arg, i)` with `i <
/// n_params`; a parameter read alone is left in place.
pub fn hoist(g: &mut Graph, arg: usize, n_params: usize, programs: &[&[ExprId]]) -> Hoisted {
    let n = g.len();
    let dep = dependence(g, arg, n_params);
    let is_lifted_kind = |g: &Graph, e: ExprId, dep: &[Dependence]| {
        dep[e.index()] == Dependence::Params && !matches!(g.node(e), Node::Input { .. })
    };

    // Nodes the rewritten programs reach: the roots and, below every node
    // that depends on more than parameters, its operands.
    let mut reached = vec![false; n];
    let mut stack: Vec<ExprId> = programs.iter().flat_map(|r| r.iter().copied()).collect();
    while let Some(e) = stack.pop() {
        if std::mem::replace(&mut reached[e.index()], true) {
            continue;
        }
        if dep[e.index()] == Dependence::Other {
            stack.extend(g.node(e).children());
        }
    }
    let mut map: Vec<Option<ExprId>> = vec![None; n];
    let mut derived = Vec::new();
    for i in 0..n {
        if !reached[i] {
            continue;
        }
        let e = ExprId::from_index(i);
        map[i] = Some(if is_lifted_kind(g, e, &dep) {
            derived.push(e);
            g.input(arg, n_params + derived.len() - 1)
        } else if dep[i] == Dependence::Other {
            let node = g.node(e).map_children(|c| {
                map[c.index()].expect("operands are rewritten before their parents")
            });
            g.rebuild(node)
        } else {
            e
        });
    }
    let roots = programs
        .iter()
        .map(|r| {
            r.iter()
                .map(|e| map[e.index()].expect("roots are reached"))
                .collect()
        })
        .collect();
    Hoisted { derived, roots }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::program::Program;

    const P: usize = 2;

    #[test]
    fn parameter_only_subexpressions_are_lifted_and_values_kept() {
        let mut g = Graph::new();
        let (x, a, b) = (g.input(1, 0), g.input(P, 0), g.input(P, 1));
        // tan(a) * x + (a + b) * x^2 + b: tan(a) and a + b are lifted, `b` stays a leaf.
        let ta = g.tan(a);
        let s = g.add(a, b);
        let x2 = g.mul(x, x);
        let t1 = g.mul(ta, x);
        let t2 = g.mul(s, x2);
        let sum = g.add(t1, t2);
        let root = g.add(sum, b);
        // A root of parameters alone is lifted too.
        let k = g.div(a, b);
        let h = hoist(&mut g, P, 2, &[&[root], &[k]]);
        assert_eq!(h.derived.len(), 3, "tan(a), a + b and a / b");
        let derived = Program::compile(&g, &h.derived);
        let rewritten = Program::compile(&g, &h.roots[0]);
        let constant = Program::compile(&g, &h.roots[1]);
        let params = [0.3, -1.7];
        let mut q = vec![0.0; 3];
        derived.eval(&[&[], &[], &params], &mut q);
        let mut values = params.to_vec();
        values.extend(&q);
        let xv = 0.9;
        let mut out = [0.0];
        rewritten.eval(&[&[], &[xv], &values], &mut out);
        let expected = 0.3f64.tan() * xv + (0.3 - 1.7) * xv * xv - 1.7;
        assert!(
            (out[0] - expected).abs() < 1e-15,
            "{} vs {expected}",
            out[0]
        );
        constant.eval(&[&[], &[], &values], &mut out);
        assert_eq!(out[0], 0.3 / -1.7);
        // The hot program reads parameters and derived values, computes no
        // tangent and no parameter sum any more.
        assert!(rewritten.n_ops() <= 5, "{} operations", rewritten.n_ops());
    }

    #[test]
    fn programs_without_parameters_are_unchanged() {
        let mut g = Graph::new();
        let x = g.input(1, 0);
        let s = g.sin(x);
        let two = g.constant(2.0);
        let r = g.mul(two, s);
        let n = g.len();
        let h = hoist(&mut g, P, 0, &[&[r]]);
        assert!(h.derived.is_empty());
        assert_eq!(h.roots, vec![vec![r]]);
        assert_eq!(g.len(), n, "nothing rebuilt differently");
    }
}
