//! [`Expr`], the exact symbolic scalar: a canonical numerator polynomial over
//! a product of canonical denominator factors.
//!
//! Fractions are never reduced by a polynomial gcd (the ring with
//! sin² + cos² = 1 has no unique factorization). Instead denominators are
//! kept as a list of normalized factors; a factor cancels when the numerator
//! is exactly divisible by it, which is always verified by construction.
//! Equality of two values is decided by [`Expr::is_zero`] on their
//! difference, which cross-multiplies; `==` on the data is identity of
//! representation, which implies equality but not conversely when
//! denominators are factored differently.

use num_traits::{One, Signed, Zero};

use crate::atom::{Atom, Symbol};
use crate::division::try_divide;
use crate::poly::{Monomial, Poly, Term};
use crate::Rational;

/// An exact symbolic scalar in canonical form.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub struct Expr {
    pub(crate) num: Poly,
    /// Sorted, each factor normalized (content one, first coefficient
    /// positive, not a monomial of invertible atoms), multiplicities ≥ 1.
    pub(crate) den: Vec<(Poly, u32)>,
}

impl Expr {
    /// Zero.
    pub fn zero() -> Expr {
        Expr::default()
    }

    /// One.
    pub fn one() -> Expr {
        Expr::from_poly(Poly::one())
    }

    /// An integer constant.
    pub fn int(i: i64) -> Expr {
        Expr::rational(Rational::from_integer(i.into()))
    }

    /// A rational constant.
    pub fn rational(r: Rational) -> Expr {
        Expr::from_poly(Poly::constant(r))
    }

    /// The fraction `n/d` of two integers. Panics when `d` is zero.
    pub fn frac(n: i64, d: i64) -> Expr {
        Expr::rational(Rational::new(n.into(), d.into()))
    }

    /// A polynomial with no denominator.
    pub fn from_poly(num: Poly) -> Expr {
        reduce_roots(Expr {
            num,
            den: Vec::new(),
        })
    }

    /// A symbol.
    pub fn symbol(s: Symbol) -> Expr {
        Expr::from_poly(Poly::atom(Atom::Symbol(s)))
    }

    /// A parameter.
    pub fn param(name: &str) -> Expr {
        Expr::symbol(Symbol::param(name))
    }

    /// The `order`-th derivative of coordinate `name`.
    pub fn coord(name: &str, order: u32) -> Expr {
        Expr::symbol(Symbol::coord(name, order))
    }

    /// An unknown.
    pub fn unknown(name: &str) -> Expr {
        Expr::symbol(Symbol::unknown(name))
    }

    /// The numerator polynomial.
    pub fn numerator(&self) -> &Poly {
        &self.num
    }

    /// The denominator factors with their multiplicities.
    pub fn denominator(&self) -> &[(Poly, u32)] {
        &self.den
    }

    /// Whether the value is identically zero. Exact.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// Whether the two values are equal as functions. Exact (up to the
    /// opacity of roots and of non-linear angles).
    pub fn equals(&self, other: &Expr) -> bool {
        self == other || self.sub(other).is_zero()
    }

    /// The value when it is a rational constant.
    pub fn as_rational(&self) -> Option<Rational> {
        if self.den.is_empty() {
            self.num.as_constant()
        } else {
            None
        }
    }

    /// The value when it is a single symbol.
    pub fn as_symbol(&self) -> Option<&Symbol> {
        match (self.num.terms(), self.den.is_empty()) {
            ([t], true) if t.coef.is_one() => match t.mono.factors() {
                [(Atom::Symbol(s), 1)] => Some(s),
                _ => None,
            },
            _ => None,
        }
    }

    /// Whether the expression has no denominator.
    pub fn is_polynomial(&self) -> bool {
        self.den.is_empty()
    }

    /// Sum.
    pub fn add(&self, other: &Expr) -> Expr {
        if self.den.is_empty() && other.den.is_empty() {
            return Expr::from_poly(self.num.add(&other.num));
        }
        if self.is_zero() {
            return other.clone();
        }
        if other.is_zero() {
            return self.clone();
        }
        let common = lcm_factors(&self.den, &other.den);
        let left = self.num.mul(&cofactor(&common, &self.den));
        let right = other.num.mul(&cofactor(&common, &other.den));
        normalize(left.add(&right), common)
    }

    /// The sum of many: polynomials merged in one pass (adding one by one
    /// copies the growing sum once per term), fractions added in order.
    pub fn sum<'a, I>(values: I) -> Expr
    where
        I: IntoIterator<Item = &'a Expr>,
        I::IntoIter: Clone,
    {
        let values = values.into_iter();
        if values.clone().all(|v| v.den.is_empty()) {
            let terms = values.flat_map(|v| v.num.terms().iter().cloned());
            Expr::from_poly(Poly::from_unsorted(terms.collect()))
        } else {
            values.fold(Expr::zero(), |acc, v| acc.add(v))
        }
    }

    /// Difference.
    pub fn sub(&self, other: &Expr) -> Expr {
        self.add(&other.neg())
    }

    /// Negation.
    pub fn neg(&self) -> Expr {
        Expr {
            num: self.num.neg(),
            den: self.den.clone(),
        }
    }

    /// Product.
    pub fn mul(&self, other: &Expr) -> Expr {
        let num = self.num.mul(&other.num);
        if self.den.is_empty() && other.den.is_empty() {
            return Expr::from_poly(num);
        }
        let mut den = self.den.clone();
        den.extend(other.den.iter().cloned());
        normalize(num, den)
    }

    /// Multiplication by a rational.
    pub fn scale(&self, c: &Rational) -> Expr {
        if c.is_zero() {
            return Expr::zero();
        }
        Expr {
            num: self.num.scale(c),
            den: self.den.clone(),
        }
    }

    /// The reciprocal, `None` for zero (division by zero).
    pub fn recip(&self) -> Option<Expr> {
        if self.is_zero() {
            return None;
        }
        let mut num = Poly::one();
        for (f, k) in &self.den {
            num = num.mul(&f.pow(*k));
        }
        Some(normalize(num, vec![(self.num.clone(), 1)]))
    }

    /// Quotient, `None` when the divisor is zero.
    pub fn div(&self, other: &Expr) -> Option<Expr> {
        Some(self.mul(&other.recip()?))
    }

    /// Integer power; `None` for a negative power of zero.
    pub fn powi(&self, exp: i32) -> Option<Expr> {
        if exp < 0 {
            return self.recip()?.powi(-exp);
        }
        let exp = exp as u32;
        if self.den.is_empty() {
            return Some(Expr::from_poly(self.num.pow(exp)));
        }
        let den = self.den.iter().map(|(f, k)| (f.clone(), k * exp)).collect();
        Some(normalize(self.num.pow(exp), den))
    }

    /// Rational power `self^(p/q)`: integer powers exactly, exact roots of
    /// rational constants, otherwise a principal-root atom.
    /// `None` for a negative power of zero.
    pub fn pow(&self, exp: &Rational) -> Option<Expr> {
        if exp.is_integer() {
            let e: i32 = exp.to_integer().try_into().ok()?;
            return self.powi(e);
        }
        if self.is_zero() {
            return (exp.is_positive()).then(Expr::zero);
        }
        let index: u32 = exp.denom().try_into().ok()?;
        let p: i32 = exp.numer().try_into().ok()?;
        let root = match self.as_rational().and_then(|r| exact_root(&r, index)) {
            Some(r) => Expr::rational(r),
            None => Expr::from_poly(Poly::atom(Atom::Root {
                base: Box::new(self.clone()),
                index,
            })),
        };
        root.powi(p)
    }

    /// The principal square root.
    pub fn sqrt(&self) -> Expr {
        self.pow(&Rational::new(1.into(), 2.into()))
            .expect("a positive power is always defined")
    }

    /// Whether the expression mentions `symbol` anywhere.
    pub fn mentions(&self, symbol: &Symbol) -> bool {
        self.num.any_atom(|a| a.mentions(symbol))
            || self
                .den
                .iter()
                .any(|(f, _)| f.any_atom(|a| a.mentions(symbol)))
    }

    /// Whether the expression is constant in time.
    pub fn is_constant(&self) -> bool {
        !self.num.any_atom(|a| !a.is_constant())
            && !self
                .den
                .iter()
                .any(|(f, _)| f.any_atom(|a| !a.is_constant()))
    }

    /// Every symbol the expression mentions, sorted and deduplicated.
    pub fn symbols(&self) -> Vec<Symbol> {
        let mut out = Vec::new();
        collect_symbols_poly(&self.num, &mut out);
        for (f, _) in &self.den {
            collect_symbols_poly(f, &mut out);
        }
        out.sort();
        out.dedup();
        out
    }
}

fn collect_symbols_poly(p: &Poly, out: &mut Vec<Symbol>) {
    for t in p.terms() {
        for (a, _) in t.mono.factors() {
            match a {
                Atom::Symbol(s) => out.push(s.clone()),
                Atom::Sin(angle) | Atom::Cos(angle) => out.extend(angle.to_expr().symbols()),
                Atom::Root { base, .. } => out.extend(base.symbols()),
            }
        }
    }
}

/// The exact `index`-th root of a rational, when there is one (and it is
/// real: no even root of a negative number).
fn exact_root(r: &Rational, index: u32) -> Option<Rational> {
    use num_bigint::BigInt;
    fn root(n: &BigInt, index: u32) -> Option<BigInt> {
        let candidate = n.nth_root(index);
        (num_traits::pow(candidate.clone(), index as usize) == *n).then_some(candidate)
    }
    if r.is_negative() && index.is_multiple_of(2) {
        return None;
    }
    let n = root(&r.numer(), index)?;
    let d = root(&r.denom(), index)?;
    Some(Rational::new(n, d))
}

/// The least common multiple of two factor lists: every factor at its
/// larger multiplicity.
fn lcm_factors(a: &[(Poly, u32)], b: &[(Poly, u32)]) -> Vec<(Poly, u32)> {
    let mut out: Vec<(Poly, u32)> = a.to_vec();
    for (f, k) in b {
        match out.iter_mut().find(|(g, _)| g == f) {
            Some((_, m)) => *m = (*m).max(*k),
            None => out.push((f.clone(), *k)),
        }
    }
    out.sort();
    out
}

/// `common / part` multiplied out, where `part` divides `common`.
fn cofactor(common: &[(Poly, u32)], part: &[(Poly, u32)]) -> Poly {
    let mut out = Poly::one();
    for (f, k) in common {
        let have = part
            .iter()
            .find(|(g, _)| g == f)
            .map(|(_, m)| *m)
            .unwrap_or(0);
        if *k > have {
            out = out.mul(&f.pow(k - have));
        }
    }
    out
}

/// Brings `num / Π den` to canonical form: normalizes each factor (moving
/// constants and invertible monomials into the numerator), merges equal
/// factors, and cancels every factor that exactly divides the numerator.
pub(crate) fn normalize(mut num: Poly, den: Vec<(Poly, u32)>) -> Expr {
    if num.is_zero() {
        return Expr::zero();
    }
    let mut factors: Vec<(Poly, u32)> = Vec::new();
    for (f, k) in den {
        let (coef, mono, parts) = normalize_factor(&f);
        let scale = coef.pow(k as i32).recip();
        num = num.mul_monomial(&mono.pow_raw(-(k as i32))).scale(&scale);
        for (p, m) in parts {
            match factors.iter_mut().find(|(g, _)| *g == p) {
                Some((_, n)) => *n += m * k,
                None => factors.push((p, m * k)),
            }
        }
    }
    for (f, k) in factors.iter_mut() {
        while *k > 0 {
            match try_divide(&num, f) {
                Some(q) => {
                    num = q;
                    *k -= 1;
                }
                None => break,
            }
        }
    }
    factors.retain(|(_, k)| *k > 0);
    factors.sort();
    reduce_roots(Expr { num, den: factors })
}

/// Splits a denominator factor into a rational, an invertible monomial (both
/// to be moved to the numerator) and normalized factors with multiplicities.
fn normalize_factor(f: &Poly) -> (Rational, Monomial, Vec<(Poly, u32)>) {
    let (coef, content) = f.content();
    let primitive = f.div_content(&coef, &content);
    let mut invertible = Vec::new();
    let mut parts = Vec::new();
    for (atom, e) in content.factors() {
        if atom.is_invertible() {
            invertible.push((atom.clone(), *e));
        } else {
            parts.push((Poly::atom(atom.clone()), *e as u32));
        }
    }
    if !primitive.is_one() {
        match one_minus_cos_squared(&primitive) {
            Some(sin) => parts.push((sin, 2)),
            None => parts.push((primitive, 1)),
        }
    }
    (coef, Monomial(invertible), parts)
}

/// `sin x` when `p` is `1 − cos²x`: that factor is kept as sin²x so that a
/// singular configuration reads sin θ = 0 and cancels against sines.
fn one_minus_cos_squared(p: &Poly) -> Option<Poly> {
    match p.terms() {
        [one, c2] if one.mono.is_one() && one.coef.is_one() && c2.coef == -Rational::one() => {
            match c2.mono.factors() {
                [(Atom::Cos(angle), 2)] => Some(Poly::atom(Atom::Sin(angle.clone()))),
                _ => None,
            }
        }
        _ => None,
    }
}

/// Rewrites every root raised to a power at least its index: r^n with
/// n = q·index + s becomes base^q · r^s.
fn reduce_roots(e: Expr) -> Expr {
    let needs = e.num.terms().iter().any(|t| {
        t.mono
            .factors()
            .iter()
            .any(|(a, k)| matches!(a, Atom::Root { index, .. } if *k >= *index as i32))
    });
    if !needs {
        return e;
    }
    let mut total = Expr::zero();
    for Term { mono, coef } in e.num.terms() {
        let mut kept = Vec::new();
        let mut factor = Expr::rational(coef.clone());
        for (atom, k) in mono.factors() {
            match atom {
                Atom::Root { base, index } if *k >= *index as i32 => {
                    let q = k / *index as i32;
                    let s = k % *index as i32;
                    factor = factor.mul(&base.powi(q).expect("positive power"));
                    if s != 0 {
                        kept.push((atom.clone(), s));
                    }
                }
                _ => kept.push((atom.clone(), *k)),
            }
        }
        let rest = Expr {
            num: Poly::term(Monomial(kept), Rational::one()),
            den: Vec::new(),
        };
        total = total.add(&factor.mul(&rest));
    }
    let den_only = Expr {
        num: Poly::one(),
        den: e.den,
    };
    if den_only.den.is_empty() {
        total
    } else {
        total.mul(&den_only)
    }
}
