//! The computation the generated code performs, as data: a hash-consed
//! expression DAG ([`Dag`]) of floating-point operations over the inputs
//! of a function, and a [`Tape`], the DAG with the values a function
//! returns and the checks it makes before dividing.
//!
//! Nodes are created in evaluation order (every operand exists before the
//! node that reads it), so a tape is evaluated by one pass over its nodes:
//! [`Tape::evaluate`] does that, and is the interpreter a simulator can use
//! instead of compiling the generated module. Equal operations are created
//! once: building `a·b` twice returns the same node.

use std::collections::HashMap;

use eom_cas::{rational_to_f64, Rational};

/// A node of a [`Dag`]: an index into its operations.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Node(pub u32);

impl Node {
    /// The index of the node.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An input of a tape.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Leaf {
    /// A model parameter (or an initial value the equations mention), by
    /// its index in the program's parameter list.
    Parameter(usize),
    /// A constant precomputed once from the parameters, by its index in the
    /// program's derived constants.
    Derived(usize),
    /// The coordinate q_i.
    Coordinate(usize),
    /// The second half of the state, i-th entry: the rate q̇_i, or, in a
    /// program with speeds ([`Kinematics`](crate::Kinematics)), the i-th
    /// independent speed u_i (in its `speeds_of_rates` function alone,
    /// the rate q̇_i again).
    Rate(usize),
    /// The time t.
    Time,
    /// The i-th acceleration (q̈_i, or u̇_i with speeds), solved numerically
    /// from M and f before the function runs: an input of the reactions and
    /// the coordinates' accelerations when the program has no closed-form
    /// accelerations (beyond three speeds).
    Acceleration(usize),
}

/// One floating-point operation.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Op {
    /// An input.
    Leaf(Leaf),
    /// A non-negative rational literal.
    Number(Rational),
    /// π.
    Pi,
    /// The relative tolerance below which a denominator counts as zero.
    Tolerance,
    /// a + b.
    Add(Node, Node),
    /// a − b.
    Sub(Node, Node),
    /// a · b.
    Mul(Node, Node),
    /// a / b.
    Div(Node, Node),
    /// −a.
    Neg(Node),
    /// sin a.
    Sin(Node),
    /// cos a.
    Cos(Node),
    /// |a| (a sign-bit operation, not counted as a flop).
    Abs(Node),
    /// √a.
    Sqrt(Node),
    /// ∛a.
    Cbrt(Node),
    /// a^(1/n), n ≥ 4.
    Root(Node, u32),
}

impl Op {
    /// The operands, in order.
    pub fn operands(&self) -> Vec<Node> {
        match self {
            Op::Leaf(_) | Op::Number(_) | Op::Pi | Op::Tolerance => Vec::new(),
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => vec![*a, *b],
            Op::Neg(a)
            | Op::Sin(a)
            | Op::Cos(a)
            | Op::Abs(a)
            | Op::Sqrt(a)
            | Op::Cbrt(a)
            | Op::Root(a, _) => vec![*a],
        }
    }

    /// The floating-point operations it costs: + − × ÷, negation and
    /// roots count one; inputs, literals, |·|, sin and cos count zero
    /// (sin and cos are counted apart, see [`Dag::transcendentals`]).
    pub fn flops(&self) -> usize {
        match self {
            Op::Add(..)
            | Op::Sub(..)
            | Op::Mul(..)
            | Op::Div(..)
            | Op::Neg(_)
            | Op::Sqrt(_)
            | Op::Cbrt(_)
            | Op::Root(..) => 1,
            _ => 0,
        }
    }
}

/// A node with a sign: the value is `node` or `−node`. Builders pass
/// signs up instead of creating negations, so that `a + (−b)` becomes one
/// subtraction.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Signed {
    /// The node.
    pub node: Node,
    /// Whether the value is the node's negation.
    pub negative: bool,
}

impl Signed {
    /// The node itself.
    pub fn plus(node: Node) -> Signed {
        Signed {
            node,
            negative: false,
        }
    }

    /// The same node with the opposite sign.
    pub fn negated(self) -> Signed {
        Signed {
            node: self.node,
            negative: !self.negative,
        }
    }
}

/// A hash-consed DAG of operations, in evaluation order.
#[derive(Clone, Debug, Default)]
pub struct Dag {
    ops: Vec<Op>,
    /// Lookup only; never iterated, so output order never depends on it.
    index: HashMap<Op, Node>,
}

impl Dag {
    /// An empty DAG.
    pub fn new() -> Dag {
        Dag::default()
    }

    /// The operations, in evaluation order.
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// The operation of a node.
    pub fn op(&self, n: Node) -> &Op {
        &self.ops[n.index()]
    }

    /// How many nodes there are.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// The node of `op`, created unless an equal one exists. The operands
    /// of commutative operations are ordered, so `a·b` and `b·a` are one
    /// node.
    pub fn add_op(&mut self, op: Op) -> Node {
        let op = match op {
            Op::Add(a, b) if b < a => Op::Add(b, a),
            Op::Mul(a, b) if b < a => Op::Mul(b, a),
            other => other,
        };
        if let Some(n) = self.index.get(&op) {
            return *n;
        }
        let n = Node(self.ops.len() as u32);
        self.index.insert(op.clone(), n);
        self.ops.push(op);
        n
    }

    /// An input node.
    pub fn leaf(&mut self, leaf: Leaf) -> Node {
        self.add_op(Op::Leaf(leaf))
    }

    /// A literal, with its sign.
    pub fn number(&mut self, r: &Rational) -> Signed {
        use num_traits::Signed as _;
        let node = self.add_op(Op::Number(r.abs()));
        Signed {
            node,
            negative: r.is_negative(),
        }
    }

    /// The sum of two signed values, as one addition or subtraction.
    pub fn sum(&mut self, a: Signed, b: Signed) -> Signed {
        match (a.negative, b.negative) {
            (false, false) => Signed::plus(self.add_op(Op::Add(a.node, b.node))),
            (false, true) => Signed::plus(self.add_op(Op::Sub(a.node, b.node))),
            (true, false) => Signed::plus(self.add_op(Op::Sub(b.node, a.node))),
            (true, true) => Signed::plus(self.add_op(Op::Add(a.node, b.node))).negated(),
        }
    }

    /// The product of two signed values.
    pub fn product(&mut self, a: Signed, b: Signed) -> Signed {
        Signed {
            node: self.add_op(Op::Mul(a.node, b.node)),
            negative: a.negative != b.negative,
        }
    }

    /// The quotient of two signed values.
    pub fn quotient(&mut self, a: Signed, b: Signed) -> Signed {
        Signed {
            node: self.add_op(Op::Div(a.node, b.node)),
            negative: a.negative != b.negative,
        }
    }

    /// A node holding the signed value (a negation only when negative).
    pub fn materialize(&mut self, s: Signed) -> Node {
        if s.negative {
            self.add_op(Op::Neg(s.node))
        } else {
            s.node
        }
    }

    /// A mark to [`Dag::rollback`] to.
    pub fn checkpoint(&self) -> usize {
        self.ops.len()
    }

    /// Removes every node created since the checkpoint.
    pub fn rollback(&mut self, checkpoint: usize) {
        for op in self.ops.drain(checkpoint..) {
            self.index.remove(&op);
        }
    }

    /// The flops of the nodes created since the checkpoint.
    pub fn flops_since(&self, checkpoint: usize) -> usize {
        self.ops[checkpoint..].iter().map(Op::flops).sum()
    }

    /// Every node the given roots depend on, roots included, as a mask.
    pub fn reachable(&self, roots: impl IntoIterator<Item = Node>) -> Vec<bool> {
        let mut seen = vec![false; self.ops.len()];
        let mut stack: Vec<Node> = roots.into_iter().collect();
        while let Some(n) = stack.pop() {
            if !std::mem::replace(&mut seen[n.index()], true) {
                stack.extend(self.op(n).operands());
            }
        }
        seen
    }

    /// The flops of the nodes in the mask.
    pub fn flops_of(&self, mask: &[bool]) -> usize {
        self.ops
            .iter()
            .zip(mask)
            .filter(|(_, m)| **m)
            .map(|(op, _)| op.flops())
            .sum()
    }

    /// The sines and cosines in the mask.
    pub fn transcendentals(&self, mask: &[bool]) -> usize {
        self.ops
            .iter()
            .zip(mask)
            .filter(|(op, m)| **m && matches!(op, Op::Sin(_) | Op::Cos(_)))
            .count()
    }

    /// Replaces every input by `map(input)`, keeping node numbers.
    pub fn map_leaves(&mut self, map: impl Fn(Leaf) -> Leaf) {
        for op in &mut self.ops {
            if let Op::Leaf(l) = op {
                *l = map(*l);
            }
        }
        self.index = self
            .ops
            .iter()
            .enumerate()
            .map(|(i, op)| (op.clone(), Node(i as u32)))
            .collect();
    }
}

/// A check that a denominator does not vanish: the function fails when
/// `|node| ≤ threshold` (or the value is NaN).
#[derive(Clone, Debug, PartialEq)]
pub struct Guard {
    /// The value checked.
    pub node: Node,
    /// The threshold, already scaled by the tolerance.
    pub threshold: Node,
    /// Which of the program's singular factors this is.
    pub factor: usize,
}

/// A function's computation: a DAG, the values it returns, and the guards
/// checked (in order) before its results are used.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    /// The operations.
    pub dag: Dag,
    /// The returned values, in order.
    pub outputs: Vec<Node>,
    /// The checks, in order.
    pub guards: Vec<Guard>,
}

impl Tape {
    /// The nodes the outputs and guards need.
    pub fn live(&self) -> Vec<bool> {
        let roots = self
            .outputs
            .iter()
            .copied()
            .chain(self.guards.iter().flat_map(|g| [g.node, g.threshold]));
        self.dag.reachable(roots)
    }

    /// The flops one evaluation costs (every live node once).
    pub fn flops(&self) -> usize {
        self.dag.flops_of(&self.live())
    }

    /// Evaluates every node with `input` for the leaves and `tolerance` for
    /// [`Op::Tolerance`], into `values` (one per node). Returns the index
    /// of the first guard that fails, if one does.
    pub fn evaluate(
        &self,
        input: &dyn Fn(Leaf) -> f64,
        tolerance: f64,
        values: &mut Vec<f64>,
    ) -> Result<(), usize> {
        values.clear();
        for op in self.dag.ops() {
            let v = |n: &Node| values[n.index()];
            let x = match op {
                Op::Leaf(l) => input(*l),
                Op::Number(r) => rational_to_f64(r),
                Op::Pi => std::f64::consts::PI,
                Op::Tolerance => tolerance,
                Op::Add(a, b) => v(a) + v(b),
                Op::Sub(a, b) => v(a) - v(b),
                Op::Mul(a, b) => v(a) * v(b),
                Op::Div(a, b) => v(a) / v(b),
                Op::Neg(a) => -v(a),
                Op::Sin(a) => v(a).sin(),
                Op::Cos(a) => v(a).cos(),
                Op::Abs(a) => v(a).abs(),
                Op::Sqrt(a) => v(a).sqrt(),
                Op::Cbrt(a) => v(a).cbrt(),
                Op::Root(a, n) => v(a).powf(1.0 / *n as f64),
            };
            values.push(x);
        }
        match self.guards.iter().position(|g| {
            let x = values[g.node.index()];
            x.abs() <= values[g.threshold.index()] || x.is_nan()
        }) {
            Some(i) => Err(i),
            None => Ok(()),
        }
    }

    /// The outputs' derivatives along a direction, by forward-mode
    /// differentiation: `input` gives each leaf's value and derivative.
    /// The guards are not checked (a tape without them is meant).
    pub fn tangent(
        &self,
        input: &dyn Fn(Leaf) -> (f64, f64),
        values: &mut Vec<(f64, f64)>,
    ) -> Vec<f64> {
        values.clear();
        for op in self.dag.ops() {
            let v = |n: &Node| values[n.index()];
            let constant = |x: f64| (x, 0.0);
            let x = match op {
                Op::Leaf(l) => input(*l),
                Op::Number(r) => constant(rational_to_f64(r)),
                Op::Pi => constant(std::f64::consts::PI),
                Op::Tolerance => constant(0.0),
                Op::Add(a, b) => (v(a).0 + v(b).0, v(a).1 + v(b).1),
                Op::Sub(a, b) => (v(a).0 - v(b).0, v(a).1 - v(b).1),
                Op::Mul(a, b) => (v(a).0 * v(b).0, v(a).1 * v(b).0 + v(a).0 * v(b).1),
                Op::Div(a, b) => {
                    let q = v(a).0 / v(b).0;
                    (q, (v(a).1 - q * v(b).1) / v(b).0)
                }
                Op::Neg(a) => (-v(a).0, -v(a).1),
                Op::Sin(a) => (v(a).0.sin(), v(a).1 * v(a).0.cos()),
                Op::Cos(a) => (v(a).0.cos(), -v(a).1 * v(a).0.sin()),
                Op::Abs(a) => (v(a).0.abs(), v(a).1 * v(a).0.signum()),
                Op::Sqrt(a) => {
                    let r = v(a).0.sqrt();
                    (r, v(a).1 / (2.0 * r))
                }
                Op::Cbrt(a) => {
                    let r = v(a).0.cbrt();
                    (r, v(a).1 / (3.0 * r * r))
                }
                Op::Root(a, n) => {
                    let n = *n as f64;
                    let r = v(a).0.powf(1.0 / n);
                    (r, v(a).1 * r / (n * v(a).0))
                }
            };
            values.push(x);
        }
        self.outputs.iter().map(|o| values[o.index()].1).collect()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn equal_operations_are_one_node_and_signs_become_subtractions() {
        let mut dag = Dag::new();
        let a = Signed::plus(dag.leaf(Leaf::Coordinate(0)));
        let b = Signed::plus(dag.leaf(Leaf::Rate(0)));
        let ab = dag.product(a, b);
        assert_eq!(dag.product(b, a), ab);
        assert_eq!(dag.leaf(Leaf::Coordinate(0)), a.node);
        let difference = dag.sum(a, b.negated());
        assert_eq!(dag.op(difference.node), &Op::Sub(a.node, b.node));
        let mark = dag.checkpoint();
        let trial = dag.sum(ab, a);
        assert_eq!(dag.flops_since(mark), 1);
        dag.rollback(mark);
        assert_eq!(dag.len(), mark);
        assert_eq!(dag.sum(ab, a), trial, "a rolled-back node is made anew");
    }

    #[test]
    fn a_tape_evaluates_in_one_pass_and_its_guard_fails_at_zero() {
        let mut dag = Dag::new();
        let x = dag.leaf(Leaf::Coordinate(0));
        let sin = dag.add_op(Op::Sin(x));
        let one = dag.number(&Rational::from(1)).node;
        let quotient = dag.add_op(Op::Div(one, sin));
        let threshold = dag.add_op(Op::Tolerance);
        let tape = Tape {
            dag,
            outputs: vec![quotient],
            guards: vec![Guard {
                node: sin,
                threshold,
                factor: 0,
            }],
        };
        assert_eq!(tape.flops(), 1);
        let mut values = Vec::new();
        let at = |q: f64| move |_: Leaf| q;
        assert_eq!(tape.evaluate(&at(0.5), 1e-10, &mut values), Ok(()));
        assert_eq!(values[quotient.index()], 1.0 / 0.5f64.sin());
        assert_eq!(tape.evaluate(&at(0.0), 1e-10, &mut values), Err(0));
    }

    /// A tape of every operation of q (`Coordinate(0)`), u (`Rate(0)`) and
    /// t, with outputs |…| of all of them, sin q · u and u.
    pub(crate) fn every_operation() -> Tape {
        let mut dag = Dag::new();
        let q = dag.leaf(Leaf::Coordinate(0));
        let u = dag.leaf(Leaf::Rate(0));
        let t = dag.leaf(Leaf::Time);
        let sin = dag.add_op(Op::Sin(q));
        let cos = dag.add_op(Op::Cos(t));
        let product = dag.add_op(Op::Mul(sin, u));
        let sum = dag.add_op(Op::Add(product, cos));
        let sqrt = dag.add_op(Op::Sqrt(sum));
        let cbrt = dag.add_op(Op::Cbrt(sqrt));
        let root = dag.add_op(Op::Root(sum, 5));
        let quotient = dag.add_op(Op::Div(cbrt, cos));
        let difference = dag.add_op(Op::Sub(quotient, root));
        let negated = dag.add_op(Op::Neg(difference));
        let magnitude = dag.add_op(Op::Abs(negated));
        Tape {
            dag,
            outputs: vec![magnitude, product, u],
            guards: Vec::new(),
        }
    }

    /// Every operation's derivative rule, against a central difference
    /// along the same direction.
    #[test]
    fn the_tangent_is_the_directional_derivative() {
        let tape = every_operation();
        let (q0, u0, t0, dq, du) = (0.7, 1.3, 0.4, -0.6, 0.25);
        let value = |h: f64| {
            let mut values = Vec::new();
            let at = |l: Leaf| match l {
                Leaf::Coordinate(_) => q0 + dq * h,
                Leaf::Rate(_) => u0 + du * h,
                _ => t0 + h,
            };
            tape.evaluate(&at, 1e-10, &mut values).unwrap();
            tape.outputs
                .iter()
                .map(|o| values[o.index()])
                .collect::<Vec<f64>>()
        };
        let tangent = tape.tangent(
            &|l| match l {
                Leaf::Coordinate(_) => (q0, dq),
                Leaf::Rate(_) => (u0, du),
                _ => (t0, 1.0),
            },
            &mut Vec::new(),
        );
        let h = 1e-5;
        for (k, d) in tangent.iter().enumerate() {
            let central = (value(h)[k] - value(-h)[k]) / (2.0 * h);
            assert!((d - central).abs() < 1e-8, "output {k}: {d} vs {central}");
        }
    }
}
