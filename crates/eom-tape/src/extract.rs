//! The computing form of an expression: the extraction by computing cost
//! (floating-point operations, shared subexpressions counted once), as
//! opposed to the presenter's reading cost.
//!
//! An expression is split into a polynomial over the *inputs* (coordinates,
//! rates, sin and cos of coordinates, time) whose coefficients are
//! *constants* (anything of parameters only: `C/A`, `(A − C)/A`, `m g l/A`),
//! over a denominator. Constants are computed once per parameter set (the
//! caller's [`Inputs::constant`] decides where), so a term costs one
//! multiplication for its coefficient at most. The polynomial is then built
//! multivariate-Horner style: the monomial common to every term is pulled
//! out, then the sum is split as `v·Q + R` on an input `v`, or `κ·Q + R` on
//! a constant `κ`, that several terms share. Which split to take is decided
//! by trying each (up to a budget) and counting the flops the trial adds to
//! the DAG *as it already is*: a split that reuses what earlier expressions
//! built is cheaper, which is how subexpressions end up shared across a
//! whole function. Every sum built is remembered by its exact value (and
//! its negation), so an equal sum met again, however it arose, is one node.

use std::collections::{BTreeMap, HashMap};

use num_traits::{One, Signed as _, Zero};

use eom_cas::{Angle, Atom, Expr, Monomial, Poly, Rational, Symbol};

use super::dag::{Dag, Node, Op, Signed};

/// What the extractor reads as inputs and how it gets constants.
pub(crate) trait Inputs {
    /// Whether the atom is a constant (goes into a coefficient) rather
    /// than an input (is computed with).
    fn is_constant(&self, atom: &Atom) -> bool;
    /// The node of an input symbol.
    fn symbol(&mut self, dag: &mut Dag, symbol: &Symbol) -> Signed;
    /// The node of a constant coefficient that is not a rational.
    fn constant(&mut self, dag: &mut Dag, value: &Expr) -> Signed;
}

/// One term of a split polynomial: an input monomial (positive powers)
/// with its constant coefficient.
pub(crate) type SplitTerm = (Mono, Expr);

/// A denominator factor that can vanish, as built.
#[derive(Clone, Debug)]
pub(crate) struct Denominator {
    /// Its node.
    pub node: Signed,
    /// Its value.
    pub factor: Expr,
    /// Its split terms (for the scale of the singularity check).
    pub terms: Vec<SplitTerm>,
}

/// How many trial builds one top-level expression may spend.
const TRIAL_BUDGET: usize = 400;
/// How many splits are tried at each level.
const CANDIDATES_TRIED: usize = 4;

/// The extractor over one DAG.
pub(crate) struct Extractor<'a, I: Inputs> {
    pub dag: &'a mut Dag,
    pub inputs: &'a mut I,
    /// The value of every sum built, to its node (positive sign).
    sums: HashMap<Vec<SplitTerm>, Node>,
    /// Built input monomials of degree ≥ 2, in creation order.
    monomials: Vec<(Mono, Node)>,
    /// Undo logs, for rollback after a trial.
    sum_log: Vec<Vec<SplitTerm>>,
    budget: usize,
}

/// A mark to roll an extractor back to.
struct Mark {
    dag: usize,
    sums: usize,
    monomials: usize,
}

/// A way to split a sum.
#[derive(Clone, Debug)]
enum Split {
    /// On an input atom.
    Input(Atom),
    /// On a constant (a primitive coefficient).
    Constant(Expr),
}

impl<'a, I: Inputs> Extractor<'a, I> {
    pub fn new(dag: &'a mut Dag, inputs: &'a mut I) -> Self {
        Extractor {
            dag,
            inputs,
            sums: HashMap::new(),
            monomials: Vec::new(),
            sum_log: Vec::new(),
            budget: TRIAL_BUDGET,
        }
    }

    fn mark(&self) -> Mark {
        Mark {
            dag: self.dag.checkpoint(),
            sums: self.sum_log.len(),
            monomials: self.monomials.len(),
        }
    }

    fn rollback(&mut self, m: &Mark) {
        self.dag.rollback(m.dag);
        for key in self.sum_log.drain(m.sums..) {
            self.sums.remove(&key);
        }
        self.monomials.truncate(m.monomials);
    }

    /// The value of `e`, and the denominator factors that can vanish.
    pub fn expr(&mut self, e: &Expr) -> (Signed, Vec<Denominator>) {
        self.budget = TRIAL_BUDGET;
        let (numerator, cleared, constant_den, variable_den) = self.split_expr(e);
        let numerator = numerator
            .into_iter()
            .map(|(m, c)| (m, divide(&c, &constant_den)))
            .collect::<Vec<_>>();
        let value = self.sum(&group(numerator));
        let mut dens = Vec::new();
        for (factor, k) in &variable_den {
            let terms = self.split_poly(factor);
            let node = self.sum(&terms);
            dens.push((
                Denominator {
                    node,
                    factor: Expr::from_poly(factor.clone()),
                    terms,
                },
                *k,
            ));
        }
        for (atom, k) in cleared.factors() {
            let node = self.atom(atom);
            let mono = Mono::atom(atom.clone(), 1);
            dens.push((
                Denominator {
                    node,
                    factor: Expr::from_poly(Poly::atom(atom.clone())),
                    terms: vec![(mono, Expr::one())],
                },
                *k as u32,
            ));
        }
        if dens.is_empty() {
            return (value, Vec::new());
        }
        let mut product: Option<Signed> = None;
        for (d, k) in &dens {
            for _ in 0..*k {
                product = Some(match product {
                    None => d.node,
                    Some(p) => self.dag.product(p, d.node),
                });
            }
        }
        let quotient = self
            .dag
            .quotient(value, product.expect("a denominator factor"));
        (quotient, dens.into_iter().map(|(d, _)| d).collect())
    }

    /// The value of a polynomial of inputs with constant coefficients.
    pub fn polynomial_terms(&mut self, terms: &[SplitTerm]) -> Signed {
        self.budget = TRIAL_BUDGET;
        self.sum(terms)
    }

    /// `e` as input monomials with constant coefficients, the input
    /// monomial cleared from negative powers, the constant part of the
    /// denominator and its input factors.
    #[allow(clippy::type_complexity)]
    fn split_expr(&self, e: &Expr) -> (Vec<SplitTerm>, Mono, Expr, Vec<(Poly, u32)>) {
        let mut lowest: BTreeMap<Atom, i32> = BTreeMap::new();
        let mut terms = Vec::new();
        for t in e.numerator().terms() {
            let (constant, input) = self.split_monomial(&t.mono);
            for (a, k) in input.factors() {
                if *k < 0 {
                    let entry = lowest.entry(a.clone()).or_insert(0);
                    *entry = (*entry).min(*k);
                }
            }
            terms.push((input, coefficient(&t.coef, constant)));
        }
        let cleared = Mono::new(lowest.iter().map(|(a, k)| (a.clone(), -k)));
        let terms = terms
            .into_iter()
            .map(|(m, c)| (m.times(&cleared), c))
            .collect();
        let mut constant_den = Expr::one();
        let mut variable_den = Vec::new();
        for (f, k) in e.denominator() {
            if f.terms().iter().all(|t| {
                t.mono
                    .factors()
                    .iter()
                    .all(|(a, _)| self.inputs.is_constant(a))
            }) {
                let fk = Expr::from_poly(f.clone())
                    .powi(*k as i32)
                    .expect("a positive power");
                constant_den = constant_den.mul(&fk);
            } else {
                variable_den.push((f.clone(), *k));
            }
        }
        (terms, cleared, constant_den, variable_den)
    }

    /// A polynomial as grouped input monomials with constant coefficients.
    fn split_poly(&self, p: &Poly) -> Vec<SplitTerm> {
        let terms = p
            .terms()
            .iter()
            .map(|t| {
                let (constant, input) = self.split_monomial(&t.mono);
                (input, coefficient(&t.coef, constant))
            })
            .collect();
        group(terms)
    }

    fn split_monomial(&self, m: &Monomial) -> (Mono, Mono) {
        let (constant, input): (Vec<_>, Vec<_>) = m
            .factors()
            .iter()
            .cloned()
            .partition(|(a, _)| self.inputs.is_constant(a));
        (Mono::new(constant), Mono::new(input))
    }

    /// The node of a sum of split terms.
    fn sum(&mut self, terms: &[SplitTerm]) -> Signed {
        match terms {
            [] => return self.dag.number(&Rational::zero()),
            [(m, c)] => return self.term(m, c),
            _ => {}
        }
        if let Some(n) = self.sums.get(terms) {
            return Signed::plus(*n);
        }
        let negated = negation(terms);
        if let Some(n) = self.sums.get(&negated) {
            return Signed::plus(*n).negated();
        }
        let result = self.sum_uncached(terms);
        let positive = if result.negative {
            negated
        } else {
            terms.to_vec()
        };
        self.sums.insert(positive.clone(), result.node);
        self.sum_log.push(positive);
        result
    }

    fn sum_uncached(&mut self, terms: &[SplitTerm]) -> Signed {
        let common = terms[1..]
            .iter()
            .fold(terms[0].0.clone(), |g, (m, _)| g.gcd(m));
        if !common.is_one() {
            let inner: Vec<SplitTerm> = terms
                .iter()
                .map(|(m, c)| (m.divided(&common), c.clone()))
                .collect();
            let factor = self.monomial(&common);
            let rest = self.sum(&inner);
            return self.dag.product(factor, rest);
        }
        let candidates = candidates(terms);
        if candidates.is_empty() {
            return self.plain_sum(terms);
        }
        let best = if candidates.len() == 1 || self.budget == 0 {
            0
        } else {
            let mut best = (usize::MAX, 0);
            for (i, split) in candidates.iter().take(CANDIDATES_TRIED).enumerate() {
                if self.budget == 0 {
                    break;
                }
                self.budget -= 1;
                let mark = self.mark();
                self.split_on(terms, split);
                let cost = self.dag.flops_since(mark.dag);
                self.rollback(&mark);
                if cost < best.0 {
                    best = (cost, i);
                }
            }
            best.1
        };
        self.split_on(terms, &candidates[best])
    }

    /// `v·Q + R` or `κ·Q + R`.
    fn split_on(&mut self, terms: &[SplitTerm], split: &Split) -> Signed {
        let mut with = Vec::new();
        let mut without = Vec::new();
        for (m, c) in terms {
            match split {
                Split::Input(atom) if m.exponent(atom) > 0 => {
                    with.push((m.divided(&Mono::atom(atom.clone(), 1)), c.clone()));
                }
                Split::Constant(k) => match c.div(k).and_then(|r| r.as_rational()) {
                    Some(r) => with.push((m.clone(), Expr::rational(r))),
                    None => without.push((m.clone(), c.clone())),
                },
                _ => without.push((m.clone(), c.clone())),
            }
        }
        let factor = match split {
            Split::Input(atom) => self.atom(atom),
            Split::Constant(k) => self.inputs.constant(self.dag, k),
        };
        let inner = self.sum(&with);
        let part = self.dag.product(factor, inner);
        if without.is_empty() {
            return part;
        }
        let rest = self.sum(&without);
        self.dag.sum(part, rest)
    }

    /// A sum with no shared factor: positive terms first, then the
    /// negative ones subtracted.
    fn plain_sum(&mut self, terms: &[SplitTerm]) -> Signed {
        let mut built: Vec<Signed> = terms.iter().map(|(m, c)| self.term(m, c)).collect();
        built.sort_by_key(|s| s.negative);
        let mut acc = built[0];
        for s in &built[1..] {
            acc = self.dag.sum(acc, *s);
        }
        acc
    }

    /// `c·m`.
    fn term(&mut self, m: &Mono, c: &Expr) -> Signed {
        let coefficient = self.coefficient(c);
        if m.is_one() {
            return coefficient.unwrap_or_else(|| {
                self.dag
                    .number(&c.as_rational().expect("a unit coefficient"))
            });
        }
        let mono = self.monomial(m);
        match coefficient {
            Some(k) => self.dag.product(k, mono),
            None if c.as_rational().is_some_and(|r| r.is_negative()) => mono.negated(),
            None => mono,
        }
    }

    /// The node of a coefficient, `None` when it is ±1.
    fn coefficient(&mut self, c: &Expr) -> Option<Signed> {
        match c.as_rational() {
            Some(r) if r.abs().is_one() => None,
            Some(r) => Some(self.dag.number(&r)),
            None => Some(self.inputs.constant(self.dag, c)),
        }
    }

    /// The node of an input monomial: the largest monomial already built
    /// that divides it, times the rest.
    fn monomial(&mut self, m: &Mono) -> Signed {
        if let [(atom, 1)] = m.factors() {
            return self.atom(atom);
        }
        if let Some((_, n)) = self.monomials.iter().find(|(b, _)| b == m) {
            return Signed::plus(*n);
        }
        let divisor = self
            .monomials
            .iter()
            .filter(|(b, _)| m.divisible_by(b))
            .max_by_key(|(b, _)| b.degree())
            .map(|(b, n)| (b.clone(), *n));
        let (left, right) = match divisor {
            Some((b, n)) => (Signed::plus(n), m.divided(&b)),
            None => {
                let (atom, k) = m.factors().last().expect("a non-unit monomial").clone();
                if k >= 2 && m.factors().len() == 1 {
                    let half = Mono::atom(atom, k / 2);
                    (self.monomial(&half), m.divided(&half))
                } else {
                    let last = Mono::atom(atom, 1);
                    (self.monomial(&m.divided(&last)), last)
                }
            }
        };
        let right = self.monomial(&right);
        let product = self.dag.product(left, right);
        let node = self.dag.materialize(product);
        self.monomials.push((m.clone(), node));
        Signed::plus(node)
    }

    /// The node of an input atom.
    pub fn atom(&mut self, a: &Atom) -> Signed {
        match a {
            Atom::Symbol(s) => self.inputs.symbol(self.dag, s),
            Atom::Sin(angle) | Atom::Cos(angle) => {
                let arg = match angle {
                    Angle::Symbol(s) => self.inputs.symbol(self.dag, s),
                    Angle::Opaque(e) => self.expr(e).0,
                };
                let arg = self.dag.materialize(arg);
                let op = if matches!(a, Atom::Sin(_)) {
                    Op::Sin(arg)
                } else {
                    Op::Cos(arg)
                };
                Signed::plus(self.dag.add_op(op))
            }
            Atom::Root { base, index } => {
                let b = self.expr(base).0;
                let b = self.dag.materialize(b);
                let op = match index {
                    2 => Op::Sqrt(b),
                    3 => Op::Cbrt(b),
                    n => Op::Root(b, *n),
                };
                Signed::plus(self.dag.add_op(op))
            }
        }
    }
}

/// `coef · constant` as an expression.
fn coefficient(coef: &Rational, constant: Mono) -> Expr {
    constant.value().scale(coef)
}

fn divide(c: &Expr, d: &Expr) -> Expr {
    if d.as_rational().is_some_and(|r| r.is_one()) {
        c.clone()
    } else {
        c.div(d).expect("a nonzero constant denominator")
    }
}

/// Merges terms of equal monomials (summing their coefficients), sorted
/// by monomial, zeros dropped.
fn group(terms: Vec<SplitTerm>) -> Vec<SplitTerm> {
    let mut by: BTreeMap<Mono, Expr> = BTreeMap::new();
    for (m, c) in terms {
        let entry = by.entry(m).or_insert_with(Expr::zero);
        *entry = entry.add(&c);
    }
    by.into_iter().filter(|(_, c)| !c.is_zero()).collect()
}

/// The terms of the negated sum. Terms are grouped and sorted by
/// monomial and coefficients are canonical, so equal lists are equal sums:
/// the lists are the cache keys.
fn negation(terms: &[SplitTerm]) -> Vec<SplitTerm> {
    terms.iter().map(|(m, c)| (m.clone(), c.neg())).collect()
}

/// The splits worth trying, best guesses first: inputs in at least two
/// terms (by how many terms, then total degree), then constants shared by
/// at least two coefficients.
fn candidates(terms: &[SplitTerm]) -> Vec<Split> {
    let mut inputs: BTreeMap<Atom, (usize, i32)> = BTreeMap::new();
    for (m, _) in terms {
        for (a, k) in m.factors() {
            let e = inputs.entry(a.clone()).or_insert((0, 0));
            e.0 += 1;
            e.1 += k;
        }
    }
    let mut ranked: Vec<(Atom, (usize, i32))> =
        inputs.into_iter().filter(|(_, (n, _))| *n >= 2).collect();
    ranked.sort_by_key(|(_, rank)| std::cmp::Reverse(*rank));
    let mut out: Vec<Split> = ranked.into_iter().map(|(a, _)| Split::Input(a)).collect();
    let mut constants: Vec<(Expr, usize)> = Vec::new();
    for (_, c) in terms {
        if c.as_rational().is_some() {
            continue;
        }
        let p = primitive(c);
        match constants.iter_mut().find(|(k, _)| *k == p) {
            Some((_, n)) => *n += 1,
            None => constants.push((p, 1)),
        }
    }
    constants.retain(|(_, n)| *n >= 2);
    constants.sort_by_key(|(_, n)| std::cmp::Reverse(*n));
    out.extend(constants.into_iter().map(|(k, _)| Split::Constant(k)));
    out
}

/// A constant with its rational content (and sign) divided out.
pub(crate) fn primitive(c: &Expr) -> Expr {
    let (r, _) = c.numerator().content();
    if r.is_zero() {
        return c.clone();
    }
    c.scale(&r.recip())
}

/// A monomial of inputs: atoms with their exponents, sorted by atom, no
/// zero exponent.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub(crate) struct Mono(Vec<(Atom, i32)>);

impl Mono {
    /// The product of the factors (merging equal atoms).
    pub fn new(factors: impl IntoIterator<Item = (Atom, i32)>) -> Mono {
        let mut map: BTreeMap<Atom, i32> = BTreeMap::new();
        for (a, k) in factors {
            *map.entry(a).or_insert(0) += k;
        }
        Mono(map.into_iter().filter(|(_, k)| *k != 0).collect())
    }

    /// One atom to a power.
    pub fn atom(a: Atom, k: i32) -> Mono {
        Mono::new([(a, k)])
    }

    /// The factors.
    pub fn factors(&self) -> &[(Atom, i32)] {
        &self.0
    }

    /// Whether it is 1.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// The exponent of an atom.
    pub fn exponent(&self, a: &Atom) -> i32 {
        self.0
            .iter()
            .find(|(b, _)| b == a)
            .map(|(_, k)| *k)
            .unwrap_or(0)
    }

    /// The sum of the exponents.
    pub fn degree(&self) -> i32 {
        self.0.iter().map(|(_, k)| k).sum()
    }

    /// The product.
    pub fn times(&self, other: &Mono) -> Mono {
        Mono::new(self.0.iter().chain(&other.0).cloned())
    }

    /// The common positive part.
    pub fn gcd(&self, other: &Mono) -> Mono {
        Mono::new(self.0.iter().filter_map(|(a, k)| {
            let j = other.exponent(a);
            (j > 0 && *k > 0).then(|| (a.clone(), (*k).min(j)))
        }))
    }

    /// The quotient.
    pub fn divided(&self, other: &Mono) -> Mono {
        Mono::new(
            self.0
                .iter()
                .cloned()
                .chain(other.0.iter().map(|(a, k)| (a.clone(), -k))),
        )
    }

    /// Whether `other` divides it.
    pub fn divisible_by(&self, other: &Mono) -> bool {
        other.0.iter().all(|(a, k)| self.exponent(a) >= *k)
    }

    /// Its exact value.
    pub fn value(&self) -> Expr {
        self.0.iter().fold(Expr::one(), |acc, (a, k)| {
            acc.mul(
                &Expr::from_poly(Poly::atom(a.clone()))
                    .powi(*k)
                    .expect("an atom is never zero"),
            )
        })
    }
}
