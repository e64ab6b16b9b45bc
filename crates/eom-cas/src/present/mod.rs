//! Presentation: from a canonical [`Expr`] to the [`Shape`] a textbook
//! prints.
//!
//! The canonical form is unique but unreadable (`A ψ̇ − A ψ̇ cos²θ + …`).
//! Presenting it takes three steps:
//! 1. a common denominator is cleared (`m g l/(C φ̇₀)`), and a constant
//!    factor common to every term is pulled out (`l(ψ̈ sin θ + …)`);
//! 2. the terms are grouped by their dynamic variables (coordinate
//!    derivatives and unknowns), so `(A sin²θ + C cos²θ) ψ̇` is one term;
//! 3. each group's coefficient is handed to an e-graph ([`egraph`]) that
//!    proposes equal shapes and extracts the one of least reading cost.
//!
//! Every result is checked equal to its input in the canonical form before
//! it is returned; a result that fails the check (or a search stopped by the
//! time limit) falls back to the plain form.

mod egraph;
mod order;
mod shape;

use rustc_hash::FxHashMap as HashMap;
use std::cell::RefCell;

use num_traits::{One, Signed};

pub use egraph::{SearchLimits, SearchReport, StopReason};
pub use order::SymbolOrder;
pub use shape::Shape;

use crate::atom::{Atom, Symbol};
use crate::poly::{Monomial, Poly, Term};
use crate::{Expr, Rational};

/// The report of a presentation that needed no e-graph search.
fn no_search(why: &str) -> SearchReport {
    SearchReport {
        stop_reason: StopReason::Other(why.into()),
        iterations: 0,
        nodes: 0,
        classes: 0,
    }
}

/// A presented expression and how its search went.
#[derive(Clone, Debug)]
pub struct Presentation {
    /// The shape to print.
    pub shape: Shape,
    /// The e-graph search's report.
    pub report: SearchReport,
}

/// Presents expressions in a model's reading order.
///
/// A document presents the same expression many times (an angular velocity
/// in the kinematics, the screws and the energy), so each result is kept:
/// the search is deterministic, and the second time costs a lookup. So is
/// each coefficient's shape: different expressions share coefficients
/// (A sin²θ + C cos²θ is in H·z₀, T and the mass matrix).
#[derive(Clone, Debug, Default)]
pub struct Presenter {
    order: SymbolOrder,
    limits: SearchLimits,
    presented: RefCell<HashMap<Expr, Presentation>>,
    /// The e-graph's shape of each sum searched alone so far (`None` when
    /// the search found none, and the plain form is used).
    coefficients: RefCell<HashMap<Poly, Option<Shape>>>,
    /// The e-nodes the searches have built so far, against
    /// [`SearchLimits::total_nodes`].
    spent: std::cell::Cell<usize>,
}

impl Presenter {
    /// A presenter with the given symbol order and default limits.
    pub fn new(order: SymbolOrder) -> Presenter {
        Presenter {
            order,
            limits: SearchLimits::default(),
            presented: RefCell::default(),
            coefficients: RefCell::default(),
            spent: std::cell::Cell::new(0),
        }
    }

    /// The same presenter with other search limits.
    pub fn with_limits(mut self, limits: SearchLimits) -> Presenter {
        self.limits = limits;
        self.presented.get_mut().clear();
        self.coefficients.get_mut().clear();
        self.spent.set(0);
        self
    }

    /// The symbol order in use.
    pub fn order(&self) -> &SymbolOrder {
        &self.order
    }

    /// The best-reading shape of `e`.
    pub fn present(&self, e: &Expr) -> Presentation {
        if let Some(done) = self.presented.borrow().get(e) {
            return done.clone();
        }
        let presentation = self.search(e);
        self.presented
            .borrow_mut()
            .insert(e.clone(), presentation.clone());
        presentation
    }

    fn search(&self, e: &Expr) -> Presentation {
        if let Some(parts) = by_denominator(e) {
            let shapes: Vec<Presentation> = parts.iter().map(|p| self.present(p)).collect();
            let shape = self.order.arrange(Shape::Sum(
                shapes
                    .iter()
                    .flat_map(|p| summands(p.shape.clone()))
                    .collect(),
            ));
            if shape.value().is_some_and(|v| v.equals(e)) {
                let report = shapes
                    .into_iter()
                    .map(|p| p.report)
                    .max_by_key(|r| r.nodes)
                    .unwrap_or_else(|| no_search("single terms: no search"));
                return Presentation { shape, report };
            }
        }
        let (plan, coefficients) = plan(e);
        let (shapes, report) = self.shapes_of(&coefficients);
        let shape = self.refine(plan.assemble(&shapes), 0);
        let shape = fold_fractions(self.order.arrange(shape));
        let shape = if shape.value().is_some_and(|v| v.equals(e)) {
            shape
        } else {
            self.order.arrange(plain(e))
        };
        Presentation { shape, report }
    }

    /// The shape of each coefficient: a single term as it is (no rule
    /// reads a product better), the sums through one shared e-graph.
    fn shapes_of(&self, coefficients: &[Poly]) -> (Vec<Shape>, SearchReport) {
        let sums: Vec<Poly> = coefficients
            .iter()
            .filter(|p| p.terms().len() > 1)
            .cloned()
            .collect();
        let (found, report) = match sums.as_slice() {
            [] => (Vec::new(), no_search("single terms: no search")),
            [sum] => self.shape_of_sum(sum),
            _ => self.best_shapes(&sums),
        };
        let mut found = found.into_iter();
        let shapes = coefficients
            .iter()
            .map(|p| {
                let searched = if p.terms().len() > 1 {
                    found.next().flatten()
                } else {
                    None
                };
                searched.unwrap_or_else(|| plain_poly(p))
            })
            .collect();
        (shapes, report)
    }

    /// The shape of an expression's only sum, searched once per presenter:
    /// a sum alone in its e-graph comes out the same every time. (Sums
    /// searched together share classes, and an equal-cost tie between
    /// shapes may then go another way, so those are not remembered.)
    fn shape_of_sum(&self, sum: &Poly) -> (Vec<Option<Shape>>, SearchReport) {
        if let Some(shape) = self.coefficients.borrow().get(sum) {
            return (vec![shape.clone()], no_search("a sum already searched"));
        }
        let (found, report) = self.best_shapes(std::slice::from_ref(sum));
        // A search stopped by the time limit depends on the machine's load:
        // its plain form is not remembered.
        if report.stop_reason != StopReason::TimeLimit {
            let shape = found.first().cloned().flatten();
            self.coefficients.borrow_mut().insert(sum.clone(), shape);
        }
        (found, report)
    }

    /// One search, within what is left of the presenter's node budget:
    /// once it is spent, every further sum is printed plain, so that a
    /// document of hundreds of large sums (a chain of ten links) is printed
    /// in seconds, the same way every time.
    fn best_shapes(&self, sums: &[Poly]) -> (Vec<Option<Shape>>, SearchReport) {
        if self.spent.get() >= self.limits.total_nodes {
            let report = SearchReport {
                stop_reason: StopReason::BudgetSpent(self.spent.get()),
                iterations: 0,
                nodes: 0,
                classes: 0,
            };
            return (vec![None; sums.len()], report);
        }
        let (found, report) = egraph::best_shapes(sums, self.limits);
        // A search the clock stopped is charged its whole node limit, so
        // that what is searched next never depends on the machine's load.
        let charged = match report.stop_reason {
            StopReason::TimeLimit => self.limits.nodes,
            _ => report.nodes,
        };
        self.spent.set(self.spent.get() + charged);
        (found, report)
    }

    /// Presents the parts the grouping leaves plain: a denominator that is a
    /// sum, and the radicand of a root (`√(C²φ̇² + 4(C − A) m g l cos θ)`).
    fn refine(&self, s: Shape, depth: usize) -> Shape {
        const MAX_DEPTH: usize = 4;
        let again = |x: Shape| -> Shape {
            match x.value() {
                Some(v) if depth < MAX_DEPTH && matches!(x, Shape::Sum(_)) => {
                    self.present_at(&v, depth + 1)
                }
                _ => self.refine(x, depth + 1),
            }
        };
        match s {
            Shape::Root(base, index) => Shape::Root(Box::new(again(*base)), index),
            Shape::Quotient(n, d) => {
                Shape::Quotient(Box::new(self.refine(*n, depth)), Box::new(again(*d)))
            }
            Shape::Sum(ts) => Shape::Sum(ts.into_iter().map(|t| self.refine(t, depth)).collect()),
            Shape::Product(fs) => {
                Shape::Product(fs.into_iter().map(|f| self.refine(f, depth)).collect())
            }
            Shape::Neg(x) => Shape::Neg(Box::new(self.refine(*x, depth))),
            Shape::Power(x, e) => Shape::Power(Box::new(self.refine(*x, depth)), e),
            other => other,
        }
    }

    fn present_at(&self, e: &Expr, depth: usize) -> Shape {
        let (plan, coefficients) = plan(e);
        let (shapes, _) = self.shapes_of(&coefficients);
        let shape = fold_fractions(
            self.order
                .arrange(self.refine(plan.assemble(&shapes), depth)),
        );
        if shape.value().is_some_and(|v| v.equals(e)) {
            shape
        } else {
            self.order.arrange(plain(e))
        }
    }

    /// A vector's components with a common constant factor pulled out when
    /// every component then becomes a single term (`l(ψ̇ sin θ û − θ̇ ŵ)`),
    /// else `None` and the components as they are.
    pub fn common_factor(&self, components: &[Expr]) -> (Option<Shape>, Vec<Expr>) {
        if components.len() < 2 || components.iter().any(|c| !c.is_polynomial()) {
            return (None, components.to_vec());
        }
        let all: Vec<Term> = components
            .iter()
            .flat_map(|c| c.numerator().terms().iter().cloned())
            .collect();
        let (coef, mono) = constant_content(&Poly::from_terms(all));
        let coef = coef.abs();
        if coef.is_one() && mono.is_one() {
            return (None, components.to_vec());
        }
        let factor = Expr::from_poly(Poly::term(mono.clone(), coef.clone()));
        let divided: Vec<Expr> = components
            .iter()
            .map(|c| c.div(&factor).expect("a nonzero content"))
            .collect();
        if divided.iter().any(|c| c.numerator().terms().len() != 1) {
            return (None, components.to_vec());
        }
        (Some(self.present(&factor).shape), divided)
    }
}

/// The content of a polynomial restricted to constants: a positive-power
/// monomial of parameters and initial values, and the rational gcd (signed
/// negative only when every term is negative).
fn constant_content(p: &Poly) -> (Rational, Monomial) {
    let (coef, mono) = p.content();
    let constant = Monomial(
        mono.factors()
            .iter()
            .filter(|(a, e)| {
                *e > 0
                    && matches!(
                        a,
                        Atom::Symbol(Symbol::Param(_) | Symbol::Initial { .. } | Symbol::Pi)
                    )
            })
            .cloned()
            .collect(),
    );
    let all_negative = p.terms().iter().all(|t| t.coef.is_negative());
    let coef = if all_negative {
        -coef.abs()
    } else {
        coef.abs()
    };
    (coef, constant)
}

/// How the presented shape is assembled from the searched coefficients.
struct Plan {
    sign_negative: bool,
    content: Option<(Rational, Monomial)>,
    /// Each group: its dynamic monomial and the index of its coefficient.
    groups: Vec<Monomial>,
    denominator: Option<Shape>,
}

impl Plan {
    fn assemble(&self, coefficients: &[Shape]) -> Shape {
        let terms: Vec<Shape> = self
            .groups
            .iter()
            .zip(coefficients)
            .map(|(dynamic, coef)| {
                let mut factors = vec![coef.clone()];
                factors.extend(monomial_factors(dynamic));
                order::product(factors)
            })
            .collect();
        // Canonical signs can hide a common minus: −ψ̇² + ψ̇² cos²θ − θ̇²
        // groups into −ψ̇² sin²θ − θ̇², which reads −(ψ̇² sin²θ + θ̇²).
        let flipped = terms.len() >= 2 && terms.iter().all(Shape::is_negative);
        let terms: Vec<Shape> = if flipped {
            terms.into_iter().map(Shape::negate).collect()
        } else {
            terms
        };
        let mut body = match terms.len() {
            0 => Shape::Number(Rational::from_integer(0.into())),
            1 => terms.into_iter().next().expect("one term"),
            _ => Shape::Sum(terms),
        };
        if let Some((coef, mono)) = &self.content {
            let mut factors = vec![Shape::Number(coef.abs())];
            factors.extend(monomial_factors(mono));
            factors.push(body);
            body = order::product(factors);
        }
        if let Some(den) = &self.denominator {
            body = match body {
                Shape::Neg(inner) => {
                    Shape::Neg(Box::new(Shape::Quotient(inner, Box::new(den.clone()))))
                }
                other => Shape::Quotient(Box::new(other), Box::new(den.clone())),
            };
        }
        if self.sign_negative != flipped {
            body.negate()
        } else {
            body
        }
    }
}

/// Whether an atom is a dynamic variable terms are grouped by.
fn is_dynamic(a: &Atom) -> bool {
    matches!(
        a,
        Atom::Symbol(Symbol::Coord { .. } | Symbol::Unknown(_) | Symbol::Time)
    )
}

/// The terms of an expression without a denominator grouped by the
/// negative powers they hold, when there are several groups: a textbook
/// writes Ω² sin θ cos θ − 3 g sin θ/(2 L), not (2 L Ω² cos θ − 3 g) sin θ/(2 L).
fn by_denominator(e: &Expr) -> Option<Vec<Expr>> {
    if !e.denominator().is_empty() || e.numerator().terms().len() < 2 {
        return None;
    }
    let mut groups: Vec<(Monomial, Vec<Term>)> = Vec::new();
    for t in e.numerator().terms() {
        let negative = Monomial(
            t.mono
                .factors()
                .iter()
                .filter(|(_, k)| *k < 0)
                .cloned()
                .collect(),
        );
        match groups.iter_mut().find(|(m, _)| *m == negative) {
            Some((_, ts)) => ts.push(t.clone()),
            None => groups.push((negative, vec![t.clone()])),
        }
    }
    if groups.len() < 2 {
        return None;
    }
    // (A − C) ψ̇²/A stays whole: a motion's monomial must not be split
    // between two denominators.
    let dynamic = |t: &Term| -> Vec<(Atom, i32)> {
        t.mono
            .factors()
            .iter()
            .filter(|(a, _)| !matches!(a, Atom::Symbol(Symbol::Param(_))))
            .cloned()
            .collect()
    };
    let mut seen: Vec<(Vec<(Atom, i32)>, usize)> = Vec::new();
    for (g, (_, ts)) in groups.iter().enumerate() {
        for t in ts {
            let d = dynamic(t);
            match seen.iter().find(|(x, _)| *x == d) {
                Some((_, h)) if *h != g => return None,
                Some(_) => {}
                None => seen.push((d, g)),
            }
        }
    }
    Some(
        groups
            .into_iter()
            .map(|(_, ts)| Expr::from_poly(Poly::from_terms(ts)))
            .collect(),
    )
}

/// The terms of a shape as summands.
fn summands(s: Shape) -> Vec<Shape> {
    match s {
        Shape::Sum(ts) => ts,
        other => vec![other],
    }
}

/// A fraction's rational coefficient joins its numerator and denominator:
/// 3 g/(2 L), not (3/2) g/L.
fn fold_fractions(s: Shape) -> Shape {
    match s {
        Shape::Quotient(n, d) => {
            let (n, d) = (fold_fractions(*n), fold_fractions(*d));
            match leading_fraction(&n) {
                Some((numerator, denominator)) => Shape::Quotient(
                    Box::new(numerator),
                    Box::new(times(Shape::Number(denominator), d)),
                ),
                None => Shape::Quotient(Box::new(n), Box::new(d)),
            }
        }
        Shape::Sum(ts) => Shape::Sum(ts.into_iter().map(fold_fractions).collect()),
        Shape::Product(fs) => Shape::Product(fs.into_iter().map(fold_fractions).collect()),
        Shape::Neg(x) => Shape::Neg(Box::new(fold_fractions(*x))),
        Shape::Power(x, k) => Shape::Power(Box::new(fold_fractions(*x)), k),
        Shape::Root(x, k) => Shape::Root(Box::new(fold_fractions(*x)), k),
        Shape::Sin(x) => Shape::Sin(Box::new(fold_fractions(*x))),
        Shape::Cos(x) => Shape::Cos(Box::new(fold_fractions(*x))),
        leaf => leaf,
    }
}

/// A numerator p/q·rest as p·rest and q, when q is not 1.
fn leading_fraction(n: &Shape) -> Option<(Shape, Rational)> {
    match n {
        Shape::Neg(x) => leading_fraction(x).map(|(rest, q)| (Shape::Neg(Box::new(rest)), q)),
        Shape::Number(r) if !r.is_integer() => Some((
            Shape::Number(Rational::from_integer(r.numer())),
            Rational::from_integer(r.denom()),
        )),
        Shape::Product(fs) => match fs.first() {
            Some(Shape::Number(r)) if !r.is_integer() => {
                let p = Rational::from_integer(r.numer());
                let mut rest: Vec<Shape> = fs[1..].to_vec();
                if !p.is_one() {
                    rest.insert(0, Shape::Number(p));
                }
                let numerator = match rest.len() {
                    1 => rest.pop().expect("one factor"),
                    _ => Shape::Product(rest),
                };
                Some((numerator, Rational::from_integer(r.denom())))
            }
            _ => None,
        },
        _ => None,
    }
}

/// q·d as one product.
fn times(q: Shape, d: Shape) -> Shape {
    match d {
        Shape::Product(mut fs) => {
            fs.insert(0, q);
            Shape::Product(fs)
        }
        other => Shape::Product(vec![q, other]),
    }
}

/// Splits `e` into the plan and the coefficient polynomials to search.
fn plan(e: &Expr) -> (Plan, Vec<Poly>) {
    let (numerator, denominator) = clear_denominator(e);
    let (content, body) = match constant_content(&numerator) {
        (c, m)
            if numerator.terms().len() >= 2
                && !(c.is_one() && m.is_one())
                && !fraction_spoils_integers(&c, &m, &numerator, denominator.is_some()) =>
        {
            let body = numerator.div_content(&c, &m);
            (Some((c, m)), body)
        }
        _ => (None, numerator),
    };
    let sign_negative = content.as_ref().is_some_and(|(c, _)| c.is_negative());
    let mut groups: Vec<(Monomial, Vec<Term>)> = Vec::new();
    for t in body.terms() {
        let (dynamic, rest): (Vec<_>, Vec<_>) = t
            .mono
            .factors()
            .iter()
            .cloned()
            .partition(|(a, _)| is_dynamic(a));
        let dynamic = Monomial(dynamic);
        let rest = Term {
            mono: Monomial(rest),
            coef: t.coef.clone(),
        };
        match groups.iter_mut().find(|(m, _)| *m == dynamic) {
            Some((_, ts)) => ts.push(rest),
            None => groups.push((dynamic, vec![rest])),
        }
    }
    let (monomials, coefficients): (Vec<Monomial>, Vec<Poly>) = groups
        .into_iter()
        .map(|(m, ts)| (m, Poly::from_terms(ts)))
        .unzip();
    let plan = Plan {
        sign_negative,
        content,
        groups: monomials,
        denominator,
    };
    (plan, coefficients)
}

/// Whether pulling a bare fraction out of a sum without a denominator
/// would turn integer coefficients into larger ones: (1/2) k θ² − m g l
/// cos θ, not (1/2)(k θ² − 2 m g l cos θ). Under a denominator the fraction
/// joins it instead ([`fold_fractions`]).
fn fraction_spoils_integers(
    content: &Rational,
    monomial: &Monomial,
    numerator: &Poly,
    has_denominator: bool,
) -> bool {
    !has_denominator
        && monomial.is_one()
        && !content.is_integer()
        && numerator.terms().iter().any(|t| t.coef.is_integer())
}

/// The numerator with negative powers cleared, and the denominator shape
/// (those powers times the denominator factors), if any.
fn clear_denominator(e: &Expr) -> (Poly, Option<Shape>) {
    let mut lowest: Vec<(Atom, i32)> = Vec::new();
    for t in e.numerator().terms() {
        for (a, k) in t.mono.factors() {
            if *k < 0 {
                match lowest.iter_mut().find(|(b, _)| b == a) {
                    Some((_, m)) => *m = (*m).min(*k),
                    None => lowest.push((a.clone(), *k)),
                }
            }
        }
    }
    lowest.sort();
    let cleared = Monomial(lowest.iter().map(|(a, k)| (a.clone(), -k)).collect());
    let numerator = e.numerator().mul_monomial(&cleared);
    let mut den_factors: Vec<Shape> = monomial_factors(&cleared);
    for (f, k) in e.denominator() {
        let shape = match f.terms() {
            [t] => order::product(term_factors(t)),
            _ => plain_poly(f),
        };
        den_factors.push(shape.pow(*k as i32));
    }
    let den = (!den_factors.is_empty()).then(|| order::product(den_factors));
    (numerator, den)
}

fn monomial_factors(m: &Monomial) -> Vec<Shape> {
    m.factors()
        .iter()
        .map(|(a, e)| atom_shape(a).pow(*e))
        .collect()
}

fn term_factors(t: &Term) -> Vec<Shape> {
    let mut factors = vec![Shape::number(t.coef.clone())];
    factors.extend(monomial_factors(&t.mono));
    factors
}

fn atom_shape(a: &Atom) -> Shape {
    match a {
        Atom::Symbol(s) => Shape::Symbol(s.clone()),
        Atom::Sin(angle) => Shape::Sin(Box::new(plain(&angle.to_expr()))),
        Atom::Cos(angle) => Shape::Cos(Box::new(plain(&angle.to_expr()))),
        Atom::Root { base, index } => Shape::Root(Box::new(plain(base)), *index),
    }
}

/// The plain shape of a polynomial: its canonical terms.
fn plain_poly(p: &Poly) -> Shape {
    let terms: Vec<Shape> = p
        .terms()
        .iter()
        .map(|t| order::product(term_factors(t)))
        .collect();
    match terms.len() {
        0 => Shape::Number(Rational::from_integer(0.into())),
        1 => terms.into_iter().next().expect("one term"),
        _ => Shape::Sum(terms),
    }
}

/// The plain shape of an expression: what the canonical form says, with no
/// search.
pub fn plain(e: &Expr) -> Shape {
    let num = plain_poly(e.numerator());
    if e.denominator().is_empty() {
        return num;
    }
    let den: Vec<Shape> = e
        .denominator()
        .iter()
        .map(|(f, k)| plain_poly(f).pow(*k as i32))
        .collect();
    Shape::Quotient(Box::new(num), Box::new(order::product(den)))
}
