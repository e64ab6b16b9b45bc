//! A tape printed as the body of a Rust function: one `let` per node that
//! is used more than once (or that a reader wants to see: each input, each
//! sine and cosine), every other node written inline into its one use,
//! with exactly the parentheses the evaluation order needs (so the printed
//! code computes what the tape computes, operation for operation).
//!
//! The sine and cosine of one argument come from one `sin_cos()` call
//! (`libm::sincos` with the `libm` option); an argument whose sine alone is
//! needed gets `sin()` alone. Guards are printed as soon as the value they
//! check is computed, in order, each returning the function's error.

use eom_tape::{Guard, Leaf, Node, Op, Tape};

use super::identifiers::{float_literal, Namespace};

/// How an input is read.
pub(crate) enum LeafText {
    /// Written where it is used (`p.C_over_A`, `t`).
    Inline(String),
    /// Bound once to a local named after `hint` (`let theta = q[1];`).
    Local {
        /// The wanted name.
        hint: String,
        /// Its value.
        init: String,
    },
}

/// The printed body: statements, then the text of each output.
pub(crate) struct Printed {
    /// The statements, unindented.
    pub lines: Vec<String>,
    /// Each output as an expression (a local's name or inline code).
    pub outputs: Vec<String>,
}

/// What the printer needs besides the tape.
pub(crate) struct Printer<'a> {
    /// Use `libm` functions instead of `f64` methods.
    pub libm: bool,
    /// The function's local names.
    pub names: &'a mut Namespace,
    /// How each input is read.
    pub leaf: &'a dyn Fn(Leaf) -> LeafText,
    /// Names for the outputs (bound with `let` when not already simple);
    /// empty to write them inline.
    pub output_names: &'a [String],
    /// Nodes to bind to a local of the given name.
    pub node_names: &'a [(Node, String)],
    /// The statement a failed guard executes, given the checked value.
    pub on_failure: &'a dyn Fn(&Guard, &str) -> String,
}

/// Binding strengths: sums, products, unary minus, primaries.
const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const UNARY: u8 = 3;
const PRIMARY: u8 = 4;

#[derive(Clone, Default)]
struct Text {
    code: String,
    precedence: u8,
    /// A float literal (needs a type suffix as a method receiver).
    literal: bool,
    /// A readable name (an input, a sine, a named node): products of two
    /// are named after them.
    named: bool,
    /// A name, a literal or a field: free to repeat.
    atomic: bool,
}

impl Printer<'_> {
    /// Prints the tape.
    pub fn print(&mut self, tape: &Tape) -> Printed {
        let dag = &tape.dag;
        let live = tape.live();
        let mut uses = vec![0usize; dag.len()];
        for (i, op) in dag.ops().iter().enumerate() {
            if live[i] {
                for o in op.operands() {
                    uses[o.index()] += 1;
                }
            }
        }
        for o in &tape.outputs {
            uses[o.index()] += 1;
        }
        let mut forced = vec![false; dag.len()];
        for g in &tape.guards {
            uses[g.node.index()] += 1;
            uses[g.threshold.index()] += 1;
            forced[g.node.index()] = true;
        }
        let mut wanted: Vec<Option<String>> = vec![None; dag.len()];
        for (n, name) in self.node_names {
            wanted[n.index()] = Some(name.clone());
            forced[n.index()] = true;
        }
        let mut texts: Vec<Text> = vec![Text::default(); dag.len()];
        let mut done = vec![false; dag.len()];
        let mut lines = Vec::new();
        // Literals and inputs read in place need no statement: they are
        // ready from the start (so a guard against the tolerance is printed
        // as soon as its value is).
        for (i, op) in dag.ops().iter().enumerate() {
            let text = match op {
                Op::Number(_) | Op::Pi | Op::Tolerance => self.expression(op, &texts),
                Op::Leaf(l) => match (self.leaf)(*l) {
                    LeafText::Inline(code) => primary(code, false),
                    LeafText::Local { .. } => continue,
                },
                _ => continue,
            };
            texts[i] = text;
            done[i] = true;
        }
        let mut next_guard = 0;
        let mut temporaries = 0;
        for i in self.order(tape, &live) {
            let op = dag.op(Node(i as u32));
            if !done[i] {
                let text = match op {
                    Op::Leaf(l) => match (self.leaf)(*l) {
                        LeafText::Inline(code) => primary(code, false),
                        LeafText::Local { hint, init } => {
                            let name = self.names.claim(&hint);
                            lines.push(format!("let {name} = {init};"));
                            Text {
                                named: true,
                                ..primary(name, false)
                            }
                        }
                    },
                    Op::Sin(a) | Op::Cos(a) => {
                        let written =
                            self.trig(tape, &live, Node(i as u32), *a, &mut texts, &mut lines);
                        for w in written {
                            done[w] = true;
                        }
                        texts[i].clone()
                    }
                    _ => self.expression(op, &texts),
                };
                let bind = (forced[i] || uses[i] >= 2) && !text.atomic;
                texts[i] = if bind || (wanted[i].is_some() && !text.named) {
                    let hint = wanted[i].clone().unwrap_or_else(|| {
                        self.hint(op, &texts).unwrap_or_else(|| {
                            temporaries += 1;
                            format!("w{temporaries}")
                        })
                    });
                    let name = self.names.claim(&hint);
                    lines.push(format!("let {name} = {};", text.code));
                    Text {
                        named: true,
                        ..primary(name, false)
                    }
                } else {
                    text
                };
                done[i] = true;
            }
            while let Some(g) = tape.guards.get(next_guard) {
                if !done[g.node.index()] || !done[g.threshold.index()] {
                    break;
                }
                let value = &texts[g.node.index()].code;
                let threshold = &texts[g.threshold.index()].code;
                let magnitude = if self.libm {
                    format!("libm::fabs({value})")
                } else {
                    format!("{value}.abs()")
                };
                lines.push(format!(
                    "if {magnitude} <= {threshold} || {value}.is_nan() {{\n    {}\n}}",
                    (self.on_failure)(g, value)
                ));
                next_guard += 1;
            }
        }
        let mut outputs = Vec::new();
        for (k, o) in tape.outputs.iter().enumerate() {
            let text = &texts[o.index()];
            match self.output_names.get(k) {
                Some(hint) if !text.atomic => {
                    let name = self.names.claim(hint);
                    lines.push(format!("let {name} = {};", text.code));
                    outputs.push(name);
                }
                _ => outputs.push(text.code.clone()),
            }
        }
        Printed { lines, outputs }
    }

    /// The order statements are printed in: the inputs bound to locals
    /// (coordinates, then rates), the sines and cosines of inputs, then
    /// everything else in evaluation order.
    fn order(&self, tape: &Tape, live: &[bool]) -> Vec<usize> {
        let dag = &tape.dag;
        let is_input = |n: usize| matches!(dag.op(Node(n as u32)), Op::Leaf(_));
        let mut inputs: Vec<(Leaf, usize)> = (0..dag.len())
            .filter(|&i| live[i])
            .filter_map(|i| match dag.op(Node(i as u32)) {
                Op::Leaf(l) => Some((*l, i)),
                _ => None,
            })
            .collect();
        inputs.sort();
        let trig: Vec<usize> = (0..dag.len())
            .filter(|&i| live[i])
            .filter(|&i| match dag.op(Node(i as u32)) {
                Op::Sin(a) | Op::Cos(a) => is_input(a.index()),
                _ => false,
            })
            .collect();
        let mut order: Vec<usize> = inputs.into_iter().map(|(_, i)| i).collect();
        order.extend(&trig);
        let mut placed = vec![false; dag.len()];
        for &i in &order {
            placed[i] = true;
        }
        order.extend((0..dag.len()).filter(|&i| live[i] && !placed[i]));
        order
    }

    /// Binds sin and/or cos of `arg` (both with one call when both live);
    /// returns the nodes written.
    fn trig(
        &mut self,
        tape: &Tape,
        live: &[bool],
        node: Node,
        arg: Node,
        texts: &mut [Text],
        lines: &mut Vec<String>,
    ) -> Vec<usize> {
        let dag = &tape.dag;
        let find = |want_sin: bool| {
            dag.ops().iter().enumerate().position(|(j, op)| {
                live[j]
                    && match op {
                        Op::Sin(b) => want_sin && *b == arg,
                        Op::Cos(b) => !want_sin && *b == arg,
                        _ => false,
                    }
            })
        };
        let (sin, cos) = (find(true), find(false));
        let stem = match &texts[arg.index()] {
            t if t.named => t.code.clone(),
            // A field read in place (`parameters.tilt`): its name.
            t if t.atomic && t.code.contains('.') && !t.literal => {
                t.code.rsplit('.').next().unwrap_or("angle").to_string()
            }
            _ => "angle".to_string(),
        };
        let receiver = self.receiver(&texts[arg.index()]);
        let argument = &texts[arg.index()].code;
        match (sin, cos) {
            (Some(s), Some(c)) => {
                let sn = self.names.claim(&format!("sin_{stem}"));
                let cn = self.names.claim(&format!("cos_{stem}"));
                let call = if self.libm {
                    format!("libm::sincos({argument})")
                } else {
                    format!("{receiver}.sin_cos()")
                };
                lines.push(format!("let ({sn}, {cn}) = {call};"));
                texts[s] = Text {
                    named: true,
                    ..primary(sn, false)
                };
                texts[c] = Text {
                    named: true,
                    ..primary(cn, false)
                };
                vec![s, c]
            }
            _ => {
                let is_sin = matches!(dag.op(node), Op::Sin(_));
                let f = if is_sin { "sin" } else { "cos" };
                let name = self.names.claim(&format!("{f}_{stem}"));
                let call = if self.libm {
                    format!("libm::{f}({argument})")
                } else {
                    format!("{receiver}.{f}()")
                };
                lines.push(format!("let {name} = {call};"));
                texts[node.index()] = Text {
                    named: true,
                    ..primary(name, false)
                };
                vec![node.index()]
            }
        }
    }

    /// The code of an operation over its operands' texts.
    fn expression(&self, op: &Op, texts: &[Text]) -> Text {
        let t = |n: &Node| &texts[n.index()];
        match op {
            Op::Number(r) => primary(float_literal(r), true),
            Op::Pi => primary("core::f64::consts::PI".into(), false),
            Op::Tolerance => primary("SINGULAR_TOLERANCE".into(), false),
            Op::Add(a, b) => binary(t(a), "+", t(b), SUM),
            Op::Sub(a, b) => binary(t(a), "-", t(b), SUM),
            Op::Mul(a, b) => binary(t(a), "*", t(b), PRODUCT),
            Op::Div(a, b) => binary(t(a), "/", t(b), PRODUCT),
            Op::Neg(a) => Text {
                code: format!("-{}", wrap(t(a), UNARY)),
                precedence: UNARY,
                ..Text::default()
            },
            Op::Abs(a) => self.call(t(a), "abs", "fabs", None),
            Op::Sqrt(a) => self.call(t(a), "sqrt", "sqrt", None),
            Op::Cbrt(a) => self.call(t(a), "cbrt", "cbrt", None),
            Op::Root(a, n) => {
                let e = float_literal(&eom_cas::Rational::new(1.into(), (*n as i64).into()));
                self.call(t(a), "powf", "pow", Some(e))
            }
            Op::Leaf(_) | Op::Sin(_) | Op::Cos(_) => unreachable!("printed apart"),
        }
    }

    /// `x.f()` or `libm::g(x)`.
    fn call(&self, x: &Text, method: &str, libm: &str, extra: Option<String>) -> Text {
        let code = match (self.libm, extra) {
            (false, None) => format!("{}.{method}()", self.receiver(x)),
            (false, Some(e)) => format!("{}.{method}({e})", self.receiver(x)),
            (true, None) => format!("libm::{libm}({})", x.code),
            (true, Some(e)) => format!("libm::{libm}({}, {e})", x.code),
        };
        Text {
            atomic: false,
            ..primary(code, false)
        }
    }

    /// `x` as a method receiver.
    fn receiver(&self, x: &Text) -> String {
        if x.literal {
            format!("{}_f64", x.code)
        } else {
            wrap(x, PRIMARY)
        }
    }

    /// A name for a node from its operands' names (`psi_dot_cos_theta`).
    fn hint(&self, op: &Op, texts: &[Text]) -> Option<String> {
        let Op::Mul(x, y) = op else { return None };
        let (a, b) = (&texts[x.index()], &texts[y.index()]);
        let simple = |t: &Text| t.named && !t.code.contains('.');
        if x == y {
            return simple(a).then(|| format!("{}_sq", a.code));
        }
        (simple(a) && simple(b) && a.code.len() + b.code.len() < 24)
            .then(|| format!("{}_{}", a.code, b.code))
    }
}

fn primary(code: String, literal: bool) -> Text {
    Text {
        code,
        precedence: PRIMARY,
        literal,
        named: false,
        atomic: true,
    }
}

/// `a op b`, parenthesizing so that the parse is the tape's order: the
/// left operand when it binds looser, the right one when it does not bind
/// tighter (`a − (b − c)`, `a / (b · c)`).
fn binary(a: &Text, op: &str, b: &Text, precedence: u8) -> Text {
    let left = wrap(a, precedence);
    let right = if b.precedence <= precedence {
        format!("({})", b.code)
    } else {
        b.code.clone()
    };
    Text {
        code: format!("{left} {op} {right}"),
        precedence,
        ..Text::default()
    }
}

fn wrap(t: &Text, min: u8) -> String {
    if t.precedence < min {
        format!("({})", t.code)
    } else {
        t.code.clone()
    }
}
