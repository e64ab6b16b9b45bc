//! The order in which a textbook writes factors and terms.
//!
//! Factors: number, constants (in declaration order: m g l), parenthesized
//! sums, coordinate derivatives (higher order first, then declaration
//! order), unknowns, time, then sin and cos. Terms: by their dynamic
//! variables, higher derivatives first, then coordinate order, terms with no
//! dynamic variable last, then, in a sum without angles, fewer constant
//! factors first (A + m d²); and a sum starts with a positive term when it has
//! one (`C − A`, not `−A + C`). A difference of two names of a cycle (a
//! body's principal moments A, B, C) is written in the cycle's order,
//! B − C, C − A, A − B, its sign carried by the product it is a factor of:
//! `A ẇ₁ − (B − C) w₂ w₃`, Euler's form, not `A ẇ₁ + (C − B) w₂ w₃`.

use std::collections::HashMap;

use num_traits::One;

use crate::atom::Symbol;

use super::shape::Shape;

/// Declaration ranks of the model's names; undeclared names come after the
/// declared ones, alphabetically.
#[derive(Clone, Debug, Default)]
pub struct SymbolOrder {
    ranks: HashMap<String, usize>,
    /// Triples of names in cyclic order: each name's successor.
    successors: HashMap<String, String>,
}

impl SymbolOrder {
    /// Ranks names in the order given (coordinates, then parameters, then
    /// unknowns is the natural call).
    pub fn new<'a>(names: impl IntoIterator<Item = &'a str>) -> SymbolOrder {
        let mut ranks = HashMap::new();
        for n in names {
            let next = ranks.len();
            ranks.entry(n.to_string()).or_insert(next);
        }
        SymbolOrder {
            ranks,
            successors: HashMap::new(),
        }
    }

    /// This order, writing the differences of the three names in their
    /// cyclic order (b − c, c − a, a − b). A name already in a cycle keeps
    /// its first one.
    pub fn with_cycle(mut self, [a, b, c]: [&str; 3]) -> SymbolOrder {
        let distinct = a != b && b != c && c != a;
        let free = [a, b, c].iter().all(|n| !self.successors.contains_key(*n));
        if distinct && free {
            for (x, y) in [(a, b), (b, c), (c, a)] {
                self.successors.insert(x.to_string(), y.to_string());
            }
        }
        self
    }

    /// The terms of a sum, each product with a difference written against
    /// a cycle turned to it, its sign changed (`+ (C − B) w` is
    /// `− (B − C) w`); unless that would leave no positive term to start
    /// the sum with, where one was.
    fn along_cycles(&self, terms: Vec<Shape>) -> Vec<Shape> {
        if self.successors.is_empty() {
            return terms;
        }
        let turned: Vec<Shape> = terms.iter().map(|t| self.turned_term(t)).collect();
        let positive = |ts: &[Shape]| ts.iter().any(|t| !t.is_negative());
        if positive(&terms) && !positive(&turned) {
            terms
        } else {
            turned
        }
    }

    /// A term (a product, or a negated one) with its differences in their
    /// cycles' order, negated once per difference turned.
    fn turned_term(&self, t: &Shape) -> Shape {
        let (negative, product) = match t {
            Shape::Neg(inner) => (true, &**inner),
            other => (false, other),
        };
        let Shape::Product(factors) = product else {
            return t.clone();
        };
        let mut flips = negative;
        let factors = factors
            .iter()
            .map(|f| match self.against_cycle(f) {
                Some(turned) => {
                    flips = !flips;
                    turned
                }
                None => f.clone(),
            })
            .collect();
        let p = Shape::Product(factors);
        if flips {
            p.negate()
        } else {
            p
        }
    }

    /// `y − x` when the factor is the difference `x − y` of two names of a
    /// cycle written against it (y's successor is x), else `None`.
    fn against_cycle(&self, factor: &Shape) -> Option<Shape> {
        let Shape::Sum(terms) = factor else {
            return None;
        };
        let [Shape::Symbol(Symbol::Param(x)), Shape::Neg(y)] = terms.as_slice() else {
            return None;
        };
        let Shape::Symbol(Symbol::Param(y)) = &**y else {
            return None;
        };
        (self.successors.get(&**y)? == &**x).then(|| {
            Shape::Sum(vec![
                Shape::Symbol(Symbol::Param(*y)),
                Shape::Symbol(Symbol::Param(*x)).negate(),
            ])
        })
    }

    fn rank(&self, name: &str) -> (usize, String) {
        match self.ranks.get(name) {
            Some(r) => (*r, String::new()),
            None => (usize::MAX, name.to_string()),
        }
    }

    /// The sort key of a symbol among the factors of a product.
    fn symbol_key(&self, s: &Symbol) -> (u8, i64, (usize, String)) {
        match s {
            Symbol::Pi => (1, 0, (0, String::new())),
            Symbol::Param(n) => (1, 1, self.rank(n)),
            Symbol::Initial { name, order } => (1, 2 + *order as i64, self.rank(name)),
            Symbol::Coord { name, order } => (3, -(*order as i64), self.rank(name)),
            Symbol::Unknown(n) => (4, 0, self.rank(n)),
            Symbol::Time => (5, 0, (0, String::new())),
        }
    }

    fn factor_key(&self, f: &Shape) -> (u8, i64, (usize, String)) {
        match f {
            Shape::Number(_) => (0, 0, (0, String::new())),
            Shape::Symbol(s) => self.symbol_key(s),
            Shape::Power(base, _) => self.factor_key(base),
            Shape::Sum(_) | Shape::Neg(_) | Shape::Quotient(..) | Shape::Product(_) => {
                (2, 0, (0, String::new()))
            }
            Shape::Sin(a) => (6, 0, self.angle_rank(a)),
            Shape::Cos(a) => (6, 1, self.angle_rank(a)),
            Shape::Root(..) => (7, 0, (0, String::new())),
        }
    }

    fn angle_rank(&self, a: &Shape) -> (usize, String) {
        match a {
            Shape::Symbol(Symbol::Coord { name, .. } | Symbol::Param(name)) => self.rank(name),
            other => (usize::MAX, other.to_string()),
        }
    }

    /// The sort key of a term in a sum: its dynamic variables (order
    /// descending, then rank), then its unknowns, constants and angles.
    fn term_key(&self, t: &Shape) -> TermKey {
        let mut key = TermKey::default();
        self.collect(t, 1, &mut key);
        key.dynamics.sort();
        key.unknowns.sort();
        key.constants.sort();
        key.degree = constant_degree(t);
        key.static_term = key.dynamics.is_empty();
        key
    }

    fn collect(&self, s: &Shape, power: i32, key: &mut TermKey) {
        match s {
            Shape::Symbol(sym) => {
                let entry = |k: (usize, String)| std::iter::repeat_n(k, power.max(1) as usize);
                match sym {
                    Symbol::Coord { name, order } => key
                        .dynamics
                        .extend(entry(self.rank(name)).map(|r| (-(*order as i64), r))),
                    Symbol::Unknown(n) => key.unknowns.extend(entry(self.rank(n))),
                    Symbol::Param(n) | Symbol::Initial { name: n, .. } => {
                        key.constants.extend(entry(self.rank(n)))
                    }
                    Symbol::Pi | Symbol::Time => {}
                }
            }
            Shape::Power(base, e) => self.collect(base, power * e, key),
            Shape::Sin(a) | Shape::Cos(a) => {
                key.angles.push(self.angle_rank(a));
            }
            Shape::Neg(x) | Shape::Root(x, _) => self.collect(x, power, key),
            Shape::Sum(xs) | Shape::Product(xs) => {
                for x in xs {
                    self.collect(x, power, key);
                }
            }
            Shape::Quotient(n, _) => self.collect(n, power, key),
            Shape::Number(_) => {}
        }
    }

    /// Sorts every product and sum of the shape into reading order.
    pub fn arrange(&self, s: Shape) -> Shape {
        match s {
            Shape::Sum(terms) => {
                let terms: Vec<Shape> = terms.into_iter().map(|t| self.arrange(t)).collect();
                let terms = self.along_cycles(terms);
                let mut keyed: Vec<(TermKey, Shape)> =
                    terms.into_iter().map(|t| (self.term_key(&t), t)).collect();
                // The degree orders sums of constants and rates (A + m d²);
                // among angles the declaration order reads better.
                if keyed.iter().any(|(k, _)| !k.angles.is_empty()) {
                    keyed.iter_mut().for_each(|(k, _)| k.degree = 0);
                }
                keyed.sort_by(|a, b| a.0.cmp(&b.0));
                let mut terms: Vec<Shape> = keyed.into_iter().map(|(_, t)| t).collect();
                if terms.first().is_some_and(Shape::is_negative) {
                    if let Some(i) = terms.iter().position(|t| !t.is_negative()) {
                        let positive = terms.remove(i);
                        terms.insert(0, positive);
                    }
                }
                Shape::Sum(terms)
            }
            Shape::Product(factors) => {
                let mut factors: Vec<Shape> =
                    factors.into_iter().map(|f| self.arrange(f)).collect();
                factors.sort_by_cached_key(|f| self.factor_key(f));
                Shape::Product(factors)
            }
            Shape::Neg(x) => Shape::Neg(Box::new(self.arrange(*x))),
            Shape::Power(x, e) => Shape::Power(Box::new(self.arrange(*x)), e),
            Shape::Quotient(n, d) => {
                Shape::Quotient(Box::new(self.arrange(*n)), Box::new(self.arrange(*d)))
            }
            Shape::Sin(x) => Shape::Sin(Box::new(self.arrange(*x))),
            Shape::Cos(x) => Shape::Cos(Box::new(self.arrange(*x))),
            Shape::Root(x, i) => Shape::Root(Box::new(self.arrange(*x)), i),
            leaf => leaf,
        }
    }
}

/// How many constant factors a term multiplies: m d² three, A one,
/// l(m₁ + 2 m₂) two (a sum counts as its highest term).
fn constant_degree(s: &Shape) -> usize {
    match s {
        Shape::Symbol(Symbol::Param(_) | Symbol::Initial { .. }) => 1,
        Shape::Product(fs) => fs.iter().map(constant_degree).sum(),
        Shape::Sum(ts) => ts.iter().map(constant_degree).max().unwrap_or(0),
        Shape::Neg(x) => constant_degree(x),
        Shape::Power(x, e) => constant_degree(x) * (*e).max(0) as usize,
        Shape::Quotient(n, d) => constant_degree(n).saturating_sub(constant_degree(d)),
        Shape::Root(x, k) => constant_degree(x) / *k as usize,
        _ => 0,
    }
}

#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
struct TermKey {
    static_term: bool,
    dynamics: Vec<(i64, (usize, String))>,
    unknowns: Vec<(usize, String)>,
    /// Fewer constant factors first in a sum without angles: A + m d²,
    /// the parallel-axis theorem's order.
    degree: usize,
    constants: Vec<(usize, String)>,
    angles: Vec<(usize, String)>,
}

/// A product shape from factors: nested products flattened, unit factors
/// dropped, the signs of negated factors lifted out front, and the powers
/// of one base merged into one (`sin θ · sin²θ` is `sin³θ`: a factored
/// content can bring a base its cofactor's shape also has).
pub(crate) fn product(factors: Vec<Shape>) -> Shape {
    let mut negative = false;
    let mut out = Vec::new();
    for f in factors {
        let f = match f {
            Shape::Neg(inner) => {
                negative = !negative;
                *inner
            }
            other => other,
        };
        match f {
            Shape::Number(r) if r.is_one() => {}
            Shape::Product(inner) => out.extend(inner),
            other => out.push(other),
        }
    }
    let mut out = merge_powers(out);
    let p = match out.len() {
        0 => Shape::Number(One::one()),
        1 => out.pop().expect("one factor"),
        _ => Shape::Product(out),
    };
    if negative {
        p.negate()
    } else {
        p
    }
}

/// The factors with equal bases (other than numbers) gathered into one
/// power at the place of the first, exponents added; a base whose
/// exponents cancel is dropped.
fn merge_powers(factors: Vec<Shape>) -> Vec<Shape> {
    let mut merged: Vec<(Shape, i32)> = Vec::with_capacity(factors.len());
    for f in factors {
        let (base, exponent) = match f {
            Shape::Power(base, e) => (*base, e),
            other => (other, 1),
        };
        let same = (!matches!(base, Shape::Number(_)))
            .then(|| merged.iter_mut().find(|(b, _)| *b == base))
            .flatten();
        match same {
            Some((_, e)) => *e += exponent,
            None => merged.push((base, exponent)),
        }
    }
    merged
        .into_iter()
        .filter(|(_, e)| *e != 0)
        .map(|(base, e)| base.pow(e))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn param(n: &str) -> Shape {
        Shape::param(n)
    }

    fn difference(a: &str, b: &str) -> Shape {
        Shape::Sum(vec![param(a), param(b).negate()])
    }

    /// In a sum, `+ (C − B) w` is turned to `− (B − C) w` and `(C − A) w`
    /// kept; nothing changes without a cycle; a sum keeps a positive term
    /// first.
    #[test]
    fn differences_follow_the_cycle() {
        let order = SymbolOrder::new(["A", "B", "C", "w", "u"]);
        let cyclic = order.clone().with_cycle(["A", "B", "C"]);
        let term = |a, b| Shape::Product(vec![param("w"), difference(a, b)]);
        let sum = |t: Shape| Shape::Sum(vec![param("u"), t]);
        // `same(x, y)`: x presented with the cycle reads as y without.
        let same = |x: Shape, y: Shape| assert_eq!(cyclic.arrange(x), order.arrange(y));
        let kept = |x: Shape| same(x.clone(), x);
        same(sum(term("C", "B")), sum(term("B", "C").negate()));
        same(sum(term("B", "A").negate()), sum(term("A", "B")));
        kept(sum(term("C", "A")));
        // Fewer constant factors first.
        assert_eq!(
            order.arrange(sum(term("C", "B"))).to_string(),
            "u + w*(C - B)"
        );
        // A product alone, or the one positive term of a sum, is kept.
        kept(term("C", "B"));
        kept(Shape::Sum(vec![term("C", "B"), param("u").negate()]));
        // Two differences turned: the sign is kept.
        let both = Shape::Product(vec![difference("C", "B"), difference("B", "A")]);
        let turned = Shape::Product(vec![difference("B", "C"), difference("A", "B")]);
        same(sum(both), sum(turned));
    }
}
