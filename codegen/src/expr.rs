//! Hash-consed expression graph: every distinct node exists once, so common
//! subexpressions are shared from the moment they are built. Constructors
//! simplify locally (constant folding, neutral and absorbing elements, double
//! negation, like terms) so that structural zeros vanish before
//! differentiation and emission. The rewrites keep values wherever the
//! operands are finite (up to rounding where like terms are collected);
//! they do assume finiteness: `x * 0`, `x - x` and `0 / x` become 0 and
//! `x / x` becomes 1 even where x is infinite, NaN or zero.

use std::collections::HashMap;

/// Index of a node in its [`Graph`]. Children always have smaller ids than
/// their parents, so increasing id order is a valid evaluation order.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(u32);

impl ExprId {
    /// Position of the node in the arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    pub(crate) fn from_index(i: usize) -> Self {
        ExprId(u32::try_from(i).expect("expression graph exceeds 2^32 nodes"))
    }
}

/// Operations of one operand.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unary {
    Neg,
    Sqrt,
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Abs,
    /// -1, 0 or 1 (NaN stays NaN); see [`sign`].
    Sign,
}

/// Operations of two operands. `Atan2(y, x)` keeps the order of `f64::atan2`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Binary {
    Add,
    Sub,
    Mul,
    Div,
    Powf,
    Atan2,
    Min,
    Max,
}

/// One node of the graph.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Node {
    Const(f64),
    /// Element `index` of input slice `arg` of the generated function.
    Input {
        arg: u16,
        index: u32,
    },
    Unary(Unary, ExprId),
    Binary(Binary, ExprId, ExprId),
    Powi(ExprId, i32),
    /// `if cond > 0 { a } else { b }`.
    Select {
        cond: ExprId,
        a: ExprId,
        b: ExprId,
    },
}

impl Node {
    /// The node's operands, in order.
    pub fn children(&self) -> impl Iterator<Item = ExprId> {
        let (list, n): ([ExprId; 3], usize) = match *self {
            Node::Const(_) | Node::Input { .. } => ([ExprId(0); 3], 0),
            Node::Unary(_, a) | Node::Powi(a, _) => ([a, a, a], 1),
            Node::Binary(_, a, b) => ([a, b, b], 2),
            Node::Select { cond, a, b } => ([cond, a, b], 3),
        };
        list.into_iter().take(n)
    }

    /// The node with each operand `c` replaced by `f(c)`.
    pub fn map_children(self, f: impl Fn(ExprId) -> ExprId) -> Node {
        match self {
            Node::Const(_) | Node::Input { .. } => self,
            Node::Unary(op, a) => Node::Unary(op, f(a)),
            Node::Binary(op, a, b) => Node::Binary(op, f(a), f(b)),
            Node::Powi(a, n) => Node::Powi(f(a), n),
            Node::Select { cond, a, b } => Node::Select {
                cond: f(cond),
                a: f(a),
                b: f(b),
            },
        }
    }
}

/// The sign function of the engine: 1 for x > 0, -1 for x < 0, x itself for
/// zero and NaN (so sign(0) = 0, which piecewise laws expect, unlike
/// `f64::signum`).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x
    }
}

/// Value of a unary operation; the evaluator and constant folding share it
/// so that folding gives exactly what evaluation would.
#[inline]
pub fn apply_unary(op: Unary, x: f64) -> f64 {
    match op {
        Unary::Neg => -x,
        Unary::Sqrt => x.sqrt(),
        Unary::Sin => x.sin(),
        Unary::Cos => x.cos(),
        Unary::Tan => x.tan(),
        Unary::Exp => x.exp(),
        Unary::Ln => x.ln(),
        Unary::Abs => x.abs(),
        Unary::Sign => sign(x),
    }
}

/// Value of a binary operation (shared by evaluator and constant folding).
#[inline]
pub fn apply_binary(op: Binary, a: f64, b: f64) -> f64 {
    match op {
        Binary::Add => a + b,
        Binary::Sub => a - b,
        Binary::Mul => a * b,
        Binary::Div => a / b,
        Binary::Powf => a.powf(b),
        Binary::Atan2 => a.atan2(b),
        Binary::Min => a.min(b),
        Binary::Max => a.max(b),
    }
}

/// Value of a select.
#[inline]
pub fn apply_select(cond: f64, a: f64, b: f64) -> f64 {
    if cond > 0.0 {
        a
    } else {
        b
    }
}

/// Hashable identity of a node (constants by their bit pattern).
type Key = (u8, u64, u64, u64);

fn key(node: &Node) -> Key {
    let id = |e: ExprId| e.0 as u64;
    match *node {
        Node::Const(v) => (0, v.to_bits(), 0, 0),
        Node::Input { arg, index } => (1, arg as u64, index as u64, 0),
        Node::Unary(op, a) => (2, op as u64, id(a), 0),
        Node::Binary(op, a, b) => (3, op as u64, id(a), id(b)),
        Node::Powi(a, n) => (4, id(a), n as u32 as u64, 0),
        Node::Select { cond, a, b } => (5, id(cond), id(a), id(b)),
    }
}

/// Arena of hash-consed nodes.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    lookup: HashMap<Key, ExprId>,
    /// Memo of derivatives, (node, variable) -> derivative; see `diff`.
    pub(crate) derivatives: HashMap<(ExprId, ExprId), ExprId>,
}

impl Graph {
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn node(&self, e: ExprId) -> &Node {
        &self.nodes[e.index()]
    }

    pub fn as_const(&self, e: ExprId) -> Option<f64> {
        match self.nodes[e.index()] {
            Node::Const(v) => Some(v),
            _ => None,
        }
    }

    pub fn is_zero(&self, e: ExprId) -> bool {
        self.as_const(e) == Some(0.0)
    }

    /// Whether `e` is a constant or an input (has no operands).
    pub fn is_leaf(&self, e: ExprId) -> bool {
        self.node(e).children().next().is_none()
    }

    /// Adds `node` unless an identical node exists (hash-consing).
    fn intern(&mut self, node: Node) -> ExprId {
        let k = key(&node);
        if let Some(&e) = self.lookup.get(&k) {
            return e;
        }
        let id = u32::try_from(self.nodes.len()).expect("expression graph exceeds 2^32 nodes");
        let e = ExprId(id);
        self.nodes.push(node);
        self.lookup.insert(k, e);
        e
    }

    pub fn constant(&mut self, v: f64) -> ExprId {
        self.intern(Node::Const(v))
    }

    /// A leaf: element `index` of input slice number `arg` of the generated
    /// function. The engine gives args no meaning.
    pub fn input(&mut self, arg: usize, index: usize) -> ExprId {
        let arg = u16::try_from(arg).expect("input argument number exceeds u16");
        let index = u32::try_from(index).expect("input index exceeds u32");
        self.intern(Node::Input { arg, index })
    }

    /// Commutative operands in canonical order: constants first, then by id.
    fn ordered(&self, a: ExprId, b: ExprId) -> (ExprId, ExprId) {
        let rank = |e: ExprId| (self.as_const(e).is_none(), e);
        if rank(a) <= rank(b) {
            (a, b)
        } else {
            (b, a)
        }
    }

    /// `e` as coefficient * base: c*x -> (c, x), -x -> (-1, x), x -> (1, x).
    fn split_coefficient(&self, e: ExprId) -> (f64, ExprId) {
        match *self.node(e) {
            Node::Binary(Binary::Mul, a, b) => match self.as_const(a) {
                Some(c) => (c, b),
                None => (1.0, e),
            },
            Node::Unary(Unary::Neg, x) => (-1.0, x),
            _ => (1.0, e),
        }
    }

    /// c * base, without creating 1*x or -1*x.
    fn scaled(&mut self, c: f64, base: ExprId) -> ExprId {
        let c = self.constant(c);
        self.mul(c, base)
    }

    fn unary(&mut self, op: Unary, a: ExprId) -> ExprId {
        if let Some(x) = self.as_const(a) {
            return self.constant(apply_unary(op, x));
        }
        self.intern(Node::Unary(op, a))
    }

    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let (a, b) = self.ordered(a, b);
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(0.0), None) => return b,
            _ => {}
        }
        // c1 + (c2 + x) -> (c1 + c2) + x
        if let (Some(c1), Node::Binary(Binary::Add, l, r)) = (self.as_const(a), *self.node(b)) {
            if let Some(c2) = self.as_const(l) {
                let c = self.constant(c1 + c2);
                return self.add(c, r);
            }
        }
        // a + (-b) -> a - b
        if let Node::Unary(Unary::Neg, nb) = *self.node(b) {
            return self.sub(a, nb);
        }
        if let Node::Unary(Unary::Neg, na) = *self.node(a) {
            return self.sub(b, na);
        }
        // like terms: c1*x + c2*x -> (c1 + c2)*x
        let (ca, xa) = self.split_coefficient(a);
        let (cb, xb) = self.split_coefficient(b);
        if xa == xb {
            return self.scaled(ca + cb, xa);
        }
        self.intern(Node::Binary(Binary::Add, a, b))
    }

    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x - y),
            (_, Some(0.0)) => return a,
            (Some(0.0), _) => return self.neg(b),
            _ => {}
        }
        // a - (-b) -> a + b
        if let Node::Unary(Unary::Neg, nb) = *self.node(b) {
            return self.add(a, nb);
        }
        // (-a) - b -> -(a + b)
        if let Node::Unary(Unary::Neg, na) = *self.node(a) {
            let s = self.add(na, b);
            return self.neg(s);
        }
        // like terms: c1*x - c2*x -> (c1 - c2)*x, in particular x - x -> 0
        let (ca, xa) = self.split_coefficient(a);
        let (cb, xb) = self.split_coefficient(b);
        if xa == xb {
            return self.scaled(ca - cb, xa);
        }
        self.intern(Node::Binary(Binary::Sub, a, b))
    }

    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let (a, b) = self.ordered(a, b);
        if let Some(x) = self.as_const(a) {
            if let Some(y) = self.as_const(b) {
                return self.constant(x * y);
            }
            if x == 0.0 {
                return a;
            }
            if x == 1.0 {
                return b;
            }
            if x == -1.0 {
                return self.neg(b);
            }
            match *self.node(b) {
                // c1 * (c2 * x) -> (c1 c2) * x
                Node::Binary(Binary::Mul, l, r) => {
                    if let Some(c2) = self.as_const(l) {
                        let c = self.constant(x * c2);
                        return self.mul(c, r);
                    }
                }
                // c * (-x) -> (-c) * x
                Node::Unary(Unary::Neg, nb) => {
                    let c = self.constant(-x);
                    return self.mul(c, nb);
                }
                _ => {}
            }
        }
        // negations move outwards: (-a) b -> -(a b), (-a)(-b) -> a b
        match (*self.node(a), *self.node(b)) {
            (Node::Unary(Unary::Neg, na), Node::Unary(Unary::Neg, nb)) => return self.mul(na, nb),
            (Node::Unary(Unary::Neg, na), _) => {
                let p = self.mul(na, b);
                return self.neg(p);
            }
            (_, Node::Unary(Unary::Neg, nb)) => {
                let p = self.mul(a, nb);
                return self.neg(p);
            }
            _ => {}
        }
        if a == b {
            return self.powi(a, 2);
        }
        self.intern(Node::Binary(Binary::Mul, a, b))
    }

    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x / y),
            (Some(0.0), _) => return a,
            (_, Some(1.0)) => return a,
            (_, Some(-1.0)) => return self.neg(a),
            _ => {}
        }
        if a == b {
            return self.constant(1.0);
        }
        self.intern(Node::Binary(Binary::Div, a, b))
    }

    pub fn neg(&mut self, a: ExprId) -> ExprId {
        match *self.node(a) {
            Node::Const(x) => self.constant(-x),
            Node::Unary(Unary::Neg, x) => x,
            // -(x - y) -> y - x (exact: IEEE rounding is symmetric)
            Node::Binary(Binary::Sub, x, y) => self.sub(y, x),
            // -(c x) -> (-c) x
            Node::Binary(Binary::Mul, l, r) if self.as_const(l).is_some() => {
                let c = self.constant(-self.as_const(l).unwrap_or_default());
                self.mul(c, r)
            }
            _ => self.intern(Node::Unary(Unary::Neg, a)),
        }
    }

    pub fn powi(&mut self, a: ExprId, n: i32) -> ExprId {
        if let Some(x) = self.as_const(a) {
            return self.constant(x.powi(n));
        }
        match n {
            0 => self.constant(1.0),
            1 => a,
            _ => self.intern(Node::Powi(a, n)),
        }
    }

    pub fn powf(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x.powf(y)),
            (_, Some(0.0)) => return self.constant(1.0),
            (_, Some(1.0)) => return a,
            _ => {}
        }
        self.intern(Node::Binary(Binary::Powf, a, b))
    }

    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        self.unary(Unary::Sqrt, a)
    }

    pub fn sin(&mut self, a: ExprId) -> ExprId {
        // sin(-x) = -sin(x) exactly (libm sin is odd)
        if let Node::Unary(Unary::Neg, x) = *self.node(a) {
            let s = self.sin(x);
            return self.neg(s);
        }
        self.unary(Unary::Sin, a)
    }

    pub fn cos(&mut self, a: ExprId) -> ExprId {
        if let Node::Unary(Unary::Neg, x) = *self.node(a) {
            return self.cos(x);
        }
        self.unary(Unary::Cos, a)
    }

    pub fn tan(&mut self, a: ExprId) -> ExprId {
        self.unary(Unary::Tan, a)
    }

    pub fn exp(&mut self, a: ExprId) -> ExprId {
        self.unary(Unary::Exp, a)
    }

    pub fn ln(&mut self, a: ExprId) -> ExprId {
        self.unary(Unary::Ln, a)
    }

    pub fn abs(&mut self, a: ExprId) -> ExprId {
        match *self.node(a) {
            Node::Unary(Unary::Neg, x) => self.abs(x),
            Node::Unary(Unary::Abs, _) => a,
            _ => self.unary(Unary::Abs, a),
        }
    }

    pub fn sign(&mut self, a: ExprId) -> ExprId {
        match *self.node(a) {
            Node::Unary(Unary::Sign, _) => a,
            _ => self.unary(Unary::Sign, a),
        }
    }

    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        if let (Some(a), Some(b)) = (self.as_const(y), self.as_const(x)) {
            return self.constant(a.atan2(b));
        }
        self.intern(Node::Binary(Binary::Atan2, y, x))
    }

    fn min_max(&mut self, op: Binary, a: ExprId, b: ExprId) -> ExprId {
        let (a, b) = self.ordered(a, b);
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(apply_binary(op, x, y));
        }
        if a == b {
            return a;
        }
        self.intern(Node::Binary(op, a, b))
    }

    pub fn min(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.min_max(Binary::Min, a, b)
    }

    pub fn max(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.min_max(Binary::Max, a, b)
    }

    /// `if cond > 0 { a } else { b }`.
    pub fn select(&mut self, cond: ExprId, a: ExprId, b: ExprId) -> ExprId {
        if let Some(c) = self.as_const(cond) {
            return if c > 0.0 { a } else { b };
        }
        if a == b {
            return a;
        }
        self.intern(Node::Select { cond, a, b })
    }

    /// `node` built again through the simplifying constructors (its
    /// operands may have been replaced since it was first built).
    pub fn rebuild(&mut self, node: Node) -> ExprId {
        match node {
            Node::Const(v) => self.constant(v),
            Node::Input { arg, index } => self.input(arg as usize, index as usize),
            Node::Unary(op, a) => match op {
                Unary::Neg => self.neg(a),
                Unary::Sqrt => self.sqrt(a),
                Unary::Sin => self.sin(a),
                Unary::Cos => self.cos(a),
                Unary::Tan => self.tan(a),
                Unary::Exp => self.exp(a),
                Unary::Ln => self.ln(a),
                Unary::Abs => self.abs(a),
                Unary::Sign => self.sign(a),
            },
            Node::Binary(op, a, b) => match op {
                Binary::Add => self.add(a, b),
                Binary::Sub => self.sub(a, b),
                Binary::Mul => self.mul(a, b),
                Binary::Div => self.div(a, b),
                Binary::Powf => self.powf(a, b),
                Binary::Atan2 => self.atan2(a, b),
                Binary::Min => self.min(a, b),
                Binary::Max => self.max(a, b),
            },
            Node::Powi(a, n) => self.powi(a, n),
            Node::Select { cond, a, b } => self.select(cond, a, b),
        }
    }

    /// Sum of `terms` (0 for none).
    pub fn sum(&mut self, terms: &[ExprId]) -> ExprId {
        let zero = self.constant(0.0);
        terms.iter().fold(zero, |acc, &t| self.add(acc, t))
    }

    /// Dot product of two equally long slices.
    pub fn dot(&mut self, a: &[ExprId], b: &[ExprId]) -> ExprId {
        assert_eq!(
            a.len(),
            b.len(),
            "dot product of slices of different lengths"
        );
        let zero = self.constant(0.0);
        a.iter().zip(b).fold(zero, |acc, (&x, &y)| {
            let p = self.mul(x, y);
            self.add(acc, p)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_nodes_are_shared() {
        let mut g = Graph::new();
        let x = g.input(1, 0);
        let y = g.input(1, 1);
        let s1 = g.sin(x);
        let a = g.add(s1, y);
        let s2 = g.sin(x);
        let b = g.add(y, s2);
        assert_eq!(a, b, "commutative operands are ordered canonically");
        assert_eq!(g.input(1, 0), x);
        let n = g.len();
        g.mul(a, y);
        g.mul(y, b);
        assert_eq!(g.len(), n + 1);
    }

    #[test]
    fn structural_zeros_vanish() {
        let mut g = Graph::new();
        let x = g.input(1, 0);
        let zero = g.constant(0.0);
        let one = g.constant(1.0);
        assert!(g.is_zero(g.clone().mul(x, zero)));
        assert!(g.is_zero(g.clone().sub(x, x)));
        assert_eq!(g.mul(one, x), x);
        assert_eq!(g.add(zero, x), x);
        let n = g.neg(x);
        assert_eq!(g.neg(n), x);
        assert!(g.is_zero(g.clone().add(x, n)));
        let two = g.constant(2.0);
        let three = g.constant(3.0);
        let tx = g.mul(two, x);
        let t3 = g.mul(three, x);
        let d = g.sub(t3, tx);
        assert_eq!(d, x, "3x - 2x = x");
        let s = g.add(tx, x);
        assert_eq!(s, t3, "2x + x = 3x");
    }

    #[test]
    fn constants_fold() {
        let mut g = Graph::new();
        let a = g.constant(2.0);
        let b = g.constant(0.5);
        let p = g.powf(a, b);
        assert_eq!(g.as_const(p), Some(2f64.sqrt()));
        let s = g.sum(&[a, b, a]);
        assert_eq!(g.as_const(s), Some(4.5));
        let e = g.sum(&[]);
        assert!(g.is_zero(e));
        let c = g.constant(-1.0);
        let sel = g.select(c, a, b);
        assert_eq!(sel, b);
        let z = g.constant(0.0);
        let sg = g.sign(z);
        assert_eq!(g.as_const(sg), Some(0.0));
    }
}
