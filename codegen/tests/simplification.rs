//! Random expression trees, evaluated directly in f64 and through the graph
//! (which simplifies at construction), the scheduled program and the
//! interpreter: simplification never changes a value.

use codegen::expr::{Binary, ExprId, Graph, Unary};
use codegen::program::Program;
use proptest::prelude::*;

/// An expression tree as a person would write it, with no sharing and no
/// simplification.
#[derive(Clone, Debug)]
enum Tree {
    Var(usize),
    Const(f64),
    Unary(Unary, Box<Tree>),
    Binary(Binary, Box<Tree>, Box<Tree>),
    Powi(Box<Tree>, i32),
    Select(Box<Tree>, Box<Tree>, Box<Tree>),
}

use Tree::*;

const N_VARS: usize = 3;

/// The tree evaluated directly; None once any intermediate value is not
/// finite (where `x * 0 -> 0` and `x - x -> 0` are meant to differ), or at
/// atan2(0, x <= 0), whose value hangs on the zeros' signs, which `x * 0 -> 0`
/// does not keep (atan2(-0, -1) = -pi, atan2(0, -1) = pi, atan2(-0, -0) = -pi).
/// `perturb` scales every leaf value, for the conditioning estimate.
fn direct(t: &Tree, vars: &[f64], perturb: &dyn Fn(f64) -> f64) -> Option<f64> {
    let value = match t {
        Var(i) => perturb(vars[*i]),
        Const(c) => perturb(*c),
        Unary(op, a) => {
            let a = direct(a, vars, perturb)?;
            match op {
                Unary::Neg => -a,
                Unary::Sqrt => a.sqrt(),
                Unary::Sin => a.sin(),
                Unary::Cos => a.cos(),
                Unary::Tan => a.tan(),
                Unary::Exp => a.exp(),
                Unary::Ln => a.ln(),
                Unary::Abs => a.abs(),
                Unary::Sign => {
                    if a > 0.0 {
                        1.0
                    } else if a < 0.0 {
                        -1.0
                    } else {
                        0.0
                    }
                }
            }
        }
        Binary(op, a, b) => {
            let (a, b) = (direct(a, vars, perturb)?, direct(b, vars, perturb)?);
            match op {
                Binary::Add => a + b,
                Binary::Sub => a - b,
                Binary::Mul => a * b,
                Binary::Div => a / b,
                Binary::Powf => a.powf(b),
                Binary::Atan2 if a == 0.0 && b <= 0.0 => return None,
                Binary::Atan2 => a.atan2(b),
                Binary::Min => a.min(b),
                Binary::Max => a.max(b),
            }
        }
        Powi(a, n) => direct(a, vars, perturb)?.powi(*n),
        Select(c, a, b) => {
            let (c, a, b) = (
                direct(c, vars, perturb)?,
                direct(a, vars, perturb)?,
                direct(b, vars, perturb)?,
            );
            if c > 0.0 {
                a
            } else {
                b
            }
        }
    };
    value.is_finite().then_some(value)
}

/// The tree built through the graph's simplifying constructors.
fn build(t: &Tree, g: &mut Graph) -> ExprId {
    match t {
        Var(i) => g.input(0, *i),
        Const(c) => g.constant(*c),
        Unary(op, a) => {
            let a = build(a, g);
            match op {
                Unary::Neg => g.neg(a),
                Unary::Sqrt => g.sqrt(a),
                Unary::Sin => g.sin(a),
                Unary::Cos => g.cos(a),
                Unary::Tan => g.tan(a),
                Unary::Exp => g.exp(a),
                Unary::Ln => g.ln(a),
                Unary::Abs => g.abs(a),
                Unary::Sign => g.sign(a),
            }
        }
        Binary(op, a, b) => {
            let (a, b) = (build(a, g), build(b, g));
            match op {
                Binary::Add => g.add(a, b),
                Binary::Sub => g.sub(a, b),
                Binary::Mul => g.mul(a, b),
                Binary::Div => g.div(a, b),
                Binary::Powf => g.powf(a, b),
                Binary::Atan2 => g.atan2(a, b),
                Binary::Min => g.min(a, b),
                Binary::Max => g.max(a, b),
            }
        }
        Powi(a, n) => {
            let a = build(a, g);
            g.powi(a, *n)
        }
        Select(c, a, b) => {
            let (c, a, b) = (build(c, g), build(a, g), build(b, g));
            g.select(c, a, b)
        }
    }
}

fn interpreted(t: &Tree, vars: &[f64]) -> f64 {
    let mut g = Graph::new();
    let e = build(t, &mut g);
    let mut out = [0.0];
    Program::compile(&g, &[e]).eval(&[vars], &mut out);
    out[0]
}

/// Trees built from `leaf` with `unary` and `binary` operations, and with the
/// shapes the simplifier looks for: x - x, x * 0, x + 0, c1 x + c2 x, -(-x).
fn trees(
    leaf: BoxedStrategy<Tree>,
    unary: Vec<Unary>,
    binary: Vec<Binary>,
    with_select: bool,
    depth: u32,
) -> impl Strategy<Value = Tree> {
    leaf.prop_recursive(depth, 48, 3, move |inner| {
        let u = proptest::sample::select(unary.clone());
        let b = proptest::sample::select(binary.clone());
        let c = proptest::sample::select(vec![-1.5, -1.0, 0.0, 0.5, 1.0, 2.0]);
        let mut options = vec![
            (u, inner.clone())
                .prop_map(|(op, a)| Unary(op, Box::new(a)))
                .boxed(),
            (b, inner.clone(), inner.clone())
                .prop_map(|(op, a, b)| Binary(op, Box::new(a), Box::new(b)))
                .boxed(),
            (inner.clone(), 0..=2i32)
                .prop_map(|(a, n)| Powi(Box::new(a), n))
                .boxed(),
            inner
                .clone()
                .prop_map(|a| Binary(Binary::Sub, Box::new(a.clone()), Box::new(a)))
                .boxed(),
            (inner.clone(), c.clone(), any::<bool>())
                .prop_map(|(a, c, mul)| {
                    let op = if mul { Binary::Mul } else { Binary::Add };
                    Binary(op, Box::new(a), Box::new(Const(c)))
                })
                .boxed(),
            (inner.clone(), c.clone(), c)
                .prop_map(|(a, c1, c2)| {
                    let t1 = Binary(Binary::Mul, Box::new(Const(c1)), Box::new(a.clone()));
                    let t2 = Binary(Binary::Mul, Box::new(a), Box::new(Const(c2)));
                    Binary(Binary::Add, Box::new(t1), Box::new(t2))
                })
                .boxed(),
            inner
                .clone()
                .prop_map(|a| Unary(Unary::Neg, Box::new(Unary(Unary::Neg, Box::new(a)))))
                .boxed(),
        ];
        if with_select {
            options.push(
                (inner.clone(), inner.clone(), inner)
                    .prop_map(|(c, a, b)| Select(Box::new(c), Box::new(a), Box::new(b)))
                    .boxed(),
            );
        }
        proptest::strategy::Union::new(options)
    })
}

/// Leaves and operations whose results are exact in f64: halves up to 2 in
/// magnitude, combined by + - * min max abs sign select and squares, need
/// at most about 2 * 2^4 + 4 significant bits at depth 4, below the 53 of f64. Any reassociation or like-term
/// collection must then give bit-identical results.
fn exact_trees() -> impl Strategy<Value = Tree> {
    let half = (-4..=4i32).prop_map(|k| k as f64 / 2.0);
    let leaf = prop_oneof![(0..N_VARS).prop_map(Var), half.prop_map(Const)].boxed();
    trees(
        leaf,
        vec![Unary::Neg, Unary::Abs, Unary::Sign],
        vec![
            Binary::Add,
            Binary::Sub,
            Binary::Mul,
            Binary::Min,
            Binary::Max,
        ],
        true,
        4,
    )
}

/// All continuous operations on real leaves.
fn real_trees() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (0..N_VARS).prop_map(Var),
        (-3.0..3.0f64).prop_map(Const),
        proptest::sample::select(vec![0.0, 1.0, -1.0, 2.0]).prop_map(Const),
    ]
    .boxed();
    trees(
        leaf,
        vec![
            Unary::Neg,
            Unary::Sqrt,
            Unary::Sin,
            Unary::Cos,
            Unary::Tan,
            Unary::Exp,
            Unary::Ln,
            Unary::Abs,
        ],
        vec![
            Binary::Add,
            Binary::Sub,
            Binary::Mul,
            Binary::Div,
            Binary::Powf,
            Binary::Atan2,
            Binary::Min,
            Binary::Max,
        ],
        false,
        5,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn simplification_is_exact_where_arithmetic_is(
        t in exact_trees(),
        vars in proptest::collection::vec((-4..=4i32).prop_map(|k| k as f64 / 2.0), N_VARS),
    ) {
        let want = direct(&t, &vars, &|v| v).expect("exact trees stay finite");
        let got = interpreted(&t, &vars);
        prop_assert_eq!(got, want, "{:?}", t);
    }

    /// Evaluation through graph, program and interpreter against the
    /// direct formula. Reassociation and like terms may change rounding, so
    /// the tolerance is set by the conditioning of the tree: the spread of
    /// the direct value under relative perturbations of 1e-13 of the leaves,
    /// with a pseudo-random sign per leaf occurrence (so cancellations show,
    /// also between two occurrences of one variable: `(x + 1) - 1 - x` is
    /// 0 simplified and -2.2e-16 directly).
    #[test]
    fn interpreter_matches_direct_evaluation(
        t in real_trees(),
        vars in proptest::collection::vec(-3.0..3.0f64, N_VARS),
    ) {
        let Some(want) = direct(&t, &vars, &|v| v) else {
            return Ok(()); // a non-finite intermediate value: nothing to compare
        };
        let mut spread = 0.0f64;
        for bit in [3, 17, 29, 41] {
            let occurrence = std::cell::Cell::new(0u64);
            let perturb = |v: f64| {
                occurrence.set(occurrence.get() + 1);
                let mixed = (v.to_bits() ^ occurrence.get().wrapping_mul(0x9E37_79B9_7F4A_7C15)) >> bit;
                let sign = if mixed & 1 == 1 { 1.0 } else { -1.0 };
                v * (1.0 + 1e-13 * sign)
            };
            match direct(&t, &vars, &perturb) {
                Some(p) => spread = spread.max((p - want).abs()),
                None => return Ok(()), // ill-conditioned at the edge of the domain
            }
        }
        let got = interpreted(&t, &vars);
        let tolerance = 1e-12 * want.abs() + 1e3 * spread;
        prop_assert!(
            (got - want).abs() <= tolerance,
            "got {got}, direct {want}, tolerance {tolerance} for {t:?} at {vars:?}"
        );
    }
}
