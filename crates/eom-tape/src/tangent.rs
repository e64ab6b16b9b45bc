//! Forward-mode differentiation of a tape into a tape: the derivative of
//! its outputs along a direction in which each leaf moves at the value of
//! another leaf (a coordinate at its rate, time at 1, the rest held). The
//! generated Rust computes the constraint rows' rates of change Ḃ and ḃ
//! this way, for the multipliers' right-hand side, without the CAS
//! differentiating the rows (the bicycle's Ḃ cost it 13 s).
//!
//! Each node's value is copied, then its tangent built from the operands'
//! by the chain rule; a tangent known to be zero is no node, so the held
//! parts cost nothing.

use num_traits::One;

use crate::dag::{Dag, Leaf, Node, Op, Signed, Tape};
use eom_cas::Rational;

/// How a leaf moves along the direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Held: zero tangent.
    Held,
    /// At the unit rate (time).
    Unit,
    /// At the value of this leaf (a coordinate at its rate).
    Leaf(Leaf),
}

/// The tape of the outputs' tangents along `direction`. The tape must have
/// no guards (a guarded division's tangent would divide unguarded).
pub fn tangent_tape(tape: &Tape, direction: &dyn Fn(Leaf) -> Motion) -> Tape {
    assert!(
        tape.guards.is_empty(),
        "the tangent of a guarded tape is not taken"
    );
    let mut dag = Dag::new();
    let mut values: Vec<Node> = Vec::with_capacity(tape.dag.len());
    let mut tangents: Vec<Option<Signed>> = Vec::with_capacity(tape.dag.len());
    for op in tape.dag.ops() {
        let value = |n: &Node| values[n.index()];
        let tangent = |n: &Node| tangents[n.index()];
        let (node, rate) = match op {
            Op::Leaf(l) => {
                let node = dag.leaf(*l);
                let rate = match direction(*l) {
                    Motion::Held => None,
                    Motion::Unit => Some(dag.number(&Rational::one())),
                    Motion::Leaf(by) => Some(Signed::plus(dag.leaf(by))),
                };
                (node, rate)
            }
            Op::Number(_) | Op::Pi | Op::Tolerance => (dag.add_op(op.clone()), None),
            Op::Add(a, b) | Op::Sub(a, b) => {
                let node = dag.add_op(match op {
                    Op::Add(..) => Op::Add(value(a), value(b)),
                    _ => Op::Sub(value(a), value(b)),
                });
                let tb = tangent(b).map(|t| match op {
                    Op::Add(..) => t,
                    _ => t.negated(),
                });
                (node, add(&mut dag, tangent(a), tb))
            }
            Op::Mul(a, b) => {
                let node = dag.add_op(Op::Mul(value(a), value(b)));
                let left = tangent(a).map(|t| dag.product(t, Signed::plus(value(b))));
                let right = tangent(b).map(|t| dag.product(Signed::plus(value(a)), t));
                (node, add(&mut dag, left, right))
            }
            Op::Div(a, b) => {
                // (a/b)' = (a' − (a/b)·b')/b.
                let node = dag.add_op(Op::Div(value(a), value(b)));
                let shifted = tangent(b).map(|t| dag.product(Signed::plus(node), t).negated());
                let numerator = add(&mut dag, tangent(a), shifted);
                let rate = numerator.map(|t| dag.quotient(t, Signed::plus(value(b))));
                (node, rate)
            }
            Op::Neg(a) => (
                dag.add_op(Op::Neg(value(a))),
                tangent(a).map(Signed::negated),
            ),
            Op::Sin(a) => {
                let node = dag.add_op(Op::Sin(value(a)));
                let rate = tangent(a).map(|t| {
                    let cos = dag.add_op(Op::Cos(value(a)));
                    dag.product(t, Signed::plus(cos))
                });
                (node, rate)
            }
            Op::Cos(a) => {
                let node = dag.add_op(Op::Cos(value(a)));
                let rate = tangent(a).map(|t| {
                    let sin = dag.add_op(Op::Sin(value(a)));
                    dag.product(t, Signed::plus(sin)).negated()
                });
                (node, rate)
            }
            Op::Abs(a) => {
                // |a|' = a'·a/|a|.
                let node = dag.add_op(Op::Abs(value(a)));
                let rate = tangent(a).map(|t| {
                    let sign = dag.add_op(Op::Div(value(a), node));
                    dag.product(t, Signed::plus(sign))
                });
                (node, rate)
            }
            Op::Sqrt(a) | Op::Cbrt(a) | Op::Root(a, _) => {
                // (a^(1/n))' = a'·a^(1/n)/(n·a).
                let node = dag.add_op(op_on(op, value(a)));
                let index = match op {
                    Op::Sqrt(_) => 2,
                    Op::Cbrt(_) => 3,
                    Op::Root(_, n) => *n,
                    _ => unreachable!("a root"),
                };
                let rate = tangent(a).map(|t| {
                    let n = dag.number(&Rational::from(i64::from(index)));
                    let denominator = dag.product(n, Signed::plus(value(a)));
                    let ratio = dag.quotient(Signed::plus(node), denominator);
                    dag.product(t, ratio)
                });
                (node, rate)
            }
        };
        values.push(node);
        tangents.push(rate);
    }
    let outputs = tape
        .outputs
        .iter()
        .map(|o| match tangents[o.index()] {
            Some(t) => dag.materialize(t),
            None => dag.number(&Rational::from(0)).node,
        })
        .collect();
    Tape {
        dag,
        outputs,
        guards: Vec::new(),
    }
}

fn add(dag: &mut Dag, a: Option<Signed>, b: Option<Signed>) -> Option<Signed> {
    match (a, b) {
        (Some(a), Some(b)) => Some(dag.sum(a, b)),
        (a, None) => a,
        (None, b) => b,
    }
}

/// `op` (a root) applied to `operand`.
fn op_on(op: &Op, operand: Node) -> Op {
    match op {
        Op::Sqrt(_) => Op::Sqrt(operand),
        Op::Cbrt(_) => Op::Cbrt(operand),
        Op::Root(_, n) => Op::Root(operand, *n),
        _ => unreachable!("a root"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tangent tape computes what forward-mode evaluation
    /// ([`Tape::tangent`]) computes.
    #[test]
    fn the_tangent_tape_evaluates_the_tangent() {
        let tape = crate::dag::tests::every_operation();
        // q moves at u's value, t at 1, u held.
        let direction = |l: Leaf| match l {
            Leaf::Coordinate(0) => Motion::Leaf(Leaf::Rate(0)),
            Leaf::Time => Motion::Unit,
            _ => Motion::Held,
        };
        let tangent = tangent_tape(&tape, &direction);
        let (q0, u0, t0) = (0.7, 1.3, 0.4);
        let value = |l: Leaf| match l {
            Leaf::Coordinate(_) => q0,
            Leaf::Rate(_) => u0,
            _ => t0,
        };
        let mut values = Vec::new();
        tangent.evaluate(&value, 1e-10, &mut values).unwrap();
        let printed: Vec<f64> = tangent.outputs.iter().map(|o| values[o.index()]).collect();
        let expected = tape.tangent(
            &|l| match l {
                Leaf::Coordinate(_) => (q0, u0),
                Leaf::Rate(_) => (u0, 0.0),
                _ => (t0, 1.0),
            },
            &mut Vec::new(),
        );
        for (k, (a, b)) in printed.iter().zip(&expected).enumerate() {
            assert!(
                (a - b).abs() < 1e-14 * b.abs().max(1.0),
                "output {k}: {a} vs {b}"
            );
        }
        assert_eq!(printed[2], 0.0, "a held leaf's tangent");
    }
}
