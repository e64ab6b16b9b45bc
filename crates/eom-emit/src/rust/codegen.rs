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
//!
//! The code is tokens, never text: an operation's operands are wrapped in
//! explicit `( )` groups exactly where the evaluation order needs them,
//! and the syntax tree the module parses them into (and prettyplease
//! prints) keeps those groups as written, adding none.

use eom_tape::{Guard, Leaf, Node, Op, Tape};
use proc_macro2::TokenStream;
use quote::quote;

use super::identifiers::{float_literal, float_receiver, ident, Namespace};

/// How an input is read.
pub(crate) enum LeafText {
    /// Written where it is used (`p.C_over_A`, `t`), with the name of the
    /// field it reads if it reads one (`C_over_A`).
    Inline {
        /// The expression.
        code: TokenStream,
        /// The field's name.
        field: Option<String>,
    },
    /// Bound once to a local named after `hint` (`let theta = q[1];`).
    Local {
        /// The wanted name.
        hint: String,
        /// Its value.
        init: TokenStream,
    },
}

/// The printed body: statements, then the code of each output.
pub(crate) struct Printed {
    /// The statements.
    pub lines: Vec<TokenStream>,
    /// Each output as an expression (a local's name or inline code).
    pub outputs: Vec<TokenStream>,
    /// The local each output is bound to, if it is one.
    pub output_locals: Vec<Option<String>>,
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
    pub on_failure: &'a dyn Fn(&Guard, &TokenStream) -> TokenStream,
}

/// Binding strengths: sums, products, unary minus, primaries.
const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const UNARY: u8 = 3;
const PRIMARY: u8 = 4;

#[derive(Clone, Default)]
struct Text {
    code: TokenStream,
    precedence: u8,
    /// A float literal's value (it needs a type suffix as a method
    /// receiver).
    literal: Option<f64>,
    /// The local the code is, when it is a readable name (an input, a
    /// sine, a named node): products of two are named after them.
    name: Option<String>,
    /// The field the code reads in place (`tilt` of `parameters.tilt`).
    field: Option<String>,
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
                    LeafText::Inline { code, field } => Text {
                        field,
                        ..primary(code)
                    },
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
                        LeafText::Inline { code, field } => Text {
                            field,
                            ..primary(code)
                        },
                        LeafText::Local { hint, init } => {
                            let name = self.names.claim(&hint);
                            lines.push(bind(&name, &init));
                            local(name)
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
                let bound = (forced[i] || uses[i] >= 2) && !text.atomic;
                let named = text.name.is_some();
                texts[i] = if bound || (wanted[i].is_some() && !named) {
                    let hint = wanted[i].clone().unwrap_or_else(|| {
                        self.hint(op, &texts).unwrap_or_else(|| {
                            temporaries += 1;
                            format!("w{temporaries}")
                        })
                    });
                    let name = self.names.claim(&hint);
                    lines.push(bind(&name, &text.code));
                    local(name)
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
                    quote!(libm::fabs(#value))
                } else {
                    quote!(#value.abs())
                };
                let failure = (self.on_failure)(g, value);
                lines.push(quote! {
                    if #magnitude <= #threshold || #value.is_nan() {
                        #failure
                    }
                });
                next_guard += 1;
            }
        }
        let mut outputs = Vec::new();
        let mut output_locals = Vec::new();
        for (k, o) in tape.outputs.iter().enumerate() {
            let text = &texts[o.index()];
            match self.output_names.get(k) {
                Some(hint) if !text.atomic => {
                    let name = self.names.claim(hint);
                    lines.push(bind(&name, &text.code));
                    outputs.push(local(name.clone()).code);
                    output_locals.push(Some(name));
                }
                _ => {
                    outputs.push(text.code.clone());
                    output_locals.push(text.name.clone());
                }
            }
        }
        Printed {
            lines,
            outputs,
            output_locals,
        }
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
        lines: &mut Vec<TokenStream>,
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
        let of = &texts[arg.index()];
        let stem = match (&of.name, &of.field) {
            (Some(name), _) => name.clone(),
            // A field read in place (`parameters.tilt`): its name.
            (None, Some(field)) => field.clone(),
            _ => "angle".to_string(),
        };
        let receiver = self.receiver(of);
        let argument = &of.code;
        match (sin, cos) {
            (Some(s), Some(c)) => {
                let sn = self.names.claim(&format!("sin_{stem}"));
                let cn = self.names.claim(&format!("cos_{stem}"));
                let call = if self.libm {
                    quote!(libm::sincos(#argument))
                } else {
                    quote!(#receiver.sin_cos())
                };
                let (si, ci) = (ident(&sn), ident(&cn));
                lines.push(quote!(let (#si, #ci) = #call;));
                texts[s] = local(sn);
                texts[c] = local(cn);
                vec![s, c]
            }
            _ => {
                let is_sin = matches!(dag.op(node), Op::Sin(_));
                let f = if is_sin { "sin" } else { "cos" };
                let name = self.names.claim(&format!("{f}_{stem}"));
                let f = ident(f);
                let call = if self.libm {
                    quote!(libm::#f(#argument))
                } else {
                    quote!(#receiver.#f())
                };
                lines.push(bind(&name, &call));
                texts[node.index()] = local(name);
                vec![node.index()]
            }
        }
    }

    /// The code of an operation over its operands' texts.
    fn expression(&self, op: &Op, texts: &[Text]) -> Text {
        let t = |n: &Node| &texts[n.index()];
        match op {
            Op::Number(r) => {
                let value = eom_cas::rational_to_f64(r);
                Text {
                    literal: Some(value),
                    ..primary(float_literal(r))
                }
            }
            Op::Pi => primary(quote!(core::f64::consts::PI)),
            Op::Tolerance => primary(quote!(SINGULAR_TOLERANCE)),
            Op::Add(a, b) => binary(t(a), quote!(+), t(b), SUM),
            Op::Sub(a, b) => binary(t(a), quote!(-), t(b), SUM),
            Op::Mul(a, b) => binary(t(a), quote!(*), t(b), PRODUCT),
            Op::Div(a, b) => binary(t(a), quote!(/), t(b), PRODUCT),
            Op::Neg(a) => {
                let operand = wrap(t(a), UNARY);
                Text {
                    code: quote!(-#operand),
                    precedence: UNARY,
                    ..Text::default()
                }
            }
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
    fn call(&self, x: &Text, method: &str, libm: &str, extra: Option<TokenStream>) -> Text {
        let (method, libm, code) = (ident(method), ident(libm), &x.code);
        let code = match (self.libm, extra) {
            (false, None) => {
                let receiver = self.receiver(x);
                quote!(#receiver.#method())
            }
            (false, Some(e)) => {
                let receiver = self.receiver(x);
                quote!(#receiver.#method(#e))
            }
            (true, None) => quote!(libm::#libm(#code)),
            (true, Some(e)) => quote!(libm::#libm(#code, #e)),
        };
        Text {
            atomic: false,
            ..primary(code)
        }
    }

    /// `x` as a method receiver.
    fn receiver(&self, x: &Text) -> TokenStream {
        match x.literal {
            Some(value) => float_receiver(value),
            None => wrap(x, PRIMARY),
        }
    }

    /// A name for a node from its operands' names (`psi_dot_cos_theta`).
    fn hint(&self, op: &Op, texts: &[Text]) -> Option<String> {
        let Op::Mul(x, y) = op else { return None };
        let (a, b) = (&texts[x.index()].name, &texts[y.index()].name);
        if x == y {
            return a.as_ref().map(|a| format!("{a}_sq"));
        }
        match (a, b) {
            (Some(a), Some(b)) if a.len() + b.len() < 24 => Some(format!("{a}_{b}")),
            _ => None,
        }
    }
}

fn primary(code: TokenStream) -> Text {
    Text {
        code,
        precedence: PRIMARY,
        literal: None,
        name: None,
        field: None,
        atomic: true,
    }
}

/// A local, by its name.
fn local(name: String) -> Text {
    let id = ident(&name);
    Text {
        name: Some(name),
        ..primary(quote!(#id))
    }
}

/// `let name = value;`
fn bind(name: &str, value: &TokenStream) -> TokenStream {
    let name = ident(name);
    quote!(let #name = #value;)
}

/// `a op b`, parenthesizing so that the parse is the tape's order: the
/// left operand when it binds looser, the right one when it does not bind
/// tighter (`a − (b − c)`, `a / (b · c)`).
fn binary(a: &Text, op: TokenStream, b: &Text, precedence: u8) -> Text {
    let left = wrap(a, precedence);
    let right = &b.code;
    let right = if b.precedence <= precedence {
        quote!((#right))
    } else {
        quote!(#right)
    };
    Text {
        code: quote!(#left #op #right),
        precedence,
        ..Text::default()
    }
}

/// The code, in a `( )` group if it binds looser than `min`.
fn wrap(t: &Text, min: u8) -> TokenStream {
    let code = &t.code;
    if t.precedence < min {
        quote!((#code))
    } else {
        quote!(#code)
    }
}
