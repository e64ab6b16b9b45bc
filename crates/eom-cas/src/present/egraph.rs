//! The e-graph that searches for the best-reading form of a coefficient.
//!
//! Each e-class stands for one value; its analysis data is that value in
//! canonical form, and two classes with the same canonical form are merged
//! as soon as both exist. So equality never comes from rewrite rules, and
//! there are no commutativity or associativity rules to blow the graph up:
//! the rules only *propose shapes* (factoring, collecting by trig monomial,
//! the two uses of sin² + cos² = 1, pulling out a sign), each built from the
//! class's canonical value, and the analysis decides what they are equal to.
//! Extraction then picks, per class, the shape of least [`ReadingCost`].

use rustc_hash::FxHashMap as HashMap;
use std::time::{Duration, Instant};

use egg::{
    Analysis, Applier, CostFunction, DidMerge, EGraph, Extractor, Id, Language, PatternAst,
    RecExpr, Rewrite, Runner, SearchMatches, Searcher, Subst, Var,
};
use num_traits::{One, Signed, Zero};

use crate::atom::{Angle, Atom, Symbol};
use crate::poly::{Monomial, Poly, Term};
use crate::{Expr, Rational};

use super::shape::Shape;

/// An e-node of the presentation language.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Node {
    Num(Rational),
    Sym(Symbol),
    Add(Vec<Id>),
    Mul(Vec<Id>),
    Neg([Id; 1]),
    Pow([Id; 1], i32),
    Sin([Id; 1]),
    Cos([Id; 1]),
    Root([Id; 1], u32),
    Div([Id; 2]),
}

impl Language for Node {
    type Discriminant = std::mem::Discriminant<Node>;

    fn discriminant(&self) -> Self::Discriminant {
        std::mem::discriminant(self)
    }

    fn matches(&self, other: &Self) -> bool {
        match (self, other) {
            (Node::Num(a), Node::Num(b)) => a == b,
            (Node::Sym(a), Node::Sym(b)) => a == b,
            (Node::Add(a), Node::Add(b)) | (Node::Mul(a), Node::Mul(b)) => a.len() == b.len(),
            (Node::Pow(_, a), Node::Pow(_, b)) => a == b,
            (Node::Root(_, a), Node::Root(_, b)) => a == b,
            _ => self.discriminant() == other.discriminant(),
        }
    }

    fn children(&self) -> &[Id] {
        match self {
            Node::Num(_) | Node::Sym(_) => &[],
            Node::Add(c) | Node::Mul(c) => c,
            Node::Neg(c) | Node::Pow(c, _) | Node::Sin(c) | Node::Cos(c) | Node::Root(c, _) => c,
            Node::Div(c) => c,
        }
    }

    fn children_mut(&mut self) -> &mut [Id] {
        match self {
            Node::Num(_) | Node::Sym(_) => &mut [],
            Node::Add(c) | Node::Mul(c) => c,
            Node::Neg(c) | Node::Pow(c, _) | Node::Sin(c) | Node::Cos(c) | Node::Root(c, _) => c,
            Node::Div(c) => c,
        }
    }
}

/// The analysis: each class's canonical value, and the index that merges
/// classes of equal value.
#[derive(Default)]
pub(crate) struct Values {
    by_value: HashMap<Expr, Id>,
}

/// A class's data: its value, and the rules already expanded on it (a bit
/// per rule), so that a rule runs once per value. One class per value, so
/// the bits are the value's.
#[derive(Debug)]
pub(crate) struct ClassValue {
    value: Expr,
    done: u8,
}

type Graph = EGraph<Node, Values>;

impl Analysis<Node> for Values {
    type Data = ClassValue;

    fn make(egraph: &mut Graph, enode: &Node, _id: Id) -> ClassValue {
        let v = |i: &Id| &egraph[*i].data.value;
        let value = match enode {
            Node::Num(r) => Expr::rational(r.clone()),
            Node::Sym(s) => Expr::symbol(s.clone()),
            Node::Add(c) => Expr::sum(c.iter().map(v)),
            Node::Mul(c) => c.iter().fold(Expr::one(), |acc, i| acc.mul(v(i))),
            Node::Neg([a]) => v(a).neg(),
            Node::Pow([a], e) => v(a).powi(*e).unwrap_or_default(),
            Node::Sin([a]) => v(a).sin(),
            Node::Cos([a]) => v(a).cos(),
            Node::Root([a], i) => v(a)
                .pow(&Rational::new(1.into(), (*i).into()))
                .unwrap_or_default(),
            Node::Div([a, b]) => v(a).div(v(b)).unwrap_or_default(),
        };
        ClassValue { value, done: 0 }
    }

    fn merge(&mut self, a: &mut ClassValue, b: ClassValue) -> DidMerge {
        // Classes are only ever merged when their values are equal; what
        // was done on either is done on both. The parents need no update.
        a.done |= b.done;
        DidMerge(false, false)
    }

    fn modify(egraph: &mut Graph, id: Id) {
        match egraph
            .analysis
            .by_value
            .get(&egraph[id].data.value)
            .copied()
        {
            Some(other) if egraph.find(other) != egraph.find(id) => {
                egraph.union(id, other);
            }
            Some(_) => {}
            None => {
                let value = egraph[id].data.value.clone();
                egraph.analysis.by_value.insert(value, id);
            }
        }
    }
}

/// Adds the plain shape of a canonical expression and returns its class.
pub(crate) fn add_expr(g: &mut Graph, e: &Expr) -> Id {
    let num = add_poly(g, e.numerator());
    if e.denominator().is_empty() {
        return num;
    }
    let factors: Vec<Id> = e
        .denominator()
        .iter()
        .map(|(f, k)| {
            let f = add_poly(g, f);
            if *k == 1 {
                f
            } else {
                g.add(Node::Pow([f], *k as i32))
            }
        })
        .collect();
    let den = product(g, factors);
    g.add(Node::Div([num, den]))
}

/// The plain shape of a polynomial: a sum of monomials.
pub(crate) fn add_poly(g: &mut Graph, p: &Poly) -> Id {
    match p.terms() {
        [] => g.add(Node::Num(Rational::zero())),
        [t] => add_term(g, &t.coef, &t.mono),
        terms => {
            let ids = terms
                .iter()
                .map(|t| add_term(g, &t.coef, &t.mono))
                .collect();
            g.add(Node::Add(ids))
        }
    }
}

fn add_term(g: &mut Graph, coef: &Rational, mono: &Monomial) -> Id {
    let mut factors = Vec::new();
    if !coef.abs().is_one() || mono.is_one() {
        factors.push(g.add(Node::Num(coef.abs())));
    }
    for (atom, e) in mono.factors() {
        let base = add_atom(g, atom);
        factors.push(if *e == 1 {
            base
        } else {
            g.add(Node::Pow([base], *e))
        });
    }
    let p = product(g, factors);
    if coef.is_negative() {
        g.add(Node::Neg([p]))
    } else {
        p
    }
}

fn product(g: &mut Graph, mut factors: Vec<Id>) -> Id {
    match factors.len() {
        0 => g.add(Node::Num(Rational::one())),
        1 => factors.pop().expect("one factor"),
        _ => g.add(Node::Mul(factors)),
    }
}

fn add_atom(g: &mut Graph, atom: &Atom) -> Id {
    match atom {
        Atom::Symbol(s) => g.add(Node::Sym(s.clone())),
        Atom::Sin(a) => {
            let arg = add_angle(g, a);
            g.add(Node::Sin([arg]))
        }
        Atom::Cos(a) => {
            let arg = add_angle(g, a);
            g.add(Node::Cos([arg]))
        }
        Atom::Root { base, index } => {
            let b = add_expr(g, base);
            g.add(Node::Root([b], *index))
        }
    }
}

fn add_angle(g: &mut Graph, a: &Angle) -> Id {
    match a {
        Angle::Symbol(s) => g.add(Node::Sym(s.clone())),
        Angle::Opaque(e) => add_expr(g, e),
    }
}

/// The shape-proposing rules. Each reads a class's canonical value and adds
/// an equal shape built from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Rule {
    /// content × primitive part: `C ψ̇ c + C φ̇ → C(ψ̇ c + φ̇)`.
    Factor,
    /// Terms grouped by their trigonometric monomial:
    /// `C s c − A s c → (C − A) s c`.
    CollectTrig,
    /// Terms grouped by their non-trigonometric monomial.
    CollectSymbols,
    /// Every cos²ⁱ made homogeneous with sin² + cos² = 1:
    /// `A + (C − A) c² → A s² + C c²`.
    Homogenize,
    /// Every cos² replaced by 1 − sin².
    CosToSin,
    /// A sum written as the negation of its opposite.
    Negate,
}

// Each rule has a bit in a class's `done: u8`.
const _: () = assert!(RULES.len() <= 8);

const RULES: [Rule; 6] = [
    Rule::Factor,
    Rule::CollectTrig,
    Rule::CollectSymbols,
    Rule::Homogenize,
    Rule::CosToSin,
    Rule::Negate,
];

impl Rule {
    /// This rule's bit in [`ClassValue::done`].
    fn bit(self) -> u8 {
        1 << self as u8
    }

    fn name(self) -> &'static str {
        match self {
            Rule::Factor => "factor",
            Rule::CollectTrig => "collect-trig",
            Rule::CollectSymbols => "collect-symbols",
            Rule::Homogenize => "pythagoras-homogenize",
            Rule::CosToSin => "pythagoras-cos-to-sin",
            Rule::Negate => "negate",
        }
    }

    /// Adds this rule's shape for `value`, returning its class.
    fn propose(self, g: &mut Graph, value: &Poly) -> Option<Id> {
        match self {
            Rule::Factor => factor(g, value),
            Rule::CollectTrig => collect(g, value, |a| matches!(a, Atom::Sin(_) | Atom::Cos(_))),
            Rule::CollectSymbols => {
                collect(g, value, |a| !matches!(a, Atom::Sin(_) | Atom::Cos(_)))
            }
            Rule::Homogenize => pythagoras(g, value, homogenized_group),
            Rule::CosToSin => pythagoras(g, value, sine_group),
            Rule::Negate => {
                let opposite = add_poly(g, &value.neg());
                Some(g.add(Node::Neg([opposite])))
            }
        }
    }
}

impl Searcher<Node, Values> for Rule {
    fn search_eclass_with_limit(
        &self,
        egraph: &Graph,
        eclass: Id,
        _limit: usize,
    ) -> Option<SearchMatches<'_, Node>> {
        let data = &egraph[eclass].data;
        let applicable = data.done & self.bit() == 0
            && data.value.is_polynomial()
            && data.value.numerator().terms().len() >= 2;
        applicable.then(|| SearchMatches {
            eclass,
            substs: vec![Subst::default()],
            ast: None,
        })
    }

    fn vars(&self) -> Vec<Var> {
        Vec::new()
    }
}

impl Applier<Node, Values> for Rule {
    fn apply_one(
        &self,
        egraph: &mut Graph,
        eclass: Id,
        _subst: &Subst,
        _ast: Option<&PatternAst<Node>>,
        _rule: egg::Symbol,
    ) -> Vec<Id> {
        let data = &mut egraph[eclass].data;
        if data.done & self.bit() != 0 {
            return Vec::new();
        }
        data.done |= self.bit();
        let value = data.value.clone();
        let Some(id) = self.propose(egraph, value.numerator()) else {
            return Vec::new();
        };
        // The analysis computed the proposal's value independently; only an
        // equal value may join the class.
        if egraph[id].data.value == value && egraph.union(eclass, id) {
            vec![eclass]
        } else {
            Vec::new()
        }
    }
}

/// content × primitive part, with the content taken positive: the sign
/// then sits inside (`4 m g l (C − A)`), and the negated variant
/// `−4 m g l (A − C)` is proposed too, for extraction to weigh.
fn factor(g: &mut Graph, p: &Poly) -> Option<Id> {
    let (coef, mono) = p.content();
    let positive = coef.abs();
    if positive.is_one() && mono.is_one() {
        return None;
    }
    let inner = p.div_content(&positive, &mono);
    let content = add_term(g, &positive, &mono);
    let inner_id = add_poly(g, &inner);
    let plain = g.add(Node::Mul(vec![content, inner_id]));
    let opposite = add_poly(g, &inner.neg());
    let negated_product = g.add(Node::Mul(vec![content, opposite]));
    let negated = g.add(Node::Neg([negated_product]));
    g.union(plain, negated);
    Some(plain)
}

/// Groups the terms by the part of their monomial whose atoms satisfy
/// `key`; each group's cofactor becomes its own class.
fn collect(g: &mut Graph, p: &Poly, key: impl Fn(&Atom) -> bool) -> Option<Id> {
    let mut groups: Vec<(Monomial, Vec<Term>)> = Vec::new();
    for t in p.terms() {
        let (k, rest): (Vec<_>, Vec<_>) =
            t.mono.factors().iter().cloned().partition(|(a, _)| key(a));
        let k = Monomial(k);
        let rest = Term {
            mono: Monomial(rest),
            coef: t.coef.clone(),
        };
        match groups.iter_mut().find(|(m, _)| *m == k) {
            Some((_, ts)) => ts.push(rest),
            None => groups.push((k, vec![rest])),
        }
    }
    if groups.iter().all(|(_, ts)| ts.len() == 1) {
        return None;
    }
    let terms: Vec<Id> = groups
        .into_iter()
        .map(|(k, ts)| {
            let cofactor = add_poly(g, &Poly::from_unsorted(ts));
            let k = add_term(g, &Rational::one(), &k);
            g.add(Node::Mul(vec![cofactor, k]))
        })
        .collect();
    Some(if terms.len() == 1 {
        terms[0]
    } else {
        g.add(Node::Add(terms))
    })
}

/// One trig-parity group of a polynomial for one angle: the coefficients
/// `g_i` of `sin^σ cos^(π+2i)`.
struct ParityGroup {
    sin_exp: i32,
    cos_parity: i32,
    coefficients: Vec<Poly>,
}

/// Rewrites the polynomial with sin² + cos² = 1 used on one angle, each
/// parity group rewritten by `rewrite` into (sin exponent, cos exponent,
/// coefficient) terms.
fn pythagoras(
    g: &mut Graph,
    p: &Poly,
    rewrite: fn(&ParityGroup) -> Vec<(i32, i32, Poly)>,
) -> Option<Id> {
    let angle = p.terms().iter().find_map(|t| {
        t.mono.factors().iter().find_map(|(a, e)| match a {
            Atom::Cos(angle) if *e >= 2 => Some(angle.clone()),
            _ => None,
        })
    })?;
    let groups = parity_groups(p, &angle);
    let sin = add_atom(g, &Atom::Sin(angle.clone()));
    let cos = add_atom(g, &Atom::Cos(angle));
    let mut terms = Vec::new();
    for group in &groups {
        for (s, c, coef) in rewrite(group) {
            if coef.is_zero() {
                continue;
            }
            let mut factors = vec![add_poly(g, &coef)];
            for (base, e) in [(sin, s), (cos, c)] {
                match e {
                    0 => {}
                    1 => factors.push(base),
                    _ => factors.push(g.add(Node::Pow([base], e))),
                }
            }
            terms.push(g.add(Node::Mul(factors)));
        }
    }
    Some(match terms.len() {
        0 => g.add(Node::Num(Rational::zero())),
        1 => terms[0],
        _ => g.add(Node::Add(terms)),
    })
}

fn parity_groups(p: &Poly, angle: &Angle) -> Vec<ParityGroup> {
    let sin = Atom::Sin(angle.clone());
    let cos = Atom::Cos(angle.clone());
    let mut groups: Vec<ParityGroup> = Vec::new();
    for t in p.terms() {
        let (s, c) = (t.mono.exponent(&sin), t.mono.exponent(&cos));
        let rest = Monomial(
            t.mono
                .factors()
                .iter()
                .filter(|(a, _)| *a != sin && *a != cos)
                .cloned()
                .collect(),
        );
        let i = (c / 2) as usize;
        let index = groups
            .iter()
            .position(|gr| gr.sin_exp == s && gr.cos_parity == c % 2)
            .unwrap_or_else(|| {
                groups.push(ParityGroup {
                    sin_exp: s,
                    cos_parity: c % 2,
                    coefficients: Vec::new(),
                });
                groups.len() - 1
            });
        let coefficients = &mut groups[index].coefficients;
        if coefficients.len() <= i {
            coefficients.resize(i + 1, Poly::zero());
        }
        coefficients[i] = coefficients[i].add(&Poly::term(rest, t.coef.clone()));
    }
    groups
}

fn binomial(n: usize, k: usize) -> Rational {
    (0..k).fold(Rational::one(), |acc, i| {
        acc * Rational::from_integer((n - i).into()) / Rational::from_integer((i + 1).into())
    })
}

/// Σᵢ gᵢ c²ⁱ (s² + c²)^(d−i) = Σₖ hₖ s²ᵏ c^(2(d−k)), hₖ = Σ_{i≤d−k} gᵢ C(d−i, k).
fn homogenized_group(group: &ParityGroup) -> Vec<(i32, i32, Poly)> {
    let d = group.coefficients.len() - 1;
    (0..=d)
        .map(|k| {
            let h = (0..=d - k).fold(Poly::zero(), |acc, i| {
                acc.add(&group.coefficients[i].scale(&binomial(d - i, k)))
            });
            let (s, c) = (2 * k as i32, 2 * (d - k) as i32);
            (group.sin_exp + s, group.cos_parity + c, h)
        })
        .collect()
}

/// Σᵢ gᵢ (1 − s²)ⁱ = Σₖ (−1)ᵏ (Σ_{i≥k} gᵢ C(i, k)) s²ᵏ.
fn sine_group(group: &ParityGroup) -> Vec<(i32, i32, Poly)> {
    let d = group.coefficients.len() - 1;
    (0..=d)
        .map(|k| {
            let sign = if k % 2 == 0 {
                Rational::one()
            } else {
                -Rational::one()
            };
            let h = (k..=d).fold(Poly::zero(), |acc, i| {
                acc.add(&group.coefficients[i].scale(&(binomial(i, k) * &sign)))
            });
            (group.sin_exp + 2 * k as i32, group.cos_parity, h)
        })
        .collect()
}

/// What a reader pays for a shape: subtractions first, then operations,
/// then symbols written. Compared lexicographically.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub(crate) struct ReadingCost {
    subtractions: u32,
    operations: u32,
    leaves: u32,
}

impl std::ops::Add for ReadingCost {
    type Output = ReadingCost;
    fn add(self, o: ReadingCost) -> ReadingCost {
        ReadingCost {
            subtractions: self.subtractions + o.subtractions,
            operations: self.operations + o.operations,
            leaves: self.leaves + o.leaves,
        }
    }
}

struct Reading;

impl CostFunction<Node> for Reading {
    type Cost = ReadingCost;

    fn cost<C>(&mut self, enode: &Node, mut costs: C) -> ReadingCost
    where
        C: FnMut(Id) -> ReadingCost,
    {
        let own = match enode {
            Node::Num(r) => ReadingCost {
                subtractions: 0,
                operations: u32::from(!r.is_integer()),
                leaves: 1,
            },
            Node::Sym(_) => ReadingCost {
                subtractions: 0,
                operations: 0,
                leaves: 1,
            },
            Node::Neg(_) => ReadingCost {
                subtractions: 1,
                operations: 0,
                leaves: 0,
            },
            Node::Add(c) | Node::Mul(c) => ReadingCost {
                subtractions: 0,
                operations: c.len().saturating_sub(1) as u32,
                leaves: 0,
            },
            _ => ReadingCost {
                subtractions: 0,
                operations: 1,
                leaves: 0,
            },
        };
        enode.fold(own, |acc, id| acc + costs(id))
    }
}

/// Limits of one search. The node and iteration limits bind first; the
/// time limit is a safety net only.
#[derive(Clone, Copy, Debug)]
pub struct SearchLimits {
    /// Most terms of the sums handed to one search: a larger input is
    /// printed plain, since the rules' work grows with it and the reading a
    /// search finds for a sum of hundreds of terms is not one anybody reads
    /// (a ten-link chain's mass matrix).
    pub terms: usize,
    /// Most e-nodes all the searches of one presenter build together.
    pub total_nodes: usize,
    /// Most e-nodes.
    pub nodes: usize,
    /// Most rule iterations.
    pub iterations: usize,
    /// Wall-clock safety net; when it fires the plain form is used, so that
    /// output never depends on machine load.
    pub time: Duration,
}

impl Default for SearchLimits {
    fn default() -> Self {
        SearchLimits {
            terms: 400,
            total_nodes: 250_000,
            nodes: 20_000,
            iterations: 6,
            time: Duration::from_secs(5),
        }
    }
}

/// Why a search stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    /// No rule proposed anything new.
    Saturated,
    /// The iteration limit was reached.
    IterationLimit(usize),
    /// The node limit was reached.
    NodeLimit(usize),
    /// The time limit fired: the plain canonical form was used instead.
    TimeLimit,
    /// The input had this many terms, more than
    /// [`SearchLimits::terms`]: not searched, the plain form is used.
    TermLimit(usize),
    /// The presenter's searches had built this many nodes
    /// ([`SearchLimits::total_nodes`]): not searched, the plain form is
    /// used.
    BudgetSpent(usize),
    /// The search was not needed (a single term) or failed.
    Other(String),
}

/// What a search did.
#[derive(Clone, Debug)]
pub struct SearchReport {
    /// Why it stopped.
    pub stop_reason: StopReason,
    /// Rule iterations run.
    pub iterations: usize,
    /// E-nodes at the end.
    pub nodes: usize,
    /// E-classes at the end.
    pub classes: usize,
}

/// The message of the hook that enforces [`SearchLimits::time`].
const TIME_LIMIT: &str = "time limit";

/// Finds the best-reading shape of each polynomial in `roots`, in one
/// shared e-graph. Returns `None` for a root whose search hit the time
/// limit (the caller then uses the plain form).
pub(crate) fn best_shapes(
    roots: &[Poly],
    limits: SearchLimits,
) -> (Vec<Option<Shape>>, SearchReport) {
    let terms: usize = roots.iter().map(|p| p.terms().len()).sum();
    if terms > limits.terms {
        let report = SearchReport {
            stop_reason: StopReason::TermLimit(terms),
            iterations: 0,
            nodes: 0,
            classes: 0,
        };
        return (vec![None; roots.len()], report);
    }
    let mut graph = Graph::new(Values::default());
    let ids: Vec<Id> = roots.iter().map(|p| add_poly(&mut graph, p)).collect();
    let rules: Vec<Rewrite<Node, Values>> = RULES
        .iter()
        .map(|r| Rewrite::new(r.name(), *r, *r).expect("a rule with no variables"))
        .collect();
    // egg times its phases with `quanta`, whose first clock calibrates the
    // processor's counter for about a millisecond: a tenth of a whole
    // `eom derive`. The search runs under a mock clock instead, and the
    // time limit is a hook on the standard clock, checked every iteration
    // (the node limit bounds the work of one).
    let (mock_clock, _) = quanta::Clock::mock();
    let started = Instant::now();
    let runner = quanta::with_clock(&mock_clock, || {
        Runner::default()
            .with_egraph(graph)
            .with_node_limit(limits.nodes)
            .with_iter_limit(limits.iterations)
            .with_time_limit(Duration::MAX)
            .with_hook(move |_| {
                if started.elapsed() > limits.time {
                    Err(TIME_LIMIT.to_string())
                } else {
                    Ok(())
                }
            })
            .run(&rules)
    });
    let stop_reason = match runner.stop_reason {
        Some(egg::StopReason::Saturated) => StopReason::Saturated,
        Some(egg::StopReason::IterationLimit(n)) => StopReason::IterationLimit(n),
        Some(egg::StopReason::NodeLimit(n)) => StopReason::NodeLimit(n),
        Some(egg::StopReason::TimeLimit(_)) => StopReason::TimeLimit,
        Some(egg::StopReason::Other(s)) if s == TIME_LIMIT => StopReason::TimeLimit,
        Some(egg::StopReason::Other(s)) => StopReason::Other(s),
        None => StopReason::Other("not run".into()),
    };
    let report = SearchReport {
        iterations: runner.iterations.len(),
        nodes: runner.egraph.total_number_of_nodes(),
        classes: runner.egraph.number_of_classes(),
        stop_reason,
    };
    if report.stop_reason == StopReason::TimeLimit {
        return (vec![None; roots.len()], report);
    }
    let extractor = Extractor::new(&runner.egraph, Reading);
    let shapes = ids
        .iter()
        .map(|id| {
            let (_, expr) = extractor.find_best(runner.egraph.find(*id));
            Some(to_shape(&expr, expr.root()))
        })
        .collect();
    (shapes, report)
}

/// Converts an extracted term to a shape, flattening nested sums and
/// products.
fn to_shape(expr: &RecExpr<Node>, id: Id) -> Shape {
    let node = &expr[id];
    let child = |i: &Id| to_shape(expr, *i);
    match node {
        Node::Num(r) => Shape::Number(r.clone()),
        Node::Sym(s) => Shape::Symbol(s.clone()),
        Node::Add(c) => Shape::Sum(flatten(c.iter().map(child), |s| match s {
            Shape::Sum(ts) => Some(ts),
            _ => None,
        })),
        Node::Mul(c) => {
            let factors = flatten(c.iter().map(child), |s| match s {
                Shape::Product(fs) => Some(fs),
                _ => None,
            });
            super::order::product(factors)
        }
        Node::Neg([a]) => child(a).negate(),
        Node::Pow([a], e) => child(a).pow(*e),
        Node::Sin([a]) => Shape::Sin(Box::new(child(a))),
        Node::Cos([a]) => Shape::Cos(Box::new(child(a))),
        Node::Root([a], i) => Shape::Root(Box::new(child(a)), *i),
        Node::Div([a, b]) => Shape::Quotient(Box::new(child(a)), Box::new(child(b))),
    }
}

fn flatten(
    items: impl Iterator<Item = Shape>,
    open: impl Fn(Shape) -> Option<Vec<Shape>>,
) -> Vec<Shape>
where
{
    let mut out = Vec::new();
    for s in items {
        let probe = s.clone();
        match open(probe) {
            Some(inner) => out.extend(inner),
            None => out.push(s),
        }
    }
    out
}
