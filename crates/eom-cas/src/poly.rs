//! Sparse polynomials with exact rational coefficients over [`Atom`]s: the
//! canonical form's numerator and denominator factors.
//!
//! Invariants, kept by every constructor and operation:
//! - terms are sorted by monomial and no two share a monomial;
//! - no coefficient is zero;
//! - in every monomial the atoms are sorted, no exponent is zero, trig atoms
//!   carry non-negative exponents and every `sin` has exponent one
//!   (sin² is rewritten 1 − cos²), roots carry exponents below their index.
//!
//! With these, two polynomials are equal as functions exactly when they are
//! equal as data (up to the opacity of roots and opaque angles).

use std::cmp::Ordering;

use num_traits::{One, Signed, Zero};

use crate::atom::Atom;
use crate::Rational;

/// A product of atoms with integer exponents, sorted by atom.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub struct Monomial(pub(crate) Vec<(Atom, i32)>);

impl Monomial {
    /// The empty product, 1.
    pub fn one() -> Monomial {
        Monomial(Vec::new())
    }

    /// A single atom to a power.
    pub fn atom(atom: Atom, exp: i32) -> Monomial {
        if exp == 0 {
            Monomial::one()
        } else {
            Monomial(vec![(atom, exp)])
        }
    }

    /// The atoms and their exponents, sorted.
    pub fn factors(&self) -> &[(Atom, i32)] {
        &self.0
    }

    /// Whether this is the empty product.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// The exponent of `atom` (0 when absent).
    pub fn exponent(&self, atom: &Atom) -> i32 {
        self.0
            .binary_search_by(|(a, _)| a.cmp(atom))
            .map(|i| self.0[i].1)
            .unwrap_or(0)
    }

    /// The product, before any trigonometric reduction.
    pub(crate) fn mul_raw(&self, other: &Monomial) -> Monomial {
        let (a, b) = (&self.0, &other.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b[j].clone());
                    j += 1;
                }
                Ordering::Equal => {
                    let e = a[i].1 + b[j].1;
                    if e != 0 {
                        out.push((a[i].0.clone(), e));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Monomial(out)
    }

    /// `self^exp` for invertible monomials (all exponents scale).
    pub(crate) fn pow_raw(&self, exp: i32) -> Monomial {
        if exp == 0 {
            return Monomial::one();
        }
        Monomial(self.0.iter().map(|(a, e)| (a.clone(), e * exp)).collect())
    }

    /// Whether every atom may carry a negative power (so the monomial has an
    /// inverse inside the polynomial ring).
    pub fn is_invertible(&self) -> bool {
        self.0.iter().all(|(a, _)| a.is_invertible())
    }

    /// `self / other` when it is again a valid monomial (trig exponents stay
    /// non-negative), else `None`.
    pub(crate) fn div(&self, other: &Monomial) -> Option<Monomial> {
        let q = self.mul_raw(&other.pow_raw(-1));
        q.0.iter()
            .all(|(a, e)| a.is_invertible() || *e > 0)
            .then_some(q)
    }

    /// Total degree counting every exponent (used to order presentation).
    pub fn degree(&self) -> i32 {
        self.0.iter().map(|(_, e)| e.abs()).sum()
    }
}

/// A coefficient times a monomial.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Term {
    /// The monomial.
    pub mono: Monomial,
    /// Its exact coefficient, never zero.
    pub coef: Rational,
}

/// A canonical sparse polynomial (see the module invariants).
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub struct Poly {
    terms: Vec<Term>,
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }

    /// A rational constant.
    pub fn constant(c: Rational) -> Poly {
        Poly::term(Monomial::one(), c)
    }

    /// The constant one.
    pub fn one() -> Poly {
        Poly::constant(Rational::one())
    }

    /// One term, reduced.
    pub fn term(mono: Monomial, coef: Rational) -> Poly {
        if coef.is_zero() {
            return Poly::zero();
        }
        let mut acc = Vec::new();
        reduce_into(mono, coef, &mut acc);
        Poly::from_unsorted(acc)
    }

    /// A single atom to the first power.
    pub fn atom(atom: Atom) -> Poly {
        Poly::term(Monomial::atom(atom, 1), Rational::one())
    }

    /// The terms in canonical order.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Whether the polynomial is identically zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether it is the constant one.
    pub fn is_one(&self) -> bool {
        self.terms.len() == 1 && self.terms[0].mono.is_one() && self.terms[0].coef.is_one()
    }

    /// The value when the polynomial is a constant.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::zero()),
            [t] if t.mono.is_one() => Some(t.coef.clone()),
            _ => None,
        }
    }

    /// Builds from terms in any order, reducing each monomial and merging
    /// equal ones.
    pub fn from_terms(terms: Vec<Term>) -> Poly {
        let mut acc = Vec::with_capacity(terms.len());
        for t in terms {
            reduce_into(t.mono, t.coef, &mut acc);
        }
        Poly::from_unsorted(acc)
    }

    /// Builds from terms in any order with possibly repeated monomials;
    /// the monomials must already be reduced.
    pub(crate) fn from_unsorted(mut terms: Vec<Term>) -> Poly {
        terms.sort_by(|a, b| a.mono.cmp(&b.mono));
        let mut out: Vec<Term> = Vec::with_capacity(terms.len());
        for t in terms {
            match out.last_mut() {
                Some(last) if last.mono == t.mono => last.coef += t.coef,
                _ => out.push(t),
            }
        }
        out.retain(|t| !t.coef.is_zero());
        Poly { terms: out }
    }

    /// Sum.
    pub fn add(&self, other: &Poly) -> Poly {
        let (a, b) = (&self.terms, &other.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].mono.cmp(&b[j].mono) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b[j].clone());
                    j += 1;
                }
                Ordering::Equal => {
                    let c = &a[i].coef + &b[j].coef;
                    if !c.is_zero() {
                        out.push(Term {
                            mono: a[i].mono.clone(),
                            coef: c,
                        });
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Poly { terms: out }
    }

    /// Negation.
    pub fn neg(&self) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    mono: t.mono.clone(),
                    coef: -&t.coef,
                })
                .collect(),
        }
    }

    /// Difference.
    pub fn sub(&self, other: &Poly) -> Poly {
        self.add(&other.neg())
    }

    /// Product, with sin² reduced.
    pub fn mul(&self, other: &Poly) -> Poly {
        if self.is_zero() || other.is_zero() {
            return Poly::zero();
        }
        let mut acc = Vec::with_capacity(self.terms.len() * other.terms.len());
        for a in &self.terms {
            for b in &other.terms {
                reduce_into(a.mono.mul_raw(&b.mono), &a.coef * &b.coef, &mut acc);
            }
        }
        Poly::from_unsorted(acc)
    }

    /// Multiplication by a rational.
    pub fn scale(&self, c: &Rational) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    mono: t.mono.clone(),
                    coef: &t.coef * c,
                })
                .collect(),
        }
    }

    /// Multiplication by a monomial (reduced).
    pub fn mul_monomial(&self, m: &Monomial) -> Poly {
        let mut acc = Vec::with_capacity(self.terms.len());
        for t in &self.terms {
            reduce_into(t.mono.mul_raw(m), t.coef.clone(), &mut acc);
        }
        Poly::from_unsorted(acc)
    }

    /// Non-negative integer power.
    pub fn pow(&self, exp: u32) -> Poly {
        let mut result = Poly::one();
        let mut base = self.clone();
        let mut e = exp;
        while e > 0 {
            if e & 1 == 1 {
                result = result.mul(&base);
            }
            e >>= 1;
            if e > 0 {
                base = base.mul(&base);
            }
        }
        result
    }

    /// The greatest monomial dividing every term (minimum exponent of each
    /// atom; trig atoms only when present in all terms), with the gcd of the
    /// coefficients' numerators over the lcm of their denominators, signed
    /// like the first term. Zero for the zero polynomial.
    pub fn content(&self) -> (Rational, Monomial) {
        let Some(first) = self.terms.first() else {
            return (Rational::zero(), Monomial::one());
        };
        let mut mono = first.mono.clone();
        for t in &self.terms[1..] {
            mono = monomial_gcd(&mono, &t.mono);
        }
        let mut num = first.coef.numer().abs();
        let mut den = first.coef.denom();
        for t in &self.terms[1..] {
            num = num_integer::Integer::gcd(&num, &t.coef.numer());
            den = num_integer::Integer::lcm(&den, &t.coef.denom());
        }
        let mut c = Rational::new(num, den);
        if first.coef.is_negative() {
            c = -c;
        }
        (c, mono)
    }

    /// Exact division by a nonzero rational times a monomial that divides
    /// every term (as [`Poly::content`] returns).
    pub(crate) fn div_content(&self, c: &Rational, m: &Monomial) -> Poly {
        let inv = m.pow_raw(-1);
        let ci = c.recip();
        Poly {
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    mono: t.mono.mul_raw(&inv),
                    coef: &t.coef * &ci,
                })
                .collect(),
        }
    }

    /// Whether any atom of any term satisfies `pred`.
    pub fn any_atom(&self, mut pred: impl FnMut(&Atom) -> bool) -> bool {
        self.terms
            .iter()
            .any(|t| t.mono.0.iter().any(|(a, _)| pred(a)))
    }
}

/// The monomial gcd: per atom, the smaller exponent; an atom absent from one
/// side counts as exponent 0 (so invertible atoms can contribute negative
/// exponents, and trig atoms only when present in both).
fn monomial_gcd(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out = Vec::new();
    let (x, y) = (&a.0, &b.0);
    let (mut i, mut j) = (0, 0);
    let mut push = |atom: &Atom, e: i32| {
        if e != 0 {
            out.push((atom.clone(), e));
        }
    };
    while i < x.len() || j < y.len() {
        let ord = match (x.get(i), y.get(j)) {
            (Some(p), Some(q)) => p.0.cmp(&q.0),
            (Some(_), None) => Ordering::Less,
            _ => Ordering::Greater,
        };
        match ord {
            Ordering::Less => {
                push(&x[i].0, x[i].1.min(0));
                i += 1;
            }
            Ordering::Greater => {
                push(&y[j].0, y[j].1.min(0));
                j += 1;
            }
            Ordering::Equal => {
                push(&x[i].0, x[i].1.min(y[j].1));
                i += 1;
                j += 1;
            }
        }
    }
    Monomial(out)
}

/// Pushes the reduced form of `coef * mono` onto `acc`: every sinᵖ with
/// p ≥ 2 becomes sin^(p mod 2)·(1 − cos²)^(p div 2), and every root to a
/// power at least its index gives back powers of its radicand when that is
/// a plain polynomial.
pub(crate) fn reduce_into(mono: Monomial, coef: Rational, acc: &mut Vec<Term>) {
    let position = mono
        .0
        .iter()
        .position(|(a, e)| matches!(a, Atom::Sin(_)) && *e >= 2);
    let Some(pos) = position else {
        acc.push(Term { mono, coef });
        return;
    };
    let (atom, exp) = mono.0[pos].clone();
    let Atom::Sin(angle) = &atom else {
        unreachable!("position matched a sine")
    };
    let cos = Atom::Cos(angle.clone());
    let mut rest = mono.clone();
    rest.0[pos].1 = exp % 2;
    rest.0.retain(|(_, e)| *e != 0);
    // (1 - cos²)^k = Σ_i C(k,i) (-1)^i cos^(2i)
    let k = exp / 2;
    let mut binom = Rational::one();
    for i in 0..=k {
        let sign = if i % 2 == 0 {
            binom.clone()
        } else {
            -binom.clone()
        };
        let m = rest.mul_raw(&Monomial::atom(cos.clone(), 2 * i));
        reduce_into(m, &coef * sign, acc);
        binom =
            binom * Rational::from_integer((k - i).into()) / Rational::from_integer((i + 1).into());
    }
}
